#include "glassbench/simulator/rgb_integrator.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numbers>
#include <optional>
#include <sstream>
#include <type_traits>
#include <vector>

#include <opencv2/core.hpp>

#include "glassbench/datasets/error.h"
#include "glassbench/datasets/parallel.h"
#include "threading.h"

namespace glassbench::sim {
namespace {

// Purposes of the hashed random numbers (the last key), so that no two draws share their
// coordinates.
constexpr std::uint64_t kJitterX = 1, kJitterY = 2, kAreaU = 3, kAreaV = 4, kNoise = 5;

// Tile edge of the Embree path, a multiple of the 4x4 packet: 1200 tasks of a 640x480 image
// balance the two cores (glass pixels cost ten times the others) at negligible overhead.
constexpr int kTile = 16;

// What the integrator computes of an area light alone, once per image instead of once per ray or
// shading point (the same expressions, so the same bits).
struct AreaLightGeometry {
  Eigen::Vector3d normal;      // edge_u x edge_v
  double uu, uv, vv, det;      // the parallelogram's Gram matrix and its determinant
  double area;                 // |normal|
  Eigen::Vector3d direction;   // normal / area
  int samples, columns, rows;  // stratified samples on a columns x rows grid
};

std::vector<AreaLightGeometry> AreaLightGeometries(const Scene& scene) {
  std::vector<AreaLightGeometry> geometries;
  for (const AreaLight& light : scene.area_lights) {
    AreaLightGeometry& g = geometries.emplace_back();
    g.normal = light.edge_u.cross(light.edge_v);
    g.uu = light.edge_u.squaredNorm();
    g.uv = light.edge_u.dot(light.edge_v);
    g.vv = light.edge_v.squaredNorm();
    g.det = g.uu * g.vv - g.uv * g.uv;
    g.area = g.normal.norm();
    g.direction = g.normal / g.area;  // used only where area > 0
    g.samples = std::max(1, light.samples);
    g.columns = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(g.samples))));
    g.rows = (g.samples + g.columns - 1) / g.columns;
  }
  return geometries;
}

// Ray parameter of the hit of origin + t direction with the parallelogram of `light`, or a negative
// value.
double IntersectAreaLight(const AreaLight& light, const AreaLightGeometry& g,
                          const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                          double t_min, double t_max) {
  const double denom = direction.dot(g.normal);
  if (std::abs(denom) < 1e-15) return -1.0;
  const double t = (light.corner - origin).dot(g.normal) / denom;
  if (!(t > t_min && t < t_max)) return -1.0;
  const Eigen::Vector3d p = origin + t * direction - light.corner;
  const double pu = p.dot(light.edge_u), pv = p.dot(light.edge_v);
  const double a = (pu * g.vv - pv * g.uv) / g.det, b = (pv * g.uu - pu * g.uv) / g.det;
  return (a >= 0.0 && a <= 1.0 && b >= 0.0 && b <= 1.0) ? t : -1.0;
}

// AtDielectric(hit, direction, ior).reflectance without the reflected and refracted directions
// (the same normal, cosine and Fresnel arithmetic): what a shadow ray through glass needs.
double InterfaceReflectance(const SurfaceHit& hit, const Eigen::Vector3d& direction, double ior) {
  const Eigen::Vector3d geometric = hit.front_face ? hit.normal : Eigen::Vector3d(-hit.normal);
  const Eigen::Vector3d shading =
      hit.front_face ? hit.shading_normal : Eigen::Vector3d(-hit.shading_normal);
  const Eigen::Vector3d& normal =
      (shading.dot(direction) < 0.0 && shading.dot(geometric) > 0.0) ? shading : geometric;
  const double eta_i = hit.front_face ? 1.0 : ior, eta_t = hit.front_face ? ior : 1.0;
  const double cos_i = std::clamp(-direction.dot(normal), 0.0, 1.0);
  // Refract's total-internal-reflection test.
  const double eta = eta_i / eta_t;
  if (1.0 - eta * eta * (1.0 - cos_i * cos_i) < 0.0) return 1.0;
  return FresnelDielectric(cos_i, eta_i, eta_t);
}

// One shadow ray of an opaque shading point toward a point light or an area-light sample, in the
// order the lights are summed. `slot` numbers (light, sample) over the scene's lights, so that
// the queries of one slot from neighbouring pixels form a coherent packet.
struct LightQuery {
  int slot = 0;
  Eigen::Vector3d origin, wi;                // offset origin, unit direction to the light sample
  double r = 0.0;                            // distance to the light sample
  double scale = 0.0;                        // cos / r^2 (and the area-light measure)
  const Eigen::Vector3d* emitted = nullptr;  // intensity or radiance of the light
  Eigen::Vector3d shadow = Eigen::Vector3d::Ones();
  int area = -1;  // the area light (index into Scene::area_lights), or -1 for a point light
};

// The transmittance of a shadow ray over the glass surfaces along it, in order: the arithmetic
// of Whitted::ShadowTransmittance's hit-by-hit walk, each absorption over the path from the
// previous surface.
struct ShadowWalk {
  const Eigen::Vector3d& direction;
  Eigen::Vector3d transmittance;
  double previous_t;

  static void Visit(const SurfaceHit& hit, void* user) {
    auto& walk = *static_cast<ShadowWalk*>(user);
    walk.transmittance *=
        1.0 - InterfaceReflectance(hit, walk.direction, hit.material->ior_visible);
    if (!hit.front_face) {
      walk.transmittance = walk.transmittance.cwiseProduct(
          BeerLambert(hit.material->absorption_per_m, hit.t - walk.previous_t));
    }
    walk.previous_t = hit.t;
  }
};

// x^e for x in (0, 1] by repeated squaring when e is a whole number up to 64 (the Phong exponents
// of the materials are), else std::pow; the two agree to a few units in the last place.
double PowUnit(double x, double e, int whole_e) {
  if (whole_e < 0) return std::pow(x, e);
  double result = 1.0;
  for (int n = whole_e; n > 0; n >>= 1) {
    if (n & 1) result *= x;
    x *= x;
  }
  return result;
}

// `e` as a whole number in [0, 64] for PowUnit, or -1.
int WholeExponent(double e) {
  return (e >= 0.0 && e <= 64.0 && e == std::floor(e)) ? static_cast<int>(e) : -1;
}

