#pragma once
// The theory of the paper's PD law (controller type `pd`): the equilibrium of
// Eq. 23, V of Eq. 16, the closed loop linearized about the equilibrium, the
// steady squeeze (steady_state.h), and the warnings where it does not hold.

#include <string>
#include <vector>

#include "app/theory/law_theory.h"

namespace cot {

using Mat3 = Eigen::Matrix3d;

// The `pd` law's theory, as theory_for("pd") (and "pd-tracking") gives it.
const LawTheory& pd_theory();
// pd-attitude's: the PD law's equilibrium R* = ΔR_d·R_WP(0) and loads,
// without the warnings about undamped rotations and the PD loop's decay.
const LawTheory& pd_attitude_theory();

// Eq. (23): e_o* = −(1/N)·R*·ρ_o.
Vec3 predicted_error(const Eigen::Quaterniond& final_orientation, const Vec3& rho_o, std::size_t robot_count);

// Eq. (16) for the PD law, written with Σ(x_i − x_d) = N·e_c + R·ρ:
// V = kp/(2N)·|Σ(x_i − x_d)|² + ½·m·|ẋ_c|² + ½·ωᵀ·J·ω, with ω in the payload
// frame and J the whole system's inertia about C in the payload frame's axes.
double lyapunov_pd(double kp, std::size_t robot_count, const Vec3& sum_robot_offsets, double mass,
                   const Vec3& com_velocity, const Vec3& angular_velocity_P, const Mat3& J_C);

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

// The motion slowest_decay's loop linearizes, in the world frame: the active
// robots' centroid from the target, the velocity of C and ω.
struct LinearMotion {
  Vec3 centroid_offset = Vec3::Zero();
  Vec3 com_velocity = Vec3::Zero();
  Vec3 angular_velocity = Vec3::Zero();
};
// Where that loop, with the target at rest, takes `start` (at the attitude
// R_WP) in `elapsed` s: exp(A·elapsed) applied to it.
LinearMotion linearized_motion(const std::vector<Vec3>& active_robots_C, const Mat3& R_WP, double mass, const Mat3& J_C,
                               double kp, double kd, const LinearMotion& start, double elapsed);

// Teams for which the paper's LaSalle argument does not give convergence:
// with one robot or all robots on one line, rotation about that line is not
// damped (Q of Eq. 20 is only semidefinite).
std::vector<std::string> team_warnings(const std::vector<Vec3>& robot_positions_P);

}  // namespace cot
