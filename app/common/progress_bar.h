#pragma once
// A one-line progress bar on stderr (items done, items/s, time left), shown
// only when stderr is a terminal, so logs and CI output stay clean. The
// renderer counts frames with it, the simulation steps.

#include <chrono>
#include <string>

namespace cot {

class ProgressBar {
 public:
  // Shown when `enabled` and stderr is a terminal; `unit` names what is
  // counted ("frames", "steps").
  ProgressBar(long long total, bool enabled, std::string label, std::string unit = "frames");
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  // Redraws at most ten times a second, and always for the last item.
  void update(long long done);

 private:
  using Clock = std::chrono::steady_clock;
  long long total_;
  bool shown_;
  std::string label_;
  std::string unit_;
  Clock::time_point start_, last_draw_;
  bool drew_ = false;
};

}  // namespace cot
