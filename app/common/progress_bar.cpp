#include "app/common/progress_bar.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace cot {

ProgressBar::ProgressBar(long long total, bool enabled, std::string label, std::string unit)
    : total_(std::max(1LL, total)),
      shown_(enabled && isatty(STDERR_FILENO) == 1),
      label_(std::move(label)),
      unit_(std::move(unit)),
      start_(Clock::now()),
      last_draw_(start_) {}

ProgressBar::~ProgressBar() {
  if (drew_) std::fputc('\n', stderr);
}

void ProgressBar::update(long long done) {
  if (!shown_) return;
  const auto now = Clock::now();
  if (done < total_ && drew_ && now - last_draw_ < std::chrono::milliseconds(100)) return;
  last_draw_ = now;
  drew_ = true;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double rate = elapsed > 0.0 ? static_cast<double>(done) / elapsed : 0.0;
  const double left = rate > 0.0 ? static_cast<double>(total_ - done) / rate : 0.0;
  constexpr int kWidth = 30;
  const int filled = static_cast<int>(kWidth * done / total_);
  char bar[kWidth + 1];
  for (int i = 0; i < kWidth; ++i) bar[i] = i < filled ? '#' : '-';
  bar[kWidth] = '\0';
  std::fprintf(stderr, "\r%s [%s] %lld/%lld %s  %.1f %s/s  %d:%02d left ", label_.c_str(), bar, done, total_,
               unit_.c_str(), rate, unit_.c_str(), static_cast<int>(left) / 60, static_cast<int>(left) % 60);
  std::fflush(stderr);
}

}  // namespace cot
