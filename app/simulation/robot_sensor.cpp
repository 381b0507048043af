#include "app/simulation/robot_sensor.h"

#include <cstring>

namespace cot {

RobotSensor::RobotSensor(const SensingSpec& spec, long long delay_steps, std::size_t robot_index)
    : history_(static_cast<std::size_t>(delay_steps) + 1),
      position_sigma_(spec.position_noise),
      velocity_sigma_(spec.velocity_noise),
      random_({spec.seed, robot_index}) {}

namespace {

static_assert(sizeof(controllers::Sensing::obstacle_points) / sizeof(controllers::Sensing::obstacle_points[0]) ==
              kMaxSensedObstacles);

// Copied whole: stores of the widths the controller's loads read back
// (a load that spans two narrower stores waits for both to reach the cache,
// which was most of the cost of a PD update).
void put(const Vec3& v, double out[3]) { std::memcpy(out, v.data(), 3 * sizeof(double)); }

// w, x, y, z: the order of the plug-in interface.
void put(const Eigen::Quaterniond& q, double out[4]) {
  out[0] = q.w();
  out[1] = q.x();
  out[2] = q.y();
  out[3] = q.z();
}

}  // namespace

void RobotSensor::observe(const Vec3& position, const Vec3& velocity, const Eigen::Quaterniond& q_WB,
                          const Vec3& omega) {
  if (!observed_) {
    observed_ = true;
    put(q_WB, sensing_.initial_orientation);
  }
  history_[next_] = {position, velocity, q_WB, omega};
  // Counted, not taken modulo the ring's size: a division per robot and step
  // was a tenth of the loop's overhead.
  if (++next_ == history_.size()) {
    next_ = 0;
    wrapped_ = true;
  }
}

const controllers::Sensing& RobotSensor::sense(double time, const ReferenceState& reference, const GripReading* grip) {
  // The ring holds the last delay + 1 states; once full, the oldest (the
  // state from `delay` ago) is the slot written next. Before t = delay it
  // has not wrapped, and slot 0 still holds the initial state.
  const Sample& s = history_[wrapped_ ? next_ : 0];
  const Vec3 position = noisy(s.position, position_sigma_);
  const Vec3 velocity = noisy(s.velocity, velocity_sigma_);
  controllers::Sensing& sensing = sensing_;
  if (obstacle_sensing_) {
    // Seen relative to the robot, placed with its own position estimate.
    obstacle_points_ = obstacle_sensing_(s.position);
    for (Vec3& p : obstacle_points_) p += position - s.position;
    sensing.obstacle_count = static_cast<int>(obstacle_points_.size());
    for (std::size_t k = 0; k < kMaxSensedObstacles; ++k) {
      if (k < obstacle_points_.size())
        put(obstacle_points_[k], sensing.obstacle_points[k]);
      else
        put(Vec3::Zero(), sensing.obstacle_points[k]);
    }
  }
  sensing.time = time;
  put(position, sensing.position);
  put(velocity, sensing.velocity);
  put(s.q_WB, sensing.orientation);
  put(s.omega, sensing.angular_velocity);
  put(reference.position, sensing.target_position);
  put(reference.velocity, sensing.target_velocity);
  put(reference.rotation, sensing.target_rotation);
  put(reference.angular_velocity, sensing.target_angular_velocity);
  // Without a grip sensor the readings stay zero: written only while there is one, or the update it goes.
  if (grip || sensing.has_grip) {
    sensing.has_grip = grip ? 1 : 0;
    put(grip ? grip->force_B : Vec3::Zero(), sensing.grip_force);
    put(grip ? grip->moment_B : Vec3::Zero(), sensing.grip_torque);
  }
  return sensing;
}

Vec3 RobotSensor::noise(double sigma) {
  const double nx = random_.normal();
  const double ny = random_.normal();
  const double nz = random_.normal();
  return sigma * Vec3(nx, ny, nz);
}

}  // namespace cot
