#include "glassbench/engine/support_plane.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>
#include <opencv2/core.hpp>
#include <opencv2/core/check.hpp>
#include <opencv2/imgproc.hpp>

#include "glassbench/datasets/error.h"
#include "glassbench/datasets/random.h"

namespace glassbench::engine {
namespace {

// Indices of the points within `threshold` of `plane` (NaN points never qualify).
std::vector<int> Inliers(const std::vector<Eigen::Vector3d>& points, const Plane3d& plane,
                         double threshold) {
  std::vector<int> inliers;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (std::abs(plane.SignedDistance(points[i])) < threshold)
      inliers.push_back(static_cast<int>(i));
  }
  return inliers;
}

int CountInliers(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& normal,
                 double offset, double threshold) {
  int count = 0;
  for (const Eigen::Vector3d& p : points) count += std::abs(normal.dot(p) + offset) < threshold;
  return count;
}

// Total least squares: the plane through the centroid normal to the smallest principal axis.
std::optional<Plane3d> FitLeastSquares(const std::vector<Eigen::Vector3d>& points,
                                       const std::vector<int>& indices) {
  if (indices.size() < 3) return std::nullopt;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (int i : indices) centroid += points[i];
  centroid /= static_cast<double>(indices.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (int i : indices) {
    const Eigen::Vector3d d = points[i] - centroid;
    covariance += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  if (solver.info() != Eigen::Success) return std::nullopt;
  Plane3d plane;
  plane.normal = solver.eigenvectors().col(0).normalized();  // eigenvalues ascend
  plane.offset = -plane.normal.dot(centroid);
  return plane;
}

// Orients the normal to the camera side (Plane3d's convention): the origin at positive distance.
Plane3d TowardsCamera(Plane3d plane) {
  if (plane.offset < 0.0 || (plane.offset == 0.0 && plane.normal.z() > 0.0)) {
    plane.normal = -plane.normal;
    plane.offset = -plane.offset;
  }
  return plane;
}

void CheckRansacOptions(const char* where, const PlaneRansacOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(where, "invalid PlaneRansacOptions: " + why);
}

}  // namespace

bool PlaneRansacOptions::IsValid(std::string* error) const {
  std::ostringstream why;
  if (!(std::isfinite(inlier_threshold_m) && inlier_threshold_m > 0.0))
    why << "inlier_threshold_m must be a positive number (got " << inlier_threshold_m << ")";
  else if (max_iterations < 1)
    why << "max_iterations must be >= 1 (got " << max_iterations << ")";
  else if (!(confidence > 0.0 && confidence <= 1.0))
    why << "confidence must be in (0, 1] (got " << confidence << ")";
  else if (min_inliers < 3)
    why << "min_inliers must be >= 3 (got " << min_inliers << ")";
  if (why.str().empty()) return true;
  if (error != nullptr) *error = why.str();
  return false;
}

bool SupportPlaneOptions::IsValid(std::string* error) const {
  std::string ransac_why;
  if (!ransac.IsValid(&ransac_why)) {
    if (error != nullptr) *error = "ransac." + ransac_why;
    return false;
  }
  std::ostringstream why;
  if (stride_px < 1)
    why << "stride_px must be >= 1 (got " << stride_px << ")";
  else if (!(max_view_angle_deg > 0.0 && max_view_angle_deg <= 90.0))
    why << "max_view_angle_deg must be in (0, 90] (got " << max_view_angle_deg << ")";
  else if (max_attempts < 1)
    why << "max_attempts must be >= 1 (got " << max_attempts << ")";
  if (why.str().empty()) return true;
  if (error != nullptr) *error = why.str();
  return false;
}

std::optional<Plane3d> FitPlaneRansac(const std::vector<Eigen::Vector3d>& points,
                                      const PlaneRansacOptions& options,
                                      std::vector<int>* inliers) {
  CheckRansacOptions("FitPlaneRansac", options);
  if (inliers != nullptr) inliers->clear();
  const std::size_t n = points.size();
  if (n < 3) return std::nullopt;

  const datasets::RandomStream stream(options.seed, "plane_ransac");
  int best_count = 0;
  Plane3d best;
  int needed = options.max_iterations;
  for (int it = 0; it < needed; ++it) {
    const std::uint64_t base = 3 * static_cast<std::uint64_t>(it);
    const Eigen::Vector3d& a = points[stream.Bits(base) % n];
    const Eigen::Vector3d& b = points[stream.Bits(base + 1) % n];
    const Eigen::Vector3d& c = points[stream.Bits(base + 2) % n];
    const Eigen::Vector3d ab = b - a, ac = c - a;
    const Eigen::Vector3d cross = ab.cross(ac);
    const double norm = cross.norm();
    // Repeated or (nearly) collinear samples span no plane; `!(>)` also rejects NaN points.
    if (!(norm > 1e-9 * ab.norm() * ac.norm())) continue;
    const Eigen::Vector3d normal = cross / norm;
    const double offset = -normal.dot(a);
    const int count = CountInliers(points, normal, offset, options.inlier_threshold_m);
    if (count <= best_count) continue;
    best_count = count;
    best.normal = normal;
    best.offset = offset;
    // Adaptive stopping: enough samples that an all-inlier one was drawn with `confidence`.
    const double w = static_cast<double>(count) / static_cast<double>(n);
    const double p_good = w * w * w;
    if (p_good >= 1.0) {
      needed = it + 1;
    } else if (options.confidence < 1.0) {
      const double k = std::log(1.0 - options.confidence) / std::log(1.0 - p_good);
      if (k < needed) needed = std::max(it + 1, static_cast<int>(std::ceil(k)));
    }
  }
  if (best_count < 3) return std::nullopt;

  // The sample's plane goes through three noisy points; refitting on the inliers twice (the second
  // time with the inliers of the first refit) gives the least-squares plane of the final set.
  std::vector<int> support = Inliers(points, best, options.inlier_threshold_m);
  Plane3d plane = best;
  for (int round = 0; round < 2; ++round) {
    const std::optional<Plane3d> refit = FitLeastSquares(points, support);
    if (!refit) return std::nullopt;
    plane = *refit;
    support = Inliers(points, plane, options.inlier_threshold_m);
  }
  if (static_cast<int>(support.size()) < options.min_inliers) return std::nullopt;
  if (inliers != nullptr) *inliers = std::move(support);
  return TowardsCamera(plane);
}

std::optional<SupportPlane> FindSupportPlane(const cv::Mat& depth,
                                             const datasets::CameraIntrinsics& camera,
                                             const SupportPlaneOptions& options) {
  constexpr const char* kWhere = "FindSupportPlane";
  std::string why;
  if (!camera.IsValid(&why)) throw Error(kWhere, "invalid camera intrinsics: " + why);
  if (!options.IsValid(&why)) throw Error(kWhere, "invalid SupportPlaneOptions: " + why);
  if (depth.type() != CV_32FC1 || depth.empty())
    throw Error(
        kWhere,
        "depth must be CV_32FC1 metres (got " +
            (depth.empty() ? std::string("an empty image") : cv::typeToString(depth.type())) + ")");
  if (depth.cols != camera.width || depth.rows != camera.height) {
    std::ostringstream what;
    what << "depth must be " << camera.width << "x" << camera.height << " as the camera (got "
         << depth.cols << "x" << depth.rows << ")";
    throw Error(kWhere, what.str());
  }

  const int stride = options.stride_px;
  std::vector<Eigen::Vector3d> points;
  std::vector<cv::Point> pixels;
  for (int v = 0; v < depth.rows; v += stride) {
    const float* row = depth.ptr<float>(v);
    for (int u = 0; u < depth.cols; u += stride) {
      const float z = row[u];
      if (!(std::isfinite(z) && z > 0.0f)) continue;
      points.push_back(camera.Unproject(u, v, z));
      pixels.emplace_back(u, v);
    }
  }

  const double max_angle_rad = options.max_view_angle_deg * std::numbers::pi / 180.0;
  std::vector<int> active(points.size());
  for (std::size_t i = 0; i < active.size(); ++i) active[i] = static_cast<int>(i);
  for (int attempt = 0; attempt < options.max_attempts; ++attempt) {
    std::vector<Eigen::Vector3d> candidates;
    candidates.reserve(active.size());
    for (int i : active) candidates.push_back(points[i]);
    std::vector<int> inliers;
    const std::optional<Plane3d> plane = FitPlaneRansac(candidates, options.ransac, &inliers);
    if (!plane) return std::nullopt;

    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (int i : inliers) centroid += candidates[i];
    centroid /= static_cast<double>(inliers.size());
    const double cos_view = plane->normal.dot(-centroid.normalized());
    if (std::acos(std::clamp(cos_view, -1.0, 1.0)) > max_angle_rad) {
      // Seen edge-on: not the table. Try the largest plane among the other points.
      std::vector<std::uint8_t> drop(active.size(), 0);
      for (int i : inliers) drop[i] = 1;
      std::vector<int> rest;
      for (std::size_t k = 0; k < active.size(); ++k) {
        if (!drop[k]) rest.push_back(active[k]);
      }
      active = std::move(rest);
      continue;
    }

    // The inlier pixels on the stride grid; their largest 8-connected cluster is the table.
    const int grid_w = (depth.cols + stride - 1) / stride;
    const int grid_h = (depth.rows + stride - 1) / stride;
    cv::Mat grid = cv::Mat::zeros(grid_h, grid_w, CV_8UC1);
    for (int i : inliers) {
      const cv::Point& p = pixels[active[i]];
      grid.at<std::uint8_t>(p.y / stride, p.x / stride) = 255;
    }
    int keep_label = -1;  // -1: every inlier
    cv::Mat labels;
    if (options.largest_cluster_only) {
      cv::Mat stats, centroids;
      const int count = cv::connectedComponentsWithStats(grid, labels, stats, centroids, 8, CV_32S);
      int best_area = 0;
      for (int l = 1; l < count; ++l) {
        if (stats.at<int>(l, cv::CC_STAT_AREA) > best_area) {
          best_area = stats.at<int>(l, cv::CC_STAT_AREA);
          keep_label = l;
        }
      }
    }
    std::vector<cv::Point> table_pixels;
    table_pixels.reserve(inliers.size());
    for (int i : inliers) {
      const cv::Point& p = pixels[active[i]];
      if (keep_label < 0 || labels.at<int>(p.y / stride, p.x / stride) == keep_label)
        table_pixels.push_back(p);
    }

    SupportPlane support;
    support.plane = *plane;
    support.inlier_count = static_cast<int>(inliers.size());
    cv::convexHull(table_pixels, support.hull_px);
    support.hull_mask = cv::Mat::zeros(depth.size(), CV_8UC1);
    cv::fillConvexPoly(support.hull_mask, support.hull_px, cv::Scalar(255));
    return support;
  }
  return std::nullopt;
}

bool PointOnTable(const cv::Point2d& point_px, const SupportPlane& support) {
  if (support.hull_px.size() < 3) return false;
  const cv::Point2f p(static_cast<float>(point_px.x), static_cast<float>(point_px.y));
  return cv::pointPolygonTest(support.hull_px, p, false) >= 0.0;
}

bool SegmentOnTable(const Segment& segment, const SupportPlane& support) {
  return PointOnTable(segment.centroid_px, support);
}

}  // namespace glassbench::engine
