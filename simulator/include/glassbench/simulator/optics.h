#pragma once
// Surface optics shared by the RGB and the depth integrators: exact Fresnel reflectance of a
// dielectric interface for unpolarised light, Snell refraction with total internal reflection,
// mirror reflection, Beer-Lambert transmittance; the hashed random numbers every sample is drawn
// from (STYLE.md, after PBRT-v4: a pure function of (seed, pixel, sample, dimension)); and the
// small ray-query interface (`RayTracer`) the integrators are written against, so that tests can
// drive them with an analytic scene and the Renderer with the Embree `RayScene` (`RaySceneTracer`).
//
// Conventions: directions are unit vectors in the world frame; `direction` points along the
// travelling ray; an interface normal passed to Reflect/Refract faces the side the ray comes from
// (dot(direction, n) < 0). Indices of refraction: eta_i on the incident side, eta_t on the
// transmitted side.

#include <cstdint>
#include <optional>

#include <Eigen/Core>

#include "glassbench/simulator/ray_scene.h"
#include "glassbench/simulator/scene.h"

namespace glassbench::sim {

// ---------------------------------------------------------------------------------------------------------
// Fresnel, Snell, Beer-Lambert

// Power reflectances of the s (perpendicular) and p (parallel) polarisations.
struct FresnelReflectance {
  double s = 0.0;
  double p = 0.0;
  double Unpolarised() const { return 0.5 * (s + p); }
};

// Exact Fresnel equations of a lossless dielectric interface (Born & Wolf 1.5.3). `cos_i` is the
// cosine of the incidence angle in [0, 1]; beyond the critical angle (eta_i > eta_t) both
// reflectances are 1 (TIR). Throws Error when an index is not positive or cos_i is outside [0, 1]
// (beyond rounding).
FresnelReflectance FresnelDielectricPolarised(double cos_i, double eta_i, double eta_t);
// The unpolarised reflectance R = (Rs + Rp) / 2; the transmittance is 1 - R (energy is conserved).
// n = 1.5: 4.0 % at normal incidence, 5.0 % at 45 deg, 8.9 % at 60 deg (SENSORS.md).
double FresnelDielectric(double cos_i, double eta_i, double eta_t);

// Mirror reflection of `direction` about `normal` (either orientation of the normal gives the same
// result).
Eigen::Vector3d Reflect(const Eigen::Vector3d& direction, const Eigen::Vector3d& normal);

// Snell refraction of unit `direction` at an interface with unit `normal` facing the incident side
// (dot(direction, normal) < 0). Returns the unit transmitted direction, or nullopt under total
// internal reflection (sin(theta_t) = eta_i / eta_t * sin(theta_i) > 1).
std::optional<Eigen::Vector3d> Refract(const Eigen::Vector3d& direction,
                                       const Eigen::Vector3d& normal, double eta_i, double eta_t);

// Beer-Lambert transmittance exp(-absorption_per_m * length_m) of a path inside an absorbing
// medium.
double BeerLambert(double absorption_per_m, double length_m);
Eigen::Vector3d BeerLambert(const Eigen::Vector3d& absorption_per_m, double length_m);

// Critical angle asin(eta_t / eta_i) in radians (41.8 deg inside n = 1.5 glass); throws Error
// unless eta_i > eta_t > 0.
double CriticalAngle(double eta_i, double eta_t);
// Brewster angle atan(eta_t / eta_i) in radians, where the p reflectance vanishes (56.3 deg for 1
// -> 1.5).
double BrewsterAngle(double eta_i, double eta_t);

// ---------------------------------------------------------------------------------------------------------
// A dielectric surface hit seen from a ray

// What happens to a ray of unit `direction` at a dielectric hit of a glass body in air: entering
// when hit.front_face (air -> ior), leaving otherwise (ior -> air). The interface normal is the
// shading normal (smooth glass) unless it lies on the other side of the surface than the geometric
// normal for this ray, then the geometric one.
struct DielectricEvent {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit, facing the incident side
  double eta_i = 1.0;                                 // index on the incident side
  double eta_t = 1.0;                                 // index on the transmitted side
  double cos_i = 1.0;                                 // cosine of the incidence angle
  bool total_internal_reflection = false;
  double reflectance = 0.0;  // unpolarised Fresnel reflectance, 1 under TIR
  Eigen::Vector3d reflected = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d refracted =
      Eigen::Vector3d::UnitZ();  // meaningful unless total_internal_reflection
};
DielectricEvent AtDielectric(const SurfaceHit& hit, const Eigen::Vector3d& direction, double ior);

// The origin of a ray leaving `point` along `direction`, moved by `epsilon` metres off the surface
// (along the geometric normal, to the side the new ray goes to) so that it does not hit the surface
// it starts on.
Eigen::Vector3d OffsetRayOrigin(const Eigen::Vector3d& point,
                                const Eigen::Vector3d& geometric_normal,
                                const Eigen::Vector3d& direction, double epsilon);

// ---------------------------------------------------------------------------------------------------------
// Hashed random numbers (no global RNG: images never depend on thread count or scheduling)

// A 64-bit mix of the seed and up to four keys (datasets::Mix64, splitmix64's finaliser, chained
// over the keys; datasets/random.h). Uniforms are datasets::ToUnit of such a hash.
std::uint64_t HashKeys(std::uint64_t seed, std::uint64_t a, std::uint64_t b = 0,
                       std::uint64_t c = 0, std::uint64_t d = 0);
// Uniform in [0, 1) and standard normal (Box-Muller over two hashed uniforms), pure functions of
// the keys.
double HashUniform(std::uint64_t seed, std::uint64_t a, std::uint64_t b = 0, std::uint64_t c = 0,
                   std::uint64_t d = 0);
double HashGaussian(std::uint64_t seed, std::uint64_t a, std::uint64_t b = 0, std::uint64_t c = 0,
                    std::uint64_t d = 0);
// HashUniform in two steps for the many draws that share (seed, a, b), such as the random numbers
// of one pixel sample: HashUniformAfter(HashPrefix(seed, a, b), c, d) == HashUniform(seed, a, b, c,
// d), bit for bit, at two mixes per draw instead of five.
std::uint64_t HashPrefix(std::uint64_t seed, std::uint64_t a, std::uint64_t b);
double HashUniformAfter(std::uint64_t prefix, std::uint64_t c, std::uint64_t d);

// ---------------------------------------------------------------------------------------------------------
// Colour

// The sRGB transfer function (IEC 61966-2-1) and its inverse, for values in [0, 1].
double SrgbToLinear(double encoded);
double LinearToSrgb(double linear);

// ---------------------------------------------------------------------------------------------------------
// Camera rays

// The unit world-frame direction of the ray of the pinhole `camera` with pose `world_from_cam`
// through the image point (u, v) in pixels (pixel centres at integer coordinates,
// datasets/camera.h).
Eigen::Vector3d CameraRayDirection(const CameraIntrinsics& camera, const Rigid3d& world_from_cam,
                                   double u, double v);

// ---------------------------------------------------------------------------------------------------------
// Ray queries

// What the integrators need from a ray-traced scene; the contract of RayScene (ray_scene.h): world
// frame, unit directions, hits with outward geometric normals and `front_face`. Implementations
// must be safe to call from many threads at once.
class RayTracer {
 public:
  virtual ~RayTracer() = default;
  virtual SurfaceHit Intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                               double t_min, double t_max) const = 0;
  virtual bool Occluded(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                        double t_min, double t_max) const = 0;
  // Linear RGB and near-infrared albedo at a hit, in [0, 1]. Defaults: the material's albedo times
  // its 8-bit sRGB texture at hit.uv (bilinear, wrapping), and the material's ir_albedo.
  virtual Eigen::Vector3d Albedo(const SurfaceHit& hit) const;
  virtual double IrAlbedo(const SurfaceHit& hit) const;
};

// The Embree scene behind the RayTracer interface (inline, so that this header costs nothing to
// code that does not use RayScene).
class RaySceneTracer final : public RayTracer {
 public:
  explicit RaySceneTracer(const RayScene& rays) : rays_(rays) {}
  SurfaceHit Intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                       double t_min, double t_max) const override {
    return rays_.Intersect(origin, direction, t_min, t_max);
  }
  bool Occluded(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_min,
                double t_max) const override {
    return rays_.Occluded(origin, direction, t_min, t_max);
  }
  // Textured table and wall (texture.h) and object materials, as RayScene evaluates them.
  Eigen::Vector3d Albedo(const SurfaceHit& hit) const override { return rays_.Albedo(hit); }
  double IrAlbedo(const SurfaceHit& hit) const override { return rays_.IrAlbedo(hit); }

 private:
  const RayScene& rays_;
};

}  // namespace glassbench::sim