// The state of an opaque shading point between its setup (which draws the area-light samples and
// lists the shadow rays) and its finish (which sums the lights once the shadows are known).
struct OpaquePoint {
  Eigen::Vector3d view, normal, albedo, radiance;
  double ks = 0.0, shininess = 0.0, phong_norm = 0.0;
  // Per point instead of per light (the same operands, so the same bits): albedo / pi and
  // ks * phong_norm.
  Eigen::Vector3d diffuse;
  double ks_phong_norm = 0.0;
  int whole_shininess = -1;  // WholeExponent(shininess)
};

// One pixel sample's recursion; `dimension` counts the random numbers drawn along the sample's ray
// tree, which is traversed in a fixed order, so that each draw has fixed coordinates. `Tracer` is
// RayTracer (virtual, any scene) or RayScene (Embree, called directly): the same arithmetic.
// `queries` is scratch storage of the caller (no allocation per sample); an opaque point uses it
// only until its lights are summed, before any recursion, so nested points can share it.
template <class Tracer>
class Whitted {
 public:
  Whitted(const Tracer& tracer, const Scene& scene,
          const std::vector<AreaLightGeometry>& area_geometry, const RgbOptions& options,
          std::uint64_t seed, std::uint64_t pixel_key, int sample, std::uint64_t hash_prefix,
          std::vector<LightQuery>* queries)
      : tracer_(tracer),
        scene_(scene),
        area_geometry_(area_geometry),
        options_(options),
        seed_(seed),
        pixel_key_(pixel_key),
        sample_(sample),
        hash_prefix_(hash_prefix),
        queries_(*queries) {}

  Eigen::Vector3d Radiance(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                           int depth, double weight, bool see_emission) {
    const SurfaceHit hit = tracer_.Intersect(origin, direction, 0.0, 1e30);
    Eigen::Vector3d radiance;
    if (ShadeUnlessOpaque(hit, origin, direction, depth, weight, see_emission, &radiance)) {
      return radiance;
    }
    OpaquePoint point;
    OpaqueSetup(hit, direction, depth, &point);
    // Ray by ray: behind glass most of these shadow rays are blocked (measured: an occlusion
    // pre-test as for the camera-ray packets makes the frame 40 % slower).
    for (LightQuery& q : queries_) q.shadow = ShadowTransmittance(q.origin, q.wi, q.r, q.area);
    return OpaqueFinish(hit, direction, depth, weight, &point);
  }

  // The radiance of a ray that sees an area light or leaves the scene with no surface on the way
  // (one occlusion query); false when it ends on a surface.
  bool UnblockedEmission(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                         Eigen::Vector3d* radiance) const {
    double best = 1e30;
    const AreaLight* seen = nullptr;
    for (std::size_t l = 0; l < scene_.area_lights.size(); ++l) {
      const AreaLight& light = scene_.area_lights[l];
      const double t = IntersectAreaLight(light, area_geometry_[l], origin, direction, 0.0, best);
      if (t > 0.0) best = t, seen = &light;
    }
    if (tracer_.Occluded(origin, direction, 0.0, best)) return false;
    *radiance = seen != nullptr ? seen->radiance : scene_.environment.sky_color;
    return true;
  }

  // Everything but an opaque surface: a visible area light, the sky, glass. False (and nothing
  // traced) when `hit` is an opaque surface.
  bool ShadeUnlessOpaque(const SurfaceHit& hit, const Eigen::Vector3d& origin,
                         const Eigen::Vector3d& direction, int depth, double weight,
                         bool see_emission, Eigen::Vector3d* radiance) {
    const double t_hit = hit.hit() ? hit.t : 1e30;
    if (see_emission) {
      // The nearest area light in front of the surface (lights are not geometry of the RayScene).
      double best = t_hit;
      const AreaLight* seen = nullptr;
      for (std::size_t l = 0; l < scene_.area_lights.size(); ++l) {
        const AreaLight& light = scene_.area_lights[l];
        const double t = IntersectAreaLight(light, area_geometry_[l], origin, direction, 0.0, best);
        if (t > 0.0) best = t, seen = &light;
      }
      if (seen != nullptr) {
        *radiance = seen->radiance;
        return true;
      }
    }
    if (!hit.hit()) {
      *radiance = scene_.environment.sky_color;
      return true;
    }
    GB_CHECK(hit.material != nullptr);
    if (hit.material->kind == datasets::SurfaceKind::kDielectric) {
      *radiance = Dielectric(hit, direction, depth, weight);
      return true;
    }
    return false;
  }

  // Transmittance (RGB) of a shadow ray from `origin` along `direction` toward a light sample
  // `distance` metres away (area light `area`, or a point light when -1): 0 behind an opaque
  // surface, else over the glass on the way the product of (1 - Fresnel) and Beer absorption.
  // With RgbOptions::refracted_shadow_rays the ray is refracted at each glass interface (the
  // light's path traced backwards) and arrives only where that path still reaches the light
  // (RefractedShadowTransmittance); otherwise it goes straight through the glass.
  Eigen::Vector3d ShadowTransmittance(Eigen::Vector3d origin, const Eigen::Vector3d& direction,
                                      double distance, int area) const {
    if (options_.refracted_shadow_rays) {
      return RefractedShadowTransmittance(origin, direction, distance, area);
    }
    if constexpr (std::is_same_v<Tracer, RayScene>) {
      // All glass surfaces of the segment in one traversal instead of one per interface (the
      // same factors, in the same order along the ray).
      if (options_.max_shadow_interfaces <= RayScene::kMaxDielectricHits) {
        ShadowWalk walk{direction, Eigen::Vector3d::Ones(), 0.0};
        if (!tracer_.VisitDielectricHits(origin, direction, 0.0, distance,
                                         options_.max_shadow_interfaces, &ShadowWalk::Visit,
                                         &walk)) {
          return Eigen::Vector3d::Zero();
        }
        return walk.transmittance.maxCoeff() <= 0.0 ? Eigen::Vector3d::Zero() : walk.transmittance;
      }
    }
    Eigen::Vector3d transmittance = Eigen::Vector3d::Ones();
    for (int crossings = 0; crossings <= options_.max_shadow_interfaces; ++crossings) {
      const SurfaceHit hit = tracer_.Intersect(origin, direction, 0.0, distance);
      if (!hit.hit()) return transmittance;
      GB_CHECK(hit.material != nullptr);
      if (hit.material->kind != datasets::SurfaceKind::kDielectric) return Eigen::Vector3d::Zero();
      transmittance *= 1.0 - InterfaceReflectance(hit, direction, hit.material->ior_visible);
      if (!hit.front_face) {
        transmittance =
            transmittance.cwiseProduct(BeerLambert(hit.material->absorption_per_m, hit.t));
      }
      if (transmittance.maxCoeff() <= 0.0) return Eigen::Vector3d::Zero();
      distance -= hit.t;
      origin = OffsetRayOrigin(hit.point, hit.normal, direction, options_.ray_epsilon);
    }
    return Eigen::Vector3d::Zero();
  }

