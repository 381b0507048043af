#include "app/theory/law_theory.h"

#include <string>
#include <utility>

#include "app/theory/pd_theory.h"

namespace cot {

const LawTheory* theory_for(std::string_view controller_type) {
  static const std::pair<std::string_view, const LawTheory*> kTheories[] = {{"pd", &pd_theory()}};
  for (const auto& [type, theory] : kTheories)
    if (type == controller_type) return theory;
  return nullptr;
}

void predict(const TeamModel& model, Trajectory* tr) {
  const std::string& type = model.controller.type;
  if (const LawTheory* theory = theory_for(type)) {
    theory->predict(model, tr);
    return;
  }
  Summary& s = tr->summary;
  const std::string none = "none: the " + type + " controller has no theory; only the scenario's expect block applies";
  s.has_prediction = false;
  s.rho_o = rho_o(tr->geometry.robot_positions, tr->geometry.payload_com);
  if (s.effects) s.effects->prediction = none;
  if (s.loads) s.loads->steady_state = none;
}

}  // namespace cot
