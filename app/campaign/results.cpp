#include "app/campaign/results.h"

#include <algorithm>
#include <stdexcept>

#include "app/common/csv.h"
#include "app/simulation/simulate.h"
#include "app/theory/law_theory.h"

namespace cot::campaign {

namespace {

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

}  // namespace

std::string trial_name(const std::string& plan_name, std::size_t cell, std::size_t trial) {
  return plan_name + "-c" + std::to_string(cell) + "-t" + std::to_string(trial);
}

const std::vector<std::string>& summarized_columns() {
  static const std::vector<std::string> columns = [] {
    std::vector<std::string> names;
    for (const Measure* m : measures_shown(kSummarized)) names.push_back(m->name);
    return names;
  }();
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
  for (const Measure& m : measures()) columns.push_back(m.name);
  columns.push_back(kFailureColumn);
  return columns;
}

std::string value_field(const nlohmann::json& value) {
  if (value.is_number()) return csv_number(value.get<double>());
  if (value.is_string()) return value.get<std::string>();
  return value.dump();
}

std::size_t figure_column_count() { return measures().size(); }

std::string error_failure_field(const std::string& message) {
  std::string field = "error:" + message.substr(0, kMaxFailureMessage);
  for (char& c : field)
    if (c == '\n' || c == '\r') c = ' ';
  return field;
}

std::vector<std::string> figure_fields(const Trajectory& trajectory) {
  std::vector<std::string> fields;
  for (const Measure& m : measures()) fields.push_back(measure_field(m.value(trajectory)));
  return fields;
}

}  // namespace cot::campaign
