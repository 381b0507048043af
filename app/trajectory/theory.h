#pragma once
// What the paper predicts, and the checks of a run against it.

#include <optional>
#include <string>
#include <vector>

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

Settling assess_settling(const Trajectory& trajectory, const SettleRule& rule);

// Teams for which the paper's LaSalle argument does not give convergence:
// with one robot or all robots on one line, rotation about that line is not
// damped (Q of Eq. 20 is only semidefinite).
std::vector<std::string> team_warnings(const std::vector<Vec3>& robot_positions_P);

// Fills trajectory->summary from its frames and geometry.
void summarize(Trajectory* trajectory, const SettleRule& rule);

}  // namespace cot