  // The shadow ray refracted through the glass on its way, interface by interface (total internal
  // reflection blocks it: the light would need a reflected path). Past the last interface its
  // direction must still reach the light: an area light's parallelogram, hit by the refracted ray
  // (the deterministic caustic path of a light of finite size, without the change of solid angle
  // the glass causes), or, for a point light, which no bent ray hits exactly, a direction within
  // RgbOptions::shadow_refraction_tolerance_deg of the light's (full transmittance up to the
  // tolerance, falling linearly to 0 at twice it): a thin pane or a thin curved wall, which deflect
  // the light by a fraction of a degree, pass it as before; lens-like parts (stems, bases, thick
  // bottoms, the rims seen edge-on by the light) send it elsewhere (the caustic a Whitted tracer
  // cannot place) and leave their shadow dark.
  Eigen::Vector3d RefractedShadowTransmittance(const Eigen::Vector3d& start,
                                               const Eigen::Vector3d& start_direction,
                                               double distance, int area) const {
    Eigen::Vector3d origin = start, direction = start_direction;
    // Where the light sample is: the point light's position, or the sample on the area light.
    const Eigen::Vector3d target = start + distance * start_direction;
    Eigen::Vector3d transmittance = Eigen::Vector3d::Ones();
    bool bent = false;
    double t_max = distance;
    for (int crossings = 0; crossings <= options_.max_shadow_interfaces; ++crossings) {
      const SurfaceHit hit = tracer_.Intersect(origin, direction, 0.0, t_max);
      if (!hit.hit()) {
        if (!bent) return transmittance;
        if (area >= 0) {
          const AreaLight& light = scene_.area_lights[static_cast<std::size_t>(area)];
          const double t = IntersectAreaLight(light, area_geometry_[static_cast<std::size_t>(area)],
                                              origin, direction, 0.0, 1e30);
          return t > 0.0 ? transmittance : Eigen::Vector3d::Zero();
        }
        const Eigen::Vector3d to_light = target - origin;
        const double length = to_light.norm();
        if (!(length > 0.0)) return transmittance;
        const double cos_angle = std::clamp(direction.dot(to_light) / length, -1.0, 1.0);
        const double angle_deg = std::acos(cos_angle) * (180.0 / std::numbers::pi);
        const double tolerance = options_.shadow_refraction_tolerance_deg;
        const double weight =
            tolerance > 0.0 ? std::clamp(2.0 - angle_deg / tolerance, 0.0, 1.0) : 0.0;
        return weight * transmittance;
      }
      GB_CHECK(hit.material != nullptr);
      if (hit.material->kind != datasets::SurfaceKind::kDielectric) return Eigen::Vector3d::Zero();
      const DielectricEvent event = AtDielectric(hit, direction, hit.material->ior_visible);
      if (event.total_internal_reflection) return Eigen::Vector3d::Zero();
      transmittance *= 1.0 - event.reflectance;
      if (!hit.front_face) {
        transmittance =
            transmittance.cwiseProduct(BeerLambert(hit.material->absorption_per_m, hit.t));
      }
      if (transmittance.maxCoeff() <= 0.0) return Eigen::Vector3d::Zero();
      origin = OffsetRayOrigin(hit.point, hit.normal, event.refracted, options_.ray_epsilon);
      direction = event.refracted;
      bent = true;
      // On to the light: as far as its sample along the new direction (its plane for an area
      // light), at least past the sample's distance so that nothing beyond it blocks.
      const double along = (target - origin).dot(direction);
      t_max = along > 0.0 ? along : (target - origin).norm();
    }
    return Eigen::Vector3d::Zero();
  }

  // First half of an opaque shading point: the ambient term, the random area-light samples (in
  // the order of the draws) and the list of shadow rays in queries_ (each with shadow = 1).
  void OpaqueSetup(const SurfaceHit& hit, const Eigen::Vector3d& direction, int depth,
                   OpaquePoint* point) {
    const datasets::Material& material = *hit.material;
    point->view = -direction;
    const Eigen::Vector3d geometric = hit.front_face ? hit.normal : Eigen::Vector3d(-hit.normal);
    point->normal = hit.front_face ? hit.shading_normal : Eigen::Vector3d(-hit.shading_normal);
    if (point->normal.dot(point->view) <= 0.0) point->normal = geometric;
    const Eigen::Vector3d& normal = point->normal;
    point->albedo = tracer_.Albedo(hit);
    point->ks = material.specular;
    point->shininess = material.shininess;
    point->phong_norm = (point->shininess + 2.0) / (2.0 * std::numbers::pi);
    point->diffuse = point->albedo / std::numbers::pi;
    point->ks_phong_norm = point->ks * point->phong_norm;
    point->whole_shininess = WholeExponent(point->shininess);
    point->radiance = point->albedo.cwiseProduct(scene_.environment.ambient);
    queries_.clear();
    int slot = 0;
    for (const PointLight& light : scene_.point_lights) {
      const int this_slot = slot++;
      Eigen::Vector3d wi = light.position - hit.point;
      const double r = wi.norm();
      if (r <= 0.0) continue;
      wi /= r;
      const double cos_x = normal.dot(wi);
      if (cos_x <= 0.0 || geometric.dot(wi) <= 0.0) continue;
      LightQuery& q = queries_.emplace_back();
      q.slot = this_slot;
      q.origin = OffsetRayOrigin(hit.point, hit.normal, wi, options_.ray_epsilon);
      q.wi = wi;
      q.r = r;
      q.scale = cos_x / (r * r);
      q.emitted = &light.intensity;
    }
    for (std::size_t l = 0; l < scene_.area_lights.size(); ++l) {
      const AreaLight& light = scene_.area_lights[l];
      const AreaLightGeometry& g = area_geometry_[l];
      const int n = g.samples;
      const int first_slot = slot;
      slot += n;
      const int columns = g.columns, rows = g.rows;
      const double area = g.area;
      if (area <= 0.0) continue;
      const Eigen::Vector3d& light_dir = g.direction;
      // Fewer rays than strata take turns over the strata by sample.
      const int wanted =
          depth > 0 ? options_.secondary_area_light_samples : options_.primary_area_light_samples;
      const int rays = wanted > 0 ? std::min(n, wanted) : n;
      for (int j = 0; j < rays; ++j) {
        const int k = rays == n ? j : static_cast<int>((static_cast<long>(sample_) * rays + j) % n);
        const double a = ((k % columns) + Uniform(kAreaU)) / columns;
        const double b = ((k / columns) + Uniform(kAreaV)) / rows;
        Eigen::Vector3d wi = light.corner + a * light.edge_u + b * light.edge_v - hit.point;
        const double r = wi.norm();
        if (r <= 0.0) continue;
        wi /= r;
        const double cos_x = normal.dot(wi);
        // Two-sided emitter: the sign convention of edge_u x edge_v does not matter.
        const double cos_l = std::abs(light_dir.dot(wi));
        if (cos_x <= 0.0 || geometric.dot(wi) <= 0.0 || cos_l <= 0.0) continue;
        LightQuery& q = queries_.emplace_back();
        q.slot = first_slot + k;
        q.area = static_cast<int>(l);
        q.origin = OffsetRayOrigin(hit.point, hit.normal, wi, options_.ray_epsilon);
        q.wi = wi;
        q.r = r;
        q.scale = cos_x * cos_l * area / (r * r * rays);
        q.emitted = &light.radiance;
      }
    }
  }

