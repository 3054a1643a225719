#include "methods/sift_motion/contour.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace glassbench::engine {

std::vector<cv::Point2d> ResampleClosedContour(const std::vector<cv::Point2d>& contour,
                                               double step_px) {
  if (contour.size() < 2 || step_px <= 0.0) return contour;
  const std::size_t n = contour.size();
  double perimeter = 0.0;
  for (std::size_t i = 0; i < n; ++i) perimeter += cv::norm(contour[(i + 1) % n] - contour[i]);
  if (perimeter <= 0.0) return {contour.front()};
  const int samples = std::max(3, static_cast<int>(std::lround(perimeter / step_px)));
  const double step = perimeter / samples;
  std::vector<cv::Point2d> out;
  out.reserve(static_cast<std::size_t>(samples));
  std::size_t seg = 0;
  double seg_start = 0.0;  // arc length at contour[seg]
  for (int k = 0; k < samples; ++k) {
    const double s = k * step;
    double seg_len = cv::norm(contour[(seg + 1) % n] - contour[seg]);
    while (seg_start + seg_len < s && seg + 1 < n) {
      seg_start += seg_len;
      ++seg;
      seg_len = cv::norm(contour[(seg + 1) % n] - contour[seg]);
    }
    const double t = seg_len > 0.0 ? (s - seg_start) / seg_len : 0.0;
    out.push_back(contour[seg] + (contour[(seg + 1) % n] - contour[seg]) * t);
  }
  return out;
}

std::vector<cv::Point2d> SmoothClosedContour(const std::vector<cv::Point2d>& contour,
                                             double sigma_px, double window_sigmas) {
  if (sigma_px <= 0.0 || contour.size() < 3) return contour;
  int taps = static_cast<int>(std::lround(window_sigmas * sigma_px));
  if (taps % 2 == 0) ++taps;
  taps = std::max(taps, 3);
  const cv::Mat kernel = cv::getGaussianKernel(taps, sigma_px, CV_64F);
  const int half = taps / 2;
  const int n = static_cast<int>(contour.size());
  std::vector<cv::Point2d> out(contour.size());
  for (int i = 0; i < n; ++i) {
    cv::Point2d sum(0.0, 0.0);
    for (int t = -half; t <= half; ++t) {
      const int j = ((i + t) % n + n) % n;
      sum += contour[static_cast<std::size_t>(j)] * kernel.at<double>(t + half);
    }
    out[static_cast<std::size_t>(i)] = sum;
  }
  return out;
}

std::vector<cv::Point2d> OuterContour(const cv::Mat& mask) {
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  const auto best = std::max_element(
      contours.begin(), contours.end(),
      [](const auto& a, const auto& b) { return cv::contourArea(a) < cv::contourArea(b); });
  std::vector<cv::Point2d> out;
  if (best == contours.end()) return out;
  for (const cv::Point& p : *best) out.emplace_back(p.x, p.y);
  return out;
}

cv::Mat FilledContour(const std::vector<cv::Point2d>& contour, cv::Size size) {
  cv::Mat mask = cv::Mat::zeros(size, CV_8UC1);
  if (contour.size() < 3) return mask;
  std::vector<cv::Point> poly;
  for (const cv::Point2d& p : contour)
    poly.emplace_back(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y)));
  cv::fillPoly(mask, std::vector<std::vector<cv::Point>>{poly}, cv::Scalar(255));
  return mask;
}

cv::Mat MergeContours(const std::vector<cv::Point2d>& rgb, const std::vector<cv::Point2d>& ir,
                      cv::Size size, double max_shift_px) {
  cv::Mat merged = FilledContour(rgb, size);
  if (ir.size() < 3) return merged;
  std::vector<cv::Point2d> shifted = ir;
  if (rgb.size() >= 3) {
    std::vector<cv::Point2f> a(rgb.begin(), rgb.end()), b(ir.begin(), ir.end());
    const cv::Moments ma = cv::moments(a), mb = cv::moments(b);
    if (ma.m00 != 0.0 && mb.m00 != 0.0) {
      cv::Point2d shift(ma.m10 / ma.m00 - mb.m10 / mb.m00, ma.m01 / ma.m00 - mb.m01 / mb.m00);
      const double length = cv::norm(shift);
      if (length > max_shift_px) shift *= max_shift_px / length;
      for (cv::Point2d& p : shifted) p += shift;
    }
  }
  cv::bitwise_or(merged, FilledContour(shifted, size), merged);
  return merged;
}

cv::Vec3d SilhouetteProfile::Line() const {
  // Normal (dy, -dx) of the direction; l . p = 0 on the line.
  const double a = axis_dir_px.y, b = -axis_dir_px.x;
  return {a, b, -(a * axis_point_px.x + b * axis_point_px.y)};
}

