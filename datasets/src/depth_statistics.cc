#include "glassbench/datasets/depth_statistics.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "glassbench/datasets/error.h"

namespace glassbench::datasets {
namespace {

double Median(std::vector<double> values) {
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

}  // namespace

void DepthErrorPool::Add(const cv::Mat& depth, const cv::Mat& ideal, const cv::Mat& mask) {
  if (depth.type() != CV_32FC1 || ideal.type() != CV_32FC1 || mask.type() != CV_8UC1) {
    throw Error("DepthErrorPool::Add", "depth and ideal must be CV_32FC1, the mask CV_8UC1");
  }
  if (depth.size() != ideal.size() || depth.size() != mask.size()) {
    throw Error("DepthErrorPool::Add",
                "depth, ideal and mask must have one size (got " + std::to_string(depth.cols) +
                    "x" + std::to_string(depth.rows) + ", " + std::to_string(ideal.cols) + "x" +
                    std::to_string(ideal.rows) + ", " + std::to_string(mask.cols) + "x" +
                    std::to_string(mask.rows) + ")");
  }
  for (int y = 0; y < depth.rows; ++y) {
    for (int x = 0; x < depth.cols; ++x) {
      const float truth = ideal.at<float>(y, x);
      if (mask.at<std::uint8_t>(y, x) == 0 || !(truth > 0.0f)) continue;
      ++pixels_;
      const float measured = depth.at<float>(y, x);
      if (!(measured > 0.0f)) {
        ++missing_;
        continue;
      }
      const double error = std::abs(static_cast<double>(measured) - truth);
      errors_.push_back(error);
      if (focal_baseline_ > 0.0) gaps_.push_back(focal_baseline_ * (1.0 / truth - 1.0 / measured));
      wrong_ += error > 0.01;
      behind_ += measured > truth;
      squared_ += error * error;
      relative_ += error / truth;
      const double ratio =
          std::max(static_cast<double>(measured) / truth, static_cast<double>(truth) / measured);
      delta_105_ += ratio < 1.05;
      delta_110_ += ratio < 1.10;
      delta_125_ += ratio < 1.25;
    }
  }
}

DepthErrorStatistic DepthErrorPool::Result() const {
  DepthErrorStatistic s;
  s.pixels = pixels_;
  if (pixels_ == 0) return s;
  s.missing = static_cast<double>(missing_) / pixels_;
  s.missing_or_wrong = static_cast<double>(missing_ + wrong_) / pixels_;
  if (!errors_.empty()) {
    s.median_error_m = Median(errors_);
    s.behind = static_cast<double>(behind_) / errors_.size();
    if (!gaps_.empty()) s.median_gap_px = Median(gaps_);
    const auto n = static_cast<double>(errors_.size());
    double sum = 0.0;
    for (double e : errors_) sum += e;
    s.rmse_m = std::sqrt(squared_ / n);
    s.mae_m = sum / n;
    s.rel = relative_ / n;
    s.delta_105 = delta_105_ / n;
    s.delta_110 = delta_110_ / n;
    s.delta_125 = delta_125_ / n;
  }
  return s;
}

}  // namespace glassbench::datasets
