#pragma once
// SENSORS.md's statistic of sensor depth on transparent objects, the one measured on the real
// ClearGrasp D435 frames (../shared/data/real/cleargrasp_real_val_d435/README.md): over the pixels
// of a mask that have ideal depth, the fraction whose depth is missing or more than 1 cm wrong and
// the fraction missing; where depth exists, the median error, the fraction lying behind the true
// surface and the median disparity gap f b (1 / ideal - 1 / depth). One frame or several pooled
// (every pixel alike). `glassbench inspect` and the realism tests (docs/realism.md) use it.

#include <vector>

#include <opencv2/core/mat.hpp>

namespace glassbench::datasets {

struct DepthErrorStatistic {
  int pixels = 0;                 // mask pixels with ideal depth
  double missing_or_wrong = 0.0;  // no depth, or |depth - ideal| > 1 cm
  double missing = 0.0;
  double median_error_m = 0.0;  // where depth exists
  double behind = 0.0;          // of those, depth > ideal
  // Where depth exists: the median of f b (1 / ideal - 1 / depth), px, at the pool's f b; free of
  // the viewing distance (at the same gap an error in metres grows with z^2), the quantity a
  // stereo matcher works in. 0 when the pool has no f b.
  double median_gap_px = 0.0;
  // The depth-completion metrics of ClearGrasp (Sajjan et al. 2020) and TransCG (Fang et al. 2022)
  // where depth exists (with `missing`, the coverage they leave out): RMSE and MAE, metres;
  // REL = mean |depth - ideal| / ideal; delta_t = the fraction with max(depth / ideal, ideal /
  // depth) < t, t = 1.05, 1.10, 1.25. 0 when no pixel has depth.
  double rmse_m = 0.0;
  double mae_m = 0.0;
  double rel = 0.0;
  double delta_105 = 0.0, delta_110 = 0.0, delta_125 = 0.0;
};

class DepthErrorPool {
 public:
  // `focal_baseline` (px m) for the median gap; 0 leaves it out.
  explicit DepthErrorPool(double focal_baseline = 0.0) : focal_baseline_(focal_baseline) {}

  // depth, ideal: CV_32FC1 metres (0 or NaN = none); mask: CV_8UC1, non-zero = counted; all of one
  // size. Throws Error otherwise.
  void Add(const cv::Mat& depth, const cv::Mat& ideal, const cv::Mat& mask);

  DepthErrorStatistic Result() const;

 private:
  double focal_baseline_;
  int pixels_ = 0, missing_ = 0, wrong_ = 0, behind_ = 0;
  int delta_105_ = 0, delta_110_ = 0, delta_125_ = 0;
  double squared_ = 0.0, relative_ = 0.0;
  std::vector<double> errors_, gaps_;
};

}  // namespace glassbench::datasets
