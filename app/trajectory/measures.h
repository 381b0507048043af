#pragma once
// The figures of a run's summary that tables show, each declared once: its
// name, unit, meaning and how it is read from the summary. results.csv's
// columns and rows, summary.json's statistics (and `keep.by`), `verify
// --json`, the site's run list and the tests of docs/campaign-format.md's
// table all read this list, so a new figure is one entry here (and its test).

#include <nlohmann/json.hpp>
#include <string>
#include <variant>
#include <vector>

#include "app/trajectory/trajectory.h"

namespace cot {

// The `warnings` figure's code for a run that did not settle, after the
// summary's warning codes (each once).
inline constexpr const char* kNotSettledCode = "not_settled";

// A figure of one run: none (the run has no such figure: an effect not in
// force), a number, a whole number, a yes/no, or a text.
using MeasureValue = std::variant<std::monostate, double, long long, bool, std::string>;

// Where a measure is shown beyond results.csv, which shows them all.
enum MeasureShown : unsigned {
  kInResults = 0,
  // summary.json gives its statistics per cell, and `keep.by` may name it.
  kSummarized = 1u << 0,
  // `verify --json` gives it for each scenario.
  kInVerify = 1u << 1,
  // The site's run list (manifest.json) gives it for each run.
  kInListing = 1u << 2,
};

struct Measure {
  const char* name;         // results.csv's column, and summary.json's key
  const char* unit;         // "m", "s", "N", "rad", "" for a count, a share or a text
  const char* description;  // one line; docs/campaign-format.md says more
  unsigned shown;           // MeasureShown flags
  MeasureValue (*value)(const Trajectory&);
};

// The listed contact episode of the largest impulse, the contact whose
// figures do not grow as the time step shrinks; null without one.
const ContactEpisode* largest_contact_episode(const ObstaclesSummary& obstacles);

// Every measure, in results.csv's order.
const std::vector<Measure>& measures();

// The measures with every flag of `shown`, in that order.
std::vector<const Measure*> measures_shown(unsigned shown);

// A value as results.csv writes it: empty for none, a number in shortest
// round-trip form, 1 or 0 for yes or no.
std::string measure_field(const MeasureValue& value);
// A value as JSON: null for none.
nlohmann::ordered_json measure_json(const MeasureValue& value);

}  // namespace cot
