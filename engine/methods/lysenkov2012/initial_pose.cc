#include "methods/lysenkov2012/initial_pose.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <numeric>
#include <sstream>
#include <utility>

#include <Eigen/Geometry>

#include "glassbench/datasets/error.h"
#include "glassbench/datasets/kd_tree.h"

namespace glassbench::engine {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

using Points2dAdaptor = datasets::PointsAdaptor<2>;
using KdTree2d = datasets::KdTree<2>;

Eigen::Vector2d ClosestOnSegment(const Eigen::Vector2d& q, const Eigen::Vector2d& a,
                                 const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double length2 = ab.squaredNorm();
  if (length2 <= 0.0) return a;
  const double u = std::clamp((q - a).dot(ab) / length2, 0.0, 1.0);
  return a + u * ab;
}

// Closest points on a point set (or on the closed polyline through it, in order), by a k-d tree of
// its vertices: the closest polyline point lies on a segment at the nearest vertex for the dense
// pixel chains that contours are.
class ClosestPoints {
 public:
  ClosestPoints(const std::vector<Eigen::Vector2d>& points, bool closed_polyline)
      : closed_polyline_(closed_polyline) {
    GB_CHECK(!points.empty());
    adaptor_.points = &points;
    tree_ = std::make_unique<KdTree2d>(2, adaptor_, nanoflann::KDTreeSingleIndexAdaptorParams(10));
    tree_->buildIndex();
  }

  // The closest point to q; `normal` (optional) receives the unit normal of the polyline segment it
  // lies on, or zero for a point set.
  Eigen::Vector2d Closest(const Eigen::Vector2d& q, Eigen::Vector2d* normal = nullptr) const {
    const std::vector<Eigen::Vector2d>& p = *adaptor_.points;
    std::uint32_t index = 0;
    double squared = 0.0;
    tree_->knnSearch(q.data(), 1, &index, &squared);
    if (normal != nullptr) normal->setZero();
    if (!closed_polyline_ || p.size() < 2) return p[index];
    const std::size_t n = p.size();
    const Eigen::Vector2d& v = p[index];
    const Eigen::Vector2d& before = p[(index + n - 1) % n];
    const Eigen::Vector2d& after = p[(index + 1) % n];
    const Eigen::Vector2d a = ClosestOnSegment(q, before, v);
    const Eigen::Vector2d b = ClosestOnSegment(q, v, after);
    const bool first = (a - q).squaredNorm() <= (b - q).squaredNorm();
    if (normal != nullptr) {
      const Eigen::Vector2d d = first ? Eigen::Vector2d(v - before) : Eigen::Vector2d(after - v);
      const double length = d.norm();
      if (length > 0.0) *normal = Eigen::Vector2d(-d.y(), d.x()) / length;
    }
    return first ? a : b;
  }

 private:
  Points2dAdaptor adaptor_;
  std::unique_ptr<KdTree2d> tree_;
  bool closed_polyline_;
};

// At most `max_points` of `points`, evenly spaced along the sequence (all when max_points is 0).
std::vector<Eigen::Vector2d> EvenSubset(const std::vector<Eigen::Vector2d>& points,
                                        int max_points) {
  if (max_points <= 0 || points.size() <= static_cast<std::size_t>(max_points)) return points;
  std::vector<Eigen::Vector2d> subset(static_cast<std::size_t>(max_points));
  for (std::size_t i = 0; i < subset.size(); ++i)
    subset[i] = points[i * points.size() / subset.size()];
  return subset;
}

Eigen::Vector2d Centroid(const std::vector<Eigen::Vector2d>& points) {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& p : points) c += p;
  return c / static_cast<double>(points.size());
}

double Scatter(const std::vector<Eigen::Vector2d>& points, const Eigen::Vector2d& centroid) {
  double sum = 0.0;
  for (const Eigen::Vector2d& p : points) sum += (p - centroid).squaredNorm();
  return std::sqrt(sum / static_cast<double>(points.size()));
}

