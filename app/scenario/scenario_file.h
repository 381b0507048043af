#pragma once
// Reading scenario files (format cotransport.scenario/1), strictly: unknown
// keys, missing keys, wrong types, out-of-range and non-finite values are all
// errors that name the file, the key path and the value.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "app/common/json_node.h"
#include "app/scenario/scenario.h"

namespace cot {

inline constexpr const char* kScenarioFormat = "cotransport.scenario/1";

// @throws InputError for anything that is not a valid scenario.
Scenario load_scenario(const std::filesystem::path& file);
// `source` names the document in errors and anchors relative mesh paths.
Scenario parse_scenario(const nlohmann::json& document, const std::filesystem::path& source);

// The scenario as loaded, with defaults filled in: a valid scenario document.
nlohmann::ordered_json scenario_to_json(const Scenario& scenario);

}  // namespace cot
