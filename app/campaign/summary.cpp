#include "app/campaign/summary.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "app/campaign/results.h"

namespace cot::campaign {

using nlohmann::ordered_json;

namespace {

ordered_json mean_or_null(const std::vector<double>& values) {
  if (values.empty()) return nullptr;
  double sum = 0.0;
  for (const double v : values) sum += v;
  return sum / static_cast<double>(values.size());
}

ordered_json statistics(std::vector<double> values) {
  ordered_json stats = {{"count", values.size()}};
  const char* keys[] = {"mean", "median", "p5", "p95", "max"};
  if (values.empty()) {
    for (const char* key : keys) stats[key] = nullptr;
    return stats;
  }
  std::sort(values.begin(), values.end());
  stats["mean"] = mean_or_null(values);
  stats["median"] = quantile(values, 0.5);
  stats["p5"] = quantile(values, 0.05);
  stats["p95"] = quantile(values, 0.95);
  stats["max"] = values.back();
  return stats;
}

}  // namespace

double quantile(const std::vector<double>& sorted, double q) {
  const double position = q * static_cast<double>(sorted.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(position));
  if (below + 1 >= sorted.size()) return sorted.back();
  return sorted[below] + (sorted[below + 1] - sorted[below]) * (position - static_cast<double>(below));
}

ResultNumbers::ResultNumbers() : columns(summarized_columns()) {
  columns.insert(columns.begin(), {"N", "settled"});
  values.resize(columns.size());
}

std::size_t ResultNumbers::column(const std::string& name) const {
  const auto found = std::find(columns.begin(), columns.end(), name);
  if (found == columns.end()) throw std::out_of_range("results.csv has no column " + name);
  return static_cast<std::size_t>(found - columns.begin());
}

std::vector<double> ResultNumbers::numbers(const std::string& name, std::size_t begin, std::size_t end) const {
  const std::vector<double>& column_values = values[column(name)];
  std::vector<double> found;
  for (std::size_t i = begin; i < end; ++i)
    if (!std::isnan(column_values[i])) found.push_back(column_values[i]);
  return found;
}

std::vector<KeptTrial> worst_trials(const Plan& plan, const ResultNumbers& results) {
  std::vector<KeptTrial> kept;
  if (!plan.keep) return kept;
  const std::vector<double>& by = results.values[results.column(plan.keep->by)];
  const std::vector<double>& settled = results.values[results.column("settled")];
  // A trial that did not settle has no settling time, and is the slowest
  // to settle of all: by settling_time it ranks first, so it can be kept.
  const bool unsettled_slowest = plan.keep->by == "settling_time";
  for (std::size_t cell = 0; cell < plan.cell_count(); ++cell) {
    std::vector<KeptTrial> ranked;
    for (std::size_t trial = 0; trial < plan.trials; ++trial) {
      const std::size_t row = cell * plan.trials + trial;
      const double value = unsettled_slowest && settled[row] == 0.0 ? HUGE_VAL : by[row];
      if (!std::isnan(value)) ranked.push_back({cell, trial, value});
    }
    std::stable_sort(ranked.begin(), ranked.end(),
                     [](const KeptTrial& a, const KeptTrial& b) { return a.value > b.value; });
    ranked.resize(std::min(ranked.size(), plan.keep->worst));
    kept.insert(kept.end(), ranked.begin(), ranked.end());
  }
  return kept;
}

std::optional<TrialOutcome> trial_outcome(const std::string& field) {
  if (field.empty()) return TrialOutcome::kNone;
  if (field == "reached") return TrialOutcome::kReached;
  if (field == "blocked") return TrialOutcome::kBlocked;
  if (field == "moving") return TrialOutcome::kMoving;
  return std::nullopt;
}

std::optional<TrialFailure> trial_failure(const std::string& field) {
  const auto after = [&](const std::string& prefix) -> std::optional<std::string> {
    if (field.rfind(prefix, 0) != 0) return std::nullopt;
    return field.substr(prefix.size());
  };
  if (field.empty()) return TrialFailure::kNone;
  if (field == "timeout") return TrialFailure::kTimeout;
  if (field == "out_of_memory") return TrialFailure::kOutOfMemory;
  if (const auto message = after("error:")) {
    if (message->empty()) return std::nullopt;
    return TrialFailure::kError;
  }
  if (const auto name = after("signal:SIG")) {
    const bool word = !name->empty() && std::all_of(name->begin(), name->end(), [](char c) {
      return (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '+' || c == '-';
    });
    if (!word) return std::nullopt;
    return TrialFailure::kSignal;
  }
  if (const auto status = after("exit:")) {
    const bool digits = !status->empty() && status->size() <= 3 &&
                        std::all_of(status->begin(), status->end(), [](char c) { return c >= '0' && c <= '9'; });
    if (!digits || std::stoi(*status) > 255 || (status->size() > 1 && (*status)[0] == '0')) return std::nullopt;
    return TrialFailure::kExit;
  }
  return std::nullopt;
}

std::optional<std::uint8_t> warning_bits(const std::string& field) {
  const std::vector<std::string>& codes = warning_codes();
  std::uint8_t bits = 0;
  std::size_t start = 0;
  while (start < field.size()) {
    const std::size_t end = std::min(field.find(';', start), field.size());
    const auto found = std::find(codes.begin(), codes.end(), field.substr(start, end - start));
    if (found == codes.end()) return std::nullopt;
    bits |= static_cast<std::uint8_t>(1u << (found - codes.begin()));
    start = end + 1;
  }
  return bits;
}

namespace {

// How many trials of rows [begin, end) failed, by kind.
ordered_json failure_counts(const ResultNumbers& results, std::size_t begin, std::size_t end) {
  const auto count = [&](TrialFailure kind) {
    return std::count(results.failures.begin() + static_cast<std::ptrdiff_t>(begin),
                      results.failures.begin() + static_cast<std::ptrdiff_t>(end), kind);
  };
  return {{"signal", count(TrialFailure::kSignal)},
          {"exit", count(TrialFailure::kExit)},
          {"timeout", count(TrialFailure::kTimeout)},
          {"out_of_memory", count(TrialFailure::kOutOfMemory)},
          {"error", count(TrialFailure::kError)}};
}

// Each warning code's share of the trials in rows [begin, end) whose
// `warnings` field holds it, every code of warning_codes() in its order.
ordered_json warning_shares(const ResultNumbers& results, std::size_t begin, std::size_t end) {
  ordered_json shares = ordered_json::object();
  const std::vector<std::string>& codes = warning_codes();
  for (std::size_t c = 0; c < codes.size(); ++c) {
    const auto with = std::count_if(results.warnings.begin() + static_cast<std::ptrdiff_t>(begin),
                                    results.warnings.begin() + static_cast<std::ptrdiff_t>(end),
                                    [c](std::uint8_t bits) { return (bits >> c) & 1u; });
    shares[codes[c]] = static_cast<double>(with) / static_cast<double>(end - begin);
  }
  return shares;
}

// The shares of the obstacle outcomes in rows [begin, end), and of trials
// that touched an obstacle at all ("collided"); null for trials without
// obstacles (their outcome field is empty).
ordered_json outcome_shares(const ResultNumbers& results, std::size_t begin, std::size_t end) {
  double counted = 0.0, reached = 0.0, blocked = 0.0, moving = 0.0;
  for (std::size_t row = begin; row < end; ++row) {
    const TrialOutcome outcome = results.outcomes[row];
    if (outcome == TrialOutcome::kNone) continue;
    ++counted;
    reached += outcome == TrialOutcome::kReached;
    blocked += outcome == TrialOutcome::kBlocked;
    moving += outcome == TrialOutcome::kMoving;
  }
  if (counted == 0.0) return nullptr;
  const std::vector<double> events = results.numbers("contact_events", begin, end);
  const double collided =
      static_cast<double>(std::count_if(events.begin(), events.end(), [](double e) { return e > 0; }));
  return {{"reached", reached / counted},
          {"blocked", blocked / counted},
          {"moving", moving / counted},
          {"collided", collided / counted}};
}

}  // namespace

ordered_json summary_json(const Plan& plan, const std::string& plan_hash, const ResultNumbers& results,
                          const std::vector<KeptTrial>& kept) {
  ordered_json grid_keys = ordered_json::array();
  for (const auto& g : plan.grid) grid_keys.push_back(g.path);
  ordered_json cells = ordered_json::array();
  for (std::size_t cell = 0; cell < plan.cell_count(); ++cell) {
    const std::size_t begin = cell * plan.trials, end = begin + plan.trials;
    ordered_json grid = ordered_json::object();
    const auto indices = plan.grid_indices(cell);
    for (std::size_t k = 0; k < plan.grid.size(); ++k) grid[plan.grid[k].path] = plan.grid[k].values[indices[k]];
    // N is the cell's when every trial has the same number of robots.
    const std::vector<double> counts = results.numbers("N", begin, end);
    const bool one_count = std::all_of(counts.begin(), counts.end(), [&](double n) { return n == counts.front(); });
    const std::vector<double> settled = results.numbers("settled", begin, end);
    ordered_json stats = ordered_json::object();
    for (const auto& column : summarized_columns()) stats[column] = statistics(results.numbers(column, begin, end));
    ordered_json kept_here = ordered_json::array();
    for (const auto& k : kept) {
      if (k.cell != cell) continue;
      const std::string name = trial_name(plan.name, k.cell, k.trial);
      kept_here.push_back({{"trial", k.trial},
                           {"name", name},
                           {"trajectory", "trials/" + name + ".trajectory.json"},
                           // The link the trials' own index.html gives this run (web/src/index_page.js).
                           {"viewer", "trials/viewer.html?run=" + name + ".packed.json"},
                           {"by", plan.keep->by},
                           // null for a trial ranked as never settling (JSON has no infinity)
                           {"value", std::isinf(k.value) ? ordered_json(nullptr) : ordered_json(k.value)}});
    }
    cells.push_back(
        {{"cell", cell},
         {"grid", grid},
         {"N", one_count && !counts.empty() ? ordered_json(static_cast<std::size_t>(counts.front()))
                                            : ordered_json(nullptr)},
         {"count", end - begin},
         {"failures", failure_counts(results, begin, end)},
         {"settled_fraction", mean_or_null(settled)},
         {"warnings", warning_shares(results, begin, end)},
         {"stats", stats},
         {"theory", {{"predicted_error_norm_mean", mean_or_null(results.numbers("predicted_error_norm", begin, end))}}},
         {"kept", kept_here}});
    // Only plans with obstacles, so that other summaries keep their bytes.
    if (ordered_json outcomes = outcome_shares(results, begin, end); !outcomes.is_null())
      cells.back()["outcomes"] = outcomes;
  }
  ordered_json columns = ordered_json::array();
  for (const auto& c : summarized_columns()) columns.push_back(c);
  return {{"format", "cotransport.campaign-summary/1"},
          {"name", plan.name},
          {"title", plan.title},
          {"seed", plan.seed},
          {"trials", plan.trials},
          {"plan_hash", plan_hash},
          {"grid_keys", grid_keys},
          {"columns", columns},
          {"cells", cells}};
}

}  // namespace cot::campaign
