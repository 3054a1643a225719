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
  std::vector<double> errors_, gaps_;
};

}  // namespace glassbench::datasets
