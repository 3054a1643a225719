#include "glassbench/engine/icp.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "glassbench/datasets/error.h"
#include "glassbench/datasets/kd_tree.h"
#include "glassbench/engine/method_options.h"

namespace glassbench::engine {
namespace {

using KdTree3d = datasets::KdTree<3>;
constexpr int kMaxNeighbours = 16;

// One matched pair: the source point at the current pose, its target point and normal.
struct Match {
  Eigen::Vector3d p;  // target frame
  Eigen::Vector3d q;
  Eigen::Vector3d n;
};

}  // namespace

std::string_view ToString(IcpMetric metric) {
  return metric == IcpMetric::kPointToPoint ? "point_to_point" : "point_to_plane";
}

bool IcpOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (max_iterations < 1)
    return fail("max_iterations must be >= 1 (got " + std::to_string(max_iterations) + ")");
  if (!(min_correspondence_m > 0.0) || !std::isfinite(min_correspondence_m)) {
    return fail("min_correspondence_m must be a finite number > 0 (got " +
                std::to_string(min_correspondence_m) + ")");
  }
  if (!(max_correspondence_m >= min_correspondence_m) || !std::isfinite(max_correspondence_m)) {
    return fail("max_correspondence_m must be finite and >= min_correspondence_m (got " +
                std::to_string(max_correspondence_m) + ")");
  }
  if (!(convergence_step >= 0.0))
    return fail("convergence_step must be >= 0 (got " + std::to_string(convergence_step) + ")");
  if (neighbours < 1 || neighbours > kMaxNeighbours) {
    return fail("neighbours must lie in [1, " + std::to_string(kMaxNeighbours) + "] (got " +
                std::to_string(neighbours) + ")");
  }
  return true;
}

bool ValidIcpRefinement(int icp_iterations, double min_correspondence_m,
                        double max_correspondence_m, double model_sample_spacing_m,
                        std::string* error) {
  if (icp_iterations < 1)
    return FailValidation(
        error, "icp_iterations must be >= 1 (got " + std::to_string(icp_iterations) + ")");
  if (!(min_correspondence_m > 0.0) || !std::isfinite(min_correspondence_m)) {
    return FailValidation(error, "min_correspondence_m must be a finite number > 0 (got " +
                                     std::to_string(min_correspondence_m) + ")");
  }
  if (!(max_correspondence_m >= min_correspondence_m) || !std::isfinite(max_correspondence_m)) {
    return FailValidation(error,
                          "max_correspondence_m must be finite and >= min_correspondence_m (got " +
                              std::to_string(max_correspondence_m) + " < " +
                              std::to_string(min_correspondence_m) + ")");
  }
  if (!(model_sample_spacing_m >= 0.0005)) {
    return FailValidation(error, "model_sample_spacing_m must be >= 0.0005 (got " +
                                     std::to_string(model_sample_spacing_m) + ")");
  }
  return true;
}

struct IcpTarget::Impl {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3d> normals;
  datasets::PointsAdaptor<3> adaptor;
  std::unique_ptr<KdTree3d> tree;

  // The nearest target point to p (target frame) within sqrt(max_d2) that faces `viewpoint`
  // (when given), or -1.
  int Nearest(const Eigen::Vector3d& p, double max_d2, const Eigen::Vector3d* viewpoint,
              int neighbours) const {
    std::array<std::uint32_t, kMaxNeighbours> index{};
    std::array<double, kMaxNeighbours> d2{};
    const int k = viewpoint != nullptr ? neighbours : 1;
    const std::size_t found =
        tree->knnSearch(p.data(), static_cast<std::size_t>(k), index.data(), d2.data());
    for (std::size_t i = 0; i < found; ++i) {
      if (d2[i] > max_d2) break;
      const auto j = static_cast<std::size_t>(index[i]);
      if (viewpoint != nullptr && normals[j].dot(*viewpoint - points[j]) <= 0.0) continue;
      return static_cast<int>(j);
    }
    return -1;
  }
};

