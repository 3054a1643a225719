#pragma once
// The progress line of long commands: "\rSTAGE [#####     ] 12/40 frames, elapsed 0:00:31, ETA
// 0:01:12" on a stream that is not the results' (stderr), rewritten in place, ended by a newline
// when done.

#include <chrono>
#include <ostream>
#include <string>

namespace glassbench::scenarios {

// "H:MM:SS".
std::string FormatDuration(double seconds);

class ProgressBar {
 public:
  // Draws the empty bar at once when `enabled`.
  ProgressBar(std::ostream& stream, std::string stage, int total, bool enabled = true,
              std::string unit = "frames");
  // Sets the finished count (monotone) and redraws.
  void Update(int done);
  double ElapsedSeconds() const;

 private:
  void Draw() const;

  std::ostream& stream_;
  std::string stage_, unit_;
  int total_ = 0, done_ = 0;
  bool enabled_ = true;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace glassbench::scenarios
