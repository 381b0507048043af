#include "app/render/look.h"

#include <cstdlib>
#include <nlohmann/json.hpp>

#include "app/common/json_node.h"
#include "app/render/look_json.h"  // generated: kLookJson, the text of web/look.json

namespace cot::render {
namespace {

Colour colour(const JsonNode& node) {
  const std::string text = node.string();
  const bool hex =
      text.size() == 7 && text[0] == '#' && text.find_first_not_of("0123456789abcdefABCDEF", 1) == std::string::npos;
  if (!hex) node.fail("must be a colour \"#rrggbb\"");
  const long value = std::strtol(text.c_str() + 1, nullptr, 16);
  return Colour(static_cast<float>((value >> 16) & 0xff), static_cast<float>((value >> 8) & 0xff),
                static_cast<float>(value & 0xff)) /
         255.0f;
}

}  // namespace

Look parse_look(const std::string& json_text, const std::string& name) {
  nlohmann::json value;
  try {
    value = nlohmann::json::parse(json_text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(name + ": not JSON: " + e.what());
  }
  const JsonNode root(value, "", name);
  root.expect_object({"format", "background", "payload", "robot", "arm", "gripper", "path", "floor", "axes", "target",
                      "thrust", "failed", "grip", "report", "obstacle", "contact", "clearance", "safety_clearance",
                      "reference_path"});
  if (root.at("format").string() != "cotransport.look/1") root.at("format").fail("must be \"cotransport.look/1\"");
  root.at("payload").expect_object({"color"});
  root.at("robot").expect_object({"color"});
  root.at("arm").expect_object({"color", "radius"});
  root.at("gripper").expect_object({"color", "edge"});
  root.at("path").expect_object({"color", "dash", "width"});
  root.at("floor").expect_object({"grid_color", "cells", "width"});
  root.at("axes").expect_object({"colors", "width"});
  root.at("target").expect_object({"color", "width"});
  root.at("thrust").expect_object({"color", "clipped_color", "scale_m_per_N", "width", "head"});
  root.at("failed").expect_object({"off_color", "stuck_color"});
  root.at("grip").expect_object({"color", "peak_length", "width", "head", "load_colors"});
  root.at("obstacle").expect_object({"color", "opacity"});
  root.at("contact").expect_object({"color", "flash", "radius"});
  root.at("clearance").expect_object({"color"});
  root.at("safety_clearance").expect_object({"color"});
  root.at("reference_path").expect_object({"color", "width"});
  Look look;
  look.background = colour(root.at("background"));
  look.payload = colour(root.at("payload").at("color"));
  look.robot = colour(root.at("robot").at("color"));
  look.arm = colour(root.at("arm").at("color"));
  look.arm_radius = root.at("arm").at("radius").positive();
  look.gripper = colour(root.at("gripper").at("color"));
  look.gripper_edge = root.at("gripper").at("edge").non_negative();
  look.path = colour(root.at("path").at("color"));
  look.path_dash = root.at("path").at("dash").positive();
  look.path_width = root.at("path").at("width").positive();
  const JsonNode floor = root.at("floor");
  look.grid = colour(floor.at("grid_color"));
  look.grid_cells = static_cast<int>(floor.at("cells").positive());
  if (look.grid_cells != floor.at("cells").number()) floor.at("cells").fail("must be a whole number");
  look.grid_width = floor.at("width").positive();
  const JsonNode axes = root.at("axes").at("colors");
  if (axes.array_size() != 3) axes.fail("must hold 3 colours (x, y, z)");
  for (std::size_t i = 0; i < 3; ++i) look.axes[i] = colour(axes.element(i));
  look.axes_width = root.at("axes").at("width").positive();
  look.target = colour(root.at("target").at("color"));
  look.target_width = root.at("target").at("width").positive();
  const JsonNode thrust = root.at("thrust");
  look.thrust = colour(thrust.at("color"));
  look.thrust_clipped = colour(thrust.at("clipped_color"));
  look.thrust_scale = thrust.at("scale_m_per_N").positive();
  look.thrust_width = thrust.at("width").positive();
  look.thrust_head = thrust.at("head").positive();
  look.robot_off = colour(root.at("failed").at("off_color"));
  look.robot_stuck = colour(root.at("failed").at("stuck_color"));
  const JsonNode grip = root.at("grip");
  look.grip = colour(grip.at("color"));
  look.grip_peak_length = grip.at("peak_length").positive();
  look.grip_width = grip.at("width").positive();
  look.grip_head = grip.at("head").positive();
  const JsonNode load_colours = grip.at("load_colors");
  if (load_colours.array_size() < 2) load_colours.fail("must hold at least 2 colours (no load, the run's peak)");
  for (std::size_t i = 0; i < load_colours.array_size(); ++i)
    look.load_colours.push_back(colour(load_colours.element(i)));
  // The campaign report's colours: checked here too, though only the web page draws them.
  const JsonNode report = root.at("report");
  report.expect_object({"mean_color", "theory_color"});
  colour(report.at("mean_color"));
  colour(report.at("theory_color"));
  look.obstacle = colour(root.at("obstacle").at("color"));
  look.obstacle_opacity = root.at("obstacle").at("opacity").positive_at_most(1.0);
  const JsonNode contact = root.at("contact");
  look.contact = colour(contact.at("color"));
  look.contact_flash = contact.at("flash").positive();
  look.contact_radius = contact.at("radius").positive();
  look.clearance = colour(root.at("clearance").at("color"));
  look.safety_clearance = colour(root.at("safety_clearance").at("color"));
  look.reference_path = colour(root.at("reference_path").at("color"));
  look.reference_path_width = root.at("reference_path").at("width").positive();
  return look;
}

const Colour& robot_colour(const Look& look, RobotState state) {
  switch (state) {
    case RobotState::kOff:
      return look.robot_off;
    case RobotState::kStuck:
      return look.robot_stuck;
    case RobotState::kActive:
      break;
  }
  return look.robot;
}

const Look& look() {
  static const Look compiled = parse_look(kLookJson, "web/look.json");
  return compiled;
}

}  // namespace cot::render