// Closest-point pairs (src point, dst point) of one ICP iteration, trimmed, with their squared
// residuals in dst pixels.
struct Pairs {
  std::vector<Eigen::Vector2d> src, dst;
  std::vector<Eigen::Vector2d> normal;  // unit normal at dst (dst frame), or zero
  std::vector<double> squared;
  double sum_squared = 0.0;
  std::size_t count = 0;

  void Clear() {
    src.clear();
    dst.clear();
    normal.clear();
    squared.clear();
    sum_squared = 0.0;
    count = 0;
  }
};

// Appends the nearest `trim_fraction` of the candidate pairs [first, end) of `pairs` (kept in
// order, ties by order) and drops the rest.
void TrimTail(Pairs& pairs, std::size_t first, double trim_fraction, std::vector<double>& scratch) {
  const std::size_t n = pairs.src.size() - first;
  if (n == 0) return;
  const std::size_t keep = std::clamp<std::size_t>(
      static_cast<std::size_t>(std::ceil(trim_fraction * static_cast<double>(n))), 1, n);
  double threshold = kInf;
  if (keep < n) {
    scratch.assign(pairs.squared.begin() + static_cast<std::ptrdiff_t>(first), pairs.squared.end());
    std::nth_element(scratch.begin(), scratch.begin() + static_cast<std::ptrdiff_t>(keep - 1),
                     scratch.end());
    threshold = scratch[keep - 1];
  }
  std::size_t out = first, kept = 0;
  for (std::size_t i = first; i < pairs.src.size(); ++i) {
    if (pairs.squared[i] > threshold || kept == keep) continue;
    pairs.src[out] = pairs.src[i];
    pairs.dst[out] = pairs.dst[i];
    pairs.normal[out] = pairs.normal[i];
    pairs.squared[out] = pairs.squared[i];
    pairs.sum_squared += pairs.squared[i];
    ++out;
    ++kept;
  }
  pairs.src.resize(out);
  pairs.dst.resize(out);
  pairs.normal.resize(out);
  pairs.squared.resize(out);
  pairs.count = out;
}

// One side of an ICP problem: the points that query (a subset) and the closest-point structure of
// the whole contour.
struct IcpSide {
  const std::vector<Eigen::Vector2d>* queries = nullptr;
  const ClosestPoints* closest = nullptr;
};

// Forward pairs (each src query with its closest dst point) and, when `src.closest` and
// `dst.queries` are given, backward pairs (each dst query with its closest src point).
void MakePairs(const IcpSide& src, const IcpSide& dst, const Similarity2d& s, double trim_fraction,
               Pairs& pairs, std::vector<double>& scratch) {
  pairs.Clear();
  for (const Eigen::Vector2d& p : *src.queries) {
    const Eigen::Vector2d q = s * p;
    Eigen::Vector2d normal;
    const Eigen::Vector2d c = dst.closest->Closest(q, &normal);
    pairs.src.push_back(p);
    pairs.dst.push_back(c);
    pairs.normal.push_back(normal);
    pairs.squared.push_back((c - q).squaredNorm());
  }
  TrimTail(pairs, 0, trim_fraction, scratch);
  if (src.closest == nullptr || dst.queries == nullptr || dst.queries->empty()) return;
  const std::size_t first = pairs.src.size();
  const Similarity2d inverse = s.Inverse();
  const Eigen::Matrix2d rotation = Eigen::Rotation2Dd(s.angle).toRotationMatrix();
  for (const Eigen::Vector2d& d : *dst.queries) {
    const Eigen::Vector2d q = inverse * d;
    Eigen::Vector2d normal;
    const Eigen::Vector2d c = src.closest->Closest(q, &normal);
    pairs.src.push_back(c);
    pairs.dst.push_back(d);
    pairs.normal.push_back(rotation * normal);  // the src normal carried into the dst frame
    pairs.squared.push_back(s.scale * s.scale * (c - q).squaredNorm());
  }
  TrimTail(pairs, first, trim_fraction, scratch);
  pairs.count = pairs.src.size();
}

