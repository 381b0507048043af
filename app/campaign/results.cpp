#include "app/campaign/results.h"

#include <algorithm>
#include <stdexcept>

#include "app/common/csv.h"
#include "app/simulation/simulate.h"
#include "app/theory/law_theory.h"

namespace cot::campaign {

namespace {

// The figures after the drawn values. Effect figures are empty for runs
// without the effect, so that every trial of a plan has the same columns.
const std::vector<std::string>& figure_columns() {
  static const std::vector<std::string> columns = {
      "N",
      "final_error.0",
      "final_error.1",
      "final_error.2",
      "final_error_norm",
      "predicted_error_norm",
      "settled",
      "settling_time",
      "max_peak_thrust",    // largest |f| on any robot axis (N), with robot effects
      "max_clipped_share",  // largest share of a robot's updates the thrust limit clipped
      "clipped_share_x",    // the same per axis of the robot frame, with robot effects
      "clipped_share_y",
      "clipped_share_z",
      "noise_error_mean_norm",  // |mean e_o| over the final window, with sensing noise
      "noise_error_std",        // σ of |e_o| over the final window, with sensing noise
      "max_peak_grip_force",    // largest peak |F_i| of any robot's grip (N)
      "peak_internal_force",    // peak ‖F_int‖ over the run (N)
      "warnings",               // the run's warning codes, each once, ';'-separated; not_settled when it did not settle
      "min_clearance",          // least body–obstacle distance (m), with obstacles
      "contact_events",         // how often a pair touched after not touching, with obstacles
      "outcome",                // reached, blocked or moving, with obstacles
  };
  return columns;
}

// How many columns a drawn vector takes; 0 for a value in one column.
std::size_t vector_elements(const Distribution& d) {
  const auto numbers = [](const nlohmann::json& v) {
    return v.is_array() && !v.empty() &&
           std::all_of(v.begin(), v.end(), [](const nlohmann::json& x) { return x.is_number(); });
  };
  switch (d.kind) {
    case Distribution::Kind::kRotation:
      return 3;
    case Distribution::Kind::kUniform:
      return d.vector ? d.low.size() : 0;
    case Distribution::Kind::kChoice: {
      // Vectors of numbers, all of one length, expand like a uniform vector.
      const std::size_t n = d.choices.front().size();
      const bool vectors = std::all_of(d.choices.begin(), d.choices.end(),
                                       [&](const nlohmann::json& c) { return numbers(c) && c.size() == n; });
      return vectors ? n : 0;
    }
    default:
      return 0;
  }
}

// The `warnings` field: the summary's warning codes, each once (a limit
// binding on three robots is one reason), then kNotSettledCode when the run
// did not settle, ';'-separated.
std::string warnings_field(const Summary& s) {
  std::vector<std::string> codes;
  for (const auto& code : s.warning_codes)
    if (std::find(codes.begin(), codes.end(), code) == codes.end()) codes.push_back(code);
  if (!s.settled) codes.push_back(kNotSettledCode);
  std::string field;
  for (const auto& code : codes) field += (field.empty() ? "" : ";") + code;
  return field;
}

}  // namespace

std::string trial_name(const std::string& plan_name, std::size_t cell, std::size_t trial) {
  return plan_name + "-c" + std::to_string(cell) + "-t" + std::to_string(trial);
}

const std::vector<std::string>& summarized_columns() {
  static const std::vector<std::string> columns = {
      "final_error_norm",    "predicted_error_norm", "settling_time",   "max_peak_thrust",       "max_clipped_share",
      "clipped_share_x",     "clipped_share_y",      "clipped_share_z", "noise_error_mean_norm", "noise_error_std",
      "max_peak_grip_force", "peak_internal_force",  "min_clearance",   "contact_events"};
  return columns;
}

const std::vector<std::string>& warning_codes() {
  static const std::vector<std::string> codes = {kDegenerateTeamCode,  kSlowToSettleCode,  kThrustLimitBindingCode,
                                                 kInsideClearanceCode, kEndsInContactCode, kNotSettledCode};
  return codes;
}

bool is_summarized_column(const std::string& name) {
  const auto& columns = summarized_columns();
  return std::find(columns.begin(), columns.end(), name) != columns.end();
}

std::string summarized_columns_text() {
  std::string text;
  for (const auto& c : summarized_columns()) text += (text.empty() ? "\"" : ", \"") + c + "\"";
  return text;
}

std::vector<std::string> drawn_columns(const RandomKey& key) {
  if (key.distribution.kind == Distribution::Kind::kSurface) return {};
  if (key.distribution.kind == Distribution::Kind::kList) return {key.path + ".count"};
  const std::size_t elements = vector_elements(key.distribution);
  if (elements == 0) return {key.path};
  std::vector<std::string> columns;
  for (std::size_t i = 0; i < elements; ++i) columns.push_back(key.path + "." + std::to_string(i));
  return columns;
}

std::vector<std::string> result_columns(const Plan& plan) {
  std::vector<std::string> columns = {"cell", "trial"};
  for (const auto& g : plan.grid) columns.push_back(g.path);
  for (const auto& r : plan.random)
    for (auto& c : drawn_columns(r)) columns.push_back(std::move(c));
  for (const auto& c : figure_columns()) columns.push_back(c);
  return columns;
}

std::string value_field(const nlohmann::json& value) {
  if (value.is_number()) return csv_number(value.get<double>());
  if (value.is_string()) return value.get<std::string>();
  return value.dump();
}

std::vector<std::string> figure_fields(const Trajectory& trajectory) {
  const Summary& s = trajectory.summary;
  std::optional<double> peak_thrust, clipped_share, noise, noise_std, peak_grip, peak_internal;
  std::optional<double> axis_share[3];
  if (s.effects) {
    for (const auto& r : s.effects->robots) {
      peak_thrust = std::max(peak_thrust.value_or(0.0), r.peak_force.maxCoeff());
      clipped_share = std::max(clipped_share.value_or(0.0), r.clipped_share);
    }
    if (s.effects->axis_clipped_share)
      for (int a = 0; a < 3; ++a) axis_share[a] = (*s.effects->axis_clipped_share)[a];
    if (s.effects->noise) {
      noise = s.effects->noise->error_mean_norm;
      noise_std = s.effects->noise->error_norm_std;
    }
  }
  if (s.loads) {
    for (const auto& r : s.loads->robots) peak_grip = std::max(peak_grip.value_or(0.0), r.peak_grip_force);
    peak_internal = s.loads->peak_internal_force;
  }
  return {std::to_string(trajectory.robot_count()),
          csv_number(s.final_error.x()),
          csv_number(s.final_error.y()),
          csv_number(s.final_error.z()),
          csv_number(s.final_error_norm),
          s.has_prediction ? csv_number(s.predicted_error_norm) : std::string(),
          s.settled ? "1" : "0",
          csv_number(s.settling_time),
          csv_number(peak_thrust),
          csv_number(clipped_share),
          csv_number(axis_share[0]),
          csv_number(axis_share[1]),
          csv_number(axis_share[2]),
          csv_number(noise),
          csv_number(noise_std),
          csv_number(peak_grip),
          csv_number(peak_internal),
          warnings_field(s),
          s.obstacles ? csv_number(s.obstacles->min_clearance) : std::string(),
          s.obstacles ? std::to_string(s.obstacles->contact_events) : std::string(),
          s.obstacles ? s.obstacles->outcome : std::string()};
}

}  // namespace cot::campaign
