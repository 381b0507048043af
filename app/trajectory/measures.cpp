#include "app/trajectory/measures.h"

#include <algorithm>
#include <optional>

#include "app/common/csv.h"

namespace cot {

namespace {

MeasureValue number(const std::optional<double>& x) { return x ? MeasureValue(*x) : MeasureValue(); }

// The largest of `figure` over the robots of `list`; none for no robots.
template <class Robot, class Figure>
std::optional<double> largest(const std::vector<Robot>& list, Figure figure) {
  std::optional<double> most;
  for (const Robot& r : list) most = std::max(most.value_or(0.0), figure(r));
  return most;
}

std::optional<double> axis_share(const Trajectory& tr, int axis) {
  const auto& e = tr.summary.effects;
  if (!e || !e->axis_clipped_share) return std::nullopt;
  return (*e->axis_clipped_share)[axis];
}

MeasureValue tracking(const Trajectory& tr, double TrackingSummary::*figure) {
  return tr.summary.tracking ? MeasureValue((*tr.summary.tracking).*figure) : MeasureValue();
}

std::optional<MostClipped> most_clipped(const Trajectory& tr) {
  return tr.summary.effects ? tr.summary.effects->most_clipped : std::nullopt;
}

const ContactEpisode* largest_episode(const Trajectory& tr) {
  return tr.summary.obstacles ? largest_contact_episode(*tr.summary.obstacles) : nullptr;
}

// The summary's warning codes, each once (a limit binding on three robots is
// one reason), then kNotSettledCode when the run did not settle, ';'-separated.
std::string warnings_text(const Summary& s) {
  std::vector<std::string> codes;
  for (const auto& code : s.warning_codes)
    if (std::find(codes.begin(), codes.end(), code) == codes.end()) codes.push_back(code);
  if (!s.settled) codes.push_back(kNotSettledCode);
  std::string field;
  for (const auto& code : codes) field += (field.empty() ? "" : ";") + code;
  return field;
}

}  // namespace

const std::vector<Measure>& measures() {
  static const std::vector<Measure> list = {
      {"N", "", "robots", kInResults,
       [](const Trajectory& tr) { return MeasureValue(static_cast<long long>(tr.robot_count())); }},
      {"final_error.0", "m", "e_o at the last frame, x", kInResults,
       [](const Trajectory& tr) { return MeasureValue(tr.summary.final_error.x()); }},
      {"final_error.1", "m", "e_o at the last frame, y", kInResults,
       [](const Trajectory& tr) { return MeasureValue(tr.summary.final_error.y()); }},
      {"final_error.2", "m", "e_o at the last frame, z", kInResults,
       [](const Trajectory& tr) { return MeasureValue(tr.summary.final_error.z()); }},
      {"final_error_norm", "m", "|e_o| at the last frame", kSummarized | kInVerify | kInListing,
       [](const Trajectory& tr) { return MeasureValue(tr.summary.final_error_norm); }},
      {"predicted_error_norm", "m", "the theory's |rho_o|/N; none without a prediction",
       kSummarized | kInVerify | kInListing,
       [](const Trajectory& tr) {
         const Summary& s = tr.summary;
         return s.has_prediction ? MeasureValue(s.predicted_error_norm) : MeasureValue();
       }},
      {"settled", "", "whether the run settled", kInVerify | kInListing,
       [](const Trajectory& tr) { return MeasureValue(tr.summary.settled); }},
      {"settling_time", "s", "when it settled; none when not settled", kSummarized | kInVerify | kInListing,
       [](const Trajectory& tr) { return number(tr.summary.settling_time); }},
      {"max_peak_thrust", "N", "largest peak |f| of any robot on any of its axes, with robot effects", kSummarized,
       [](const Trajectory& tr) {
         const auto& e = tr.summary.effects;
         return number(e ? largest(e->robots, [](const RobotThrust& r) { return r.peak_force.maxCoeff(); })
                         : std::nullopt);
       }},
      {"max_clipped_share", "", "largest share of a robot's control updates the thrust limit clipped", kSummarized,
       [](const Trajectory& tr) {
         const auto& e = tr.summary.effects;
         return number(e ? largest(e->robots, [](const RobotThrust& r) { return r.clipped_share; }) : std::nullopt);
       }},
      {"clipped_share_x", "", "the same on the robot frame's x axis", kSummarized,
       [](const Trajectory& tr) { return number(axis_share(tr, 0)); }},
      {"clipped_share_y", "", "the same on the robot frame's y axis", kSummarized,
       [](const Trajectory& tr) { return number(axis_share(tr, 1)); }},
      {"clipped_share_z", "", "the same on the robot frame's z axis", kSummarized,
       [](const Trajectory& tr) { return number(axis_share(tr, 2)); }},
      {"noise_error_mean_norm", "m", "|mean e_o| over the final window, with sensing noise", kSummarized,
       [](const Trajectory& tr) {
         const auto& e = tr.summary.effects;
         return number(e && e->noise ? std::optional<double>(e->noise->error_mean_norm) : std::nullopt);
       }},
      {"noise_error_std", "m", "sd of |e_o| over the final window, with sensing noise", kSummarized,
       [](const Trajectory& tr) {
         const auto& e = tr.summary.effects;
         return number(e && e->noise ? e->noise->error_norm_std : std::nullopt);
       }},
      {"max_peak_grip_force", "N", "largest peak grip force |F_i| of any robot", kSummarized,
       [](const Trajectory& tr) {
         const auto& l = tr.summary.loads;
         return number(l ? largest(l->robots, [](const RobotLoads& r) { return r.peak_grip_force; }) : std::nullopt);
       }},
      {"peak_internal_force", "N", "peak internal force ||F_int|| over the run", kSummarized,
       [](const Trajectory& tr) {
         const auto& l = tr.summary.loads;
         return number(l ? std::optional<double>(l->peak_internal_force) : std::nullopt);
       }},
      {"warnings", "", "the run's warning codes, each once, then not_settled; ';'-separated", kInResults,
       [](const Trajectory& tr) { return MeasureValue(warnings_text(tr.summary)); }},
      {"min_clearance", "m", "least body-obstacle distance, with obstacles", kSummarized,
       [](const Trajectory& tr) {
         const auto& o = tr.summary.obstacles;
         return number(o ? std::optional<double>(o->min_clearance) : std::nullopt);
       }},
      {"contact_events", "", "how often a pair touched after not touching, with obstacles", kSummarized,
       [](const Trajectory& tr) {
         const auto& o = tr.summary.obstacles;
         return o ? MeasureValue(o->contact_events) : MeasureValue();
       }},
      {"outcome", "", "reached, blocked or moving, with obstacles", kInResults,
       [](const Trajectory& tr) {
         const auto& o = tr.summary.obstacles;
         return o ? MeasureValue(o->outcome) : MeasureValue();
       }},
      {"tracking_error_mean", "m", "mean |e_o| to r(t) while r(t) moves", kSummarized | kInVerify,
       [](const Trajectory& tr) { return tracking(tr, &TrackingSummary::error_mean); }},
      {"tracking_error_max", "m", "largest |e_o| to r(t) while r(t) moves", kSummarized,
       [](const Trajectory& tr) { return tracking(tr, &TrackingSummary::error_max); }},
      {"tracking_lag", "m", "the robots' centroid behind r(t) along its velocity, at the last frame it moves",
       kSummarized | kInVerify, [](const Trajectory& tr) { return tracking(tr, &TrackingSummary::lag); }},
      {"predicted_tracking_lag", "m", "the theory's lag: kd*v/kp for pd, 0 for pd-tracking", kSummarized | kInVerify,
       [](const Trajectory& tr) {
         const auto& t = tr.summary.tracking;
         return number(t ? t->predicted_lag : std::nullopt);
       }},
      {"final_attitude_error", "rad", "angle from the reference attitude at the last frame", kSummarized | kInVerify,
       [](const Trajectory& tr) {
         const auto& a = tr.summary.attitude;
         return number(a ? std::optional<double>(a->final_error) : std::nullopt);
       }},
      {"predicted_attitude_error", "rad", "the theory's final attitude error: 0 for pd-attitude", kInVerify,
       [](const Trajectory& tr) {
         const auto& a = tr.summary.attitude;
         return number(a ? a->predicted_final_error : std::nullopt);
       }},
      {"final_internal_force", "N", "internal force ||F_int|| at the last frame", kSummarized,
       [](const Trajectory& tr) {
         const auto& l = tr.summary.loads;
         return number(l ? std::optional<double>(l->final_internal_force) : std::nullopt);
       }},
      {"max_final_grip_force", "N", "largest grip force |F_i| of any robot at the last frame", kSummarized,
       [](const Trajectory& tr) {
         const auto& l = tr.summary.loads;
         return number(l ? largest(l->robots, [](const RobotLoads& r) { return r.final_grip_force.norm(); })
                         : std::nullopt);
       }},
      {"most_clipped_robot", "", "the robot whose axis the thrust limit clipped most", kInResults,
       [](const Trajectory& tr) {
         const auto m = most_clipped(tr);
         return m ? MeasureValue(static_cast<long long>(m->robot)) : MeasureValue();
       }},
      {"most_clipped_axis", "", "that axis of the robot's own frame: x, y or z", kInResults,
       [](const Trajectory& tr) {
         const auto m = most_clipped(tr);
         return m ? MeasureValue(std::string(1, char('x' + m->axis))) : MeasureValue();
       }},
      {"most_clipped_share", "", "the share of that robot's control updates clipped on that axis", kSummarized,
       [](const Trajectory& tr) {
         const auto m = most_clipped(tr);
         return m ? MeasureValue(m->share) : MeasureValue();
       }},
      {"most_clipped_time", "s", "how long they held it clipped there", kSummarized,
       [](const Trajectory& tr) {
         const auto m = most_clipped(tr);
         return m ? MeasureValue(m->seconds) : MeasureValue();
       }},
      {"contact_impulse", "N s", "the normal impulses of every contact, with obstacles", kSummarized,
       [](const Trajectory& tr) {
         const auto& o = tr.summary.obstacles;
         return number(o ? std::optional<double>(o->contact_impulse) : std::nullopt);
       }},
      {"largest_episode_impulse", "N s", "the impulse of the contact episode with the largest", kSummarized,
       [](const Trajectory& tr) {
         const ContactEpisode* e = largest_episode(tr);
         return number(e ? std::optional<double>(e->impulse) : std::nullopt);
       }},
      {"largest_episode_mean_force", "N", "that episode's impulse over its duration", kSummarized,
       [](const Trajectory& tr) {
         const ContactEpisode* e = largest_episode(tr);
         return number(e ? std::optional<double>(e->mean_force) : std::nullopt);
       }},
  };
  return list;
}

const ContactEpisode* largest_contact_episode(const ObstaclesSummary& obstacles) {
  const auto& list = obstacles.episodes;
  if (list.empty()) return nullptr;
  return &*std::max_element(list.begin(), list.end(),
                            [](const ContactEpisode& a, const ContactEpisode& b) { return a.impulse < b.impulse; });
}

std::vector<const Measure*> measures_shown(unsigned shown) {
  std::vector<const Measure*> found;
  for (const Measure& m : measures())
    if ((m.shown & shown) == shown) found.push_back(&m);
  return found;
}

std::string measure_field(const MeasureValue& value) {
  struct Field {
    std::string operator()(std::monostate) const { return ""; }
    std::string operator()(double x) const { return csv_number(x); }
    std::string operator()(long long n) const { return std::to_string(n); }
    std::string operator()(bool yes) const { return yes ? "1" : "0"; }
    std::string operator()(const std::string& text) const { return text; }
  };
  return std::visit(Field{}, value);
}

nlohmann::ordered_json measure_json(const MeasureValue& value) {
  return std::visit(
      [](const auto& v) -> nlohmann::ordered_json {
        if constexpr (std::is_same_v<std::decay_t<decltype(v)>, std::monostate>)
          return nullptr;
        else
          return v;
      },
      value);
}

}  // namespace cot
