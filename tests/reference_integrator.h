#pragma once
// An independent model of the team for the tests: the paper's Eqs. (2)–(3)
// with the PD law (4), integrated by classical RK4 in Eigen. No Bullet.

#include <Eigen/Geometry>
#include <vector>

namespace cot::test {

struct ReferenceTeam {
  double mass;                     // m, whole system
  Eigen::Matrix3d J;               // about C, payload-frame axes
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

// Poses of the payload every `steps_per_sample` steps of dt, `samples` of them.
std::vector<ReferencePose> reference_payload_path(const ReferenceTeam& team, ReferenceState state, double dt,
                                                  int steps_per_sample, int samples);

}  // namespace cot::test