// Umeyama (1991) in 2D: the similarity minimising sum |dst_i - (s R src_i + t)|^2.
Similarity2d FitSimilarityPointToPoint(const Pairs& pairs, bool estimate_scale,
                                       double fixed_scale) {
  const Eigen::Vector2d mu_src = Centroid(pairs.src);
  const Eigen::Vector2d mu_dst = Centroid(pairs.dst);
  double dot = 0.0, cross = 0.0, src_squared = 0.0;
  for (std::size_t i = 0; i < pairs.src.size(); ++i) {
    const Eigen::Vector2d p = pairs.src[i] - mu_src;
    const Eigen::Vector2d q = pairs.dst[i] - mu_dst;
    dot += p.dot(q);
    cross += p.x() * q.y() - p.y() * q.x();
    src_squared += p.squaredNorm();
  }
  Similarity2d s;
  s.angle = std::atan2(cross, dot);
  s.scale =
      estimate_scale && src_squared > 0.0 ? std::hypot(dot, cross) / src_squared : fixed_scale;
  s.translation = mu_dst - s.scale * Eigen::Rotation2Dd(s.angle).toRotationMatrix() * mu_src;
  return s;
}

// The similarity x = (a, b, tx, ty), dst ~ [[a, -b], [b, a]] src + t, minimising
// sum e_i^T W_i e_i with e_i = S src_i - dst_i and W_i = n n^T + w t t^T (n the unit normal at
// dst_i, t its tangent): point-to-line distances with a tangential weight w (w = 1: Umeyama's
// point-to-point; pairs without a normal count as point-to-point). A linear least-squares problem;
// point-to-line ICP converges in a few iterations where point-to-point ICP crawls along the
// contour.
Similarity2d FitSimilarity(const Pairs& pairs, double tangential_weight) {
  // Centre the problem for conditioning.
  const Eigen::Vector2d mu_src = Centroid(pairs.src);
  const Eigen::Vector2d mu_dst = Centroid(pairs.dst);
  Eigen::Matrix4d normal_matrix = Eigen::Matrix4d::Zero();
  Eigen::Vector4d rhs = Eigen::Vector4d::Zero();
  for (std::size_t i = 0; i < pairs.src.size(); ++i) {
    const Eigen::Vector2d p = pairs.src[i] - mu_src;
    const Eigen::Vector2d c = pairs.dst[i] - mu_dst;
    Eigen::Matrix2d w = Eigen::Matrix2d::Identity();
    const Eigen::Vector2d& n = pairs.normal[i];
    if (!n.isZero()) {
      const Eigen::Vector2d t(-n.y(), n.x());
      w = n * n.transpose() + tangential_weight * t * t.transpose();
    }
    Eigen::Matrix<double, 2, 4> j;
    j << p.x(), -p.y(), 1.0, 0.0, p.y(), p.x(), 0.0, 1.0;
    const Eigen::Matrix<double, 4, 2> jtw = j.transpose() * w;
    normal_matrix += jtw * j;
    rhs += jtw * c;
  }
  const Eigen::Vector4d x = normal_matrix.ldlt().solve(rhs);
  Similarity2d s;
  s.scale = std::hypot(x[0], x[1]);
  s.angle = std::atan2(x[1], x[0]);
  s.translation = mu_dst + Eigen::Vector2d(x[2], x[3]) -
                  s.scale * Eigen::Rotation2Dd(s.angle).toRotationMatrix() * mu_src;
  return s;
}

