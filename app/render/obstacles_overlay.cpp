#include "app/render/obstacles_overlay.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "app/render/chart.h"
#include "app/render/effects_overlay.h"
#include "app/render/look.h"
#include "app/trajectory/measures.h"

namespace cot::render {
namespace {

std::string format(const char* pattern, double a, double b = 0.0) {
  char text[96];
  std::snprintf(text, sizeof text, pattern, a, b);
  return text;
}

}  // namespace

bool has_obstacles(const Trajectory& trajectory) {
  return trajectory.summary.obstacles.has_value() && trajectory.clearance.size() == trajectory.frame_count() &&
         trajectory.contacts.size() == trajectory.frame_count();
}

void draw_contacts(cv::Mat& bgr, const SceneState& state, const Camera& camera, double scale) {
  const Look& l = look();
  const cv::Scalar colour = bgr_of(l.contact);
  const double radius = l.contact_radius * scale;
  for (const ContactMark& mark : state.contacts) {
    const Eigen::Vector3d p = camera.project(mark.point, bgr.cols, bgr.rows);
    if (p.z() <= 0.0) continue;
    const cv::Point2d c(p.x(), p.y());
    if (mark.in_force) {
      cv::circle(bgr, c, std::max(2, static_cast<int>(0.6 * radius)), colour, cv::FILLED, cv::LINE_AA);
      continue;
    }
    const double share = std::clamp(mark.fade, 0.0, 1.0);
    const int thickness = std::max(1, static_cast<int>(std::lround((1.0 - share) * 3.0 * scale)));
    cv::circle(bgr, c, static_cast<int>(radius * (1.0 + 2.0 * share)), colour, thickness, cv::LINE_AA);
  }
}

void draw_reference_mark(cv::Mat& bgr, const Trajectory& trajectory, const SceneState& state, const Camera& camera,
                         double scale) {
  if (trajectory.reference_position.empty()) return;
  const Eigen::Vector3d p = camera.project(state.reference, bgr.cols, bgr.rows);
  if (p.z() <= 0.0) return;
  const cv::Scalar colour = bgr_of(look().reference_path);
  const cv::Point2d c(p.x(), p.y());
  const int thickness = std::max(1, static_cast<int>(std::lround(2 * scale)));
  cv::circle(bgr, c, static_cast<int>(6 * scale), colour, thickness, cv::LINE_AA);
  cv::circle(bgr, c, std::max(1, static_cast<int>(2 * scale)), colour, cv::FILLED, cv::LINE_AA);
  draw_text(bgr, "r(t)", cv::Point(static_cast<int>(c.x + 9 * scale), static_cast<int>(c.y + 16 * scale)), 0.5 * scale,
            colour);
}

std::vector<std::string> obstacle_facts(const Trajectory& trajectory, const SceneState& state) {
  std::vector<std::string> lines;
  if (trajectory.reference) {
    const std::size_t count = trajectory.reference->waypoints.size();
    lines.push_back("reference: " + std::to_string(count) + (count == 1 ? " waypoint, " : " waypoints, ") +
                    trajectory.reference->interpolation);
  }
  if (!has_obstacles(trajectory)) return lines;
  const ObstaclesSummary& o = *trajectory.summary.obstacles;
  lines.push_back(format("clearance = %.4f m (least %.4f m", state.clearance, o.min_clearance) +
                  format(" at %.2f s)", o.min_clearance_time));
  const auto now = static_cast<double>(
      std::count_if(state.contacts.begin(), state.contacts.end(), [](const ContactMark& m) { return m.in_force; }));
  if (!o.first_contact_time) {
    lines.emplace_back("contacts: none in the run");
  } else {
    lines.push_back(
        format("contacts: %.0f now; first at %.2f s", now, *o.first_contact_time) +
        format(o.contact_events == 1 ? ", %.0f event" : ", %.0f events", static_cast<double>(o.contact_events)));
    // The per-step peak grows as 1/dt for the same impact, so the episode's
    // impulse and mean force are shown; files before episodes have only it.
    const ContactEpisode* episode = largest_contact_episode(o);
    lines.push_back(episode ? format("largest contact: %.3g N·s over %.3g s", episode->impulse, episode->duration) +
                                  format(", mean %.3g N", episode->mean_force)
                            : format("contact force: %.3g N at most in one step", o.peak_normal_force));
  }
  lines.push_back("outcome: " + o.outcome);
  return lines;
}

}  // namespace cot::render
