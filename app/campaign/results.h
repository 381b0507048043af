#pragma once
// The rows of results.csv and of the shard files (docs/campaign-format.md,
// "results.csv"): which columns a plan gives, and one trial's row.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "app/campaign/plan.h"
#include "app/trajectory/measures.h"
#include "app/trajectory/trajectory.h"

namespace cot::campaign {

// `<plan name>-c<cell>-t<trial>`: the name of a trial's scenario and, for a
// kept trial, of its files.
std::string trial_name(const std::string& plan_name, std::size_t cell, std::size_t trial);

// The numeric result columns that summary.json summarizes per cell (and
// that `keep.by` may name): the measures flagged kSummarized.
const std::vector<std::string>& summarized_columns();
bool is_summarized_column(const std::string& name);
std::string summarized_columns_text();  // for messages

// The plan's columns, in order: cell, trial, one per grid key, the drawn
// values (vectors one column per element, `<key>.<i>`), then the figures of
// the trial's summary (app/trajectory/measures.h).
std::vector<std::string> result_columns(const Plan& plan);

// The columns a drawn value of `key` gives: none for the surface placement,
// `<key>.count` for a list (its elements' draws are not columns),
// one per element for vectors, one otherwise.
std::vector<std::string> drawn_columns(const RandomKey& key);

// A grid or drawn value as a field: a number as csv_number writes it, a
// string as it is, anything else as its compact JSON text.
std::string value_field(const nlohmann::json& value);

// Every code the `warnings` field may hold, in the order summary.json gives
// each cell's shares of them: the theory's and the run's warning codes, then
// kNotSettledCode.
const std::vector<std::string>& warning_codes();

// The figures of a trial's summary, one field per measure.
std::vector<std::string> figure_fields(const Trajectory& trajectory);
// How many figure columns there are: a failed trial's are all empty.
std::size_t figure_column_count();

// The last column, `failure`: empty for a trial that ran, else how it
// failed: "signal:SIGSEGV", "exit:0", "timeout", "out_of_memory" or
// "error:<message>" (docs/campaign-format.md, "results.csv").
inline constexpr const char* kFailureColumn = "failure";
// `error:` and a law's message on one line, at most kMaxFailureMessage bytes
// of it, so that a row stays one line of a bounded length.
inline constexpr std::size_t kMaxFailureMessage = 400;
std::string error_failure_field(const std::string& message);

}  // namespace cot::campaign
