#pragma once
// summary.json of a campaign (docs/campaign-format.md, "summary.json"): per
// cell, statistics of the summarized columns of results.csv, the settled
// share, the theory's mean and the kept trials.

#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "app/campaign/plan.h"

namespace cot::campaign {

// The q-quantile (0 <= q <= 1) of `sorted` (ascending, not empty) by linear
// interpolation between closest ranks, as numpy.percentile does by default.
double quantile(const std::vector<double>& sorted, double q);

// results.csv as fields: rows[i][c] is column `columns[c]` of trial row i.
struct ResultRows {
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;

  std::size_t column(const std::string& name) const;  // @throws std::out_of_range
  // The column's numbers in rows [begin, end); empty fields are left out.
  std::vector<double> numbers(const std::string& name, std::size_t begin, std::size_t end) const;
};

struct KeptTrial {
  std::size_t cell = 0;
  std::size_t trial = 0;
  double value = 0.0;  // of keep.by
};

// The worst `keep.worst` trials of each cell by `keep.by` (largest first,
// the lower trial first among equal values; trials with an empty value are
// not ranked). Nothing without a keep rule.
std::vector<KeptTrial> worst_trials(const Plan& plan, const ResultRows& results);

nlohmann::ordered_json summary_json(const Plan& plan, const std::string& plan_hash, const ResultRows& results,
                                    const std::vector<KeptTrial>& kept);

}  // namespace cot::campaign