IcpTarget::IcpTarget(std::vector<Eigen::Vector3d> points, std::vector<Eigen::Vector3d> normals)
    : impl_(std::make_unique<Impl>()) {
  if (points.empty()) throw Error("IcpTarget", "the target has no points");
  if (!normals.empty() && normals.size() != points.size()) {
    throw Error("IcpTarget", "normals must be empty or one per point (got " +
                                 std::to_string(normals.size()) + " for " +
                                 std::to_string(points.size()) + " points)");
  }
  impl_->points = std::move(points);
  impl_->normals = std::move(normals);
  impl_->adaptor.points = &impl_->points;
  impl_->tree =
      std::make_unique<KdTree3d>(3, impl_->adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  impl_->tree->buildIndex();
}

IcpTarget::~IcpTarget() = default;
IcpTarget::IcpTarget(IcpTarget&&) noexcept = default;
IcpTarget& IcpTarget::operator=(IcpTarget&&) noexcept = default;

const std::vector<Eigen::Vector3d>& IcpTarget::points() const { return impl_->points; }
const std::vector<Eigen::Vector3d>& IcpTarget::normals() const { return impl_->normals; }

IcpResult IcpTarget::Align(const std::vector<Eigen::Vector3d>& source,
                           const datasets::Rigid3d& initial_target_from_source,
                           const IcpOptions& options,
                           const std::optional<Eigen::Vector3d>& viewpoint_in_source) const {
  RequireValid(options, "IcpOptions");
  const bool plane = options.metric == IcpMetric::kPointToPlane;
  if ((plane || viewpoint_in_source) && impl_->normals.empty()) {
    throw Error("IcpTarget::Align",
                "point-to-plane ICP and the visibility test need target normals (got none)");
  }
  IcpResult result;
  result.target_from_source = initial_target_from_source;
  if (source.empty()) return result;

  datasets::Rigid3d pose = initial_target_from_source;
  std::vector<Match> matches;
  matches.reserve(source.size());
  // Correspondences at `pose` within `max_distance`.
  auto match = [&](double max_distance) {
    matches.clear();
    const double max_d2 = max_distance * max_distance;
    Eigen::Vector3d viewpoint;
    const Eigen::Vector3d* view = nullptr;
    if (viewpoint_in_source) {
      viewpoint = pose * *viewpoint_in_source;
      view = &viewpoint;
    }
    for (const Eigen::Vector3d& s : source) {
      const Eigen::Vector3d p = pose * s;
      const int j = impl_->Nearest(p, max_d2, view, options.neighbours);
      if (j < 0) continue;
      const auto k = static_cast<std::size_t>(j);
      matches.push_back({p, impl_->points[k],
                         impl_->normals.empty() ? Eigen::Vector3d::Zero() : impl_->normals[k]});
    }
  };

  const int half = std::max(1, options.max_iterations / 2);
  const double ratio = options.min_correspondence_m / options.max_correspondence_m;
  for (int it = 0; it < options.max_iterations; ++it) {
    // Geometric schedule from max to min over the first half, then min.
    const double t = std::min(1.0, static_cast<double>(it) / half);
    const double distance = options.max_correspondence_m * std::pow(ratio, t);
    match(distance);
    result.iterations = it + 1;
    if (static_cast<int>(matches.size()) < 6) break;

    datasets::Rigid3d step;
    if (plane) {
      Eigen::Matrix<double, 6, 6> jtj = Eigen::Matrix<double, 6, 6>::Zero();
      Eigen::Matrix<double, 6, 1> jtr = Eigen::Matrix<double, 6, 1>::Zero();
      for (const Match& m : matches) {
        Eigen::Matrix<double, 6, 1> j;
        j.head<3>() = m.p.cross(m.n);
        j.tail<3>() = m.n;
        const double r = m.n.dot(m.p - m.q);
        jtj.noalias() += j * j.transpose();
        jtr.noalias() += j * r;
      }
      // A little damping keeps degenerate geometry (a plane, a cylinder) solvable: the
      // unconstrained directions simply do not move.
      jtj.diagonal().array() += 1e-9 * std::max(1.0, jtj.trace());
      const Eigen::Matrix<double, 6, 1> delta = jtj.ldlt().solve(-jtr);
      if (!delta.allFinite()) break;
      const double angle = delta.head<3>().norm();
      step.rotation = angle > 0.0 ? datasets::AxisAngle(delta.head<3>() / angle, angle)
                                  : Eigen::Matrix3d::Identity();
      step.translation = delta.tail<3>();
    } else {
      Eigen::Matrix3Xd from(3, static_cast<Eigen::Index>(matches.size()));
      Eigen::Matrix3Xd to(3, static_cast<Eigen::Index>(matches.size()));
      for (std::size_t i = 0; i < matches.size(); ++i) {
        from.col(static_cast<Eigen::Index>(i)) = matches[i].p;
        to.col(static_cast<Eigen::Index>(i)) = matches[i].q;
      }
      const Eigen::Matrix4d m = Eigen::umeyama(from, to, false);
      if (!m.allFinite()) break;
      step = datasets::Rigid3d::FromMatrix(m);
    }
    pose = step * pose;
    const double moved = Eigen::AngleAxisd(step.rotation).angle() + step.translation.norm();
    if (t >= 1.0 && moved < options.convergence_step) {
      result.converged = true;
      break;
    }
  }

  IcpResult final = Evaluate(source, pose, options.min_correspondence_m, options.metric,
                             viewpoint_in_source, options.neighbours);
  final.iterations = result.iterations;
  final.converged = result.converged;
  return final;
}

IcpResult IcpTarget::Evaluate(const std::vector<Eigen::Vector3d>& source,
                              const datasets::Rigid3d& target_from_source, double max_distance_m,
                              IcpMetric metric,
                              const std::optional<Eigen::Vector3d>& viewpoint_in_source,
                              int neighbours) const {
  const bool plane = metric == IcpMetric::kPointToPlane;
  if ((plane || viewpoint_in_source) && impl_->normals.empty()) {
    throw Error("IcpTarget::Evaluate",
                "point-to-plane distances and the visibility test need target normals (got none)");
  }
  IcpResult result;
  result.target_from_source = target_from_source;
  if (source.empty()) return result;
  const double max_d2 = max_distance_m * max_distance_m;
  Eigen::Vector3d viewpoint;
  const Eigen::Vector3d* view = nullptr;
  if (viewpoint_in_source) {
    viewpoint = target_from_source * *viewpoint_in_source;
    view = &viewpoint;
  }
  double sum = 0.0;
  for (const Eigen::Vector3d& s : source) {
    const Eigen::Vector3d p = target_from_source * s;
    const int j = impl_->Nearest(p, max_d2, view, std::clamp(neighbours, 1, kMaxNeighbours));
    if (j < 0) continue;
    const auto k = static_cast<std::size_t>(j);
    const double d =
        plane ? impl_->normals[k].dot(p - impl_->points[k]) : (p - impl_->points[k]).norm();
    sum += d * d;
    ++result.inliers;
  }
  result.fitness = static_cast<double>(result.inliers) / static_cast<double>(source.size());
  result.rms_m = result.inliers > 0 ? std::sqrt(sum / result.inliers) : 0.0;
  return result;
}

}  // namespace glassbench::engine
