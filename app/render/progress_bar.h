#pragma once
// A one-line progress bar on stderr (frames done, frames/s, time left),
// shown only when stderr is a terminal, so logs and CI output stay clean.

#include <chrono>
#include <string>

namespace cot::render {

class ProgressBar {
 public:
  // Shown when `enabled` and stderr is a terminal.
  ProgressBar(long long total, bool enabled, std::string label);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  // Redraws at most ten times a second, and always for the last frame.
  void update(long long done);

 private:
  using Clock = std::chrono::steady_clock;
  long long total_;
  bool shown_;
  std::string label_;
  Clock::time_point start_, last_draw_;
  bool drew_ = false;
};

}  // namespace cot::render