  // Second half: the lights summed in order with their shadows (queries_[i].shadow), then the
  // mirror reflection of specular materials (which may recurse and reuse queries_).
  Eigen::Vector3d OpaqueFinish(const SurfaceHit& hit, const Eigen::Vector3d& direction, int depth,
                               double weight, OpaquePoint* point) {
    const OpaquePoint& p = *point;
    // Irradiance-weighted BRDF for one light direction: Lambert plus normalised Phong (pow is only
    // evaluated where the lobe is not zero).
    auto brdf = [&](const Eigen::Vector3d& wi) -> Eigen::Vector3d {
      const double r_dot_v = std::max(0.0, Reflect(-wi, p.normal).dot(p.view));
      const double lobe = r_dot_v > 0.0 ? PowUnit(r_dot_v, p.shininess, p.whole_shininess)
                                        : std::pow(0.0, p.shininess);
      return p.diffuse + Eigen::Vector3d::Constant(p.ks_phong_norm * lobe);
    };
    Eigen::Vector3d radiance = p.radiance;
    for (const LightQuery& q : queries_) {
      if (q.shadow.maxCoeff() <= 0.0) continue;
      radiance += q.scale * brdf(q.wi).cwiseProduct(*q.emitted).cwiseProduct(q.shadow);
    }
    // Specular surfaces (metal, glaze) add a mirror reflection of weight `specular`; it does not
    // see the area lights, whose reflection the Phong term already has.
    const double ks = p.ks;
    if (hit.material->kind == datasets::SurfaceKind::kSpecular && depth < options_.max_bounces &&
        weight * ks > options_.min_weight) {
      const Eigen::Vector3d reflected = Reflect(direction, p.normal).normalized();
      radiance +=
          ks * Radiance(OffsetRayOrigin(hit.point, hit.normal, reflected, options_.ray_epsilon),
                        reflected, depth + 1, weight * ks, false);
    }
    return radiance;
  }

  std::vector<LightQuery>& queries() { return queries_; }

 private:
  double Uniform(std::uint64_t purpose) {
    // HashUniform(seed_, pixel_key_, sample_, dimension_++, purpose).
    return HashUniformAfter(hash_prefix_, static_cast<std::uint64_t>(dimension_++), purpose);
  }

  Eigen::Vector3d Dielectric(const SurfaceHit& hit, const Eigen::Vector3d& direction, int depth,
                             double weight) {
    const datasets::Material& material = *hit.material;
    const DielectricEvent event = AtDielectric(hit, direction, material.ior_visible);
    // A back-face hit ends a segment inside the glass (glass bodies stand in air).
    const Eigen::Vector3d absorbed =
        hit.front_face ? Eigen::Vector3d::Ones() : BeerLambert(material.absorption_per_m, hit.t);
    const double absorbed_max = absorbed.maxCoeff();
    Eigen::Vector3d radiance = Eigen::Vector3d::Zero();
    // The share of the weaker branch (none under total internal reflection).
    const double minor_fraction = event.total_internal_reflection
                                      ? 0.0
                                      : std::min(event.reflectance, 1.0 - event.reflectance);
    const bool split = depth < options_.split_depth ||
                       weight * minor_fraction * absorbed_max >= options_.split_min_weight;
    if (depth < options_.max_bounces && !split) {
      // One branch traced on, the stronger (RgbOptions::split_depth). The weaker one looks one
      // ray far: the sky or an area light seen there (the highlights of glass) is added exactly;
      // a surface there is not shaded, and the stronger branch carries its weight instead.
      const bool reflect = event.total_internal_reflection || event.reflectance > 0.5;
      double major_fraction = 1.0 - minor_fraction;
      if (weight * minor_fraction * absorbed_max > options_.min_weight) {
        const Eigen::Vector3d& minor = reflect ? event.refracted : event.reflected;
        const Eigen::Vector3d minor_origin =
            OffsetRayOrigin(hit.point, hit.normal, minor, options_.ray_epsilon);
        Eigen::Vector3d emitted;
        if (UnblockedEmission(minor_origin, minor, &emitted)) {
          radiance += minor_fraction * emitted;
        } else {
          major_fraction = 1.0;
        }
      }
      const Eigen::Vector3d& major = reflect ? event.reflected : event.refracted;
      const double major_weight = weight * major_fraction * absorbed_max;
      if (major_weight > options_.min_weight) {
        radiance += major_fraction *
                    Radiance(OffsetRayOrigin(hit.point, hit.normal, major, options_.ray_epsilon),
                             major, depth + 1, major_weight, true);
      }
    } else if (depth < options_.max_bounces) {
      const double reflected_weight = weight * event.reflectance * absorbed_max;
      if (reflected_weight > options_.min_weight) {
        radiance +=
            event.reflectance *
            Radiance(OffsetRayOrigin(hit.point, hit.normal, event.reflected, options_.ray_epsilon),
                     event.reflected, depth + 1, reflected_weight, true);
      }
      const double refracted_weight = weight * (1.0 - event.reflectance) * absorbed_max;
      if (!event.total_internal_reflection && refracted_weight > options_.min_weight) {
        radiance +=
            (1.0 - event.reflectance) *
            Radiance(OffsetRayOrigin(hit.point, hit.normal, event.refracted, options_.ray_epsilon),
                     event.refracted, depth + 1, refracted_weight, true);
      }
    }
    if (hit.front_face) radiance += GlassHighlight(hit, event, direction, material.ior_visible);
    return absorbed.cwiseProduct(radiance);
  }

