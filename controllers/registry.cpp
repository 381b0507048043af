#include "controllers/registry.h"

#include "controllers/pd_controller.h"

namespace cot::controllers {

namespace {

const std::vector<ControllerType>& types() {
  static const std::vector<ControllerType> all = {
      {"pd", {"kp", "kd"}, false, &make_pd_controller},
  };
  return all;
}

}  // namespace

const ControllerType* find_controller_type(std::string_view name) {
  for (const auto& type : types())
    if (type.name == name) return &type;
  return nullptr;
}

std::string controller_type_names() {
  const auto& all = types();
  std::string names;
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (i > 0) names += i + 1 == all.size() ? " or " : ", ";
    names += "\"" + std::string(all[i].name) + "\"";
  }
  return names;
}

}  // namespace cot::controllers