Icp2dResult RunIcp(const IcpSide& src, const IcpSide& dst, const Similarity2d& initial,
                   const Icp2dOptions& options, int max_iterations) {
  Icp2dResult result;
  result.dst_from_src = initial;
  Pairs pairs;
  std::vector<double> scratch;
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    MakePairs(src, dst, result.dst_from_src, options.trim_fraction, pairs, scratch);
    const Similarity2d next =
        options.estimate_scale ? FitSimilarity(pairs, options.tangential_weight)
                               : FitSimilarityPointToPoint(pairs, false, result.dst_from_src.scale);
    if (!(next.scale > 0.0) || !std::isfinite(next.scale)) break;  // collapsed: keep the last
    double moved = 0.0;
    for (const Eigen::Vector2d& p : *src.queries) {
      moved = std::max(moved, ((next * p) - (result.dst_from_src * p)).squaredNorm());
    }
    result.dst_from_src = next;
    result.iterations = iteration + 1;
    if (std::sqrt(moved) <= options.convergence_px) {
      result.converged = true;
      break;
    }
  }
  MakePairs(src, dst, result.dst_from_src, options.trim_fraction, pairs, scratch);
  result.rms_px =
      std::sqrt(pairs.sum_squared / static_cast<double>(std::max<std::size_t>(1, pairs.count)));
  return result;
}

double BilinearAt(const cv::Mat& image, double x, double y) {
  const int x0 = std::min(static_cast<int>(std::floor(x)), image.cols - 1);
  const int y0 = std::min(static_cast<int>(std::floor(y)), image.rows - 1);
  const int x1 = std::min(x0 + 1, image.cols - 1);
  const int y1 = std::min(y0 + 1, image.rows - 1);
  const double fx = x - x0, fy = y - y0;
  const float* row0 = image.ptr<float>(y0);
  const float* row1 = image.ptr<float>(y1);
  return (1 - fy) * ((1 - fx) * row0[x0] + fx * row0[x1]) +
         fy * ((1 - fx) * row1[x0] + fx * row1[x1]);
}

template <class Options>
void CheckOptions(const Options& options, const char* where, const char* type) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(where, std::string("invalid ") + type + ": " + why);
}

struct Scored {
  Similarity2d test_from_template;
  double score = kInf;
};

}  // namespace

Eigen::Matrix3d Similarity2d::Matrix() const {
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  m.topLeftCorner<2, 2>() = scale * Eigen::Rotation2Dd(angle).toRotationMatrix();
  m.topRightCorner<2, 1>() = translation;
  return m;
}

Eigen::Vector2d Similarity2d::operator*(const Eigen::Vector2d& src) const {
  const double c = std::cos(angle), s = std::sin(angle);
  return {scale * (c * src.x() - s * src.y()) + translation.x(),
          scale * (s * src.x() + c * src.y()) + translation.y()};
}

Similarity2d Similarity2d::operator*(const Similarity2d& other) const {
  Similarity2d out;
  out.scale = scale * other.scale;
  out.angle = std::remainder(angle + other.angle, 2.0 * M_PI);
  out.translation = (*this) * other.translation;
  return out;
}

Similarity2d Similarity2d::Inverse() const {
  GB_CHECK(scale > 0.0);
  Similarity2d out;
  out.scale = 1.0 / scale;
  out.angle = -angle;
  out.translation = -(out.scale * Eigen::Rotation2Dd(out.angle).toRotationMatrix() * translation);
  return out;
}

Similarity2d ProcrustesInit(const std::vector<Eigen::Vector2d>& src,
                            const std::vector<Eigen::Vector2d>& dst) {
  GB_CHECK(!src.empty() && !dst.empty());
  const Eigen::Vector2d c_src = Centroid(src), c_dst = Centroid(dst);
  const double s_src = Scatter(src, c_src), s_dst = Scatter(dst, c_dst);
  Similarity2d s;
  s.scale = s_src > 0.0 ? s_dst / s_src : 1.0;
  s.translation = c_dst - s.scale * c_src;
  return s;
}

