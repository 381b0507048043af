#include "app/analysis/measure.h"

#include <algorithm>
#include <cmath>

#include "app/analysis/settling.h"
#include "app/analysis/tracking.h"
#include "app/common/rotation.h"

namespace cot {

void measure(Trajectory* tr, const SettleRule& rule, std::optional<EffectsSummary> effects, const GripLoads& loads) {
  Summary& s = tr->summary;
  const std::size_t last = tr->frame_count() - 1;
  s.final_error = tr->payload_position[last] - tr->reference_at(last);
  s.final_error_norm = s.final_error.norm();
  s.final_orientation = rpy_from_rotation(tr->payload_orientation[last].toRotationMatrix());
  s.settle_rule = rule;
  s.effects = std::move(effects);
  tr->lyapunov.assign(tr->frame_count(), std::nan(""));

  const bool noisy = s.effects && std::find(s.effects->in_force.begin(), s.effects->in_force.end(), "sensing_noise") !=
                                      s.effects->in_force.end();
  Settling settling;
  if (noisy) {
    NoiseStatistics statistics;
    settling = assess_noisy_settling(*tr, rule, &statistics);
    s.effects->noise = statistics;
  } else {
    settling = assess_settling(*tr, rule);
  }
  s.settled = settling.settled;
  s.settling_time = settling.time;

  if (!tr->grip_forces.empty()) s.loads = measure_loads(*tr, loads);
  s.tracking = measure_tracking(*tr);
  s.attitude = measure_attitude(*tr);
}

}  // namespace cot
