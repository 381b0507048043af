#include "app/simulation/obstacle_record.h"

#include <algorithm>
#include <cmath>

namespace cot {

int ObstacleRecord::part_of(int physics_part) const {
  const int leaves = static_cast<int>(payload_leaves_);
  return physics_part < leaves ? kPayloadPart : physics_part - leaves;
}

void ObstacleRecord::step(double t, double dt, const std::vector<physics::Contact>& contacts) {
  last_.clear();
  std::set<std::pair<int, int>> touching;
  double total = 0.0;
  for (const auto& c : contacts) {
    const int part = part_of(c.part);
    const double force = c.normal_impulse / dt;
    last_.push_back({c.obstacle, part, c.point_W, c.normal_W, force});
    total += force;
    summary_.contact_impulse += c.normal_impulse;
    if (touching.insert({c.obstacle, part}).second && !touching_.count({c.obstacle, part})) ++summary_.contact_events;
    add_to_episode({c.obstacle, part}, t, dt, c.normal_impulse);
    if (!summary_.first_contact_time) {
      summary_.first_contact_time = t;
      summary_.first_contact_pair = ClearancePair{c.obstacle, part};
    }
  }
  if (total > summary_.peak_normal_force) {
    summary_.peak_normal_force = total;
    summary_.peak_normal_force_time = t;
  }
  summary_.ends_in_contact = !contacts.empty();
  touching_ = std::move(touching);
}

void ObstacleRecord::add_to_episode(const std::pair<int, int>& pair, double t, double dt, double impulse) {
  const auto latest = latest_.find(pair);
  ContactEpisode* episode = nullptr;
  if (latest != latest_.end()) {
    ContactEpisode& last = episodes_[latest->second];
    if (t - (last.start + last.duration) < kContactEpisodeGap) episode = &last;
  }
  if (!episode) {
    latest_[pair] = episodes_.size();
    episode = &episodes_.emplace_back();
    episode->pair = {pair.first, pair.second};
    episode->start = t;
  }
  episode->duration = t + dt - episode->start;
  episode->impulse += impulse;
}

void ObstacleRecord::frame(double t, const physics::Clearance& clearance, Trajectory* tr) {
  const double d = std::max(clearance.distance, 0.0);
  const ClearancePair pair{clearance.obstacle, part_of(clearance.part)};
  tr->clearance.push_back(d);
  tr->clearance_pair.push_back(pair);
  if (!any_frame_ || d < summary_.min_clearance) {
    summary_.min_clearance = d;
    summary_.min_clearance_time = t;
    summary_.min_clearance_pair = pair;
    any_frame_ = true;
  }
}

ObstaclesSummary ObstacleRecord::summary() const {
  ObstaclesSummary s = summary_;
  s.contact_episodes = static_cast<long long>(episodes_.size());
  std::vector<ContactEpisode> largest = episodes_;
  const auto by_impulse = [](const ContactEpisode& a, const ContactEpisode& b) { return a.impulse > b.impulse; };
  std::stable_sort(largest.begin(), largest.end(), by_impulse);
  if (largest.size() > kListedContactEpisodes) largest.resize(kListedContactEpisodes);
  std::stable_sort(largest.begin(), largest.end(),
                   [](const ContactEpisode& a, const ContactEpisode& b) { return a.start < b.start; });
  for (ContactEpisode& e : largest) e.mean_force = e.impulse / e.duration;
  s.episodes = std::move(largest);
  // A contact between two frames still touched: the least clearance is 0,
  // first reached then (frames see only every few steps).
  if (s.first_contact_time && (s.min_clearance > 0.0 || *s.first_contact_time < s.min_clearance_time)) {
    s.min_clearance = 0.0;
    s.min_clearance_time = *s.first_contact_time;
    s.min_clearance_pair = *s.first_contact_pair;
  }
  return s;
}

std::string obstacle_outcome(const Trajectory& tr, const Scenario& scenario) {
  const Summary& s = tr.summary;
  const bool at_rest = tr.payload_velocity.back().norm() <= s.settle_rule.speed &&
                       tr.payload_angular_velocity.back().norm() <= s.settle_rule.angular_speed;
  if (!at_rest) return "moving";
  const bool in_contact = s.obstacles && s.obstacles->ends_in_contact;
  if (!in_contact && s.settled) return "reached";
  // Without a prediction the scenario's expect says where the team should
  // end, unless it expects the team not to get there.
  const auto& expect = scenario.expect;
  if (in_contact && expect && expect->outcome.value_or("reached") == "reached" &&
      std::abs(s.final_error_norm - expect->final_error_norm) <= expect->tolerance)
    return "reached";
  // Blocked by something: a contact, or an obstacle within what the robots
  // sense (or keep their safety clearance from, where that is larger) at the
  // end. A team at rest away from every obstacle has not arrived.
  const double near =
      std::max(scenario.sensing_range().value_or(0.0), scenario.safety ? scenario.safety->clearance : 0.0);
  if (in_contact || tr.clearance.back() <= near) return "blocked";
  return "moving";
}

}  // namespace cot
