#pragma once
// How a scene is drawn: colours, the arm's and gripper's sizes, the path's
// dashes, the floor grid and line widths. One description, web/look.json,
// serves the video (compiled in, see app/render/CMakeLists.txt) and the web
// viewer (bundled by web/build.mjs into web/src/scene.js), so a run looks
// the same in both. The keys are described in docs/rendering.md#one-look.

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "app/trajectory/trajectory.h"

namespace cot::render {

// A colour as the file writes it ("#rrggbb"), as 0..1 per channel.
using Colour = Eigen::Vector3f;

struct Look {
  Colour background;
  Colour payload;
  Colour robot;
  Colour arm;
  double arm_radius = 0.0;  // × the robot's edge
  Colour gripper;
  double gripper_edge = 0.0;  // × the robot's edge
  Colour path;
  double path_dash = 0.0;   // × the diagonal of the run's bounds
  double path_width = 0.0;  // pixels at 720 rows, in scale with the frame
  Colour grid;
  int grid_cells = 0;  // the grid's step is the largest 1, 2 or 5 × 10^k that fits this many times across the run
  double grid_width = 0.0;
  std::array<Colour, 3> axes;  // x, y, z
  double axes_width = 0.0;
  Colour target;
  double target_width = 0.0;
  // Thrust arrows: the applied force from a robot's centre, scale_m_per_N
  // metres long per newton; clipped ones (the thrust limit cut them) in
  // their own colour.
  Colour thrust;
  Colour thrust_clipped;
  double thrust_scale = 0.0;  // m per N
  double thrust_width = 0.0;  // pixels at 720 rows
  double thrust_head = 0.0;   // arrow head length, pixels at 720 rows
  // Robots whose thrusters failed, from their fault time on.
  Colour robot_off;
  Colour robot_stuck;
  // Grip-force arrows: F_i from the grip point, at a scale of the run's own
  // (grip_newtons_per_metre() in effects_overlay.h) that draws its largest
  // force grip_peak_length × the team's radius long or less.
  Colour grip;
  double grip_peak_length = 0.0;  // × team_radius()
  double grip_width = 0.0;        // pixels at 720 rows
  double grip_head = 0.0;         // arrow head length, pixels at 720 rows
  // Robots coloured by their load |F_i| / the run's peak: these colours
  // evenly spaced from 0 to 1, blended linearly between them.
  std::vector<Colour> load_colours;
  // Obstacles, drawn see-through with this opacity so that the team shows
  // behind them.
  Colour obstacle;
  double obstacle_opacity = 1.0;
  // A contact flashes at its point: a disc while in force, then a ring that
  // widens and fades for contact_flash seconds; contact_radius pixels at 720 rows.
  Colour contact;
  double contact_flash = 0.0;
  double contact_radius = 0.0;
  // The clearance plot's curve, and the safety stage's clearance on it.
  Colour clearance;
  Colour safety_clearance;
  // The reference r(t) of a moving target: its whole path and a mark at now.
  Colour reference_path;
  double reference_path_width = 0.0;  // pixels at 720 rows
};

// The colour a robot is drawn in, by what its thrusters do.
const Colour& robot_colour(const Look& look, RobotState state);

// The compiled-in web/look.json, read once.
const Look& look();

// Reads a look from JSON text; `name` names it in errors.
// @throws InputError naming the key when a value is missing or malformed.
Look parse_look(const std::string& json_text, const std::string& name);

}  // namespace cot::render