bool Icp2dOptions::IsValid(std::string* error) const {
  std::ostringstream why;
  if (max_iterations < 1)
    why << "max_iterations must be >= 1 (got " << max_iterations << ")";
  else if (!(std::isfinite(convergence_px) && convergence_px >= 0.0))
    why << "convergence_px must be a finite number >= 0 (got " << convergence_px << ")";
  else if (!(trim_fraction > 0.0 && trim_fraction <= 1.0))
    why << "trim_fraction must lie in (0, 1] (got " << trim_fraction << ")";
  else if (!(tangential_weight >= 0.0 && tangential_weight <= 1.0))
    why << "tangential_weight must lie in [0, 1] (got " << tangential_weight << ")";
  else if (max_points < 0)
    why << "max_points must be >= 0 (got " << max_points << ")";
  if (why.str().empty()) return true;
  if (error != nullptr) *error = why.str();
  return false;
}

Icp2dResult Icp2d(const std::vector<Eigen::Vector2d>& src, const std::vector<Eigen::Vector2d>& dst,
                  const Similarity2d& initial, const Icp2dOptions& options) {
  CheckOptions(options, "Icp2d", "Icp2dOptions");
  if (src.empty() || dst.empty()) throw Error("Icp2d", "src and dst must not be empty");
  if (!(initial.scale > 0.0) || !std::isfinite(initial.scale)) {
    std::ostringstream what;
    what << "initial.scale must be a finite number > 0 (got " << initial.scale << ")";
    throw Error("Icp2d", what.str());
  }
  const ClosestPoints dst_closest(dst, options.closed_polylines);
  const std::vector<Eigen::Vector2d> src_queries = EvenSubset(src, options.max_points);
  if (!options.bidirectional) {
    return RunIcp({&src_queries, nullptr}, {nullptr, &dst_closest}, initial, options,
                  options.max_iterations);
  }
  const ClosestPoints src_closest(src, options.closed_polylines);
  const std::vector<Eigen::Vector2d> dst_queries = EvenSubset(dst, options.max_points);
  return RunIcp({&src_queries, &src_closest}, {&dst_queries, &dst_closest}, initial, options,
                options.max_iterations);
}

datasets::Rigid3d PoseFromSimilarity(const Similarity2d& test_from_template,
                                     const SilhouetteTemplate& templ,
                                     const datasets::CameraIntrinsics& camera) {
  const Eigen::Matrix3d k = camera.K();
  const Eigen::Matrix3d a = k.inverse() * test_from_template.Matrix() * k;
  const double det = a.topLeftCorner<2, 2>().determinant();
  GB_CHECK_MSG(det > 0.0, "similarity with scale " << test_from_template.scale);
  const double z_bar = templ.distance;
  const double t_z = (1.0 / std::sqrt(det) - 1.0) * z_bar;
  const Eigen::Vector3d t(a(0, 2) * (z_bar + t_z), a(1, 2) * (z_bar + t_z), t_z);
  const Eigen::Matrix2d r2 = (1.0 + t_z / z_bar) * a.topLeftCorner<2, 2>();
  // The nearest rotation to r2 (exactly r2 when fx = fy).
  const double angle = std::atan2(r2(1, 0) - r2(0, 1), r2(0, 0) + r2(1, 1));
  const datasets::Rigid3d motion(datasets::AxisAngle(Eigen::Vector3d::UnitZ(), angle), t);
  return motion * templ.CamFromObj();
}

