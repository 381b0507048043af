#pragma once
// What the paper predicts, and the checks of a run against it.

#include <optional>
#include <string>
#include <vector>

#include "app/trajectory/loads.h"
#include "app/trajectory/trajectory.h"

namespace cot {

using Mat3 = Eigen::Matrix3d;

// ρ_o = Σ r_{i,o}: robots measured from the payload's centre of mass O, in P.
Vec3 rho_o(const std::vector<Vec3>& robot_positions_P, const Vec3& payload_com_P);

// Eq. (23): e_o* = −(1/N)·R*·ρ_o.
Vec3 predicted_error(const Eigen::Quaterniond& final_orientation, const Vec3& rho_o, std::size_t robot_count);

// Eq. (16) for the PD law, written with Σ(x_i − x_d) = N·e_c + R·ρ:
// V = kp/(2N)·|Σ(x_i − x_d)|² + ½·m·|ẋ_c|² + ½·ωᵀ·J·ω, with ω in the payload
// frame and J the whole system's inertia about C in the payload frame's axes.
double lyapunov_pd(double kp, std::size_t robot_count, const Vec3& sum_robot_offsets, double mass,
                   const Vec3& com_velocity, const Vec3& angular_velocity_P, const Mat3& J_C);

struct Settling {
  bool settled = false;
  std::optional<double> time;
};

// The ideal-model rule (docs/trajectory-format.md): at rest at the last frame,
// the active robots' centroid on the target, then the band test backwards.
Settling assess_settling(const Trajectory& trajectory, const SettleRule& rule);

// Share of the run's time, at its end, over which noisy runs are judged.
inline constexpr double kNoiseWindowShare = 0.25;
// Noise jitters ω by about 2e-4 rad/s on the shipped noisy team; a payload
// still spinning at 1e-2 rad/s is not settled.
inline constexpr double kNoisyAngularSpeedFactor = 100.0;

// The rule for runs with sensing noise, which never come to rest: over the
// final window, the mean of e_o in its first half and in its second half
// must agree within `position_band`, the active robots' mean centroid must
// be within `position_band` of the target, and the mean |ω| must be at most
// kNoisyAngularSpeedFactor·`angular_speed`, so a drifting, swinging or
// spinning payload is not settled. The attitude itself is not held still:
// the PD law has no attitude stiffness (every attitude is an equilibrium),
// so noise makes it wander (about 2 mrad in 30 s on the shipped noisy team)
// without moving |e_o*| = |ρ_o|/N. Settling time: the earliest frame from
// which e_o stays within max(position_band, 4·σ) of the window's mean.
Settling assess_noisy_settling(const Trajectory& trajectory, const SettleRule& rule, NoiseStatistics* statistics);

// The closed loop of Eqs. (2)–(4) linearized about the equilibrium at
// attitude R_WP: the slowest decay time constant (1 / −Re λ, s) of the modes
// that are mostly translation and of those mostly rotation; infinity for an
// undamped or growing mode. Zero eigenvalues (orientation is neutral: every
// attitude is an equilibrium) are not modes that decay and are left out.
struct DecayTimes {
  double translation = 0.0;
  double rotation = 0.0;
};
DecayTimes slowest_decay(const std::vector<Vec3>& active_robots_C, const Mat3& R_WP, double mass, const Mat3& J_C,
                         double kp, double kd);

// The codes of summary.warning_codes, one per kind of warning
// (docs/trajectory-format.md): stable, for tables and scripts to match.
inline constexpr const char* kDegenerateTeamCode = "degenerate_team";
inline constexpr const char* kSlowToSettleCode = "slow_to_settle";
inline constexpr const char* kThrustLimitBindingCode = "thrust_limit_binding";

// Teams for which the paper's LaSalle argument does not give convergence:
// with one robot or all robots on one line, rotation about that line is not
// damped (Q of Eq. 20 is only semidefinite).
std::vector<std::string> team_warnings(const std::vector<Vec3>& robot_positions_P);

// What the theory needs beyond the frames and the geometry.
struct TeamModel {
  double kp = 0.0;
  double kd = 0.0;
  double mass = 0.0;            // whole system
  Vec3 com = Vec3::Zero();      // C in P
  Mat3 inertia = Mat3::Zero();  // about C, P's axes
  double duration = 0.0;        // the run's simulated length (s)
  // The effects in force, faults and thrust records from the step loop;
  // empty for the ideal model. summarize() adds the prediction and noise.
  std::optional<EffectsSummary> effects;
  // The grip points and their grasp; summary.loads is written when the
  // frames have grip loads.
  LoadsModel loads;
  // For the steady-state tolerance (docs/loads.md): σ of each axis of a
  // robot's force from sensing noise, and the sensing delay plus the control
  // period (s).
  double force_noise = 0.0;
  double control_lag = 0.0;
};

// Fills trajectory->summary (and the lyapunov column) from its frames, its
// geometry and `model`.
void summarize(Trajectory* trajectory, const SettleRule& rule, const TeamModel& model);

}  // namespace cot
