#pragma once
// Grip loads (docs/loads.md): what each gripper carries and how hard the
// team squeezes the payload, measured from the body's motion whatever the
// controller. The step loop gives each recorded frame the body's motion;
// everything here is in the payload frame P or the world W.

#include <string>
#include <vector>

#include "app/analysis/grasp.h"
#include "app/trajectory/trajectory.h"

namespace cot {

using Mat3 = Eigen::Matrix3d;

// The body's motion at one instant, world frame: what physics/ reports.
struct BodyMotion {
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();
  Vec3 x_C = Vec3::Zero();    // whole body's centre of mass
  Vec3 a_C = Vec3::Zero();    // its acceleration under the applied forces
  Vec3 alpha = Vec3::Zero();  // angular acceleration
  Vec3 omega = Vec3::Zero();  // angular velocity
};

// Where the robots hold the payload.
struct LoadsModel {
  std::vector<Vec3> grip_points_P;
  std::vector<std::string> grip_point_sources;  // "scenario" or "nearest surface point"
};

// Per-frame grip loads of one team. For robot i (point mass m_r at x_i, own
// inertia J_i about x_i, external force f_i at x_i and torque τ_i about it,
// grip point g_i):
//   a_i = a_C + α × (x_i − x_C) + ω × (ω × (x_i − x_C))
//   F_i = f_i − m_r·a_i
//   M_i = (x_i − g_i) × F_i − (J_i·α + ω × J_i·ω) + τ_i
// The grasp of the grip points is built once, here, for the whole run.
class GripLoads {
 public:
  // `robot_inertia_P`: J_i about each robot's centre in P's axes (zero for
  // point robots).
  GripLoads(double robot_mass, std::vector<Mat3> robot_inertia_P, LoadsModel grips, const Vec3& payload_com_P);

  // Appends one frame of grip_forces, grip_moments and internal_force to
  // `trajectory`, for robots at x (world) with external forces f (world:
  // each robot's thrust plus the contact forces on its cube).
  // `tau`: the external torques about the robots' centres (world: the torque
  // of a robot with `actuation: "wrench"` plus the moments (p_k − x_i) × c_k
  // of the contacts on its cube; empty where there are none), which M_i carries.
  void record(const BodyMotion& motion, const std::vector<Vec3>& x, const std::vector<Vec3>& f,
              const std::vector<Vec3>& tau, Trajectory* trajectory) const;
  // F_i and M_i (world) of every robot at one instant, as record() computes them.
  void compute(const BodyMotion& motion, const std::vector<Vec3>& x, const std::vector<Vec3>& f,
               const std::vector<Vec3>& tau, std::vector<Vec3>* forces, std::vector<Vec3>* moments) const;

  const LoadsModel& grips() const { return grips_; }
  const Grasp& grasp() const { return grasp_; }

 private:
  double robot_mass_;
  std::vector<Mat3> robot_inertia_P_;
  LoadsModel grips_;
  Grasp grasp_;
};

// The measured loads summary from the recorded frames (so a reader can check
// the peaks from the file): grip points, grasp, peaks, finals and internal
// shares. The steady-state prediction is a law's (app/theory/); until one
// adds it, `steady_state` is empty and nothing is predicted.
LoadsSummary measure_loads(const Trajectory& trajectory, const GripLoads& loads);

// The robot with the largest peak |F_i| (the first of equals; 0 for no robots).
std::size_t most_loaded(const LoadsSummary& loads);

}  // namespace cot
