#include "methods/teng_surface/surface_pose.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <utility>

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <opencv2/features2d.hpp>

#include "glassbench/datasets/error.h"
#include "glassbench/datasets/kd_tree.h"
#include "glassbench/datasets/random.h"
#include "glassbench/engine/method_options.h"

namespace glassbench::engine {

namespace {

void CheckDatabase(const cv::Mat& database, const cv::Mat& query) {
  if (database.empty() || database.type() != CV_32FC1)
    throw Error("KnnLabels", "the database must be a non-empty CV_32FC1 matrix");
  if (query.rows != 1 || query.cols != database.cols || query.type() != CV_32FC1) {
    throw Error("KnnLabels", "the query must be 1 x " + std::to_string(database.cols) +
                                 " CV_32FC1 (got " + std::to_string(query.rows) + " x " +
                                 std::to_string(query.cols) + ")");
  }
}

}  // namespace

std::vector<int> NearestRows(const cv::Mat& database, const cv::Mat& query, int count) {
  CheckDatabase(database, query);
  // Exact distances to every row (cv::BFMatcher's brute force, NORM_L2), ordered by (distance,
  // row): never an approximate index (spec 004 S4).
  cv::BFMatcher matcher(cv::NORM_L2);
  std::vector<std::vector<cv::DMatch>> matches;
  matcher.knnMatch(query, database, matches, database.rows);
  std::vector<cv::DMatch> all = matches.empty() ? std::vector<cv::DMatch>{} : matches.front();
  std::sort(all.begin(), all.end(), [](const cv::DMatch& x, const cv::DMatch& y) {
    return x.distance != y.distance ? x.distance < y.distance : x.trainIdx < y.trainIdx;
  });
  std::vector<int> rows;
  for (const cv::DMatch& m : all) {
    if (static_cast<int>(rows.size()) >= count) break;
    rows.push_back(m.trainIdx);
  }
  return rows;
}

std::vector<int> KnnLabels(const cv::Mat& database, const std::vector<int>& labels,
                           const cv::Mat& query, const std::vector<int>& ks) {
  CheckDatabase(database, query);
  if (static_cast<int>(labels.size()) != database.rows) {
    throw Error("KnnLabels", "labels must have one value per database row (got " +
                                 std::to_string(labels.size()) + " for " +
                                 std::to_string(database.rows) + " rows)");
  }
  int k_max = 0;
  for (int k : ks) {
    if (k < 1) throw Error("KnnLabels", "k must be >= 1 (got " + std::to_string(k) + ")");
    k_max = std::max(k_max, k);
  }
  const std::vector<int> nearest = NearestRows(database, query, k_max);
  std::vector<int> out;
  for (int k : ks) {
    const int n = std::min<int>(k, static_cast<int>(nearest.size()));
    std::map<int, std::pair<int, int>> votes;  // label -> (votes, rank of its first vote)
    for (int r = 0; r < n; ++r) {
      auto [it, inserted] = votes.emplace(labels[nearest[r]], std::make_pair(0, r));
      ++it->second.first;
    }
    int best = 0, best_votes = -1, best_rank = 0;
    for (const auto& [label, v] : votes) {
      if (v.first > best_votes || (v.first == best_votes && v.second < best_rank)) {
        best = label;
        best_votes = v.first;
        best_rank = v.second;
      }
    }
    out.push_back(best);
  }
  return out;
}

bool RigidRansacOptions::IsValid(std::string* error) const {
  if (max_iterations < 1)
    return FailValidation(
        error, "max_iterations must be >= 1 (got " + std::to_string(max_iterations) + ")");
  if (!(confidence > 0.0 && confidence < 1.0))
    return FailValidation(error,
                          "confidence must lie in (0, 1) (got " + std::to_string(confidence) + ")");
  if (!(inlier_distance_m > 0.0 && std::isfinite(inlier_distance_m)))
    return FailValidation(
        error, "inlier_distance_m must be > 0 (got " + std::to_string(inlier_distance_m) + ")");
  if (!(min_triangle_area_m2 >= 0.0))
    return FailValidation(error, "min_triangle_area_m2 must be >= 0 (got " +
                                     std::to_string(min_triangle_area_m2) + ")");
  if (min_inliers < 3)
    return FailValidation(error,
                          "min_inliers must be >= 3 (got " + std::to_string(min_inliers) + ")");
  if (!(min_second_singular_m >= 0.0))
    return FailValidation(error, "min_second_singular_m must be >= 0 (got " +
                                     std::to_string(min_second_singular_m) + ")");
  return true;
}

datasets::Rigid3d FitRigid(const std::vector<Eigen::Vector3d>& a,
                           const std::vector<Eigen::Vector3d>& b, const std::vector<int>& indices) {
  GB_CHECK(a.size() == b.size());
  const int n = indices.empty() ? static_cast<int>(a.size()) : static_cast<int>(indices.size());
  GB_CHECK(n >= 3);
  Eigen::Matrix3Xd src(3, n), dst(3, n);
  for (int i = 0; i < n; ++i) {
    const int j = indices.empty() ? i : indices[static_cast<std::size_t>(i)];
    src.col(i) = a[static_cast<std::size_t>(j)];
    dst.col(i) = b[static_cast<std::size_t>(j)];
  }
  const Eigen::Matrix4d m = Eigen::umeyama(src, dst, false);
  return datasets::Rigid3d(m.topLeftCorner<3, 3>(), m.topRightCorner<3, 1>());
}

namespace {

double TriangleArea(const Eigen::Vector3d& p, const Eigen::Vector3d& q, const Eigen::Vector3d& r) {
  return 0.5 * (q - p).cross(r - p).norm();
}

std::vector<int> Inliers(const std::vector<Eigen::Vector3d>& a,
                         const std::vector<Eigen::Vector3d>& b, const datasets::Rigid3d& b_from_a,
                         double distance_m) {
  std::vector<int> in;
  const double d2 = distance_m * distance_m;
  for (std::size_t i = 0; i < a.size(); ++i)
    if ((b_from_a * a[i] - b[i]).squaredNorm() < d2) in.push_back(static_cast<int>(i));
  return in;
}

double SecondSingular(const std::vector<Eigen::Vector3d>& b, const std::vector<int>& indices) {
  if (indices.size() < 2) return 0.0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int i : indices) mean += b[static_cast<std::size_t>(i)];
  mean /= static_cast<double>(indices.size());
  Eigen::MatrixX3d centred(static_cast<Eigen::Index>(indices.size()), 3);
  for (std::size_t k = 0; k < indices.size(); ++k)
    centred.row(static_cast<Eigen::Index>(k)) = (b[static_cast<std::size_t>(indices[k])] - mean);
  const Eigen::JacobiSVD<Eigen::MatrixX3d> svd(centred);
  return svd.singularValues()(1) / std::sqrt(static_cast<double>(indices.size()));
}

}  // namespace

