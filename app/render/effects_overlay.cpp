#include "app/render/effects_overlay.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <sstream>

namespace cot::render {
namespace {

// Characters of a prediction's text, which wraps in the panel.
constexpr std::size_t kFactsWidth = 64;

std::string seconds(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g s", value);
  return text;
}

const char* mode_word(RobotState state) { return state == RobotState::kOff ? "off" : "stuck"; }

cv::Point2d pixel(const Eigen::Vector3d& projected) { return {projected.x(), projected.y()}; }

// Pixels per metre at `p` across the view: how large a robot looks there.
double pixels_per_metre(const Camera& camera, const Vec3& p, const cv::Size& size) {
  const Vec3 forward = (camera.look_at - camera.eye).normalized();
  Vec3 right = forward.cross(Vec3::UnitZ());
  right = right.norm() > 1e-9 ? right.normalized() : Vec3::UnitX();
  const Eigen::Vector3d a = camera.project(p, size.width, size.height);
  const Eigen::Vector3d b = camera.project(p + right, size.width, size.height);
  return (b.head<2>() - a.head<2>()).norm();
}

}  // namespace

cv::Scalar bgr_of(const Colour& c) { return cv::Scalar(255.0 * c.z(), 255.0 * c.y(), 255.0 * c.x()); }

void draw_world_arrow(cv::Mat& bgr, const Camera& camera, const Vec3& from, const Vec3& to, const cv::Scalar& colour,
                      int thickness, double head) {
  const cv::Size size = bgr.size();
  const Eigen::Vector3d a = camera.project(from, size.width, size.height);
  const Eigen::Vector3d b = camera.project(to, size.width, size.height);
  if (a.z() <= camera.near_plane || b.z() <= camera.near_plane) return;
  const cv::Point2d start = pixel(a), along = pixel(b) - start;
  const double length = std::hypot(along.x, along.y);
  if (length < 1.0) return;
  // The head is `head` pixels long, or less on a short arrow, so that a small
  // force still reads as an arrow.
  const cv::Point2d direction = along / length, across(-direction.y, direction.x);
  const double h = std::min(head, 0.45 * length);
  const cv::Point2d tip = start + along, base = tip - h * direction;
  cv::line(bgr, start, base, colour, thickness, cv::LINE_AA);
  const cv::Point corners[3] = {tip, base + 0.5 * h * across, base - 0.5 * h * across};
  cv::fillConvexPoly(bgr, corners, 3, colour, cv::LINE_AA);
}

bool draws_thrust_arrows(const Trajectory& trajectory, bool asked) {
  return asked || trajectory.summary.effects.has_value();
}

std::vector<ThrustArrow> thrust_arrows(const SceneState& state) {
  std::vector<ThrustArrow> arrows;
  const std::size_t count = std::min(state.robot_positions.size(), state.robot_forces.size());
  for (std::size_t i = 0; i < count; ++i) {
    const Vec3& centre = state.robot_positions[i];
    arrows.push_back({centre, centre + look().thrust_scale * state.robot_forces[i], state.clipped(i)});
  }
  return arrows;
}

std::string thrust_scale_label() {
  char text[64];
  std::snprintf(text, sizeof text, "thrust arrows: 1 N = %g m", look().thrust_scale);
  return text;
}

std::vector<std::string> wrap_words(const std::string& text, std::size_t width) {
  std::vector<std::string> lines;
  std::istringstream words(text);
  std::string word, line;
  while (words >> word) {
    if (!line.empty() && line.size() + 1 + word.size() > width) {
      lines.push_back(line);
      line.clear();
    }
    line += (line.empty() ? "" : " ") + word;
  }
  if (!line.empty()) lines.push_back(line);
  return lines;
}

EffectsOverlay::EffectsOverlay(const Trajectory& trajectory, bool thrust_arrows)
    : trajectory_(trajectory), arrows_(draws_thrust_arrows(trajectory, thrust_arrows)) {
  const auto& effects = trajectory.summary.effects;
  if (!effects) return;
  std::string names;
  for (const auto& name : effects->in_force) {
    std::string words = name;
    std::replace(words.begin(), words.end(), '_', ' ');
    names += (names.empty() ? "" : ", ") + words;
  }
  fixed_facts_.push_back("effects: " + names);
  for (const auto& line : wrap_words("prediction: " + effects->prediction, kFactsWidth)) fixed_facts_.push_back(line);
}

std::vector<std::string> EffectsOverlay::facts(const SceneState& state) const {
  std::vector<std::string> lines = fixed_facts_;
  if (!trajectory_.summary.effects) return lines;
  for (const auto& fault : trajectory_.summary.effects->faults)
    if (fault.acted_at && *fault.acted_at <= state.time)
      lines.push_back("robot " + std::to_string(fault.robot) + " " + fault.mode + " since " + seconds(*fault.acted_at));
  return lines;
}

void EffectsOverlay::draw_marks(cv::Mat& bgr, const SceneState& state, const Camera& camera, double scale) const {
  const Look& l = look();
  const cv::Size size = bgr.size();
  const int thickness = std::max(1, static_cast<int>(std::lround(l.thrust_width * scale)));
  for (std::size_t i = 0; i < state.robot_positions.size(); ++i) {
    const RobotState robot = state.robot_state(i);
    if (robot == RobotState::kActive) continue;
    const Vec3& centre = state.robot_positions[i];
    const Eigen::Vector3d c = camera.project(centre, size.width, size.height);
    if (c.z() <= camera.near_plane) continue;
    // Reaching past the cube's silhouette, so the mark shows on the dark cube too.
    const double r = 0.85 * trajectory_.geometry.robot_size * pixels_per_metre(camera, centre, size);
    const cv::Scalar colour = bgr_of(robot_colour(l, robot));
    const cv::Point2d p = pixel(c);
    if (robot == RobotState::kOff) {
      cv::line(bgr, p + cv::Point2d(-r, -r), p + cv::Point2d(r, r), colour, thickness, cv::LINE_AA);
      cv::line(bgr, p + cv::Point2d(-r, r), p + cv::Point2d(r, -r), colour, thickness, cv::LINE_AA);
    } else {
      cv::circle(bgr, p, static_cast<int>(std::lround(1.2 * r)), colour, thickness, cv::LINE_AA);
    }
    draw_text(bgr, mode_word(robot), cv::Point(static_cast<int>(p.x + 1.3 * r), static_cast<int>(p.y - 0.9 * r)),
              0.5 * scale, colour);
  }
  if (!arrows_) return;
  for (const auto& arrow : thrust_arrows(state))
    draw_world_arrow(bgr, camera, arrow.from, arrow.to, bgr_of(arrow.clipped ? l.thrust_clipped : l.thrust), thickness,
                     l.thrust_head * scale);
}

std::vector<ChartMark> fault_marks(const Trajectory& trajectory) {
  std::vector<ChartMark> marks;
  if (!trajectory.summary.effects) return marks;
  for (const auto& fault : trajectory.summary.effects->faults) {
    if (!fault.acted_at) continue;
    const RobotState mode = fault.mode == "off" ? RobotState::kOff : RobotState::kStuck;
    marks.push_back({*fault.acted_at, bgr_of(robot_colour(look(), mode)),
                     "robot " + std::to_string(fault.robot) + " " + fault.mode + " at " + seconds(*fault.acted_at)});
  }
  return marks;
}

void EffectsOverlay::draw_fault_times(cv::Mat& inset, const ChartAxes& axes) const {
  for (const auto& mark : fault_marks(trajectory_)) axes.draw_mark(inset, mark);
}

}  // namespace cot::render
