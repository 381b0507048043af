#pragma once
// An independent model of the team for the tests: the paper's Eqs. (2)–(3)
// with the PD law (4), integrated by classical RK4 in Eigen. No Bullet.
// With ReferenceAttitude the robots add pd-attitude's torques.
// With ReferenceEffects it models the real robots of docs/scenario-format.md
// its own way: controller updates every `period_steps`, sensing `delay_steps`
// old, thrust clipped in each robot's frame and held there (turning with the
// body through every RK4 stage), robots switched off by faults.

#include <Eigen/Geometry>
#include <optional>
#include <vector>

namespace cot::test {

struct ReferenceTeam {
  double mass;                     // m, whole system
  Eigen::Matrix3d J;               // about C, payload-frame axes (robot inertias included)
  std::vector<Eigen::Vector3d> r;  // robots from C, payload frame
  Eigen::Vector3d O_from_C;        // payload centre of mass from C, payload frame
  double kp, kd;
  Eigen::Vector3d target;
};

struct ReferenceState {
  Eigen::Vector3d x_c;  // C, world
  Eigen::Vector3d v_c;
  Eigen::Quaterniond q;  // payload frame → world
  Eigen::Vector3d w;     // angular velocity, payload frame
};

struct ReferencePose {
  Eigen::Vector3d O;     // payload centre of mass, world
  Eigen::Quaterniond q;  // payload frame → world
};

struct ReferenceEffects {
  int period_steps = 1;
  int delay_steps = 0;
  std::optional<Eigen::Vector3d> thrust_limit;
  std::vector<Eigen::Matrix3d> R_PB;            // each robot's frame in P
  std::vector<std::optional<double>> off_time;  // per robot: off from the first update at or after it
};

// pd-attitude's torques (docs/controllers.md) toward a fixed attitude, the
// target at rest: every robot adds τ = kr·log(R_des·Rᵀ) − kw·ω (world), R
// the payload's attitude, so the team adds N of them; its force is the PD
// law's (pd-tracking with ẋ_d = 0).
struct ReferenceAttitude {
  double kr, kw;
  Eigen::Matrix3d R_des;  // ΔR_d·R_WP(0)
};

// Poses of the payload every `steps_per_sample` steps of dt, `samples` of them.
std::vector<ReferencePose> reference_payload_path(const ReferenceTeam& team, ReferenceState state, double dt,
                                                  int steps_per_sample, int samples);
std::vector<ReferencePose> reference_payload_path(const ReferenceTeam& team, ReferenceState state, double dt,
                                                  int steps_per_sample, int samples, const ReferenceEffects& effects);
std::vector<ReferencePose> reference_payload_path(const ReferenceTeam& team, ReferenceState state, double dt,
                                                  int steps_per_sample, int samples, const ReferenceAttitude& attitude);

}  // namespace cot::test