  // Blinn-Phong lobe (energy-normalised, (e + 8) / (8 pi)) of each point light on the outside of
  // glass, weighted by the Fresnel reflectance at the half vector.
  Eigen::Vector3d GlassHighlight(const SurfaceHit& hit, const DielectricEvent& event,
                                 const Eigen::Vector3d& direction, double ior) const {
    Eigen::Vector3d radiance = Eigen::Vector3d::Zero();
    const double e = options_.dielectric_highlight_exponent;
    const Eigen::Vector3d view = -direction;
    for (const PointLight& light : scene_.point_lights) {
      Eigen::Vector3d wi = light.position - hit.point;
      const double r = wi.norm();
      if (r <= 0.0) continue;
      wi /= r;
      const double cos_l = event.normal.dot(wi);
      if (cos_l <= 0.0) continue;
      const Eigen::Vector3d half = (wi + view).normalized();
      const double cos_h = std::max(0.0, event.normal.dot(half));
      if (!(cos_h > 0.0)) continue;  // pow(0, e >= 1) = 0: no lobe
      const double lobe = (e + 8.0) / (8.0 * std::numbers::pi) * std::pow(cos_h, e);
      if (lobe * light.intensity.maxCoeff() / (r * r) < 1e-6) continue;
      const double fresnel = FresnelDielectric(std::clamp(wi.dot(half), 0.0, 1.0), 1.0, ior);
      const Eigen::Vector3d shadow = ShadowTransmittance(
          OffsetRayOrigin(hit.point, hit.normal, wi, options_.ray_epsilon), wi, r, -1);
      radiance += fresnel * lobe * cos_l / (r * r) * light.intensity.cwiseProduct(shadow);
    }
    return radiance;
  }

  const Tracer& tracer_;
  const Scene& scene_;
  const std::vector<AreaLightGeometry>& area_geometry_;  // of scene_.area_lights
  const RgbOptions& options_;
  std::uint64_t seed_;
  std::uint64_t pixel_key_;
  int sample_;
  std::uint64_t hash_prefix_;  // HashPrefix(seed_, pixel_key_, sample_)
  std::vector<LightQuery>& queries_;
  int dimension_ = 0;
};

// Shadow-ray slots of a scene (LightQuery::slot): one per point light and area-light sample.
int NumLightSlots(const Scene& scene) {
  int slots = static_cast<int>(scene.point_lights.size());
  for (const AreaLight& light : scene.area_lights) slots += std::max(1, light.samples);
  return slots;
}

// The random numbers of sample s of a pixel: HashUniform(seed, pixel_key, s, ...), whose first
// mixes are this prefix (shared by the jitter and by the sample's Whitted draws).
std::uint64_t SamplePrefix(std::uint64_t seed, std::uint64_t pixel_key, int s) {
  return HashPrefix(seed, pixel_key, static_cast<std::uint64_t>(s));
}

// The camera-ray direction of sample s of pixel (x, y): jittered in its cell of the grid;
// `prefix` is SamplePrefix(seed, pixel_key, s).
Eigen::Vector3d SampleDirection(const CameraIntrinsics& camera, const Rigid3d& world_from_cam,
                                std::uint64_t prefix, int x, int y, int s, int spp, int grid) {
  // Samples spread over the grid's cells (all of them when spp is a square), jittered in each.
  const int cell = static_cast<int>(static_cast<long>(s) * grid * grid / spp);
  // HashUniform(seed, pixel_key, s, 0, kJitterX) and kJitterY.
  const double jx = ((cell % grid) + HashUniformAfter(prefix, 0, kJitterX)) / grid;
  const double jy = ((cell / grid) + HashUniformAfter(prefix, 0, kJitterY)) / grid;
  return CameraRayDirection(camera, world_from_cam, x - 0.5 + jx, y - 0.5 + jy);
}

// EncodeRgb of one pixel: `in` its linear BGR value.
cv::Vec3b EncodePixel(const cv::Vec3f& in, const RgbOptions& options, std::uint64_t seed,
                      std::uint64_t pixel_key) {
  cv::Vec3b out;
  for (int c = 0; c < 3; ++c) {
    double value = LinearToSrgb(options.exposure * in[c]);
    if (options.noise) value += options.noise_sigma * HashGaussian(seed, pixel_key, c, 0, kNoise);
    out[c] = static_cast<unsigned char>(std::clamp(std::lround(255.0 * value), 0L, 255L));
  }
  return out;
}

void ThrowIfInvalid(const RgbOptions& options, const CameraIntrinsics& camera) {
  std::string error;
  if (!options.IsValid(&error)) throw Error("RgbOptions", error);
  if (!camera.IsValid(&error)) throw Error("RenderRgb: scene.sensor.camera", error);
}

}  // namespace