Similarity2d SimilarityFromPose(const datasets::Rigid3d& cam_from_obj,
                                const SilhouetteTemplate& templ,
                                const datasets::CameraIntrinsics& camera) {
  const datasets::Rigid3d motion = cam_from_obj * templ.CamFromObj().Inverse();
  const double angle = std::atan2(motion.rotation(1, 0), motion.rotation(0, 0));
  const double z_bar = templ.distance;
  const double depth = z_bar + motion.translation.z();
  GB_CHECK_MSG(depth > 0.0, "the template centre lies behind the camera (depth " << depth << ")");
  Eigen::Matrix3d a = Eigen::Matrix3d::Identity();
  a.topLeftCorner<2, 2>() = (z_bar / depth) * Eigen::Rotation2Dd(angle).toRotationMatrix();
  a(0, 2) = motion.translation.x() / depth;
  a(1, 2) = motion.translation.y() / depth;
  const Eigen::Matrix3d k = camera.K();
  const Eigen::Matrix3d s = k * a * k.inverse();
  Similarity2d out;
  out.scale = std::sqrt(s.topLeftCorner<2, 2>().determinant());
  out.angle = std::atan2(s(1, 0) - s(0, 1), s(0, 0) + s(1, 1));
  out.translation = s.topRightCorner<2, 1>();
  return out;
}

datasets::Rigid3d AlignToViewingRay(const datasets::Rigid3d& cam_from_obj,
                                    const Eigen::Vector3d& center_in_obj) {
  const Eigen::Vector3d center_in_cam = cam_from_obj * center_in_obj;
  GB_CHECK(center_in_cam.z() > 0.0);
  const Eigen::Matrix3d ray_from_axis =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), center_in_cam.normalized())
          .toRotationMatrix();
  const Eigen::Matrix3d rotation = ray_from_axis * cam_from_obj.rotation;
  return {rotation, center_in_cam - rotation * center_in_obj};
}

double ChamferDistance(const std::vector<Eigen::Vector2d>& points_px, const cv::Mat& distance_px) {
  if (distance_px.type() != CV_32FC1 || distance_px.empty())
    throw Error("ChamferDistance", "distance_px must be a non-empty CV_32FC1 image");
  if (points_px.empty()) return kInf;
  const double max_x = distance_px.cols - 1, max_y = distance_px.rows - 1;
  double sum = 0.0;
  for (const Eigen::Vector2d& p : points_px) {
    const double x = std::clamp(p.x(), 0.0, max_x), y = std::clamp(p.y(), 0.0, max_y);
    sum += BilinearAt(distance_px, x, y) + std::hypot(p.x() - x, p.y() - y);
  }
  return sum / static_cast<double>(points_px.size());
}

bool InitialPoseOptions::IsValid(std::string* error) const {
  std::ostringstream why;
  std::string icp_why;
  if (!icp.IsValid(&icp_why))
    why << "icp." << icp_why;
  else if (num_initial_rotations < 1)
    why << "num_initial_rotations must be >= 1 (got " << num_initial_rotations << ")";
  else if (!(max_chamfer_px > 0.0))
    why << "max_chamfer_px must be > 0 (got " << max_chamfer_px << ")";
  else if (!(max_chamfer_relative > 0.0))
    why << "max_chamfer_relative must be > 0 (got " << max_chamfer_relative << ")";
  else if (!(max_ratio_to_best >= 1.0))
    why << "max_ratio_to_best must be >= 1 (got " << max_ratio_to_best << ")";
  else if (coarse_max_points < 0)
    why << "coarse_max_points must be >= 0 (got " << coarse_max_points << ")";
  else if (coarse_iterations < 1)
    why << "coarse_iterations must be >= 1 (got " << coarse_iterations << ")";
  else if (!(refine_ratio >= 1.0))
    why << "refine_ratio must be >= 1 (got " << refine_ratio << ")";
  else if (max_hypotheses < 1)
    why << "max_hypotheses must be >= 1 (got " << max_hypotheses << ")";
  if (why.str().empty()) return true;
  if (error != nullptr) *error = why.str();
  return false;
}

