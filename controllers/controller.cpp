#include "controllers/controller.h"

#include <sstream>

#include "controllers/registry.h"

namespace cot::controllers {

double ControllerConfig::gain(std::string_view name) const {
  for (const auto& [key, value] : gains)
    if (key == name) return value;
  throw std::out_of_range("controller type \"" + type + "\" has no gain \"" + std::string(name) + "\"");
}

std::unique_ptr<Controller> make_controller(const ControllerConfig& config) {
  const ControllerType* type = find_controller_type(config.type);
  if (!type)
    throw std::invalid_argument("unknown controller type \"" + config.type + "\": must be " + controller_type_names());
  return type->make(config);
}

std::string describe(const ControllerConfig& config) {
  std::ostringstream out;
  out << config.type;
  if (config.gains.empty()) return out.str();
  out << " (";
  for (std::size_t i = 0; i < config.gains.size(); ++i)
    out << (i ? ", " : "") << config.gains[i].first << "=" << config.gains[i].second;
  out << ")";
  return out.str();
}

}  // namespace cot::controllers
