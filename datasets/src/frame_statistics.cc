#include "glassbench/datasets/frame_statistics.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "glassbench/datasets/error.h"

namespace glassbench::datasets {
namespace {

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + i, v.end());
  return v[i];
}

struct EdgeShape {
  double rise_10_90 = -1.0, rise_25_75 = -1.0, peak_step = -1.0;
};

// The rises (10-90 %, 25-75 %, px) and the largest one-pixel step (a fraction of the step) of a
// profile p, a step of at least 40 levels, monotone within 4; rise_10_90 -1 when it does not
// qualify.
EdgeShape ShapeOf(const std::vector<double>& p) {
  EdgeShape shape;
  const double lo = p.front(), hi = p.back();
  const double step = hi - lo;
  if (std::abs(step) < 40.0) return shape;
  const double sign = step > 0 ? 1.0 : -1.0;
  double peak = 0.0;
  for (std::size_t i = 1; i < p.size(); ++i) {
    if (sign * (p[i] - p[i - 1]) < -4.0) return shape;
    peak = std::max(peak, sign * (p[i] - p[i - 1]));
  }
  auto crossing = [&](double level) {
    for (std::size_t i = 1; i < p.size(); ++i) {
      const double a = sign * (p[i - 1] - level), b = sign * (p[i] - level);
      if (a < 0.0 && b >= 0.0) return (i - 1) + (-a) / (b - a);
    }
    return -1.0;
  };
  const double x10 = crossing(lo + 0.1 * step), x90 = crossing(lo + 0.9 * step);
  const double x25 = crossing(lo + 0.25 * step), x75 = crossing(lo + 0.75 * step);
  if (x10 < 0.0 || x90 < 0.0 || x25 < 0.0 || x75 < 0.0) return shape;
  shape.rise_10_90 = x90 - x10;
  shape.rise_25_75 = x75 - x25;
  shape.peak_step = peak / std::abs(step);
  return shape;
}

}  // namespace

RgbFrameStatistics MeasureRgbFrame(const cv::Mat& bgr8) {
  GB_CHECK(bgr8.type() == CV_8UC3);
  RgbFrameStatistics s;
  cv::Mat grey, grey_f;
  cv::cvtColor(bgr8, grey, cv::COLOR_BGR2GRAY);
  grey.convertTo(grey_f, CV_64F);
  // Immerkaer's noise estimator per tile.
  const cv::Mat kernel = (cv::Mat_<double>(3, 3) << 1, -2, 1, -2, 4, -2, 1, -2, 1);
  cv::Mat response;
  cv::filter2D(grey_f, response, CV_64F, kernel, cv::Point(-1, -1), 0.0, cv::BORDER_REFLECT);
  response = cv::abs(response);
  std::vector<double> tiles;
  constexpr int kTile = 16;
  for (int y = 1; y + kTile < grey.rows; y += kTile) {
    for (int x = 1; x + kTile < grey.cols; x += kTile) {
      const cv::Rect r(x, y, kTile, kTile);
      const double mean = cv::mean(grey_f(r))[0];
      if (mean < 16.0 || mean > 240.0) continue;
      tiles.push_back(std::sqrt(std::numbers::pi / 2.0) / (6.0 * kTile * kTile) *
                      cv::sum(response(r))[0]);
    }
  }
  s.flat_noise_dn = Percentile(tiles, 0.25);
  cv::Mat edges;
  cv::Canny(grey, edges, 50, 150);
  s.canny_density = static_cast<double>(cv::countNonZero(edges)) / (grey.rows * grey.cols);
  cv::Mat gx, gy;
  cv::Sobel(grey_f, gx, CV_64F, 1, 0);
  cv::Sobel(grey_f, gy, CV_64F, 0, 1);
  std::vector<double> widths, core_widths, peaks;
  constexpr int kReach = 6;
  for (int y = kReach; y < grey.rows - kReach; ++y) {
    for (int x = kReach; x < grey.cols - kReach; ++x) {
      if (edges.at<std::uint8_t>(y, x) == 0) continue;
      const double ax = std::abs(gx.at<double>(y, x)), ay = std::abs(gy.at<double>(y, x));
      std::vector<double> p;
      if (ax > 2.414 * ay) {
        for (int d = -kReach; d <= kReach; ++d) p.push_back(grey_f.at<double>(y, x + d));
      } else if (ay > 2.414 * ax) {
        for (int d = -kReach; d <= kReach; ++d) p.push_back(grey_f.at<double>(y + d, x));
      } else {
        continue;
      }
      const EdgeShape shape = ShapeOf(p);
      if (shape.rise_10_90 <= 0.0) continue;
      widths.push_back(shape.rise_10_90);
      core_widths.push_back(shape.rise_25_75);
      peaks.push_back(shape.peak_step);
    }
  }
  s.edges = static_cast<int>(widths.size());
  s.edge_width_px = Percentile(widths, 0.5);
  s.edge_core_width_px = Percentile(core_widths, 0.5);
  s.edge_peak_step = Percentile(peaks, 0.5);
  return s;
}

const char* HoleSizeBinName(int bin) {
  static const char* kNames[kHoleSizeBins] = {"1", "2-4", "5-16", "17-64", "65-256", ">256"};
  GB_CHECK(bin >= 0 && bin < kHoleSizeBins);
  return kNames[bin];
}