RigidRansacResult EstimateRigidRansac(const std::vector<Eigen::Vector3d>& a,
                                      const std::vector<Eigen::Vector3d>& b,
                                      const RigidRansacOptions& options, std::uint64_t seed) {
  RequireValid(options, "EstimateRigidRansac options");
  if (a.size() != b.size()) {
    throw Error("EstimateRigidRansac", "the point sets must have the same size (got " +
                                           std::to_string(a.size()) + " and " +
                                           std::to_string(b.size()) + ")");
  }
  RigidRansacResult result;
  const std::size_t n = a.size();
  if (n < 3) return result;
  const datasets::RandomStream random(seed, "teng_surface ransac");
  std::vector<int> best;
  int needed = options.max_iterations;
  std::uint64_t draw = 0;
  int it = 0;
  for (; it < needed && it < options.max_iterations; ++it) {
    int s[3];
    for (int k = 0; k < 3; ++k) {
      for (;;) {  // three distinct indices
        s[k] = static_cast<int>(random.Uniform(draw++) * static_cast<double>(n));
        if (s[k] >= static_cast<int>(n)) s[k] = static_cast<int>(n) - 1;
        bool repeat = false;
        for (int j = 0; j < k; ++j) repeat = repeat || s[j] == s[k];
        if (!repeat) break;
      }
    }
    if (TriangleArea(a[s[0]], a[s[1]], a[s[2]]) < options.min_triangle_area_m2 ||
        TriangleArea(b[s[0]], b[s[1]], b[s[2]]) < options.min_triangle_area_m2)
      continue;
    const datasets::Rigid3d pose = FitRigid(a, b, {s[0], s[1], s[2]});
    std::vector<int> in = Inliers(a, b, pose, options.inlier_distance_m);
    if (in.size() > best.size()) {
      best = std::move(in);
      const double w = static_cast<double>(best.size()) / static_cast<double>(n);
      const double p_good = w * w * w;
      if (p_good >= 1.0) {
        needed = it + 1;
      } else if (p_good > 0.0) {
        needed = static_cast<int>(std::min<double>(
            options.max_iterations,
            std::ceil(std::log(1.0 - options.confidence) / std::log(1.0 - p_good))));
      }
    }
  }
  result.iterations = it;
  if (best.size() < 3) return result;
  // Refit on the inliers, then once more on the inliers of the refit.
  result.b_from_a = FitRigid(a, b, best);
  std::vector<int> refit = Inliers(a, b, result.b_from_a, options.inlier_distance_m);
  if (refit.size() >= 3) {
    result.b_from_a = FitRigid(a, b, refit);
    result.inliers = Inliers(a, b, result.b_from_a, options.inlier_distance_m);
  } else {
    result.inliers = best;
  }
  result.second_singular_m = SecondSingular(b, result.inliers);
  result.found = static_cast<int>(result.inliers.size()) >= options.min_inliers &&
                 result.second_singular_m >= options.min_second_singular_m;
  return result;
}

