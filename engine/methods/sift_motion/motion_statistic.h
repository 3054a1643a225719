#pragma once
// The SIFT-motion statistic of papers/001 section 3.2 (eq. 3-5): features tracked over a short
// linear camera move; a Lambertian point under pure translation parallel to the image plane moves
// by a constant image displacement, a point of the background seen through refracting glass does
// not. Per feature s with positions p_s(0..M):
//   eq. 3  dp_s(i) = p_s(i+1) - p_s(i), i = 0..M-1 (each scaled by step_scales[i], below);
//   eq. 4  sigma_s^2 = (1/M) sum_i |dp_s(i) - mean_i dp_s|^2                       (px^2);
//   eq. 5  K = (1/N) sum_s (sigma_s^2 - mean_s sigma_s^2)^2                         (px^4).
// The paper calls K "the threshold" and compares it with a value it does not give: the variance
// over the features of their displacement variances. Images in pixels.

#include <string>
#include <vector>

#include <opencv2/core/types.hpp>

namespace glassbench::engine {

// One feature tracked through every frame of the burst: positions in frames 0..M (px).
using FeatureTrack = std::vector<cv::Point2f>;

struct MotionStatistic {
  int num_features = 0;            // N: tracks used
  int num_displacements = 0;       // M: displacements per track
  std::vector<double> sigma2_px2;  // sigma_s^2 of each track (eq. 4), px^2, in track order
  double mean_sigma2_px2 = 0.0;    // mean_s sigma_s^2, px^2 (the /mean-sigma variant's statistic)
  double k_px4 = 0.0;              // K (eq. 5), px^4
};

// Eq. 3-5 over `tracks` (every track must hold M + 1 >= 2 positions, all tracks the same M;
// otherwise Error). `step_scales`: empty (all 1) or M factors by which displacement i is
// multiplied before eq. 4, |dt_0| / |dt_i| for camera steps dt_i of unequal length, so that a
// Lambertian point keeps a constant displacement. No tracks gives N = 0 and K = 0.
MotionStatistic ComputeMotionStatistic(const std::vector<FeatureTrack>& tracks,
                                       const std::vector<double>& step_scales = {});

}  // namespace glassbench::engine
