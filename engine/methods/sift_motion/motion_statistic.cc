#include "methods/sift_motion/motion_statistic.h"

#include "glassbench/datasets/error.h"

namespace glassbench::engine {

MotionStatistic ComputeMotionStatistic(const std::vector<FeatureTrack>& tracks,
                                       const std::vector<double>& step_scales) {
  MotionStatistic out;
  if (tracks.empty()) return out;
  const std::size_t positions = tracks.front().size();
  if (positions < 2) {
    throw Error("ComputeMotionStatistic",
                "a track needs at least 2 positions (got " + std::to_string(positions) + ")");
  }
  const std::size_t m = positions - 1;
  if (!step_scales.empty() && step_scales.size() != m) {
    throw Error("ComputeMotionStatistic",
                "step_scales must be empty or hold one factor per "
                "displacement (" +
                    std::to_string(m) + ", got " + std::to_string(step_scales.size()) + ")");
  }
  out.num_features = static_cast<int>(tracks.size());
  out.num_displacements = static_cast<int>(m);
  for (const FeatureTrack& track : tracks) {
    if (track.size() != positions) {
      throw Error("ComputeMotionStatistic", "every track must hold " + std::to_string(positions) +
                                                " positions (got " + std::to_string(track.size()) +
                                                ")");
    }
    std::vector<cv::Point2d> dp(m);
    cv::Point2d mean(0.0, 0.0);
    for (std::size_t i = 0; i < m; ++i) {
      const double scale = step_scales.empty() ? 1.0 : step_scales[i];
      dp[i] = cv::Point2d(track[i + 1].x - track[i].x, track[i + 1].y - track[i].y) * scale;
      mean += dp[i];
    }
    mean *= 1.0 / static_cast<double>(m);
    double sigma2 = 0.0;
    for (const cv::Point2d& d : dp) sigma2 += (d - mean).dot(d - mean);
    out.sigma2_px2.push_back(sigma2 / static_cast<double>(m));
  }
  double mean_sigma2 = 0.0;
  for (const double s : out.sigma2_px2) mean_sigma2 += s;
  mean_sigma2 /= static_cast<double>(out.sigma2_px2.size());
  double k = 0.0;
  for (const double s : out.sigma2_px2) k += (s - mean_sigma2) * (s - mean_sigma2);
  out.mean_sigma2_px2 = mean_sigma2;
  out.k_px4 = k / static_cast<double>(out.sigma2_px2.size());
  return out;
}

}  // namespace glassbench::engine
