#pragma once
// Stage 1 of a robot's stack: what robot i senses of itself. The true state
// (position, velocity, attitude, angular velocity) goes through a delay line
// (the state from `delay` ago; the initial state before t = delay); position
// and velocity get white Gaussian noise, drawn afresh at each control update
// from the robot's own stream (seed, robot index). The attitude at t = 0 is
// known exactly: it is where the robot was put.

#include <cstddef>
#include <functional>
#include <optional>
#include <vector>

#include "app/common/random.h"
#include "app/scenario/scenario.h"
#include "controllers/controller.h"

namespace cot {

// What robot i's gripper measures: F_i and M_i over the last completed
// physics step, in the robot's own frame.
struct GripReading {
  Vec3 force_B = Vec3::Zero();
  Vec3 moment_B = Vec3::Zero();
};

// The obstacle points a robot at a position senses (docs/obstacles.md,
// "Range sensing"): the nearest point of each obstacle within range, up to
// kMaxSensedObstacles, nearest first, world frame.
inline constexpr std::size_t kMaxSensedObstacles = 8;
using ObstacleSensing = std::function<std::vector<Vec3>(const Vec3& position)>;

class RobotSensor {
 public:
  // `delay_steps`: the delay as a whole number of physics steps.
  RobotSensor(const SensingSpec& spec, long long delay_steps, std::size_t robot_index);

  // Every physics step, first: the robot's true state, all in the world frame
  // (q_WB its attitude as a unit quaternion, omega its angular velocity).
  void observe(const Vec3& position, const Vec3& velocity, const Eigen::Quaterniond& q_WB, const Vec3& omega);
  // At a control update, after this step's observe(): what the controller
  // gets: the reference r(t) as every robot gets it, with `grip` the robot's
  // own grip sensor (F_i, M_i in its frame), and with range sensing the
  // obstacle points it sees. Valid until the next sense().
  const controllers::Sensing& sense(double time, const ReferenceState& reference, const GripReading* grip);
  // With range sensing: what the last sense() saw of the obstacles, from the
  // same delayed state as its position and shifted by the same noise.
  void sense_obstacles(ObstacleSensing sensing) { obstacle_sensing_ = std::move(sensing); }
  const std::vector<Vec3>& obstacle_points() const { return obstacle_points_; }

 private:
  struct Sample {
    Vec3 position;
    Vec3 velocity;
    Eigen::Quaterniond q_WB;
    Vec3 omega;
  };
  // No draws at σ = 0: the stream and the sums stay exactly those of the
  // ideal model (and the update makes no call).
  Vec3 noisy(const Vec3& value, double sigma) { return sigma == 0.0 ? value : Vec3(value + noise(sigma)); }
  Vec3 noise(double sigma);

  std::vector<Sample> history_;  // ring of the last delay_steps + 1 states
  std::size_t next_ = 0;         // the slot observe() writes next
  bool wrapped_ = false;         // every slot has been written
  bool observed_ = false;        // the first observe() has written the initial attitude
  double position_sigma_;
  double velocity_sigma_;
  Random random_;
  ObstacleSensing obstacle_sensing_;
  std::vector<Vec3> obstacle_points_;
  // What sense() gives, filled in place at each update: every field that
  // can change is written each time (the obstacle points past those seen
  // are zeroed); the initial attitude is written once, at the first
  // observe(); without range sensing the obstacle fields stay zero, and
  // without a grip reading the grip fields. A controller gets it through a
  // const pointer (controllers.md).
  controllers::Sensing sensing_{};
};

}  // namespace cot
