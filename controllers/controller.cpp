#include "controllers/controller.h"

#include <sstream>

#include "controllers/pd_controller.h"

namespace cot::controllers {

namespace {
template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;
}  // namespace

std::unique_ptr<Controller> make_controller(const ControllerConfig& config) {
  return std::visit(
      Overloaded{[](const PdGains& g) -> std::unique_ptr<Controller> { return std::make_unique<PdController>(g); }},
      config);
}

std::string describe(const ControllerConfig& config) {
  std::ostringstream out;
  std::visit(Overloaded{[&](const PdGains& g) { out << "pd (kp=" << g.kp << ", kd=" << g.kd << ")"; }}, config);
  return out.str();
}

}  // namespace cot::controllers
