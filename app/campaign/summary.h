#pragma once
// summary.json of a campaign (docs/campaign-format.md, "summary.json"): per
// cell, statistics of the summarized columns of results.csv, the settled
// share, the theory's mean and the kept trials.

#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "app/campaign/plan.h"

namespace cot::campaign {

// The q-quantile (0 <= q <= 1) of `sorted` (ascending, not empty) by linear
// interpolation between closest ranks, as numpy.percentile does by default.
double quantile(const std::vector<double>& sorted, double q);

// The numbers of results.csv that summary.json and the kept trials are made
// from: every column of summarized_columns(), N and settled, one double per
// trial (NaN for an empty field). What a merge holds per trial: a few
// numbers, not the row's text.
// A trial's obstacle outcome (results.csv's `outcome`), one byte a trial in
// the merge: kNone for a trial without obstacles (an empty field).
enum class TrialOutcome : unsigned char { kNone, kReached, kBlocked, kMoving };

// The outcome a results.csv field names; empty for a field that names none.
std::optional<TrialOutcome> trial_outcome(const std::string& field);

// How a trial failed (results.csv's `failure`, by kind), one byte a trial
// in the merge: kNone for a trial that ran (an empty field).
enum class TrialFailure : unsigned char { kNone, kSignal, kExit, kTimeout, kOutOfMemory, kError };

// The kind a results.csv `failure` field gives; empty for a field that is
// none of its forms ("signal:SIG<NAME>", "exit:<0..255>", "timeout",
// "out_of_memory", "error:<message>").
std::optional<TrialFailure> trial_failure(const std::string& field);

// The codes a results.csv `warnings` field holds, as bits: bit c for
// warning_codes()[c]; empty for a field with a code that is not one of them.
std::optional<std::uint8_t> warning_bits(const std::string& field);

struct ResultNumbers {
  std::vector<std::string> columns;         // their names
  std::vector<std::vector<double>> values;  // values[c][i]: column c of trial row i
  std::vector<TrialOutcome> outcomes;       // outcome of trial row i
  std::vector<TrialFailure> failures;       // failure of trial row i
  std::vector<std::uint8_t> warnings;       // warning_bits of trial row i

  ResultNumbers();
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
// not ranked, except by settling_time, where a trial that did not settle
// ranks as the slowest, value +inf). Nothing without a keep rule.
std::vector<KeptTrial> worst_trials(const Plan& plan, const ResultNumbers& results);

nlohmann::ordered_json summary_json(const Plan& plan, const std::string& plan_hash, const ResultNumbers& results,
                                    const std::vector<KeptTrial>& kept);

}  // namespace cot::campaign
