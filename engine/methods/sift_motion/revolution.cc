#include "methods/sift_motion/revolution.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

#include "glassbench/datasets/mesh_ops.h"

namespace glassbench::engine {

std::optional<Eigen::Vector3d> TriangulateVerticalAxis(const std::vector<AxisObservation>& views,
                                                       const Eigen::Vector3d& up_in_world,
                                                       const Eigen::Vector3d& origin_in_world) {
  if (views.size() < 2) return std::nullopt;
  const Eigen::Vector3d up = up_in_world.normalized();
  // A basis (e1, e2) of the plane perpendicular to up.
  Eigen::Vector3d e1 = up.unitOrthogonal();
  Eigen::Vector3d e2 = up.cross(e1);
  Eigen::MatrixXd a(static_cast<Eigen::Index>(views.size()), 2);
  Eigen::VectorXd b(static_cast<Eigen::Index>(views.size()));
  for (std::size_t i = 0; i < views.size(); ++i) {
    const AxisObservation& v = views[i];
    Eigen::Matrix<double, 3, 4> rt;
    rt.leftCols<3>() = v.cam_from_world.rotation;
    rt.col(3) = v.cam_from_world.translation;
    const Eigen::Matrix<double, 3, 4> p = v.intrinsics.K() * rt;
    const Eigen::Vector3d l(v.line[0], v.line[1], v.line[2]);
    Eigen::Vector4d plane = p.transpose() * l;
    const double norm = plane.head<3>().norm();
    if (norm <= 0.0) return std::nullopt;
    plane /= norm;
    const Eigen::Vector3d n = plane.head<3>();
    // n . (origin + x e1 + y e2) + d = 0.
    const auto row = static_cast<Eigen::Index>(i);
    a(row, 0) = n.dot(e1);
    a(row, 1) = n.dot(e2);
    b(row) = -(plane(3) + n.dot(origin_in_world));
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd s = svd.singularValues();
  if (s.size() < 2 || s(1) < 1e-6 * std::max(1.0, s(0))) return std::nullopt;
  const Eigen::Vector2d xy = svd.solve(b);
  return origin_in_world + xy(0) * e1 + xy(1) * e2;
}

std::vector<double> AxisResidualsPx(const std::vector<AxisObservation>& views,
                                    const Eigen::Vector3d& point_in_world) {
  std::vector<double> out;
  for (const AxisObservation& v : views) {
    const Eigen::Vector3d c = v.cam_from_world * point_in_world;
    if (c.z() <= 0.0) {
      out.push_back(std::numeric_limits<double>::infinity());
      continue;
    }
    const Eigen::Vector2d px = v.intrinsics.Project(c);
    const double n = std::hypot(v.line[0], v.line[1]);
    out.push_back(n > 0.0 ? std::abs(v.line[0] * px.x() + v.line[1] * px.y() + v.line[2]) / n
                          : std::numeric_limits<double>::infinity());
  }
  return out;
}

std::optional<Eigen::Vector3d> TriangulateVerticalAxisRobust(
    const std::vector<AxisObservation>& views, const Eigen::Vector3d& up_in_world,
    const Eigen::Vector3d& origin_in_world, double max_residual_px,
    const Eigen::Vector3d& prior_in_world, std::vector<std::size_t>* used) {
  const Eigen::Vector3d up = up_in_world.normalized();
  auto solve = [&](const std::vector<std::size_t>& keep) {
    std::vector<AxisObservation> subset;
    for (const std::size_t i : keep) subset.push_back(views[i]);
    return TriangulateVerticalAxis(subset, up, origin_in_world);
  };
  std::vector<std::size_t> keep(views.size());
  for (std::size_t i = 0; i < views.size(); ++i) keep[i] = i;
  std::optional<Eigen::Vector3d> axis = solve(keep);
  while (axis && keep.size() > 2) {
    std::vector<AxisObservation> subset;
    for (const std::size_t i : keep) subset.push_back(views[i]);
    const std::vector<double> r = AxisResidualsPx(subset, *axis);
    if (*std::max_element(r.begin(), r.end()) <= max_residual_px) break;
    double best = std::numeric_limits<double>::infinity();
    std::vector<std::size_t> best_keep;
    std::optional<Eigen::Vector3d> best_axis;
    for (std::size_t drop = 0; drop < keep.size(); ++drop) {
      std::vector<std::size_t> k = keep;
      k.erase(k.begin() + static_cast<std::ptrdiff_t>(drop));
      const std::optional<Eigen::Vector3d> a = solve(k);
      if (!a) continue;
      Eigen::Vector3d d = *a - prior_in_world;
      d -= d.dot(up) * up;
      if (d.norm() < best) {
        best = d.norm();
        best_keep = k;
        best_axis = a;
      }
    }
    if (!best_axis) break;
    keep = best_keep;
    axis = best_axis;
  }
  if (axis && used) *used = keep;
  return axis;
}

RadiusProfile ModelRadiusProfile(const datasets::ObjectModel& model, double bin_m) {
  RadiusProfile profile;
  profile.bin_m = bin_m;
  profile.radius_m = datasets::ModelRadiusProfile(model, bin_m);
  for (double& r : profile.radius_m) r = std::max(r, 0.0);
  return profile;
}

void AccumulateSideViewRadii(const std::vector<double>& row_v_px,
                             const std::vector<double>& half_width_px, double v_base_px,
                             double distance_m, const datasets::CameraIntrinsics& intrinsics,
                             double bin_m, std::vector<double>* sum, std::vector<int>* count) {
  for (std::size_t i = 0; i < row_v_px.size() && i < half_width_px.size(); ++i) {
    const double h = (v_base_px - row_v_px[i]) * distance_m / intrinsics.fy;
    if (h < 0.0) continue;
    const double r = distance_m * std::sin(std::atan(half_width_px[i] / intrinsics.fx));
    const auto bin = static_cast<std::size_t>(h / bin_m);
    if (bin >= sum->size()) {
      sum->resize(bin + 1, 0.0);
      count->resize(bin + 1, 0);
    }
    (*sum)[bin] += r;
    ++(*count)[bin];
  }
}

RadiusProfile MeanProfile(const std::vector<double>& sum, const std::vector<int>& count,
                          double bin_m) {
  RadiusProfile p;
  p.bin_m = bin_m;
  p.radius_m.resize(sum.size(), -1.0);
  for (std::size_t i = 0; i < sum.size(); ++i) {
    if (count[i] > 0) p.radius_m[i] = sum[i] / count[i];
  }
  return p;
}

double ProfileDistance(const RadiusProfile& estimate, const RadiusProfile& model) {
  const std::size_t n = std::max(estimate.radius_m.size(), model.radius_m.size());
  double total = 0.0;
  int bins = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r_est = i < estimate.radius_m.size() ? estimate.radius_m[i] : 0.0;
    if (r_est < 0.0) continue;
    const double r_m = i < model.radius_m.size() ? std::max(0.0, model.radius_m[i]) : 0.0;
    total += std::abs(r_est - r_m);
    ++bins;
  }
  return bins > 0 ? total / bins : std::numeric_limits<double>::infinity();
}

datasets::TriangleMesh RevolveProfile(const RadiusProfile& profile, double step_deg) {
  datasets::TriangleMesh mesh;
  const int steps = std::max(1, static_cast<int>(std::lround(360.0 / step_deg)));
  for (std::size_t i = 0; i < profile.radius_m.size(); ++i) {
    const double r = profile.radius_m[i];
    if (r < 0.0) continue;
    const double h = (static_cast<double>(i) + 0.5) * profile.bin_m;
    for (int k = 0; k < steps; ++k) {
      const double a = 2.0 * M_PI * k / steps;
      mesh.vertices.emplace_back(r * std::cos(a), r * std::sin(a), h);
      mesh.normals.emplace_back(std::cos(a), std::sin(a), 0.0);
    }
  }
  return mesh;
}

}  // namespace glassbench::engine
