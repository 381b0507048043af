#pragma once
// What a control law's theory predicts of a run, apart from what every run
// measures (app/analysis/). Each law with a theory registers it here by its
// controller type; a law without one (a plug-in) gets every measurement and
// no prediction, and its run is still held to the scenario's `expect`.

#include <string_view>

#include "app/trajectory/trajectory.h"
#include "controllers/controller.h"

namespace cot {

// What a theory needs beyond the frames, the geometry and the measured summary.
struct TeamModel {
  controllers::ControllerConfig controller;
  double mass = 0.0;                                  // whole system
  Vec3 com = Vec3::Zero();                            // C in P
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // about C, P's axes
  double duration = 0.0;                              // the run's simulated length (s)
  // For the steady-state tolerance (docs/loads.md): σ of the sensing noise
  // on each axis of the position (m) and the velocity (m/s), 0 without
  // noise, and the sensing delay plus the control period (s).
  double position_noise = 0.0;
  double velocity_noise = 0.0;
  double control_lag = 0.0;
};

class LawTheory {
 public:
  virtual ~LawTheory() = default;
  // Adds the law's prediction to a run that measure() has summarized:
  // has_prediction, predicted_error(_norm), rho_o, effects.prediction, the
  // warnings, the lyapunov column and, with loads, every robot's
  // predicted_grip_force and steady_state_tolerance and loads.steady_state.
  virtual void predict(const TeamModel& model, Trajectory* trajectory) const = 0;
};

// The theory of the controller type `controller_type` ("pd", ...); nullptr
// for a law that has none.
const LawTheory* theory_for(std::string_view controller_type);

// The theory of the model's controller adds its prediction; without one the
// summary says so: has_prediction false, ρ_o over every robot, no warnings,
// V null, and the reason in effects.prediction and loads.steady_state.
void predict(const TeamModel& model, Trajectory* trajectory);

}  // namespace cot