bool RgbOptions::IsValid(std::string* error) const {
  std::ostringstream message;
  if (samples_per_pixel < 1) {
    message << "samples_per_pixel must be >= 1 (got " << samples_per_pixel << ")";
  } else if (max_bounces < 0) {
    message << "max_bounces must be >= 0 (got " << max_bounces << ")";
  } else if (!(min_weight >= 0.0 && min_weight < 1.0)) {
    message << "min_weight must lie in [0, 1) (got " << min_weight << ")";
  } else if (!(dielectric_highlight_exponent >= 1.0)) {
    message << "dielectric_highlight_exponent must be >= 1 (got " << dielectric_highlight_exponent
            << ")";
  } else if (!(exposure > 0.0)) {
    message << "exposure must be > 0 (got " << exposure << ")";
  } else if (!(noise_sigma >= 0.0)) {
    message << "noise_sigma must be >= 0 (got " << noise_sigma << ")";
  } else if (!(ray_epsilon > 0.0 && ray_epsilon < 1e-2)) {
    message << "ray_epsilon must lie in (0, 0.01) m (got " << ray_epsilon << ")";
  } else if (max_shadow_interfaces < 0) {
    message << "max_shadow_interfaces must be >= 0 (got " << max_shadow_interfaces << ")";
  } else if (!(shadow_refraction_tolerance_deg >= 0.0 && shadow_refraction_tolerance_deg <= 90.0)) {
    message << "shadow_refraction_tolerance_deg must lie in [0, 90] (got "
            << shadow_refraction_tolerance_deg << ")";
  } else if (split_depth < 0) {
    message << "split_depth must be >= 0 (got " << split_depth << ")";
  } else if (!(split_min_weight >= 0.0)) {
    message << "split_min_weight must be >= 0 (got " << split_min_weight << ")";
  } else if (secondary_area_light_samples < 0) {
    message << "secondary_area_light_samples must be >= 0 (got " << secondary_area_light_samples
            << ")";
  } else if (!(adaptive_threshold >= 0.0 && adaptive_threshold <= 255.0)) {
    message << "adaptive_threshold must lie in [0, 255] levels (got " << adaptive_threshold << ")";
  } else if (primary_area_light_samples < 0) {
    message << "primary_area_light_samples must be >= 0 (got " << primary_area_light_samples << ")";
  } else {
    return true;
  }
  if (error != nullptr) *error = message.str();
  return false;
}

Eigen::Vector3d TraceRadiance(const RayTracer& tracer, const Scene& scene,
                              const RgbOptions& options, const Eigen::Vector3d& origin,
                              const Eigen::Vector3d& direction, std::uint64_t seed,
                              std::uint64_t pixel_key, int sample) {
  std::vector<LightQuery> queries;
  const std::vector<AreaLightGeometry> area_geometry = AreaLightGeometries(scene);
  Whitted<RayTracer> whitted(tracer, scene, area_geometry, options, seed, pixel_key, sample,
                             SamplePrefix(seed, pixel_key, sample), &queries);
  return whitted.Radiance(origin, direction, 0, 1.0, true);
}

cv::Mat RenderRgbLinear(const RayTracer& tracer, const Scene& scene, const RgbOptions& options,
                        std::uint64_t seed) {
  const CameraIntrinsics& camera = scene.sensor.camera;
  ThrowIfInvalid(options, camera);
  cv::Mat image(camera.height, camera.width, CV_32FC3, cv::Scalar::all(0.0));
  const int spp = options.samples_per_pixel;
  const int grid = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(spp))));
  const Eigen::Vector3d origin = scene.world_from_cam.translation;
  const std::vector<AreaLightGeometry> area_geometry = AreaLightGeometries(scene);
  datasets::ParallelForRanges(0, camera.height, [&](int rows_begin, int rows_end) {
    internal::ScopedFlushToZero ftz;
    std::vector<LightQuery> queries;
    for (int y = rows_begin; y < rows_end; ++y) {
      cv::Vec3f* row = image.ptr<cv::Vec3f>(y);
      for (int x = 0; x < camera.width; ++x) {
        const std::uint64_t pixel_key = static_cast<std::uint64_t>(y) * camera.width + x;
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        for (int s = 0; s < spp; ++s) {
          const std::uint64_t prefix = SamplePrefix(seed, pixel_key, s);
          const Eigen::Vector3d direction =
              SampleDirection(camera, scene.world_from_cam, prefix, x, y, s, spp, grid);
          Whitted<RayTracer> whitted(tracer, scene, area_geometry, options, seed, pixel_key, s,
                                     prefix, &queries);
          sum += whitted.Radiance(origin, direction, 0, 1.0, true);
        }
        sum /= spp;
        row[x] = cv::Vec3f(static_cast<float>(sum.z()), static_cast<float>(sum.y()),
                           static_cast<float>(sum.x()));
      }
    }
  });
  return image;
}

namespace {

// The scratch of one tiling task of the Embree path and the tracing of one pixel sample of a 4x4
// block of pixels: the camera rays as one rtcIntersect16 packet, the shadow rays of their opaque
// hits as one rtcOccluded16 packet per light sample.
class BlockTracer {
 public:
  BlockTracer(const RayScene& rays, const RgbOptions& options, std::uint64_t seed,
              const std::vector<AreaLightGeometry>& area_geometry)
      : rays_(rays),
        scene_(rays.scene()),
        options_(options),
        seed_(seed),
        area_geometry_(area_geometry),
        spp_(options.samples_per_pixel),
        grid_(static_cast<int>(std::ceil(std::sqrt(static_cast<double>(spp_))))),
        slots_(NumLightSlots(scene_)),
        query_of_slot_(static_cast<std::size_t>(16 * slots_)) {
    for (int i = 0; i < 16; ++i) origins_[i] = scene_.world_from_cam.translation;
  }

  // Sample s of the pixels (px + i % 4, py + i / 4) with active[i] (inside the image): their
  // radiance in radiance[i]; hits() then holds their camera rays' hits.
  void Sample(int px, int py, int s, const bool active[16], Eigen::Vector3d radiance[16]) {
    const CameraIntrinsics& camera = scene_.sensor.camera;
    const int width = camera.width;
    // Camera rays of the 4x4 block, one packet.
    for (int i = 0; i < 16; ++i) {
      valid_[i] = active[i];
      if (valid_[i]) {
        const int x = px + i % 4, y = py + i / 4;
        prefixes_[i] = SamplePrefix(seed_, static_cast<std::uint64_t>(y) * width + x, s);
        directions_[i] =
            SampleDirection(camera, scene_.world_from_cam, prefixes_[i], x, y, s, spp_, grid_);
      }
    }
    rays_.Intersect16(origins_, directions_, valid_, hits_, options_.coherent_camera_packets);
    // Everything but opaque surfaces per ray; opaque ones list their shadow rays.
    std::fill(query_of_slot_.begin(), query_of_slot_.end(), -1);
    for (int i = 0; i < 16; ++i) {
      opaque_[i] = false;
      if (!valid_[i]) continue;
      const std::uint64_t pixel_key = static_cast<std::uint64_t>(py + i / 4) * width + (px + i % 4);
      whitted_[i].emplace(rays_, scene_, area_geometry_, options_, seed_, pixel_key, s,
                          prefixes_[i], &queries_[i]);
      if (whitted_[i]->ShadeUnlessOpaque(hits_[i], origins_[i], directions_[i], 0, 1.0, true,
                                         &radiance[i])) {
        continue;
      }
      opaque_[i] = true;
      whitted_[i]->OpaqueSetup(hits_[i], directions_[i], 0, &points_[i]);
      for (std::size_t q = 0; q < queries_[i].size(); ++q) {
        query_of_slot_[static_cast<std::size_t>(queries_[i][q].slot * 16 + i)] =
            static_cast<int>(q);
      }
    }
    // Shadow rays slot by slot (one light sample for all 16 points: coherent packets); only the
    // blocked ones walk through glass one hit at a time, exactly as
    // Whitted::ShadowTransmittance, whose first step this test is.
    for (int slot = 0; slot < slots_; ++slot) {
      const int* of = &query_of_slot_[static_cast<std::size_t>(slot * 16)];
      bool any = false;
      for (int i = 0; i < 16; ++i) {
        shadow_valid_[i] = of[i] >= 0;
        if (!shadow_valid_[i]) continue;
        any = true;
        const LightQuery& q = queries_[i][static_cast<std::size_t>(of[i])];
        shadow_origins_[i] = q.origin;
        shadow_dirs_[i] = q.wi;
        shadow_t_[i] = q.r;
      }
      if (!any) continue;
      rays_.Occluded16(shadow_origins_, shadow_dirs_, shadow_t_, shadow_valid_, occluded_);
      for (int i = 0; i < 16; ++i) {
        if (!occluded_[i]) continue;
        LightQuery& q = queries_[i][static_cast<std::size_t>(of[i])];
        q.shadow = whitted_[i]->ShadowTransmittance(q.origin, q.wi, q.r, q.area);
      }
    }
    for (int i = 0; i < 16; ++i) {
      if (opaque_[i]) {
        radiance[i] = whitted_[i]->OpaqueFinish(hits_[i], directions_[i], 0, 1.0, &points_[i]);
      }
    }
  }

