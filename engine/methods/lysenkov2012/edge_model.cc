#include "methods/lysenkov2012/edge_model.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "glassbench/datasets/error.h"

namespace glassbench::engine {
namespace {

constexpr double kMinDepth = 1e-3;  // metres; points nearer than this are not projected
constexpr int kShiftBits = 4;       // sub-pixel precision of the drawing calls (1/16 px)
constexpr double kShiftScale = 1 << kShiftBits;
constexpr int kShiftHalf = 1 << (kShiftBits - 1);  // OpenCV's rounding of shifted coordinates

struct Projected {
  std::vector<Eigen::Vector2d> px;  // image pixels; NaN for points behind the camera
  double min_x = std::numeric_limits<double>::infinity(), min_y = min_x;
  double max_x = -min_x, max_y = -min_x;
  double max_radius_px = 0.0;
};

Projected ProjectPoints(const EdgeModel& model, const datasets::Rigid3d& cam_from_obj,
                        const datasets::CameraIntrinsics& camera) {
  Projected out;
  out.px.reserve(model.points_in_obj.size());
  for (const Eigen::Vector3d& p_in_obj : model.points_in_obj) {
    const Eigen::Vector3d p_in_cam = cam_from_obj * p_in_obj;
    if (p_in_cam.z() <= kMinDepth) {
      out.px.emplace_back(std::nan(""), std::nan(""));
      continue;
    }
    const Eigen::Vector2d uv = camera.Project(p_in_cam);
    out.px.push_back(uv);
    out.min_x = std::min(out.min_x, uv.x());
    out.max_x = std::max(out.max_x, uv.x());
    out.min_y = std::min(out.min_y, uv.y());
    out.max_y = std::max(out.max_y, uv.y());
    out.max_radius_px = std::max(out.max_radius_px, camera.fx * model.splat_radius / p_in_cam.z());
  }
  return out;
}

cv::Point Shifted(const Eigen::Vector2d& uv, const cv::Point& origin) {
  return {static_cast<int>(std::lround((uv.x() - origin.x) * kShiftScale)),
          static_cast<int>(std::lround((uv.y() - origin.y) * kShiftScale))};
}

}  // namespace

Silhouette RenderSilhouette(const EdgeModel& model, const datasets::Rigid3d& cam_from_obj,
                            const datasets::CameraIntrinsics& camera,
                            const SilhouetteOptions& options) {
  Silhouette out;
  const Projected proj = ProjectPoints(model, cam_from_obj, camera);
  if (!(proj.min_x <= proj.max_x)) return out;
  // A silhouette larger than a few image sizes is a degenerate pose (the object at the camera);
  // drawing it would only cost memory.
  const double extent = std::max(proj.max_x - proj.min_x, proj.max_y - proj.min_y);
  if (extent > 4.0 * std::max(camera.width, camera.height)) return out;

  const bool single_pixels = model.faces.empty() && options.point_closing_radius_px > 0;
  const int pad = options.margin_px + options.closing_iterations +
                  (single_pixels ? options.point_closing_radius_px
                                 : static_cast<int>(std::ceil(proj.max_radius_px))) +
                  1;
  const cv::Point origin(static_cast<int>(std::floor(proj.min_x)) - pad,
                         static_cast<int>(std::floor(proj.min_y)) - pad);
  const cv::Point end(static_cast<int>(std::ceil(proj.max_x)) + pad + 1,
                      static_cast<int>(std::ceil(proj.max_y)) + pad + 1);
  out.roi = cv::Rect(origin, end);
  out.mask = cv::Mat::zeros(out.roi.size(), CV_8UC1);

  if (!model.faces.empty()) {
    // Transparent objects: no self-occlusion, so every triangle is drawn.
    cv::Point tri[3];
    for (const Eigen::Vector3i& f : model.faces) {
      bool ok = true;
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector2d& uv = proj.px[f[k]];
        if (std::isnan(uv.x())) ok = false;
        tri[k] = ok ? Shifted(uv, origin) : cv::Point();
      }
      if (!ok) continue;
      // A triangle whose three corners round to one pixel fills exactly that pixel, as
      // fillConvexPoly would (its edges and its one scanline round as the corners do:
      // RenderSilhouette.OpenCvFillsATriangleInsideOnePixelAsThatPixel checks the equivalence);
      // setting it skips the call's overhead on the many such triangles of a captured model.
      const int x = (tri[0].x + kShiftHalf) >> kShiftBits,
                y = (tri[0].y + kShiftHalf) >> kShiftBits;
      if (x == (tri[1].x + kShiftHalf) >> kShiftBits &&
          x == (tri[2].x + kShiftHalf) >> kShiftBits &&
          y == (tri[1].y + kShiftHalf) >> kShiftBits &&
          y == (tri[2].y + kShiftHalf) >> kShiftBits && x >= 0 && y >= 0 && x < out.mask.cols &&
          y < out.mask.rows) {
        out.mask.at<std::uint8_t>(y, x) = 255;
      } else {
        cv::fillConvexPoly(out.mask, tri, 3, cv::Scalar(255), cv::LINE_8, kShiftBits);
      }
    }
  } else if (single_pixels) {
    // The authors' silhouette: one pixel per point, one elliptical closing.
    for (const Eigen::Vector2d& uv : proj.px) {
      if (std::isnan(uv.x())) continue;
      const int x = static_cast<int>(std::lround(uv.x())) - origin.x;
      const int y = static_cast<int>(std::lround(uv.y())) - origin.y;
      if (x >= 0 && y >= 0 && x < out.mask.cols && y < out.mask.rows)
        out.mask.at<std::uint8_t>(y, x) = 255;
    }
    const int r = options.point_closing_radius_px;
    cv::morphologyEx(out.mask, out.mask, cv::MORPH_CLOSE,
                     cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * r + 1, 2 * r + 1)));
  } else {
    out.splatted = true;
    for (std::size_t i = 0; i < proj.px.size(); ++i) {
      const Eigen::Vector2d& uv = proj.px[i];
      if (std::isnan(uv.x())) continue;
      const double z = (cam_from_obj * model.points_in_obj[i]).z();
      const double radius_px = std::max(0.5, camera.fx * model.splat_radius / z);
      cv::circle(out.mask, Shifted(uv, origin),
                 static_cast<int>(std::lround(radius_px * kShiftScale)), cv::Scalar(255),
                 cv::FILLED, cv::LINE_8, kShiftBits);
    }
  }
  if (options.closing_iterations > 0 && !single_pixels) {
    cv::morphologyEx(out.mask, out.mask, cv::MORPH_CLOSE, cv::Mat(), cv::Point(-1, -1),
                     options.closing_iterations);
  }

  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(out.mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  if (contours.empty()) return out;
  const auto largest = std::max_element(
      contours.begin(), contours.end(),
      [](const auto& a, const auto& b) { return cv::contourArea(a) < cv::contourArea(b); });
  out.contour = std::move(*largest);
  for (cv::Point& p : out.contour) p += origin;
  // One blob: what the contour encloses, holes filled (the blob is what the test segment is).
  out.mask.setTo(0);
  std::vector<std::vector<cv::Point>> blob = {out.contour};
  cv::drawContours(out.mask, blob, 0, cv::Scalar(255), cv::FILLED, cv::LINE_8, cv::noArray(),
                   std::numeric_limits<int>::max(), -origin);
  return out;
}

