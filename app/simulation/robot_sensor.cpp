#include "app/simulation/robot_sensor.h"

namespace cot {

RobotSensor::RobotSensor(const SensingSpec& spec, long long delay_steps, std::size_t robot_index)
    : history_(static_cast<std::size_t>(delay_steps) + 1),
      position_sigma_(spec.position_noise),
      velocity_sigma_(spec.velocity_noise),
      random_({spec.seed, robot_index}) {}

void RobotSensor::observe(const Vec3& position, const Vec3& velocity) {
  history_[next_] = {position, velocity};
  // Counted, not taken modulo the ring's size: a division per robot and step
  // was a tenth of the loop's overhead.
  if (++next_ == history_.size()) {
    next_ = 0;
    wrapped_ = true;
  }
}

controllers::RobotSensing RobotSensor::sense(double time, const Vec3& target) {
  // The ring holds the last delay + 1 states; once full, the oldest (the
  // state from `delay` ago) is the slot written next. Before t = delay it
  // has not wrapped, and slot 0 still holds the initial state.
  const Sample& s = history_[wrapped_ ? next_ : 0];
  const Vec3 position = noisy(s.position, position_sigma_);
  const Vec3 velocity = noisy(s.velocity, velocity_sigma_);
  if (obstacle_sensing_) {
    // Seen relative to the robot, placed with its own position estimate.
    obstacle_points_ = obstacle_sensing_(s.position);
    for (Vec3& p : obstacle_points_) p += position - s.position;
  }
  controllers::RobotSensing sensing;
  sensing.time = time;
  sensing.position = {position.x(), position.y(), position.z()};
  sensing.velocity = {velocity.x(), velocity.y(), velocity.z()};
  sensing.target = {target.x(), target.y(), target.z()};
  return sensing;
}

Vec3 RobotSensor::noisy(const Vec3& value, double sigma) {
  // No draws at σ = 0: the stream and the sums stay exactly those of the ideal model.
  if (sigma == 0.0) return value;
  const double nx = random_.normal();
  const double ny = random_.normal();
  const double nz = random_.normal();
  return value + sigma * Vec3(nx, ny, nz);
}

}  // namespace cot