std::vector<PoseHypothesis> EstimateInitialPoses(const TrainedObject& trained,
                                                 const std::vector<cv::Point>& test_contour,
                                                 const cv::Mat& test_contour_distance,
                                                 const InitialPoseOptions& options) {
  constexpr const char* kWhere = "EstimateInitialPoses";
  CheckOptions(options, kWhere, "InitialPoseOptions");
  if (test_contour_distance.type() != CV_32FC1 ||
      test_contour_distance.cols != trained.camera.width ||
      test_contour_distance.rows != trained.camera.height) {
    std::ostringstream what;
    what << "test_contour_distance must be a CV_32FC1 image of " << trained.camera.width << "x"
         << trained.camera.height << " px (got " << test_contour_distance.cols << "x"
         << test_contour_distance.rows << ", type " << test_contour_distance.type() << ")";
    throw Error(kWhere, what.str());
  }
  std::vector<PoseHypothesis> hypotheses;
  if (test_contour.empty() || trained.templates.empty()) return hypotheses;

  std::vector<Eigen::Vector2d> test;
  test.reserve(test_contour.size());
  for (const cv::Point& p : test_contour) test.emplace_back(p.x, p.y);
  const Eigen::Vector2d test_centroid = Centroid(test);
  const double test_scale = Scatter(test, test_centroid);
  if (!(test_scale > 0.0)) return hypotheses;  // a single pixel: nothing to align
  const bool closed = options.icp.closed_polylines;
  const ClosestPoints test_closest(test, closed);
  const std::vector<Eigen::Vector2d> test_fine = EvenSubset(test, options.icp.max_points);
  const std::vector<Eigen::Vector2d> test_coarse = EvenSubset(test, options.coarse_max_points);
  Icp2dOptions coarse_icp = options.icp;
  coarse_icp.convergence_px = std::max(options.icp.convergence_px, 0.1);

  // The score of a similarity: template -> test through the distance image, and test -> template
  // through the template's closest-point structure (in template pixels, scaled back to the test's).
  std::vector<Eigen::Vector2d> mapped;
  const auto score = [&](const std::vector<Eigen::Vector2d>& templ_points,
                         const std::vector<Eigen::Vector2d>& test_points,
                         const ClosestPoints& templ_closest, const Similarity2d& s) {
    mapped.resize(templ_points.size());
    for (std::size_t i = 0; i < mapped.size(); ++i) mapped[i] = s * templ_points[i];
    const double forward = ChamferDistance(mapped, test_contour_distance);
    if (!options.symmetric_chamfer) return forward;
    const Similarity2d inverse = s.Inverse();
    double backward = 0.0;
    for (const Eigen::Vector2d& p : test_points) {
      const Eigen::Vector2d q = inverse * p;
      backward += (templ_closest.Closest(q) - q).norm();
    }
    backward *= s.scale / static_cast<double>(test_points.size());
    return 0.5 * (forward + backward);
  };

  // Coarse stage: every template from every starting rotation, on few points and iterations.
  const std::size_t count = trained.templates.size();
  std::vector<Scored> scored(count);
  std::vector<std::unique_ptr<ClosestPoints>> templ_closest(count);
  double best_coarse = kInf;
  for (std::size_t ti = 0; ti < count; ++ti) {
    const SilhouetteTemplate& templ = trained.templates[ti];
    if (templ.contour.empty() || !(templ.scale > 0.0)) continue;
    templ_closest[ti] = std::make_unique<ClosestPoints>(templ.contour, closed);
    const std::vector<Eigen::Vector2d> src = EvenSubset(templ.contour, options.coarse_max_points);
    const IcpSide src_side{&src, options.icp.bidirectional ? templ_closest[ti].get() : nullptr};
    const IcpSide dst_side{&test_coarse, &test_closest};
    const double scale = test_scale / templ.scale;
    for (int k = 0; k < options.num_initial_rotations; ++k) {
      // Eq. 1-2 (centroids and scatters) with the k-th starting rotation about the centroid.
      Similarity2d start;
      start.scale = scale;
      start.angle = std::remainder(2.0 * M_PI * k / options.num_initial_rotations, 2.0 * M_PI);
      start.translation =
          test_centroid -
          scale * (Eigen::Rotation2Dd(start.angle).toRotationMatrix() * templ.centroid);
      const Icp2dResult icp =
          RunIcp(src_side, dst_side, start, coarse_icp, options.coarse_iterations);
      const double value = score(src, test_coarse, *templ_closest[ti], icp.dst_from_src);
      if (value < scored[ti].score) scored[ti] = {icp.dst_from_src, value};
    }
    best_coarse = std::min(best_coarse, scored[ti].score);
  }

  // Fine stage: the templates whose coarse score is within refine_ratio of the best, from their
  // best start, on all points.
  for (std::size_t ti = 0; ti < count; ++ti) {
    if (!(scored[ti].score <= options.refine_ratio * best_coarse)) continue;
    const SilhouetteTemplate& templ = trained.templates[ti];
    const std::vector<Eigen::Vector2d> src = EvenSubset(templ.contour, options.icp.max_points);
    const IcpSide src_side{&src, options.icp.bidirectional ? templ_closest[ti].get() : nullptr};
    const IcpSide dst_side{&test_fine, &test_closest};
    const Icp2dResult icp = RunIcp(src_side, dst_side, scored[ti].test_from_template, options.icp,
                                   options.icp.max_iterations);
    scored[ti] = {icp.dst_from_src,
                  score(templ.contour, test, *templ_closest[ti], icp.dst_from_src)};
  }

  double best = kInf;
  for (const Scored& s : scored) best = std::min(best, s.score);
  const double limit = std::min({options.max_chamfer_px, options.max_chamfer_relative * test_scale,
                                 options.max_ratio_to_best * best});
  const int num_tilts = trained.num_tilts, num_yaws = trained.num_yaws;
  const bool grid_ok = static_cast<std::size_t>(num_tilts) * num_yaws == count;
  const auto better = [&](std::size_t a, std::size_t b) {
    return scored[a].score < scored[b].score || (scored[a].score == scored[b].score && a < b);
  };
  for (std::size_t ti = 0; ti < count; ++ti) {
    if (!(scored[ti].score <= limit)) continue;
    if (options.grid_nms && grid_ok) {
      const int tilt = static_cast<int>(ti) / num_yaws, yaw = static_cast<int>(ti) % num_yaws;
      bool local_minimum = true;
      for (int dt = -1; dt <= 1 && local_minimum; ++dt) {
        for (int dy = -1; dy <= 1 && local_minimum; ++dy) {
          const int t = tilt + dt;
          if ((dt == 0 && dy == 0) || t < 0 || t >= num_tilts) continue;
          if (num_yaws == 1 && dy != 0) continue;
          const int y = ((yaw + dy) % num_yaws + num_yaws) % num_yaws;
          const std::size_t other = static_cast<std::size_t>(t * num_yaws + y);
          if (other != ti && better(other, ti)) local_minimum = false;
        }
      }
      if (!local_minimum) continue;
    }
    PoseHypothesis h;
    h.template_index = static_cast<int>(ti);
    h.test_from_template = scored[ti].test_from_template;
    h.chamfer_px = scored[ti].score;
    h.cam_from_obj =
        PoseFromSimilarity(h.test_from_template, trained.templates[ti], trained.camera);
    if (options.align_to_viewing_ray)
      h.cam_from_obj = AlignToViewingRay(h.cam_from_obj, trained.templates[ti].center_in_obj);
    hypotheses.push_back(h);
  }
  std::sort(hypotheses.begin(), hypotheses.end(),
            [](const PoseHypothesis& a, const PoseHypothesis& b) {
              return a.chamfer_px < b.chamfer_px ||
                     (a.chamfer_px == b.chamfer_px && a.template_index < b.template_index);
            });
  if (hypotheses.size() > static_cast<std::size_t>(options.max_hypotheses))
    hypotheses.resize(static_cast<std::size_t>(options.max_hypotheses));
  return hypotheses;
}

}  // namespace glassbench::engine
