#pragma once
// The controller types by name: the scenario reader checks a `controller`
// object against its type's entry, and make_controller() builds a robot's
// controller through it. One entry and one file per law.

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "controllers/controller.h"

namespace cot::controllers {

struct ControllerType {
  std::string_view name;
  // Keys of the scenario's `controller` object, each a finite number > 0.
  std::vector<std::string_view> gains;
  // The law returns torques, so it needs robots with `actuation: "wrench"`.
  bool needs_wrench = false;
  std::unique_ptr<Controller> (*make)(const ControllerConfig& config) = nullptr;
};

// nullptr for a name no type has.
const ControllerType* find_controller_type(std::string_view name);

// Every type's name, quoted, for messages: "\"pd\"" or "\"pd\", \"pd-tracking\" or \"plugin\"".
std::string controller_type_names();

}  // namespace cot::controllers
