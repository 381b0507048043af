#pragma once
// What the video shows of obstacles and moving targets
// (docs/rendering.md#obstacles-and-moving-targets), drawn with OpenCV on the
// read-back image over the scene, like the target marker: the contacts
// flashed where and when they happen, the reference r(t) at now, and the
// facts panel's lines on clearance, contacts and the outcome. The
// obstacles themselves and the reference path are in the scene
// (scene_renderer.h); the clearance inset is the overlay's (overlay.h).

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "app/render/camera.h"
#include "app/render/scene_state.h"
#include "app/trajectory/trajectory.h"

namespace cot::render {

// Whether the trajectory holds obstacles (summary.obstacles and a clearance
// at every frame); a file of a scenario without them does not.
bool has_obstacles(const Trajectory& trajectory);

// Each contact of `state`: a filled disc while in force, and a ring that
// widens from look().contact_radius to three times it and thins as it ages
// over its flash (ContactMark::fade). `scale`: pixels per pixel at 720 rows.
void draw_contacts(cv::Mat& bgr, const SceneState& state, const Camera& camera, double scale);

// A moving target's reference at now: a small ring in look().reference_path
// with "r(t)"; nothing for a fixed target (which has its own marker).
void draw_reference_mark(cv::Mat& bgr, const Trajectory& trajectory, const SceneState& state, const Camera& camera,
                         double scale);

// The facts panel's lines: with a moving target, the reference
// ("reference: 3 waypoints, linear"); with obstacles, the clearance now and
// its least, the contacts now and over the run, and the run's outcome.
std::vector<std::string> obstacle_facts(const Trajectory& trajectory, const SceneState& state);

}  // namespace cot::render
