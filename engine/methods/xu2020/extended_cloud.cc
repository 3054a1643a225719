#include "methods/xu2020/extended_cloud.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <set>
#include <tuple>

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include "glassbench/datasets/error.h"
#include "glassbench/datasets/random.h"

namespace glassbench::engine::xu2020 {

double PlaneDepth(const Plane3d& plane, const datasets::CameraIntrinsics& camera, double u,
                  double v) {
  const Eigen::Vector3d ray((u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy, 1.0);
  const double denominator = plane.normal.dot(ray);
  if (!(denominator < 0.0)) return std::numeric_limits<double>::quiet_NaN();
  return -plane.offset / denominator;
}

std::vector<ExtendedPoint> BuildExtendedCloud(const cv::Mat& mask, const cv::Mat& normals,
                                              const std::optional<Plane3d>& plane,
                                              const datasets::CameraIntrinsics& camera, int count,
                                              std::uint64_t seed) {
  if (mask.empty() || mask.type() != CV_8UC1) throw Error("xu2020 mask", "expected CV_8UC1");
  if (!normals.empty() && (normals.type() != CV_32FC3 || normals.size() != mask.size())) {
    throw Error("xu2020 normals", "expected CV_32FC3 of the mask's size");
  }
  std::vector<cv::Point> pixels;
  for (int y = 0; y < mask.rows; ++y) {
    const std::uint8_t* m = mask.ptr<std::uint8_t>(y);
    for (int x = 0; x < mask.cols; ++x) {
      if (m[x] == 0) continue;
      if (!normals.empty()) {
        const cv::Vec3f& n = normals.at<cv::Vec3f>(y, x);
        if (n.dot(n) < 0.25f) continue;
      }
      pixels.emplace_back(x, y);
    }
  }
  std::vector<ExtendedPoint> out;
  if (pixels.empty() || count < 1) return out;
  const datasets::RandomStream stream(seed, "xu2020_samples");
  std::vector<cv::Point> chosen;
  const std::size_t n = pixels.size();
  const std::size_t wanted = static_cast<std::size_t>(count);
  if (n >= wanted) {
    for (std::size_t i = 0; i < wanted; ++i) {
      const std::size_t j =
          i + std::min(n - i - 1, static_cast<std::size_t>(stream.Uniform(i) * (n - i)));
      std::swap(pixels[i], pixels[j]);
      chosen.push_back(pixels[i]);
    }
  } else {
    chosen = pixels;
    for (std::size_t i = n; i < wanted; ++i) {
      chosen.push_back(pixels[std::min(n - 1, static_cast<std::size_t>(stream.Uniform(i) * n))]);
    }
  }
  for (const cv::Point& p : chosen) {
    ExtendedPoint e;
    e.pixel = Eigen::Vector2d(p.x, p.y);
    if (!normals.empty()) {
      const cv::Vec3f& v = normals.at<cv::Vec3f>(p.y, p.x);
      e.normal = Eigen::Vector3d(v[0], v[1], v[2]).normalized();
    }
    e.plane_depth =
        plane ? PlaneDepth(*plane, camera, p.x, p.y) : std::numeric_limits<double>::quiet_NaN();
    out.push_back(e);
  }
  return out;
}

cv::Mat PerturbNormals(const cv::Mat& normals, double sigma_deg, double correlation_px,
                       std::uint64_t seed) {
  if (normals.type() != CV_32FC3) throw Error("xu2020 normals", "expected CV_32FC3");
  cv::Mat out = normals.clone();
  if (!(sigma_deg > 0.0)) return out;
  // Two white fields from a seeded stream (a pure function of seed and pixel).
  cv::Mat fields[2];
  for (int c = 0; c < 2; ++c) {
    const datasets::RandomStream stream(seed, "xu2020_normal_noise", {static_cast<uint64_t>(c)});
    fields[c].create(normals.size(), CV_32FC1);
    for (int y = 0; y < normals.rows; ++y) {
      float* f = fields[c].ptr<float>(y);
      for (int x = 0; x < normals.cols; ++x) {
        const std::uint64_t i = static_cast<std::uint64_t>(y) * normals.cols + x;
        // Box-Muller on two uniforms.
        const double u1 = std::max(1e-300, stream.Uniform(2 * i));
        const double u2 = stream.Uniform(2 * i + 1);
        f[x] = static_cast<float>(std::sqrt(-2.0 * std::log(u1)) *
                                  std::cos(2.0 * std::numbers::pi * u2));
      }
    }
    if (correlation_px > 0.0) {
      cv::GaussianBlur(fields[c], fields[c], cv::Size(0, 0), correlation_px, correlation_px,
                       cv::BORDER_REFLECT);
    }
    cv::Scalar mean, stddev;
    cv::meanStdDev(fields[c], mean, stddev);
    if (stddev[0] > 0.0) fields[c] = (fields[c] - mean[0]) / stddev[0];
  }
  const double sigma = sigma_deg * std::numbers::pi / 180.0 / std::sqrt(2.0);
  for (int y = 0; y < normals.rows; ++y) {
    for (int x = 0; x < normals.cols; ++x) {
      cv::Vec3f& v = out.at<cv::Vec3f>(y, x);
      Eigen::Vector3d n(v[0], v[1], v[2]);
      if (n.squaredNorm() < 0.25) continue;
      n.normalize();
      const Eigen::Vector3d helper =
          std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
      const Eigen::Vector3d t1 = n.cross(helper).normalized();
      const Eigen::Vector3d t2 = n.cross(t1);
      const Eigen::Vector3d d =
          sigma * (fields[0].at<float>(y, x) * t1 + fields[1].at<float>(y, x) * t2);
      const double angle = d.norm();
      const Eigen::Vector3d turned =
          angle > 0.0 ? (std::cos(angle) * n + std::sin(angle) * d / angle).eval() : n;
      v = cv::Vec3f(static_cast<float>(turned.x()), static_cast<float>(turned.y()),
                    static_cast<float>(turned.z()));
    }
  }
  return out;
}

std::vector<Eigen::Matrix3d> IcosahedralRotations() {
  const double phi = (1.0 + std::sqrt(5.0)) / 2.0;
  const Eigen::Vector3d five = Eigen::Vector3d(0.0, 1.0, phi).normalized();
  const Eigen::Vector3d three = Eigen::Vector3d(1.0, 1.0, 1.0).normalized();
  const Eigen::Matrix3d a =
      Eigen::AngleAxisd(2.0 * std::numbers::pi / 5.0, five).toRotationMatrix();
  const Eigen::Matrix3d b =
      Eigen::AngleAxisd(2.0 * std::numbers::pi / 3.0, three).toRotationMatrix();
  std::vector<Eigen::Matrix3d> group = {Eigen::Matrix3d::Identity()};
  // Closure under the two generators (breadth first): 60 elements.
  for (std::size_t i = 0; i < group.size() && group.size() < 60; ++i) {
    for (const Eigen::Matrix3d& g : {a, b}) {
      const Eigen::Matrix3d r = g * group[i];
      const bool known = std::any_of(group.begin(), group.end(), [&](const Eigen::Matrix3d& q) {
        return (q - r).norm() < 1e-6;
      });
      if (!known) group.push_back(r);
    }
  }
  GB_CHECK(group.size() == 60);
  // Conjugate so that the 5-fold axis `five` becomes z.
  const Eigen::Matrix3d q =
      Eigen::Quaterniond::FromTwoVectors(five, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (Eigen::Matrix3d& g : group) g = q * g * q.transpose();
  return group;
}

FitModel MakeFitModel(const datasets::ObjectModel& model, int num_samples, int anchor_grids) {
  FitModel out;
  out.obj_id = model.id;
  out.diameter_m = model.diameter;
  out.samples = SampleModelForMatching(model, num_samples);
  if (!out.samples.HasNormals()) {
    throw Error("model " + std::to_string(model.id) + " (" + model.name + ")",
                "xu2020 needs a mesh with faces (normals)");
  }
  double area = 0.0;
  for (const Eigen::Vector3i& f : model.mesh.faces) {
    const Eigen::Vector3d& a = model.mesh.vertices[f[0]];
    area += 0.5 * (model.mesh.vertices[f[1]] - a).cross(model.mesh.vertices[f[2]] - a).norm();
  }
  out.sample_spacing_m = std::sqrt(area / std::max<std::size_t>(1, out.samples.size()));
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const Eigen::Vector3d& v : model.mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  out.box_centre = 0.5 * (lo + hi);
  // The contact set: the support points of the hull in 200 Fibonacci directions.
  std::set<int> chosen;
  const int directions = 100;
  for (int i = 0; i < directions; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / directions;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double angle = std::numbers::pi * (3.0 - std::sqrt(5.0)) * i;
    const Eigen::Vector3d d(r * std::cos(angle), r * std::sin(angle), z);
    int best = 0;
    double best_dot = -std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < model.mesh.vertices.size(); ++k) {
      const double dot = d.dot(model.mesh.vertices[k]);
      if (dot > best_dot) {
        best_dot = dot;
        best = static_cast<int>(k);
      }
    }
    chosen.insert(best);
  }
  for (int k : chosen) out.base.push_back(model.mesh.vertices[static_cast<std::size_t>(k)]);
  // The anchors, one per class of rotations equal up to a symmetry (within 3 degrees).
  const std::vector<datasets::Rigid3d> symmetries =
      datasets::SymmetryTransforms(model.symmetry, 0.02);
  std::vector<Eigen::Matrix3d> candidates = IcosahedralRotations();
  if (anchor_grids == 2) {
    // The group again, turned by half its spacing about a generic axis: the cells' centres.
    const Eigen::Matrix3d offset =
        Eigen::AngleAxisd(22.0 * std::numbers::pi / 180.0, Eigen::Vector3d(1, 2, 3).normalized())
            .toRotationMatrix();
    for (std::size_t i = 0; i < 60; ++i) candidates.push_back(candidates[i] * offset);
  }
  for (const Eigen::Matrix3d& r : candidates) {
    bool merged = false;
    for (const Eigen::Matrix3d& kept : out.anchors) {
      for (const datasets::Rigid3d& s : symmetries) {
        const Eigen::Matrix3d delta = r.transpose() * kept * s.rotation;
        const double angle = std::acos(std::clamp((delta.trace() - 1.0) / 2.0, -1.0, 1.0));
        if (angle < 3.0 * std::numbers::pi / 180.0) {
          merged = true;
          break;
        }
      }
      if (merged) break;
    }
    if (!merged) out.anchors.push_back(r);
  }
  for (const Eigen::Matrix3d& r : out.anchors)
    out.anchor_area_1m.push_back(ProjectedAreaAt1m(out, r));
  return out;
}

double ProjectedAreaAt1m(const FitModel& model, const Eigen::Matrix3d& rotation) {
  std::vector<cv::Point2f> projected;
  projected.reserve(model.samples.points.size());
  for (const Eigen::Vector3d& p : model.samples.points) {
    const Eigen::Vector3d q = rotation * (p - model.box_centre) + Eigen::Vector3d(0, 0, 1);
    projected.emplace_back(static_cast<float>(q.x() / q.z()), static_cast<float>(q.y() / q.z()));
  }
  if (projected.size() < 3) return 0.0;
  std::vector<cv::Point2f> hull;
  cv::convexHull(projected, hull);
  return cv::contourArea(hull);
}

}  // namespace glassbench::engine::xu2020
