#include "glassbench/simulator/optics.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include <opencv2/core.hpp>

#include "glassbench/datasets/error.h"
#include "glassbench/datasets/random.h"

namespace glassbench::sim {
namespace {

using datasets::Mix64;
using datasets::ToUnit;

void CheckIndices(const char* where, double eta_i, double eta_t) {
  if (!(eta_i > 0.0) || !(eta_t > 0.0)) {
    std::ostringstream what;
    what << "indices of refraction must be positive (got eta_i " << eta_i << ", eta_t " << eta_t
         << ")";
    throw Error(where, what.str());
  }
}

// The last two keys of HashKeys, after HashPrefix has mixed in the first ones.
std::uint64_t HashAfter(std::uint64_t prefix, std::uint64_t c, std::uint64_t d) {
  return Mix64(Mix64(prefix ^ c) ^ d);
}

}  // namespace

FresnelReflectance FresnelDielectricPolarised(double cos_i, double eta_i, double eta_t) {
  CheckIndices("FresnelDielectric", eta_i, eta_t);
  if (!(cos_i >= -1e-9 && cos_i <= 1.0 + 1e-9)) {
    std::ostringstream what;
    what << "cos_i must lie in [0, 1] (got " << cos_i << ")";
    throw Error("FresnelDielectric", what.str());
  }
  cos_i = std::clamp(cos_i, 0.0, 1.0);
  const double sin_i2 = std::max(0.0, 1.0 - cos_i * cos_i);
  const double eta = eta_i / eta_t;
  const double sin_t2 = eta * eta * sin_i2;
  if (sin_t2 >= 1.0) return {1.0, 1.0};
  const double cos_t = std::sqrt(1.0 - sin_t2);
  const double rs = (eta_i * cos_i - eta_t * cos_t) / (eta_i * cos_i + eta_t * cos_t);
  const double rp = (eta_t * cos_i - eta_i * cos_t) / (eta_t * cos_i + eta_i * cos_t);
  return {rs * rs, rp * rp};
}

double FresnelDielectric(double cos_i, double eta_i, double eta_t) {
  return FresnelDielectricPolarised(cos_i, eta_i, eta_t).Unpolarised();
}

Eigen::Vector3d Reflect(const Eigen::Vector3d& direction, const Eigen::Vector3d& normal) {
  return direction - 2.0 * direction.dot(normal) * normal;
}

std::optional<Eigen::Vector3d> Refract(const Eigen::Vector3d& direction,
                                       const Eigen::Vector3d& normal, double eta_i, double eta_t) {
  CheckIndices("Refract", eta_i, eta_t);
  const double eta = eta_i / eta_t;
  const double cos_i = std::clamp(-direction.dot(normal), 0.0, 1.0);
  const double k = 1.0 - eta * eta * (1.0 - cos_i * cos_i);
  if (k < 0.0) return std::nullopt;
  return (eta * direction + (eta * cos_i - std::sqrt(k)) * normal).normalized();
}

double BeerLambert(double absorption_per_m, double length_m) {
  return std::exp(-absorption_per_m * length_m);
}

Eigen::Vector3d BeerLambert(const Eigen::Vector3d& absorption_per_m, double length_m) {
  return (-absorption_per_m * length_m).array().exp().matrix();
}

double CriticalAngle(double eta_i, double eta_t) {
  CheckIndices("CriticalAngle", eta_i, eta_t);
  if (!(eta_i > eta_t)) {
    std::ostringstream what;
    what << "a critical angle needs eta_i > eta_t (got eta_i " << eta_i << ", eta_t " << eta_t
         << ")";
    throw Error("CriticalAngle", what.str());
  }
  return std::asin(eta_t / eta_i);
}

double BrewsterAngle(double eta_i, double eta_t) {
  CheckIndices("BrewsterAngle", eta_i, eta_t);
  return std::atan(eta_t / eta_i);
}

DielectricEvent AtDielectric(const SurfaceHit& hit, const Eigen::Vector3d& direction, double ior) {
  DielectricEvent event;
  // Facing normals: the geometric one decides the side; the shading one (smooth glass) is used when
  // it agrees, because interpolated normals of a coarse mesh can tip past the ray near silhouettes.
  const Eigen::Vector3d geometric = hit.front_face ? hit.normal : Eigen::Vector3d(-hit.normal);
  const Eigen::Vector3d shading =
      hit.front_face ? hit.shading_normal : Eigen::Vector3d(-hit.shading_normal);
  event.normal =
      (shading.dot(direction) < 0.0 && shading.dot(geometric) > 0.0) ? shading : geometric;
  event.eta_i = hit.front_face ? 1.0 : ior;
  event.eta_t = hit.front_face ? ior : 1.0;
  event.cos_i = std::clamp(-direction.dot(event.normal), 0.0, 1.0);
  event.reflected = Reflect(direction, event.normal).normalized();
  const std::optional<Eigen::Vector3d> refracted =
      Refract(direction, event.normal, event.eta_i, event.eta_t);
  if (refracted) {
    event.refracted = *refracted;
    event.reflectance = FresnelDielectric(event.cos_i, event.eta_i, event.eta_t);
  } else {
    event.total_internal_reflection = true;
    event.reflectance = 1.0;
    event.refracted = event.reflected;
  }
  return event;
}

Eigen::Vector3d OffsetRayOrigin(const Eigen::Vector3d& point,
                                const Eigen::Vector3d& geometric_normal,
                                const Eigen::Vector3d& direction, double epsilon) {
  return point + (direction.dot(geometric_normal) > 0.0 ? epsilon : -epsilon) * geometric_normal;
}

std::uint64_t HashKeys(std::uint64_t seed, std::uint64_t a, std::uint64_t b, std::uint64_t c,
                       std::uint64_t d) {
  return HashAfter(HashPrefix(seed, a, b), c, d);
}

double HashUniform(std::uint64_t seed, std::uint64_t a, std::uint64_t b, std::uint64_t c,
                   std::uint64_t d) {
  return ToUnit(HashKeys(seed, a, b, c, d));
}

std::uint64_t HashPrefix(std::uint64_t seed, std::uint64_t a, std::uint64_t b) {
  return Mix64(Mix64(Mix64(seed) ^ a) ^ b);
}

double HashUniformAfter(std::uint64_t prefix, std::uint64_t c, std::uint64_t d) {
  return ToUnit(HashAfter(prefix, c, d));
}

double HashGaussian(std::uint64_t seed, std::uint64_t a, std::uint64_t b, std::uint64_t c,
                    std::uint64_t d) {
  const std::uint64_t h = HashKeys(seed, a, b, c, d);
  const double u1 = (static_cast<double>(h >> 11) + 0.5) * 0x1.0p-53;  // (0, 1): log is finite
  const double u2 = ToUnit(Mix64(h));
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

Eigen::Vector3d CameraRayDirection(const CameraIntrinsics& camera, const Rigid3d& world_from_cam,
                                   double u, double v) {
  const Eigen::Vector3d d_in_cam((u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy, 1.0);
  return (world_from_cam.rotation * d_in_cam).normalized();
}

double SrgbToLinear(double encoded) {
  return encoded <= 0.04045 ? encoded / 12.92 : std::pow((encoded + 0.055) / 1.055, 2.4);
}

double LinearToSrgb(double linear) {
  linear = std::clamp(linear, 0.0, 1.0);
  return linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1.0 / 2.4) - 0.055;
}

Eigen::Vector3d RayTracer::Albedo(const SurfaceHit& hit) const {
  if (hit.material == nullptr) return Eigen::Vector3d::Zero();
  const datasets::Material& material = *hit.material;
  const cv::Mat& texture = material.texture;
  if (texture.empty() || texture.type() != CV_8UC3) return material.albedo;
  // u right, v down from the top row (object_model.h); texel centres at (i + 0.5) / size; wrap
  // around.
  const double x = hit.uv.x() * texture.cols - 0.5, y = hit.uv.y() * texture.rows - 0.5;
  const double fx = std::floor(x), fy = std::floor(y);
  const double ax = x - fx, ay = y - fy;
  auto wrap = [](long i, int n) { return static_cast<int>(((i % n) + n) % n); };
  Eigen::Vector3d texel = Eigen::Vector3d::Zero();
  for (int dy = 0; dy < 2; ++dy) {
    for (int dx = 0; dx < 2; ++dx) {
      const double w = (dx ? ax : 1.0 - ax) * (dy ? ay : 1.0 - ay);
      const cv::Vec3b bgr = texture.at<cv::Vec3b>(wrap(static_cast<long>(fy) + dy, texture.rows),
                                                  wrap(static_cast<long>(fx) + dx, texture.cols));
      texel += w * Eigen::Vector3d(SrgbToLinear(bgr[2] / 255.0), SrgbToLinear(bgr[1] / 255.0),
                                   SrgbToLinear(bgr[0] / 255.0));
    }
  }
  return material.albedo.cwiseProduct(texel);
}

double RayTracer::IrAlbedo(const SurfaceHit& hit) const {
  return hit.material == nullptr ? 0.0 : hit.material->ir_albedo;
}

}  // namespace glassbench::sim
