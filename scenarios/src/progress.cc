#include "glassbench/scenarios/progress.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace glassbench::scenarios {

std::string FormatDuration(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  return buffer;
}

ProgressBar::ProgressBar(std::ostream& stream, std::string stage, int total, bool enabled,
                         std::string unit)
    : stream_(stream),
      stage_(std::move(stage)),
      unit_(std::move(unit)),
      total_(total),
      enabled_(enabled),
      start_(std::chrono::steady_clock::now()) {
  Draw();
}

void ProgressBar::Update(int done) {
  done_ = std::max(done_, done);
  Draw();
}

double ProgressBar::ElapsedSeconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void ProgressBar::Draw() const {
  if (!enabled_) return;
  constexpr int kWidth = 30;
  const int filled = total_ > 0 ? done_ * kWidth / total_ : kWidth;
  const double elapsed = ElapsedSeconds();
  const double eta = done_ > 0 ? elapsed / done_ * (total_ - done_) : 0.0;
  stream_ << "\r" << stage_ << " [" << std::string(static_cast<std::size_t>(filled), '#')
          << std::string(static_cast<std::size_t>(kWidth - filled), ' ') << "] " << done_ << "/"
          << total_ << " " << unit_ << ", elapsed " << FormatDuration(elapsed) << ", ETA "
          << (done_ > 0 ? FormatDuration(eta) : std::string("?")) << std::flush;
  if (done_ == total_) stream_ << "\n";
}

}  // namespace glassbench::scenarios
