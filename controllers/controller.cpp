#include "controllers/controller.h"

#include <cmath>
#include <sstream>

#include "controllers/registry.h"

namespace cot::controllers {

double ControllerConfig::gain(std::string_view name) const {
  for (const auto& [key, value] : gains)
    if (key == name) return value;
  throw std::out_of_range("controller type \"" + type + "\" has no gain \"" + std::string(name) + "\"");
}

void require_positive_gain(const char* law, const char* name, double value) {
  if (!std::isfinite(value) || value <= 0.0)
    throw std::invalid_argument(std::string(law) + " gain " + name + " must be a finite number > 0, got " +
                                std::to_string(value));
}

std::optional<std::string> non_finite_problem(const Command& command, double time) {
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(command.force[k]) || !std::isfinite(command.torque[k]))
      return "compute returned a non-finite force or torque at t = " + std::to_string(time) + " s";
  return std::nullopt;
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
  if (!config.library.empty()) out << " " << config.library;
  if (config.gains.empty()) return out.str();
  out << " (";
  for (std::size_t i = 0; i < config.gains.size(); ++i)
    out << (i ? ", " : "") << config.gains[i].first << "=" << config.gains[i].second;
  out << ")";
  return out.str();
}

}  // namespace cot::controllers