cv::Mat TrimOcclusionBand(cv::Mat* mask, const cv::Mat& depth, const cv::Rect& roi, double fx_px,
                          double baseline_m, double z_object_m) {
  CV_Assert(mask->type() == CV_8UC1 && depth.type() == CV_32FC1 && mask->size() == depth.size());
  cv::Mat cleared = cv::Mat::zeros(mask->size(), CV_8UC1);
  if (!(baseline_m > 0.0) || !(z_object_m > 0.0)) return cleared;
  const cv::Rect r = roi & cv::Rect(0, 0, mask->cols, mask->rows);
  constexpr int kReach = 10;
  std::vector<float> bg;
  for (int v = r.y; v < r.y + r.height; ++v) {
    std::uint8_t* row = mask->ptr<std::uint8_t>(v);
    std::uint8_t* out = cleared.ptr<std::uint8_t>(v);
    const float* z = depth.ptr<float>(v);
    for (int u = std::max(r.x, 1); u < r.x + r.width; ++u) {
      if (!row[u] || row[u - 1]) continue;
      // A run starts at u: the background left of it.
      bg.clear();
      for (int k = u - 1; k >= std::max(0, u - kReach); --k) {
        if (std::isfinite(z[k]) && z[k] > 0.0f) bg.push_back(z[k]);
      }
      if (bg.empty()) continue;
      std::nth_element(bg.begin(), bg.begin() + static_cast<std::ptrdiff_t>(bg.size() / 2),
                       bg.end());
      const double z_bg = bg[bg.size() / 2];
      if (z_bg <= z_object_m) continue;
      const int w =
          static_cast<int>(std::lround(fx_px * baseline_m * (1.0 / z_object_m - 1.0 / z_bg)));
      int k = u;
      for (; k < std::min(u + w, r.x + r.width) && row[k]; ++k) {
        row[k] = 0;
        out[k] = 255;
      }
      break;  // the leftmost run only (depth seen through the glass is the wall's too)
    }
  }
  return cleared;
}

std::optional<SilhouetteProfile> ProfileFromMask(const cv::Mat& mask, int min_rows,
                                                 const std::optional<cv::Point2d>& known_dir_px) {
  std::vector<cv::Point2f> mids;
  for (int v = 0; v < mask.rows; ++v) {
    const std::uint8_t* row = mask.ptr<std::uint8_t>(v);
    int lo = -1, hi = -1;
    for (int u = 0; u < mask.cols; ++u) {
      if (row[u] == 0) continue;
      if (lo < 0) lo = u;
      hi = u;
    }
    if (lo >= 0) mids.emplace_back(0.5f * static_cast<float>(lo + hi), static_cast<float>(v));
  }
  if (static_cast<int>(mids.size()) < min_rows) return std::nullopt;
  SilhouetteProfile profile;
  if (known_dir_px && cv::norm(*known_dir_px) > 0.0) {
    cv::Point2d dir = *known_dir_px * (1.0 / cv::norm(*known_dir_px));
    if (dir.y < 0.0) dir = -dir;
    const cv::Point2d normal(dir.y, -dir.x);
    std::vector<double> offsets;
    cv::Point2d mean(0.0, 0.0);
    for (const cv::Point2f& m : mids) {
      offsets.push_back(normal.dot(cv::Point2d(m)));
      mean += cv::Point2d(m);
    }
    mean *= 1.0 / static_cast<double>(mids.size());
    std::nth_element(offsets.begin(),
                     offsets.begin() + static_cast<std::ptrdiff_t>(offsets.size() / 2),
                     offsets.end());
    const double median = offsets[offsets.size() / 2];
    profile.axis_dir_px = dir;
    profile.axis_point_px = mean + normal * (median - normal.dot(mean));
  } else {
    cv::Vec4f line;
    cv::fitLine(mids, line, cv::DIST_HUBER, 0, 0.01, 0.01);
    cv::Point2d dir(line[0], line[1]);
    if (dir.y < 0.0) dir = -dir;
    profile.axis_dir_px = dir * (1.0 / cv::norm(dir));
    profile.axis_point_px = cv::Point2d(line[2], line[3]);
  }
  // Rotate the mask so that the axis is vertical (about the axis point); rows of the rotated mask
  // are then perpendicular to the axis. The angle of the axis from the image's y axis:
  const double angle_deg =
      std::atan2(-profile.axis_dir_px.x, profile.axis_dir_px.y) * 180.0 / CV_PI;
  cv::Mat rotated;
  if (std::abs(angle_deg) < 1e-3) {
    rotated = mask;
  } else {
    const cv::Mat rot =
        cv::getRotationMatrix2D(cv::Point2f(static_cast<float>(profile.axis_point_px.x),
                                            static_cast<float>(profile.axis_point_px.y)),
                                angle_deg, 1.0);
    cv::warpAffine(mask, rotated, rot, mask.size(), cv::INTER_NEAREST);
  }
  for (int v = 0; v < rotated.rows; ++v) {
    const std::uint8_t* row = rotated.ptr<std::uint8_t>(v);
    int lo = -1, hi = -1;
    for (int u = 0; u < rotated.cols; ++u) {
      if (row[u] == 0) continue;
      if (lo < 0) lo = u;
      hi = u;
    }
    if (lo < 0) continue;
    profile.along_px.push_back(v - profile.axis_point_px.y);
    // Pixel centres lo..hi: the silhouette spans hi - lo + 1 px.
    profile.half_width_px.push_back(0.5 * (hi - lo + 1));
  }
  return profile;
}

}  // namespace glassbench::engine
