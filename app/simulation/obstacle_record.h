#pragma once
// What a run records of its obstacles (docs/obstacles.md, "What a run
// records"): each step's contacts as the body's parts name them, the contact
// events and episodes, peak force and impulse over every step, and the outcome.

#include <map>
#include <set>
#include <utility>
#include <vector>

#include "app/scenario/scenario.h"
#include "app/trajectory/trajectory.h"
#include "physics/rigid_assembly.h"

namespace cot {

class ObstacleRecord {
 public:
  // `payload_leaves`: how many of the body's collision parts are payload
  // leaves (they come first; robot i's cube is part payload_leaves + i).
  explicit ObstacleRecord(std::size_t payload_leaves) : payload_leaves_(payload_leaves) {}

  // kPayloadPart or the robot index of a physics part.
  int part_of(int physics_part) const;

  // After each physics step of length dt that started at time t: the
  // contacts that pushed during it.
  void step(double t, double dt, const std::vector<physics::Contact>& contacts);
  // The last step's contacts as a frame records them.
  const std::vector<ContactRecord>& last_step() const { return last_; }
  // At a recorded frame: the clearance now (before its step).
  void frame(double t, const physics::Clearance& clearance, Trajectory* tr);

  // The summary once the run is over; `outcome` is left to the caller.
  ObstaclesSummary summary() const;

 private:
  // One step's normal impulse of `pair` (obstacle, part), in the episode it
  // continues (a touch less than kContactEpisodeGap after its last) or a new one.
  void add_to_episode(const std::pair<int, int>& pair, double t, double dt, double impulse);
  std::size_t payload_leaves_;
  std::vector<ContactRecord> last_;
  std::set<std::pair<int, int>> touching_;  // (obstacle, part) pairs of the last step
  ObstaclesSummary summary_;
  std::vector<ContactEpisode> episodes_;               // every one, in the order they began
  std::map<std::pair<int, int>, std::size_t> latest_;  // (obstacle, part) → its latest episode
  bool any_frame_ = false;
};

// The run's outcome (docs/obstacles.md): "moving" if not at rest at its
// last frame by the settle rule's speeds; "reached" if at rest where it
// should be (settled out of contact, or, ending in contact, within the
// scenario's expect block unless that expects another outcome); "blocked" if
// at rest elsewhere in contact or with an obstacle within
// robot.sensing.range (or safety.clearance, where larger) at the last frame;
// else "moving": at rest away from every obstacle, it has not arrived.
std::string obstacle_outcome(const Trajectory& tr, const Scenario& scenario);

}  // namespace cot
