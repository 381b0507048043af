#pragma once
// The scene at one instant, sampled from a trajectory between its frames.

#include <Eigen/Geometry>
#include <cmath>
#include <cstddef>
#include <vector>

#include "app/trajectory/trajectory.h"

namespace cot::render {

// A contact as the scene flashes it (docs/rendering.md#obstacles): a mark
// while it is in force, and for a while after it began, a ring that widens
// and fades.
struct ContactMark {
  Vec3 point = Vec3::Zero();  // world
  double age = 0.0;           // s since the frame it began (a ring), or 0 (in force now)
  double fade = 0.0;          // a ring's age as a share of its flash, in [0, 1)
  bool in_force = false;
};

struct SceneState {
  double time = 0.0;
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();  // payload frame P in the world
  Vec3 p_WO = Vec3::Zero();                                // payload centre of mass O
  std::vector<Vec3> robot_positions;                       // robot centres, world
  // x_d: the reference r(t) of a moving target (lerped between frames), else the target.
  Vec3 reference = Vec3::Zero();
  double error_norm = 0.0;  // |e_o| = |x_o − x_d|
  // As recorded at the last frame at or before `time` (the force is held
  // between control updates, a state changes at one): the applied force
  // (world), and with robot effects each robot's state and whether its
  // thrust was clipped (empty without effects).
  std::vector<Vec3> robot_forces;
  std::vector<RobotState> robot_states;
  std::vector<bool> robot_clipped;
  // With gripper loads (empty without), as recorded at the same frame: each
  // robot's grip force F_i (world) and ‖F_int‖.
  std::vector<Vec3> grip_forces;
  double internal_force = 0.0;
  // With obstacles (NaN without), at the same frame: the clearance (m).
  double clearance = std::nan("");
  // The contacts to flash: contact_marks(), which sample_scene leaves to
  // the caller (empty), as only it knows how long a flash lasts.
  std::vector<ContactMark> contacts;
  // Frames [0, path_frames) of the trajectory lie at or before `time`: the
  // part of the centre-of-mass path drawn so far.
  std::size_t path_frames = 0;

  RobotState robot_state(std::size_t i) const {
    return i < robot_states.size() ? robot_states[i] : RobotState::kActive;
  }
  bool clipped(std::size_t i) const { return i < robot_clipped.size() && robot_clipped[i]; }
};

// Robot i's frame B_i in the payload frame P (identity unless the scenario
// turns it).
Eigen::Matrix3d robot_rotation(const TeamGeometry& geometry, std::size_t i);

// Interpolates linearly between the two frames around `time` (positions
// lerped, the orientation slerped), clamped to the trajectory's time span.
// @throws std::invalid_argument for a trajectory with no frames.
SceneState sample_scene(const Trajectory& trajectory, double time);

// The contacts to flash at `time`, held at the frame at or before it: a mark
// at each contact it shows (Trajectory::shown_contacts: its own or, where
// none, those before the next frame), and a ring at each contact that began
// (its obstacle and part not shown the frame before) less than `flash`
// simulated seconds before `time`. Empty without obstacles.
std::vector<ContactMark> contact_marks(const Trajectory& trajectory, double time, double flash);

// Every point the scene occupies over the whole run, as an axis-aligned box
// in the world: the payload (its parts' extent around the path of O), the
// robots, the target and a moving target's reference path (not the
// obstacles: a wall would take the view from the team).
Eigen::AlignedBox3d scene_bounds(const Trajectory& trajectory);

// Radius of a sphere about O that holds the payload and the robots.
double team_radius(const Trajectory& trajectory);

}  // namespace cot::render
