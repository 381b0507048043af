#pragma once
// The step loop: scenario → one rigid body (physics/) + one controller per
// robot (controllers/) → trajectory.
//
// Each step, for every robot i: sense (x_i, ẋ_i from the body's state at that
// robot's point) → controller i → apply its force at x_i → then one physics
// step. The loop is the only place where robot and body meet, so sensing
// noise or delay, actuator limits, a slower control rate or robot failures
// are changes to the loop (or to a wrapper around a Controller), never to the
// physics or to the controllers.

#include <functional>
#include <memory>

#include "app/common/json_node.h"
#include "app/scenario/mass_properties.h"
#include "app/scenario/scenario.h"
#include "app/trajectory/trajectory.h"
#include "controllers/controller.h"

namespace cot {

using ControllerFactory = std::function<std::unique_ptr<controllers::Controller>(const controllers::ControllerConfig&)>;

// Told (steps done, steps in all) every kProgressSteps steps and at the end.
using StepProgress = std::function<void(long long done, long long total)>;
inline constexpr long long kProgressSteps = 4096;

// A law that cannot go on (its create or compute failed, it returned a
// non-finite command or a torque a force-only robot cannot give): bad input
// for `run`, one trial's failure in a campaign. The message names the file,
// the law and the robot.
class LawError : public InputError {
 public:
  using InputError::InputError;
};

// The codes of the warnings the run itself gives (beside the theory's,
// app/theory/law_theory.h), in summary.warning_codes.
inline constexpr const char* kInsideClearanceCode = "inside_clearance";
inline constexpr const char* kEndsInContactCode = "ends_in_contact";

// @throws InputError naming `obstacles[k]` when the body starts inside (or
// touching) obstacle k: bad input, found before anything runs or is written.
void check_obstacles_clear(const Scenario& scenario, const MassProperties& mass);

// Runs the scenario to its end (checking check_obstacles_clear first). `make_controller` is called once per robot.
// @throws InputError naming the scenario's file when the body leaves the
// world (±kWorldLimit, app/scenario/world.h) or its state stops being
// finite (values that make the motion blow up); LawError when a robot's
// controller fails or a plug-in's command does that (the message then names
// the plug-in, the robot and the command).
Trajectory simulate(const Scenario& scenario, const MassProperties& mass,
                    const ControllerFactory& make_controller = controllers::make_controller,
                    const SettleRule& settle_rule = {}, const StepProgress& progress = {});

}  // namespace cot