  const SurfaceHit* hits() const { return hits_; }

 private:
  const RayScene& rays_;
  const Scene& scene_;
  const RgbOptions& options_;
  std::uint64_t seed_;
  const std::vector<AreaLightGeometry>& area_geometry_;
  int spp_, grid_, slots_;
  // Reused for every packet.
  std::vector<LightQuery> queries_[16];
  std::vector<int> query_of_slot_;
  Eigen::Vector3d origins_[16], directions_[16];
  Eigen::Vector3d shadow_origins_[16], shadow_dirs_[16];
  double shadow_t_[16];
  std::uint64_t prefixes_[16];  // SamplePrefix of each ray's sample
  bool valid_[16], opaque_[16], shadow_valid_[16], occluded_[16];
  SurfaceHit hits_[16];
  OpaquePoint points_[16];
  std::optional<Whitted<RayScene>> whitted_[16];  // the sample of each ray of the packet
};

// What the camera ray of a pixel's sample 0 hit, for the edge test of adaptive sampling: -3
// nothing, -2 table, -1 wall, else the object instance.
std::int32_t SurfaceCode(const SurfaceHit& hit) {
  switch (hit.kind) {
    case HitKind::kNone:
      return -3;
    case HitKind::kTable:
      return -2;
    case HitKind::kWall:
      return -1;
    case HitKind::kObject:
      return hit.instance;
  }
  return -3;
}

// The 4x4 blocks of the image in 16x16 tiles, in parallel: `body(tracer, px, py)` once per block,
// `tracer` the BlockTracer of its task.
template <class Body>
void ForEachBlock(const RayScene& rays, const RgbOptions& options, std::uint64_t seed,
                  const std::vector<AreaLightGeometry>& area_geometry, const Body& body) {
  const CameraIntrinsics& camera = rays.scene().sensor.camera;
  const int width = camera.width, height = camera.height;
  const int tiles_x = (width + kTile - 1) / kTile, tiles_y = (height + kTile - 1) / kTile;
  datasets::ParallelFor(0, tiles_x * tiles_y, [&](int tile) {
    internal::ScopedFlushToZero ftz;
    BlockTracer tracer(rays, options, seed, area_geometry);
    const int tx = (tile % tiles_x) * kTile, ty = (tile / tiles_x) * kTile;
    for (int py = ty; py < std::min(ty + kTile, height); py += 4) {
      for (int px = tx; px < std::min(tx + kTile, width); px += 4) body(tracer, px, py);
    }
  });
}

// The Embree path of RenderRgbLinear; `store(x, y, linear_bgr)` receives each pixel's value once
// (from any thread).
template <class Store>
void TraceRgb(const RayScene& rays, const RgbOptions& options, std::uint64_t seed,
              const Store& store, RgbStats* stats) {
  const Scene& scene = rays.scene();
  const CameraIntrinsics& camera = scene.sensor.camera;
  const int width = camera.width, height = camera.height;
  const int spp = options.samples_per_pixel;
  const std::vector<AreaLightGeometry> area_geometry = AreaLightGeometries(scene);
  auto store_block = [&](int px, int py, const Eigen::Vector3d sums[16], const int samples[16]) {
    for (int i = 0; i < 16; ++i) {
      if (samples[i] == 0) continue;
      const Eigen::Vector3d sum = sums[i] / samples[i];
      store(px + i % 4, py + i / 4,
            cv::Vec3f(static_cast<float>(sum.z()), static_cast<float>(sum.y()),
                      static_cast<float>(sum.x())));
    }
  };
  auto inside = [&](int px, int py, bool valid[16]) {
    for (int i = 0; i < 16; ++i) valid[i] = px + i % 4 < width && py + i / 4 < height;
  };
  const std::int64_t pixels = static_cast<std::int64_t>(width) * height;
  if (!options.adaptive || spp == 1) {
    ForEachBlock(rays, options, seed, area_geometry, [&](BlockTracer& t, int px, int py) {
      bool valid[16];
      inside(px, py, valid);
      Eigen::Vector3d sums[16], radiance[16];
      int samples[16];
      for (int i = 0; i < 16; ++i)
        sums[i] = Eigen::Vector3d::Zero(), samples[i] = valid[i] ? spp : 0;
      for (int s = 0; s < spp; ++s) {
        t.Sample(px, py, s, valid, radiance);
        for (int i = 0; i < 16; ++i) {
          if (valid[i]) sums[i] += radiance[i];
        }
      }
      store_block(px, py, sums, samples);
    });
    if (stats != nullptr) *stats = RgbStats{pixels, pixels * spp, pixels, cv::Mat()};
    return;
  }
  // Adaptive: sample 0 of every pixel, what its camera ray hit and its encoded value.
  const auto index = [&](int x, int y) { return static_cast<std::size_t>(y) * width + x; };
  std::vector<Eigen::Vector3d> first(static_cast<std::size_t>(pixels));
  std::vector<cv::Vec3f> encoded(static_cast<std::size_t>(pixels));
  std::vector<std::int32_t> surface(static_cast<std::size_t>(pixels));
  ForEachBlock(rays, options, seed, area_geometry, [&](BlockTracer& t, int px, int py) {
    bool valid[16];
    inside(px, py, valid);
    Eigen::Vector3d radiance[16];
    t.Sample(px, py, 0, valid, radiance);
    for (int i = 0; i < 16; ++i) {
      if (!valid[i]) continue;
      const std::size_t p = index(px + i % 4, py + i / 4);
      first[p] = radiance[i];
      surface[p] = SurfaceCode(t.hits()[i]);
      for (int c = 0; c < 3; ++c) {
        encoded[p][c] = static_cast<float>(
            255.0 * LinearToSrgb(std::clamp(options.exposure * radiance[i][c], 0.0, 1.0)));
      }
    }
  });
  // Which pixels take the other samples (a pure function of the first pass: any thread count
  // decides the same).
  std::vector<std::uint8_t> refine(static_cast<std::size_t>(pixels));
  const float threshold = static_cast<float>(options.adaptive_threshold);
  datasets::ParallelForRanges(0, height, [&](int rows_begin, int rows_end) {
    for (int y = rows_begin; y < rows_end; ++y) {
      for (int x = 0; x < width; ++x) {
        const std::size_t p = index(x, y);
        float contrast = 0.0f;
        bool edge = false;
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            const int nx = x + dx, ny = y + dy;
            if (nx < 0 || ny < 0 || nx >= width || ny >= height) continue;
            const std::size_t q = index(nx, ny);
            edge = edge || surface[q] != surface[p];
            for (int c = 0; c < 3; ++c) {
              contrast = std::max(contrast, std::abs(encoded[q][c] - encoded[p][c]));
            }
          }
        }
        refine[p] = threshold <= 0.0f || edge || contrast >= threshold;
      }
    }
  });
  std::atomic<std::int64_t> refined{0};
  ForEachBlock(rays, options, seed, area_geometry, [&](BlockTracer& t, int px, int py) {
    bool valid[16], active[16];
    inside(px, py, valid);
    Eigen::Vector3d sums[16], radiance[16];
    int samples[16];
    bool any = false;
    int count = 0;
    for (int i = 0; i < 16; ++i) {
      sums[i] = Eigen::Vector3d::Zero();
      samples[i] = 0;
      active[i] = false;
      if (!valid[i]) continue;
      const std::size_t p = index(px + i % 4, py + i / 4);
      // The same additions, in the same order, as the non-adaptive sum.
      sums[i] += first[p];
      active[i] = refine[p] != 0;
      samples[i] = active[i] ? spp : 1;
      any = any || active[i];
      count += active[i];
    }
    if (any) {
      for (int s = 1; s < spp; ++s) {
        t.Sample(px, py, s, active, radiance);
        for (int i = 0; i < 16; ++i) {
          if (active[i]) sums[i] += radiance[i];
        }
      }
      refined.fetch_add(count, std::memory_order_relaxed);
    }
    store_block(px, py, sums, samples);
  });
  if (stats != nullptr) {
    *stats = RgbStats{pixels, pixels + refined.load() * (spp - 1), refined.load(),
                      cv::Mat(height, width, CV_8UC1, refine.data()).clone()};
  }
}

}  // namespace

