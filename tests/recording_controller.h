#pragma once
// A test double: the scenario's own controller, which keeps every Sensing it
// was shown. recording_factory() makes one Recorder per robot, in order.

#include <memory>
#include <vector>

#include "app/simulation/simulate.h"
#include "controllers/controller.h"

namespace cot::test {

struct Recorder {
  std::vector<controllers::Sensing> seen;
};

class RecordingController final : public controllers::Controller {
 public:
  RecordingController(Recorder* recorder, std::unique_ptr<controllers::Controller> law)
      : recorder_(recorder), law_(std::move(law)) {}
  controllers::Command compute(const controllers::Sensing& s) override {
    recorder_->seen.push_back(s);
    return law_->compute(s);
  }

 private:
  Recorder* recorder_;
  std::unique_ptr<controllers::Controller> law_;
};

// `recorders` must outlive the run.
inline ControllerFactory recording_factory(std::vector<std::unique_ptr<Recorder>>* recorders) {
  return [recorders](const controllers::ControllerConfig& config) -> std::unique_ptr<controllers::Controller> {
    recorders->push_back(std::make_unique<Recorder>());
    return std::make_unique<RecordingController>(recorders->back().get(), controllers::make_controller(config));
  };
}

}  // namespace cot::test