std::vector<int> SilhouettePointIndices(const EdgeModel& model,
                                        const datasets::Rigid3d& cam_from_obj,
                                        const datasets::CameraIntrinsics& camera,
                                        const Silhouette& silhouette, double tolerance_px) {
  std::vector<int> indices;
  if (silhouette.empty()) return indices;
  GB_CHECK(!silhouette.mask.empty());
  cv::Mat edge(silhouette.roi.size(), CV_8UC1, cv::Scalar(255));
  std::vector<std::vector<cv::Point>> contours = {silhouette.contour};
  cv::drawContours(edge, contours, 0, cv::Scalar(0), 1, cv::LINE_8, cv::noArray(),
                   std::numeric_limits<int>::max(), -silhouette.roi.tl());
  cv::Mat distance;
  cv::distanceTransform(edge, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  const cv::Point origin = silhouette.roi.tl();
  for (std::size_t i = 0; i < model.points_in_obj.size(); ++i) {
    const Eigen::Vector3d p_in_cam = cam_from_obj * model.points_in_obj[i];
    if (p_in_cam.z() <= kMinDepth) continue;
    const Eigen::Vector2d uv = camera.Project(p_in_cam);
    const int x = static_cast<int>(std::lround(uv.x())) - origin.x;
    const int y = static_cast<int>(std::lround(uv.y())) - origin.y;
    if (x < 0 || y < 0 || x >= distance.cols || y >= distance.rows) continue;
    // A splatted silhouette's contour lies a splat radius outside the points that make it.
    const double splat_px =
        silhouette.splatted ? camera.fx * model.splat_radius / p_in_cam.z() : 0.0;
    if (distance.at<float>(y, x) <= tolerance_px + splat_px) indices.push_back(static_cast<int>(i));
  }
  return indices;
}

}  // namespace glassbench::engine