DepthHoleStatistics MeasureDepthHoles(const cv::Mat& depth, const cv::Mat& ignore) {
  GB_CHECK(depth.type() == CV_32FC1);
  GB_CHECK(ignore.empty() || (ignore.type() == CV_8UC1 && ignore.size() == depth.size()));
  DepthHoleStatistics s;
  cv::Mat invalid(depth.size(), CV_8UC1, cv::Scalar(0));
  int counted = 0, missing = 0;
  for (int y = 0; y < depth.rows; ++y) {
    for (int x = 0; x < depth.cols; ++x) {
      if (!ignore.empty() && ignore.at<std::uint8_t>(y, x) != 0) continue;
      ++counted;
      const float z = depth.at<float>(y, x);
      if (!(z > 0.0f)) {
        invalid.at<std::uint8_t>(y, x) = 255;
        ++missing;
      }
    }
  }
  s.pixels = counted;
  s.invalid_fraction = counted > 0 ? static_cast<double>(missing) / counted : 0.0;
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(invalid, labels, stats, centroids, 8, CV_32S);
  std::array<int, kHoleSizeBins> count{};
  for (int i = 1; i < n; ++i) {
    const int area = stats.at<int>(i, cv::CC_STAT_AREA);
    const int bin = area <= 1     ? 0
                    : area <= 4   ? 1
                    : area <= 16  ? 2
                    : area <= 64  ? 3
                    : area <= 256 ? 4
                                  : 5;
    ++count[bin];
  }
  s.holes = n - 1;
  for (int b = 0; b < kHoleSizeBins; ++b)
    s.hole_share[b] = s.holes > 0 ? double(count[b]) / s.holes : 0.0;
  return s;
}

DepthEdgeRunStatistics MeasureDepthEdgeRuns(const cv::Mat& depth, double fx,
                                            double shadow_baseline_m, double parallax_baseline_m,
                                            const cv::Mat& ignore) {
  GB_CHECK(depth.type() == CV_32FC1 && fx > 0.0);
  GB_CHECK(ignore.empty() || (ignore.type() == CV_8UC1 && ignore.size() == depth.size()));
  constexpr double kMinJumpM = 0.02;
  constexpr int kMaxRunPx = 40;
  std::vector<double> shadow, parallax;
  auto ignored = [&](int x, int y) {
    return !ignore.empty() && ignore.at<std::uint8_t>(y, x) != 0;
  };
  for (int y = 0; y < depth.rows; ++y) {
    const float* z = depth.ptr<float>(y);
    int x = 1;
    while (x < depth.cols) {
      if (z[x] > 0.0f || !(z[x - 1] > 0.0f)) {
        ++x;
        continue;
      }
      const int start = x;  // first invalid pixel after a valid one
      bool touches_ignored = ignored(start - 1, y);
      while (x < depth.cols && !(z[x] > 0.0f)) touches_ignored |= ignored(x++, y);
      if (x == depth.cols || touches_ignored || ignored(x, y) || x - start >= kMaxRunPx) continue;
      const double left = z[start - 1], right = z[x], width = x - start;
      if (left > right + kMinJumpM) {
        shadow.push_back(width - fx * shadow_baseline_m * (1.0 / right - 1.0 / left));
      } else if (right > left + kMinJumpM) {
        parallax.push_back(width - fx * parallax_baseline_m * (1.0 / left - 1.0 / right));
      }
    }
  }
  DepthEdgeRunStatistics s;
  s.shadow_runs = static_cast<int>(shadow.size());
  s.shadow_excess_px = Percentile(shadow, 0.5);
  s.parallax_runs = static_cast<int>(parallax.size());
  s.parallax_excess_px = Percentile(parallax, 0.5);
  return s;
}

RegistrationMaskStatistics MeasureRegistrationMask(const cv::Mat& mask) {
  GB_CHECK(mask.type() == CV_8UC1);
  RegistrationMaskStatistics s;
  const int w = mask.cols, h = mask.rows;
  s.fraction = static_cast<double>(cv::countNonZero(mask)) / (w * h);
  auto run = [&](int x0, int y0, int dx, int dy, int limit) {
    int n = 0;
    while (n < limit && mask.at<std::uint8_t>(y0 + n * dy, x0 + n * dx) != 0) ++n;
    return static_cast<double>(n);
  };
  auto band = [&](bool rows, bool from_start, double* median, double* spread) {
    std::vector<double> widths, core_widths, peaks;
    const int length = rows ? h : w;
    for (int i = length / 4; i < 3 * length / 4; ++i) {
      if (rows) {
        widths.push_back(from_start ? run(0, i, 1, 0, w) : run(w - 1, i, -1, 0, w));
      } else {
        widths.push_back(from_start ? run(i, 0, 0, 1, h) : run(i, h - 1, 0, -1, h));
      }
    }
    *median = Percentile(widths, 0.5);
    *spread = *std::max_element(widths.begin(), widths.end()) -
              *std::min_element(widths.begin(), widths.end());
  };
  band(true, true, &s.left, &s.left_spread);
  band(true, false, &s.right, &s.right_spread);
  band(false, true, &s.top, &s.top_spread);
  band(false, false, &s.bottom, &s.bottom_spread);
  return s;
}

}  // namespace glassbench::datasets