cv::Mat RenderRgbLinear(const RayScene& rays, const RgbOptions& options, std::uint64_t seed,
                        RgbStats* stats) {
  const CameraIntrinsics& camera = rays.scene().sensor.camera;
  ThrowIfInvalid(options, camera);
  cv::Mat image(camera.height, camera.width, CV_32FC3, cv::Scalar::all(0.0));
  TraceRgb(
      rays, options, seed,
      [&](int x, int y, const cv::Vec3f& linear) { image.at<cv::Vec3f>(y, x) = linear; }, stats);
  return image;
}

cv::Mat EncodeRgb(const cv::Mat& linear_bgr, const RgbOptions& options, std::uint64_t seed) {
  if (linear_bgr.type() != CV_32FC3) {
    throw Error("EncodeRgb", "the linear image must be CV_32FC3 (got type " +
                                 std::to_string(linear_bgr.type()) + ")");
  }
  std::string error;
  if (!options.IsValid(&error)) throw Error("RgbOptions", error);
  cv::Mat out(linear_bgr.rows, linear_bgr.cols, CV_8UC3);
  datasets::ParallelForRanges(0, linear_bgr.rows, [&](int rows_begin, int rows_end) {
    for (int y = rows_begin; y < rows_end; ++y) {
      const cv::Vec3f* in = linear_bgr.ptr<cv::Vec3f>(y);
      cv::Vec3b* row = out.ptr<cv::Vec3b>(y);
      for (int x = 0; x < linear_bgr.cols; ++x) {
        const std::uint64_t pixel_key = static_cast<std::uint64_t>(y) * linear_bgr.cols + x;
        row[x] = EncodePixel(in[x], options, seed, pixel_key);
      }
    }
  });
  return out;
}

cv::Mat RenderRgb(const RayTracer& tracer, const Scene& scene, const RgbOptions& options,
                  std::uint64_t seed) {
  return EncodeRgb(RenderRgbLinear(tracer, scene, options, seed), options, seed);
}

cv::Mat RenderRgb(const RayScene& rays, const RgbOptions& options, std::uint64_t seed,
                  RgbStats* stats) {
  // EncodeRgb(RenderRgbLinear(rays, ...)) pixel by pixel as the tiles finish, without the linear
  // image (3.7 MB a VGA frame to allocate, page in and read back).
  const CameraIntrinsics& camera = rays.scene().sensor.camera;
  ThrowIfInvalid(options, camera);
  cv::Mat out(camera.height, camera.width, CV_8UC3);  // every pixel stored once
  const auto width = static_cast<std::uint64_t>(camera.width);
  TraceRgb(
      rays, options, seed,
      [&](int x, int y, const cv::Vec3f& linear) {
        out.at<cv::Vec3b>(y, x) =
            EncodePixel(linear, options, seed, static_cast<std::uint64_t>(y) * width + x);
      },
      stats);
  return out;
}

}  // namespace glassbench::sim