struct SurfaceFitness::Impl {
  std::vector<Eigen::Vector3d> points;
  datasets::PointsAdaptor<3> adaptor;
  std::unique_ptr<datasets::KdTree<3>> tree;
};

SurfaceFitness::SurfaceFitness(std::vector<Eigen::Vector3d> model_points_in_obj)
    : impl_(std::make_unique<Impl>()) {
  if (model_points_in_obj.empty()) throw Error("SurfaceFitness", "the model has no points");
  impl_->points = std::move(model_points_in_obj);
  impl_->adaptor.points = &impl_->points;
  impl_->tree = std::make_unique<datasets::KdTree<3>>(
      3, impl_->adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10));
}

SurfaceFitness::~SurfaceFitness() = default;
SurfaceFitness::SurfaceFitness(SurfaceFitness&&) noexcept = default;
SurfaceFitness& SurfaceFitness::operator=(SurfaceFitness&&) noexcept = default;

double SurfaceFitness::Mean(const std::vector<Eigen::Vector3d>& points_in_cam,
                            const datasets::Rigid3d& cam_from_obj) const {
  if (points_in_cam.empty()) return std::numeric_limits<double>::infinity();
  const datasets::Rigid3d obj_from_cam = cam_from_obj.Inverse();
  double sum = 0.0;
  for (const Eigen::Vector3d& q : points_in_cam) {
    const Eigen::Vector3d p = obj_from_cam * q;
    std::uint32_t index = 0;
    double d2 = 0.0;
    nanoflann::KNNResultSet<double, std::uint32_t> set(1);
    set.init(&index, &d2);
    impl_->tree->findNeighbors(set, p.data(), nanoflann::SearchParams());
    sum += std::sqrt(d2);
  }
  return sum / static_cast<double>(points_in_cam.size());
}

}  // namespace glassbench::engine
