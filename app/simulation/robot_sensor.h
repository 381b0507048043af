#pragma once
// Stage 1 of a robot's stack: what robot i senses of itself. The true state
// goes through a delay line (the state from `delay` ago; the initial state
// before t = delay) and gets white Gaussian noise, drawn afresh at each
// control update from the robot's own stream (seed, robot index).

#include <cstddef>
#include <functional>
#include <vector>

#include "app/common/random.h"
#include "app/scenario/scenario.h"
#include "controllers/controller.h"

namespace cot {

// The obstacle points a robot at a position senses (docs/obstacles.md,
// "Range sensing"): the nearest point of each obstacle within range, up to
// kMaxSensedObstacles, nearest first, world frame.
inline constexpr std::size_t kMaxSensedObstacles = 8;
using ObstacleSensing = std::function<std::vector<Vec3>(const Vec3& position)>;

class RobotSensor {
 public:
  // `delay_steps`: the delay as a whole number of physics steps.
  RobotSensor(const SensingSpec& spec, long long delay_steps, std::size_t robot_index);

  // Every physics step, first: the robot's true position and velocity (world).
  void observe(const Vec3& position, const Vec3& velocity);
  // At a control update, after this step's observe(): what the controller gets.
  controllers::RobotSensing sense(double time, const Vec3& target);
  // With range sensing: what the last sense() saw of the obstacles, from the
  // same delayed state as its position and shifted by the same noise.
  void sense_obstacles(ObstacleSensing sensing) { obstacle_sensing_ = std::move(sensing); }
  const std::vector<Vec3>& obstacle_points() const { return obstacle_points_; }

 private:
  struct Sample {
    Vec3 position;
    Vec3 velocity;
  };
  Vec3 noisy(const Vec3& value, double sigma);

  std::vector<Sample> history_;  // ring of the last delay_steps + 1 states
  std::size_t next_ = 0;         // the slot observe() writes next
  bool wrapped_ = false;         // every slot has been written
  double position_sigma_;
  double velocity_sigma_;
  Random random_;
  ObstacleSensing obstacle_sensing_;
  std::vector<Vec3> obstacle_points_;
};

}  // namespace cot
