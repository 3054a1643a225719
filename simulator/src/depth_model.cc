#include "glassbench/simulator/depth_model.h"
#include "glassbench/datasets/ground_truth.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>
#include <utility>

#include <Eigen/Dense>
#include <opencv2/core.hpp>

#include "glassbench/datasets/error.h"
#include "glassbench/datasets/frame.h"
#include "glassbench/datasets/parallel.h"
#include "glassbench/simulator/random.h"
#include "threading.h"

namespace glassbench::sim {
namespace {

using datasets::DepthFailReason;
using datasets::SurfaceKind;

constexpr std::uint64_t kDepthNoise = 0x6465707468ULL;  // "depth"

bool IsDielectric(const SurfaceHit& hit) {
  return hit.material != nullptr && hit.material->kind == SurfaceKind::kDielectric;
}

bool SameSurface(const SurfaceHit& a, const SurfaceHit& b) {
  return a.kind == b.kind && a.instance == b.instance && a.material == b.material;
}

// The dominant path (step 1); `record` false skips the interface lists (the solver's probes do not
// need them, and they are the only allocations of a path). The lists keep the capacity `path`
// had, and get some only at a path's first interface: most camera rays meet no glass, and a probe
// path reused for the next probe allocates nothing.
void TracePath(const RayTracer& tracer, const Eigen::Vector3d& origin,
               const Eigen::Vector3d& direction, int max_interfaces, double ray_epsilon,
               bool record, DominantPath& path) {
  std::vector<Eigen::Vector3d> points = std::move(path.interface_points);
  std::vector<Eigen::Vector3d> normals = std::move(path.interface_normals);
  points.clear();
  normals.clear();
  path = DominantPath{};
  path.interface_points = std::move(points);
  path.interface_normals = std::move(normals);
  Eigen::Vector3d o = origin, d = direction;
  for (;;) {
    const SurfaceHit hit = tracer.Intersect(o, d, 0.0, 1e30);
    if (path.interfaces == 0 && !path.first.hit()) path.first = hit;
    if (!hit.hit()) return;
    GB_CHECK(hit.material != nullptr);
    path.length += hit.t;
    if (!IsDielectric(hit)) {
      path.reached_surface = true;
      path.end = hit;
      path.end_direction = d;
      return;
    }
    if (path.interfaces == max_interfaces) {
      path.too_many_interfaces = true;
      return;
    }
    const DielectricEvent event = AtDielectric(hit, d, hit.material->ior_ir);
    if (!hit.front_face)
      path.transmittance *= BeerLambert(hit.material->ir_absorption_per_m, hit.t);
    path.transmittance *= event.total_internal_reflection ? 1.0 : 1.0 - event.reflectance;
    ++path.interfaces;
    if (record) {
      if (path.interface_points.capacity() == 0) {
        path.interface_points.reserve(static_cast<std::size_t>(std::min(max_interfaces, 8)));
        path.interface_normals.reserve(static_cast<std::size_t>(std::min(max_interfaces, 8)));
      }
      path.interface_points.push_back(hit.point);
      path.interface_normals.push_back(event.normal);
    }
    d = event.refracted;  // the reflected direction under TIR
    o = OffsetRayOrigin(hit.point, hit.normal, d, ray_epsilon);
  }
}

// The rectified pair: the camera and the second viewpoint (projector or right imager) at C + b
// x_cam.
struct Rig {
  CameraIntrinsics camera;
  Rigid3d world_from_cam;
  Rigid3d world_from_second;
  double focal = 0.0;
  double baseline = 0.0;

  // Pinhole projection into the second view (no glass); nullopt behind it.
  std::optional<Eigen::Vector2d> ProjectSecond(const Eigen::Vector3d& p_in_world) const {
    const Eigen::Vector3d p =
        world_from_second.rotation.transpose() * (p_in_world - world_from_second.translation);
    if (p.z() <= 1e-9) return std::nullopt;
    return camera.Project(p);
  }
};

// How the second viewpoint sees P (step 2 of depth_model.h).
struct SecondView {
  bool sees = false;
  bool through_glass = false;                     // its path to P crosses glass
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();   // image coordinate in the second view
  Eigen::Vector3d end = Eigen::Vector3d::Zero();  // where its path ends (P within the tolerance)
  double transmittance = 1.0;                     // IR losses along its path
  double cos_incidence = 0.0;                     // at P, of the arriving projector light
  double length = 0.0;                            // metres along its path
};

SecondView SolveSecondView(const RayTracer& tracer, const Rig& rig, const DominantPath& camera_path,
                           const DepthSensorOptions& sensor, const DepthModelOptions& options) {
  SecondView view;
  const SurfaceHit& p_hit = camera_path.end;
  const Eigen::Vector3d& p = p_hit.point;
  const Eigen::Vector3d c2 = rig.world_from_second.translation;
  const Eigen::Vector3d n_front = FacingNormal(p_hit, camera_path.end_direction);
  const std::optional<Eigen::Vector2d> target = rig.ProjectSecond(p);
  if (!target) return view;

  const Eigen::Vector3d to_c2 = c2 - p;
  const double distance = to_c2.norm();
  const Eigen::Vector3d l = to_c2 / distance;
  const Eigen::Vector3d start = OffsetRayOrigin(p, p_hit.normal, l, options.ray_epsilon);
  // Most segments are free: the cheaper occlusion ray first, the closest hit only when blocked.
  const bool blocked = tracer.Occluded(start, l, 0.0, distance);
  const SurfaceHit blocker = blocked ? tracer.Intersect(start, l, 0.0, distance) : SurfaceHit{};
  if (!blocker.hit()) {
    // Straight line of sight: the usual two-ray test (BlenSor, render_kinect).
    view.cos_incidence = n_front.dot(l);
    if (view.cos_incidence <= 0.0) return view;  // P faces away from the projector
    view.sees = true;
    view.uv = *target;
    view.end = p;
    view.length = distance;
    return view;
  }
  if (!IsDielectric(blocker)) return view;
  view.through_glass = true;

  // Through glass: find the second view's image point whose refracted path ends at P. Broyden's
  // method from the identity (glass mostly shifts the image without magnifying it), with a
  // finite-difference Jacobian whenever a step fails to reduce the residual: one trace per step
  // instead of Newton's three.
  struct Probe {
    Eigen::Vector2d residual = Eigen::Vector2d::Zero();
    DominantPath path;
  };
  auto trace = [&](const Eigen::Vector2d& uv, Probe& probe) -> bool {
    const Eigen::Vector3d direction =
        CameraRayDirection(rig.camera, rig.world_from_second, uv.x(), uv.y());
    TracePath(tracer, c2, direction, sensor.max_glass_interfaces, options.ray_epsilon, false,
              probe.path);
    if (!probe.path.reached_surface) return false;
    const std::optional<Eigen::Vector2d> seen = rig.ProjectSecond(probe.path.end.point);
    if (!seen) return false;
    probe.residual = *seen - *target;
    return true;
  };
  const double h = options.solve_step_px;
  auto finite_difference = [&](const Eigen::Vector2d& uv, const Probe& at,
                               Eigen::Matrix2d& jacobian) -> bool {
    Probe along;
    if (!trace(uv + Eigen::Vector2d(h, 0.0), along)) return false;
    jacobian.col(0) = (along.residual - at.residual) / h;
    if (!trace(uv + Eigen::Vector2d(0.0, h), along)) return false;
    jacobian.col(1) = (along.residual - at.residual) / h;
    return true;
  };
  Eigen::Vector2d uv = *target;
  Probe at, next;
  if (!trace(uv, at)) return view;
  Eigen::Matrix2d jacobian = Eigen::Matrix2d::Identity();
  bool fresh = false;  // the Jacobian is a finite difference at uv
  for (int iteration = 0;; ++iteration) {
    if (at.residual.norm() < options.solve_tolerance_px) {
      const DominantPath& path = at.path;
      if (!SameSurface(path.end, p_hit) ||
          (path.end.point - p).norm() > options.match_tolerance * distance) {
        return view;  // another surface on the same line of sight: P is in its shadow
      }
      view.cos_incidence = n_front.dot(-path.end_direction);
      if (view.cos_incidence <= 0.0) return view;
      view.sees = true;
      view.uv = uv;
      view.end = path.end.point;
      view.transmittance = path.transmittance;
      view.length = path.length;
      return view;
    }
    if (iteration == options.max_solve_iterations) return view;
    if (std::abs(jacobian.determinant()) < 1e-8) {
      if (fresh || !finite_difference(uv, at, jacobian)) return view;
      fresh = true;
      if (std::abs(jacobian.determinant()) < 1e-8) return view;
    }
    Eigen::Vector2d step = jacobian.inverse() * at.residual;
    // Damp wild steps (a path that switches surfaces has a meaningless Jacobian).
    const double max_step = 50.0;
    if (step.norm() > max_step) step *= max_step / step.norm();
    const bool traced = trace(uv - step, next);
    if (!traced || next.residual.norm() >= at.residual.norm()) {
      if (fresh) {
        if (!traced) return view;
      } else {
        // The Broyden estimate misled: retry from uv with the true Jacobian.
        if (!finite_difference(uv, at, jacobian)) return view;
        fresh = true;
        continue;
      }
    }
    // Broyden's rank-one update along the step taken.
    const Eigen::Vector2d dx = -step;
    const Eigen::Vector2d dr = next.residual - at.residual;
    jacobian += (dr - jacobian * dx) * dx.transpose() / dx.squaredNorm();
    fresh = false;
    uv -= step;
    std::swap(at, next);
  }
}

// Per-pixel result of the geometric pass.
struct PixelRecord {
  DepthFailReason reason = DepthFailReason::kNoSurface;
  bool has_disparity = false;  // the second view sees P (the band rule looks at these)
  double disparity = 0.0;      // noise-free, px
  double theta = 0.0;          // camera incidence at P, rad
  float ir = 0.0f;
};

// The cosine between the projector's mirror reflection on the first surface and the way back to
// the camera, when that surface is glass or specular and lit by the projector; -2 otherwise.
double MirrorCosAtFirstHit(const RayTracer& tracer, const DominantPath& path,
                           const Eigen::Vector3d& camera_direction, const Eigen::Vector3d& light,
                           double below, double epsilon) {
  const SurfaceHit& first = path.first;
  if (!first.hit() || first.material == nullptr) return -2.0;
  const SurfaceKind kind = first.material->kind;
  if (kind != SurfaceKind::kDielectric && kind != SurfaceKind::kSpecular) return -2.0;
  const Eigen::Vector3d n = FacingNormal(first, camera_direction);
  Eigen::Vector3d l = light - first.point;
  const double distance = l.norm();
  l /= distance;
  if (n.dot(l) <= 0.0) return -2.0;
  const Eigen::Vector3d mirror = Reflect(-l, n);
  const double cosine = mirror.dot(-camera_direction);
  if (cosine <= below) return -2.0;  // too far from the camera for any rule: skip the shadow ray
  if (tracer.Occluded(OffsetRayOrigin(first.point, first.normal, l, epsilon), l, 0.0, distance))
    return -2.0;
  return cosine;
}

constexpr std::uint64_t kScatterSpots = 0x73706f7473ULL;  // "spots"

// Whether the glass surface point `hit` lies in a scattering spot. The spots are balls of diameter
// scatter_spot_size fixed in the object frame (so they stay on the object from frame to frame):
// every cubic cell of that size holds one with probability scatter_coverage, centred at a hashed
// point of the cell; hashed on (instance, obj_id, cell), no per-frame seed.
bool InScatterSpot(const Scene& scene, const SurfaceHit& hit, const DepthSensorOptions& sensor) {
  if (sensor.scatter_coverage <= 0.0 || hit.kind != HitKind::kObject || hit.instance < 0 ||
      hit.instance >= static_cast<int>(scene.objects.size()))
    return false;
  const PlacedObject& object = scene.objects[static_cast<std::size_t>(hit.instance)];
  const Eigen::Vector3d p = object.world_from_obj.rotation.transpose() *
                            (hit.point - object.world_from_obj.translation) /
                            sensor.scatter_spot_size;
  const std::uint64_t key = HashValues({kScatterSpots, static_cast<std::uint64_t>(hit.instance),
                                        static_cast<std::uint64_t>(object.obj_id)});
  const Eigen::Vector3d base(std::floor(p.x()), std::floor(p.y()), std::floor(p.z()));
  for (int dz = -1; dz <= 1; ++dz) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const Eigen::Vector3d cell = base + Eigen::Vector3d(dx, dy, dz);
        const std::uint64_t c =
            HashValues({key, static_cast<std::uint64_t>(static_cast<std::int64_t>(cell.x())),
                        static_cast<std::uint64_t>(static_cast<std::int64_t>(cell.y())),
                        static_cast<std::uint64_t>(static_cast<std::int64_t>(cell.z()))});
        if (ToUnit(c) >= sensor.scatter_coverage) continue;
        const Eigen::Vector3d centre =
            cell + Eigen::Vector3d(ToUnit(HashValues({c, 1})), ToUnit(HashValues({c, 2})),
                                   ToUnit(HashValues({c, 3})));
        if ((p - centre).squaredNorm() <= 0.25) return true;  // radius: half the cell
      }
    }
  }
  return false;
}

// How the camera's path through glass moves under a step of probe_px along x and along y of the
// image: probe rays a fraction of a pixel away (the pattern distortion behind glass).
struct CameraProbes {
  bool topology_changed = false;   // a probe crossed a glass edge or changed the path's topology
  double stretch[2] = {1.0, 1.0};  // footprint on P's surface per step, over the same without glass
  Eigen::Vector3d step[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};  // end moves, m/px
  double first_curvature = 0.0;  // 1/m: the first interface's normal curvature of larger size
};

CameraProbes ProbeCameraPath(const RayTracer& tracer, const Rig& rig, const DominantPath& path,
                             double u, double v, const DepthSensorOptions& sensor,
                             const DepthModelOptions& options) {
  CameraProbes probes;
  const Eigen::Vector3d direction = CameraRayDirection(rig.camera, rig.world_from_cam, u, v);
  const Eigen::Vector3d origin = rig.world_from_cam.translation;
  const double offsets[2][2] = {{options.probe_px, 0.0}, {0.0, options.probe_px}};
  DominantPath probe;
  for (int k = 0; k < 2; ++k) {
    const Eigen::Vector3d probe_direction =
        CameraRayDirection(rig.camera, rig.world_from_cam, u + offsets[k][0], v + offsets[k][1]);
    TracePath(tracer, origin, probe_direction, sensor.max_glass_interfaces, options.ray_epsilon,
              true, probe);
    if (!probe.reached_surface || probe.interfaces != path.interfaces ||
        !SameSurface(probe.end, path.end)) {
      probes.topology_changed = true;  // the window straddles a glass edge
      return probes;
    }
    if (path.interfaces > 0) {
      // Normal curvature of the first interface along the probe's step, signed: > 0 where it
      // bulges toward the camera (its normal faces the camera and turns along the step).
      const Eigen::Vector3d dx = probe.interface_points[0] - path.interface_points[0];
      const double dx2 = dx.squaredNorm();
      if (dx2 > 1e-24) {
        const double curvature =
            (probe.interface_normals[0] - path.interface_normals[0]).dot(dx) / dx2;
        if (std::abs(curvature) > std::abs(probes.first_curvature))
          probes.first_curvature = curvature;
      }
    }
    probes.step[k] = (probe.end.point - path.end.point) / options.probe_px;
    const Eigen::Vector3d& l = path.end_direction;
    Eigen::Vector3d moved = probe.end.point - path.end.point;
    moved -= moved.dot(l) * l;
    Eigen::Vector3d turned = probe_direction - direction;
    turned -= turned.dot(direction) * direction;
    const double expected = turned.norm() * path.length;
    if (expected > 0.0) probes.stretch[k] = moved.norm() / expected;
  }
  return probes;
}

bool Stretched(const CameraProbes& probes, const DepthModelOptions& options) {
  for (const double stretch : probes.stretch) {
    if (stretch > options.max_pattern_stretch || stretch < 1.0 / options.max_pattern_stretch)
      return true;
  }
  return false;
}

// An orthonormal basis of the plane through P with normal n.
struct TangentPlane {
  Eigen::Vector3d e1, e2;
  explicit TangentPlane(const Eigen::Vector3d& n) {
    const Eigen::Vector3d helper =
        std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    e1 = n.cross(helper).normalized();
    e2 = n.cross(e1);
  }
  Eigen::Vector2d Coordinates(const Eigen::Vector3d& w) const {
    return Eigen::Vector2d(w.dot(e1), w.dot(e2));
  }
};

// The pinhole projection's Jacobian (image px per metre along e1, e2) of a view at `p`.
Eigen::Matrix2d ProjectionJacobian(const CameraIntrinsics& camera, const Rigid3d& world_from_view,
                                   const TangentPlane& plane, const Eigen::Vector3d& p) {
  const Eigen::Matrix3d rt = world_from_view.rotation.transpose();
  const Eigen::Vector3d q = rt * (p - world_from_view.translation);
  Eigen::Matrix2d jacobian;
  const Eigen::Vector3d axes[2] = {plane.e1, plane.e2};
  for (int k = 0; k < 2; ++k) {
    const Eigen::Vector3d dq = rt * axes[k];
    jacobian(0, k) = camera.fx * (dq.x() * q.z() - q.x() * dq.z()) / (q.z() * q.z());
    jacobian(1, k) = camera.fy * (dq.y() * q.z() - q.y() * dq.z()) / (q.z() * q.z());
  }
  return jacobian;
}

double LargestSingularValue(const Eigen::Matrix2d& m) {
  const double s = 0.5 * m.squaredNorm();
  const double det = m.determinant();
  return std::sqrt(s + std::sqrt(std::max(s * s - det * det, 0.0)));
}

// Left-right consistency of the pattern (active stereo: left and right windows; structured light:
// the camera's window and the projector's pattern). Each view's window lands on P's surface
// through its own path; glass makes the two footprints differ (lensing, in one view only near the
// glass's edges). The correspondence map W (second-view px per camera px) is compared with the
// one without glass, W0 (a pinhole pair looking at the same plane): the misalignment it causes at
// the border of the correlation window, window_px / 2 from its centre, in px. Infinite when a
// probe of the second view leaves P's surface (its window straddles a glass edge).
double WindowWarpPx(const RayTracer& tracer, const Rig& rig, const DominantPath& path,
                    const CameraProbes& probes, const SecondView& second,
                    const DepthSensorOptions& sensor, const DepthModelOptions& options) {
  const Eigen::Vector3d& p = path.end.point;
  const TangentPlane plane(FacingNormal(path.end, path.end_direction));
  const Eigen::Matrix2d m_cam = ProjectionJacobian(rig.camera, rig.world_from_cam, plane, p);
  const Eigen::Matrix2d m_second = ProjectionJacobian(rig.camera, rig.world_from_second, plane, p);
  if (std::abs(m_cam.determinant()) < 1e-12 || std::abs(m_second.determinant()) < 1e-12)
    return 0.0;                                // seen edge-on: the grazing-angle rule's business
  Eigen::Matrix2d foot_cam = m_cam.inverse();  // metres on the plane per camera px
  if (path.interfaces > 0) {
    foot_cam.col(0) = plane.Coordinates(probes.step[0]);
    foot_cam.col(1) = plane.Coordinates(probes.step[1]);
  }
  Eigen::Matrix2d foot_second = m_second.inverse();
  if (second.through_glass) {
    const Eigen::Vector3d c2 = rig.world_from_second.translation;
    const double offsets[2][2] = {{options.probe_px, 0.0}, {0.0, options.probe_px}};
    DominantPath probe;
    for (int k = 0; k < 2; ++k) {
      const Eigen::Vector3d direction =
          CameraRayDirection(rig.camera, rig.world_from_second, second.uv.x() + offsets[k][0],
                             second.uv.y() + offsets[k][1]);
      TracePath(tracer, c2, direction, sensor.max_glass_interfaces, options.ray_epsilon, false,
                probe);
      if (!probe.reached_surface || !SameSurface(probe.end, path.end))
        return std::numeric_limits<double>::infinity();
      foot_second.col(k) = plane.Coordinates((probe.end.point - second.end) / options.probe_px);
    }
  }
  if (std::abs(foot_second.determinant()) < 1e-18) return std::numeric_limits<double>::infinity();
  const Eigen::Matrix2d warp = foot_second.inverse() * foot_cam;
  const Eigen::Matrix2d without_glass = m_second * m_cam.inverse();
  return 0.5 * sensor.window_px * LargestSingularValue(warp - without_glass);
}

// The disparity gap, px, between the glass's own image and the background seen through it. A
// curved glass surface is not invisible to the sensor: it mirrors its lit surroundings and the
// projector's dots (Fresnel, 4 % per interface at normal incidence, tens of per cent toward its
// silhouette) into a virtual image within half its radius of curvature behind it (a convex
// mirror's focal length), so nearly at its own disparity, while the pattern seen through it has
// the background's. A flat pane's mirror image lies as far behind it as what it mirrors: its gap is
// never positive here.
double LayerGapPx(const Rig& rig, const DominantPath& path, const CameraProbes& probes,
                  const Eigen::Vector3d& direction, double u, double background_disparity) {
  if (probes.first_curvature == 0.0) return 0.0;
  // Convex: a virtual image half the radius behind the surface; concave: a real one half the
  // radius in front of it (both for surroundings far compared with the radius).
  const Eigen::Vector3d layer = path.first.point + (0.5 / probes.first_curvature) * direction;
  const std::optional<Eigen::Vector2d> seen = rig.ProjectSecond(layer);
  if (!seen) return 0.0;
  return (u - seen->x()) - background_disparity;
}

// The decorrelation rules of a path through glass (either view's): the second view's match leaves
// the row, the camera's window straddles a glass edge or is stretched, the two views' windows warp
// apart, or the background lies too far behind the glass's own image.
bool PatternLost(const RayTracer& tracer, const Rig& rig, const DominantPath& path,
                 const SecondView& second, double u, double v, double disparity,
                 const DepthSensorOptions& sensor, const DepthModelOptions& options) {
  if (std::abs(second.uv.y() - v) > options.max_vertical_disparity_px) return true;
  CameraProbes probes;
  if (path.interfaces > 0) {
    probes = ProbeCameraPath(tracer, rig, path, u, v, sensor, options);
    if (probes.topology_changed || Stretched(probes, options)) return true;
  }
  if (WindowWarpPx(tracer, rig, path, probes, second, sensor, options) > sensor.max_window_warp_px)
    return true;
  if (path.interfaces > 0 && IsDielectric(path.first)) {
    const Eigen::Vector3d direction = CameraRayDirection(rig.camera, rig.world_from_cam, u, v);
    if (LayerGapPx(rig, path, probes, direction, u, disparity) > sensor.max_layer_gap_px)
      return true;
  }
  return false;
}

// What the sensor makes of the surface P at the end of the camera's dominant path (steps 2-4).
PixelRecord BackgroundPass(const RayTracer& tracer, const Rig& rig, const DominantPath& path,
                           double u, double v, const DepthSensorOptions& sensor,
                           const DepthModelOptions& options) {
  PixelRecord record;
  if (path.too_many_interfaces) {
    record.reason = DepthFailReason::kDecorrelation;
    return record;
  }
  if (!path.reached_surface) return record;  // escaped through glass: kNoSurface

  const SecondView second = SolveSecondView(tracer, rig, path, sensor, options);
  if (!second.sees) {
    record.reason = DepthFailReason::kProjectorShadow;
    return record;
  }
  if (sensor.kind == DepthSensorKind::kActiveStereo &&
      (second.uv.x() < -0.5 || second.uv.x() > rig.camera.width - 0.5 || second.uv.y() < -0.5 ||
       second.uv.y() > rig.camera.height - 0.5)) {
    record.reason = DepthFailReason::kProjectorShadow;  // outside the right imager's field of view
    return record;
  }
  const double ir_albedo = tracer.IrAlbedo(path.end);
  const double signal = ir_albedo * path.transmittance * second.transmittance *
                        second.cos_incidence / (second.length * second.length);
  record.ir = static_cast<float>(signal);
  record.has_disparity = true;
  record.disparity = u - second.uv.x();
  const Eigen::Vector3d n = FacingNormal(path.end, path.end_direction);
  record.theta = std::acos(std::clamp(n.dot(-path.end_direction), -1.0, 1.0));

  if (record.theta > sensor.max_incidence_deg * std::numbers::pi / 180.0) {
    record.reason = DepthFailReason::kGrazingAngle;
  } else if ((path.interfaces > 0 || second.through_glass) &&
             PatternLost(tracer, rig, path, second, u, v, record.disparity, sensor, options)) {
    record.reason = DepthFailReason::kDecorrelation;
  } else if (signal < sensor.min_ir_signal) {
    record.reason = DepthFailReason::kWeakSignal;
  } else {
    record.reason = DepthFailReason::kValid;
  }
  return record;
}

// Step 4b, the surface return: the sensor measures the first glass surface itself (a straight
// line of sight to the second view, facing it, inside its image, not grazing). `signal` is the
// surface pattern's strength; false when the surface cannot be measured.
bool SurfaceReturn(const RayTracer& tracer, const Rig& rig, const SurfaceHit& first,
                   const Eigen::Vector3d& direction, double u, const DepthSensorOptions& sensor,
                   const DepthModelOptions& options, PixelRecord& record) {
  const Eigen::Vector3d n = FacingNormal(first, direction);
  const double theta = std::acos(std::clamp(n.dot(-direction), -1.0, 1.0));
  if (theta > sensor.max_incidence_deg * std::numbers::pi / 180.0) return false;
  const Eigen::Vector3d c2 = rig.world_from_second.translation;
  Eigen::Vector3d l = c2 - first.point;
  const double distance = l.norm();
  l /= distance;
  if (n.dot(l) <= 0.0) return false;
  const std::optional<Eigen::Vector2d> uv2 = rig.ProjectSecond(first.point);
  if (!uv2) return false;
  if (sensor.kind == DepthSensorKind::kActiveStereo &&
      (uv2->x() < -0.5 || uv2->x() > rig.camera.width - 0.5))
    return false;
  if (tracer.Occluded(OffsetRayOrigin(first.point, first.normal, l, options.ray_epsilon), l, 0.0,
                      distance))
    return false;
  record.reason = DepthFailReason::kValid;
  record.has_disparity = true;
  record.disparity = u - uv2->x();
  record.theta = theta;
  return true;
}

PixelRecord GeometricPass(const RayTracer& tracer, const Rig& rig, const Scene& scene, int x, int y,
                          const DepthSensorOptions& sensor, const DepthModelOptions& options) {
  const double u = x, v = y;
  const Eigen::Vector3d origin = rig.world_from_cam.translation;
  const Eigen::Vector3d direction = CameraRayDirection(rig.camera, rig.world_from_cam, u, v);
  DominantPath path;
  TracePath(tracer, origin, direction, sensor.max_glass_interfaces, options.ray_epsilon, true,
            path);
  if (!path.first.hit()) return PixelRecord{};  // kNoSurface
  const Eigen::Vector3d light = rig.world_from_second.translation;
  const double lobe = std::min(sensor.surface_return_cos, sensor.glint_cos);
  const double mirror =
      MirrorCosAtFirstHit(tracer, path, direction, light, lobe, options.ray_epsilon);
  if (mirror > sensor.glint_cos) {
    PixelRecord record;
    record.reason = DepthFailReason::kSpecularGlint;
    record.ir = static_cast<float>(options.glint_ir);
    return record;
  }
  PixelRecord record = BackgroundPass(tracer, rig, path, u, v, sensor, options);
  if (!IsDielectric(path.first)) return record;
  if (mirror > lobe) {
    // The unsaturated flank of the highlight outshines any pattern seen through the glass.
    PixelRecord surface = record;
    if (SurfaceReturn(tracer, rig, path.first, direction, u, sensor, options, surface)) {
      surface.ir = static_cast<float>(options.glint_ir);
      return surface;
    }
    return record;
  }
  if (!InScatterSpot(scene, path.first, sensor)) return record;
  // A scattering spot: its own pattern, lit straight by the projector, against the background's.
  Eigen::Vector3d l = light - path.first.point;
  const double r2 = l.squaredNorm();
  l /= std::sqrt(r2);
  const double cos_light = FacingNormal(path.first, direction).dot(l);
  const double spot_signal = sensor.scatter_albedo * std::max(cos_light, 0.0) / r2;
  const bool background_lost = record.reason != DepthFailReason::kValid;
  if (spot_signal < sensor.min_ir_signal ||
      (!background_lost && spot_signal < static_cast<double>(record.ir)))
    return record;
  PixelRecord surface = record;
  if (!SurfaceReturn(tracer, rig, path.first, direction, u, sensor, options, surface))
    return record;
  surface.ir = std::max(record.ir, static_cast<float>(spot_signal));
  return surface;
}

// The first glass surface the camera ray at (u, v) hits (step 4c): its instance (-1 when the first
// hit is no object glass), point and normal facing the camera, world frame.
struct ReliefSample {
  int instance = -1;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
};

ReliefSample SampleRelief(const RayTracer& tracer, const Rig& rig, double u, double v) {
  ReliefSample sample;
  const Eigen::Vector3d origin = rig.world_from_cam.translation;
  const Eigen::Vector3d direction = CameraRayDirection(rig.camera, rig.world_from_cam, u, v);
  const SurfaceHit first = tracer.Intersect(origin, direction, 0.0, 1e30);
  if (!first.hit() || !IsDielectric(first) || first.kind != HitKind::kObject) return sample;
  sample.instance = first.instance;
  sample.point = first.point;
  sample.normal = FacingNormal(first, direction);
  return sample;
}

// The relief's scatter of the first-hit normals over the window of `centre` (the samples of its
// instance, at least `min_samples` of them; else 0): the RMS, in radians, of what is left of the
// normals after the best affine fit n(p) = a + B (x, y, h), with (x, y, h) the window points'
// offsets from the centre along its tangent plane and its normal. Any wall of constant curvature
// (plane, cylinder, sphere: n = (p - centre of curvature) / R) fits exactly, whatever its radius
// and however obliquely it is seen; what is left is relief at the window's own scale (threads,
// rings, rounded rims, a sharp change of curvature), seen at the pixels' sampling.
double NormalScatter(const std::vector<ReliefSample>& samples, int width, int height, int x, int y,
                     int half, int min_samples) {
  const ReliefSample& centre = samples[static_cast<std::size_t>(y) * width + x];
  const TangentPlane plane(centre.normal);
  // Least squares by normal equations, accumulated in one pass (no allocation per pixel).
  Eigen::Matrix4d ata = Eigen::Matrix4d::Zero();
  Eigen::Matrix<double, 4, 3> atb = Eigen::Matrix<double, 4, 3>::Zero();
  double btb = 0.0;
  int count = 0;
  for (int wy = std::max(0, y - half); wy <= std::min(height - 1, y + half); ++wy) {
    for (int wx = std::max(0, x - half); wx <= std::min(width - 1, x + half); ++wx) {
      const ReliefSample& s = samples[static_cast<std::size_t>(wy) * width + wx];
      if (s.instance != centre.instance) continue;
      const Eigen::Vector3d dp = s.point - centre.point;
      const Eigen::Vector4d a(1.0, dp.dot(plane.e1), dp.dot(plane.e2), dp.dot(centre.normal));
      ata += a * a.transpose();
      atb += a * s.normal.transpose();
      btb += s.normal.squaredNorm();
      ++count;
    }
  }
  if (count < min_samples) return 0.0;
  // Columns scaled to unit norm, with a small ridge: a plane's h column is zero, a window across
  // a thin rim nearly so.
  Eigen::Vector4d scale;
  for (int k = 0; k < 4; ++k) scale[k] = ata(k, k) > 1e-30 ? 1.0 / std::sqrt(ata(k, k)) : 0.0;
  const Eigen::Matrix4d scaled = scale.asDiagonal() * ata * scale.asDiagonal();
  const Eigen::Matrix<double, 4, 3> rhs = scale.asDiagonal() * atb;
  const Eigen::Matrix<double, 4, 3> fit =
      (scaled + 1e-9 * Eigen::Matrix4d::Identity()).ldlt().solve(rhs);
  const double residual =
      btb - 2.0 * (fit.transpose() * rhs).trace() + (fit.transpose() * scaled * fit).trace();
  return std::sqrt(std::max(residual, 0.0) / count);
}

// Step 4c: surface returns where the window holds moulded relief. Reads `samples`, writes only the
// records of qualifying pixels (deterministic whatever the threads).
void MeasureRelief(const RayTracer& tracer, const Rig& rig,
                   const std::vector<ReliefSample>& samples, int width, int height,
                   const DepthSensorOptions& sensor, const DepthModelOptions& options,
                   std::vector<PixelRecord>& records) {
  const int half = sensor.window_px / 2;
  datasets::ParallelForRanges(0, height, [&](int rows_begin, int rows_end) {
    internal::ScopedFlushToZero ftz;
    for (int y = rows_begin; y < rows_end; ++y) {
      for (int x = 0; x < width; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * width + x;
        if (samples[i].instance < 0 || records[i].reason == DepthFailReason::kSpecularGlint)
          continue;
        const int window = (std::min(height - 1, y + half) - std::max(0, y - half) + 1) *
                           (std::min(width - 1, x + half) - std::max(0, x - half) + 1);
        const int min_samples =
            static_cast<int>(std::ceil(options.relief_min_fraction * window - 1e-9));
        if (NormalScatter(samples, width, height, x, y, half, std::max(min_samples, 5)) <
            options.relief_min_normal_scatter)
          continue;
        const Eigen::Vector3d direction = CameraRayDirection(rig.camera, rig.world_from_cam, x, y);
        const SurfaceHit first =
            tracer.Intersect(rig.world_from_cam.translation, direction, 0.0, 1e30);
        PixelRecord surface = records[i];
        if (SurfaceReturn(tracer, rig, first, direction, x, sensor, options, surface))
          records[i] = surface;
      }
    }
  });
}

// Half a correlation window lost beside disparity jumps (step 4, kOcclusionBand).
void MarkOcclusionBands(std::vector<PixelRecord>& records, int width, int height, int half,
                        double jump_px) {
  std::vector<unsigned char> band(records.size(), 0);
  auto mark = [&](int x, int y) {
    if (x >= 0 && x < width && y >= 0 && y < height)
      band[static_cast<std::size_t>(y) * width + x] = 1;
  };
  for (int y = 0; y < height; ++y) {
    const PixelRecord* row = &records[static_cast<std::size_t>(y) * width];
    // Consecutive pixels with a disparity, bridging runs of projector shadow between them.
    int previous = -1;
    for (int x = 0; x < width; ++x) {
      if (row[x].has_disparity) {
        if (previous >= 0 && std::abs(row[x].disparity - row[previous].disparity) > jump_px) {
          for (int k = 0; k < half; ++k)
            mark(previous - k, y);  // the side away from the projector (-x)
        }
        previous = x;
      } else if (row[x].reason != DepthFailReason::kProjectorShadow) {
        previous = -1;
      }
    }
  }
  for (int x = 0; x < width; ++x) {
    for (int y = 0; y + 1 < height; ++y) {
      const PixelRecord& a = records[static_cast<std::size_t>(y) * width + x];
      const PixelRecord& b = records[static_cast<std::size_t>(y + 1) * width + x];
      if (!a.has_disparity || !b.has_disparity || std::abs(a.disparity - b.disparity) <= jump_px)
        continue;
      if (a.disparity < b.disparity) {
        for (int k = 0; k < half; ++k) mark(x, y - k);  // a is the farther surface
      } else {
        for (int k = 0; k < half; ++k) mark(x, y + 1 + k);
      }
    }
  }
  for (std::size_t i = 0; i < records.size(); ++i) {
    if (band[i] && records[i].reason == DepthFailReason::kValid)
      records[i].reason = DepthFailReason::kOcclusionBand;
  }
}

void ThrowIfInvalid(const DepthSensorOptions& sensor, const CameraIntrinsics& camera,
                    const DepthModelOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw Error("DepthModelOptions", error);
  if (!camera.IsValid(&error)) throw Error("RenderSensorDepth: scene.sensor.camera", error);
  std::ostringstream what;
  if (!(sensor.baseline > 0.0)) {
    what << "baseline must be > 0 m (got " << sensor.baseline << ")";
  } else if (!(sensor.subpixel > 0.0)) {
    what << "subpixel must be > 0 px (got " << sensor.subpixel << ")";
  } else if (!(sensor.z_min >= 0.0 && sensor.z_max > sensor.z_min)) {
    what << "z_min, z_max must satisfy 0 <= z_min < z_max (got " << sensor.z_min << ", "
         << sensor.z_max << ")";
  } else if (sensor.window_px < 1) {
    what << "window_px must be >= 1 (got " << sensor.window_px << ")";
  } else if (!(sensor.noise_subpixel_rms >= 0.0)) {
    what << "noise_subpixel_rms must be >= 0 px (got " << sensor.noise_subpixel_rms << ")";
  } else if (!(sensor.max_incidence_deg > 0.0 && sensor.max_incidence_deg <= 90.0)) {
    what << "max_incidence_deg must lie in (0, 90] (got " << sensor.max_incidence_deg << ")";
  } else if (!(sensor.glint_cos > -1.0 && sensor.glint_cos <= 1.0)) {
    what << "glint_cos must lie in (-1, 1] (got " << sensor.glint_cos << ")";
  } else if (!(sensor.max_window_warp_px > 0.0)) {
    what << "max_window_warp_px must be > 0 px (got " << sensor.max_window_warp_px << ")";
  } else if (!(sensor.max_layer_gap_px > 0.0)) {
    what << "max_layer_gap_px must be > 0 px (got " << sensor.max_layer_gap_px << ")";
  } else if (sensor.max_glass_interfaces < 0) {
    what << "max_glass_interfaces must be >= 0 (got " << sensor.max_glass_interfaces << ")";
  } else if (!(sensor.surface_return_cos > -1.0 && sensor.surface_return_cos <= 1.0)) {
    what << "surface_return_cos must lie in (-1, 1] (got " << sensor.surface_return_cos << ")";
  } else if (!(sensor.scatter_coverage >= 0.0 && sensor.scatter_coverage <= 1.0)) {
    what << "scatter_coverage must lie in [0, 1] (got " << sensor.scatter_coverage << ")";
  } else if (!(sensor.scatter_albedo >= 0.0 && sensor.scatter_albedo <= 1.0)) {
    what << "scatter_albedo must lie in [0, 1] (got " << sensor.scatter_albedo << ")";
  } else if (!(sensor.scatter_spot_size > 0.0)) {
    what << "scatter_spot_size must be > 0 m (got " << sensor.scatter_spot_size << ")";
  } else {
    return;
  }
  throw Error("DepthSensorOptions", what.str());
}

}  // namespace

struct DepthWorkspace::Buffers {
  std::vector<PixelRecord> records;
  std::vector<ReliefSample> samples;
};

DepthWorkspace::DepthWorkspace() : buffers_(std::make_unique<Buffers>()) {}
DepthWorkspace::~DepthWorkspace() = default;

bool DepthModelOptions::IsValid(std::string* error) const {
  std::ostringstream message;
  if (!(jump_px > 0.0)) {
    message << "jump_px must be > 0 (got " << jump_px << ")";
  } else if (max_solve_iterations < 1) {
    message << "max_solve_iterations must be >= 1 (got " << max_solve_iterations << ")";
  } else if (!(solve_tolerance_px > 0.0)) {
    message << "solve_tolerance_px must be > 0 (got " << solve_tolerance_px << ")";
  } else if (!(solve_step_px > 0.0 && solve_step_px < 1.0)) {
    message << "solve_step_px must lie in (0, 1) (got " << solve_step_px << ")";
  } else if (!(match_tolerance > 0.0)) {
    message << "match_tolerance must be > 0 (got " << match_tolerance << ")";
  } else if (!(probe_px > 0.0 && probe_px <= 2.0)) {
    message << "probe_px must lie in (0, 2] (got " << probe_px << ")";
  } else if (!(max_pattern_stretch > 1.0)) {
    message << "max_pattern_stretch must be > 1 (got " << max_pattern_stretch << ")";
  } else if (!(max_vertical_disparity_px > 0.0)) {
    message << "max_vertical_disparity_px must be > 0 (got " << max_vertical_disparity_px << ")";
  } else if (!(nguyen_angle_deg >= 0.0 && nguyen_angle_deg < 90.0)) {
    message << "nguyen_angle_deg must lie in [0, 90) (got " << nguyen_angle_deg << ")";
  } else if (!(glint_ir >= 0.0)) {
    message << "glint_ir must be >= 0 (got " << glint_ir << ")";
  } else if (!(ray_epsilon > 0.0 && ray_epsilon < 1e-2)) {
    message << "ray_epsilon must lie in (0, 0.01) m (got " << ray_epsilon << ")";
  } else if (!(relief_min_normal_scatter >= 0.0)) {
    message << "relief_min_normal_scatter must be >= 0 rad (got " << relief_min_normal_scatter
            << ")";
  } else if (!(relief_min_fraction > 0.0 && relief_min_fraction <= 1.0)) {
    message << "relief_min_fraction must lie in (0, 1] (got " << relief_min_fraction << ")";
  } else {
    return true;
  }
  if (error != nullptr) *error = message.str();
  return false;
}

DominantPath TraceDominantPath(const RayTracer& tracer, const Eigen::Vector3d& origin,
                               const Eigen::Vector3d& direction, int max_interfaces,
                               double ray_epsilon) {
  DominantPath path;
  TracePath(tracer, origin, direction, max_interfaces, ray_epsilon, true, path);
  return path;
}

SecondViewOfPath SolveSecondViewOfPath(const RayTracer& tracer, const CameraIntrinsics& camera,
                                       const Rigid3d& world_from_cam,
                                       const Rigid3d& world_from_second, const DominantPath& path,
                                       const DepthSensorOptions& sensor,
                                       const DepthModelOptions& options) {
  SecondViewOfPath out;
  if (!path.reached_surface) return out;
  Rig rig;
  rig.camera = camera;
  rig.world_from_cam = world_from_cam;
  rig.world_from_second = world_from_second;
  rig.focal = camera.fx;
  rig.baseline = (world_from_second.translation - world_from_cam.translation).norm();
  const SecondView view = SolveSecondView(tracer, rig, path, sensor, options);
  out.sees = view.sees;
  out.through_glass = view.through_glass;
  out.uv = view.uv;
  out.transmittance = view.transmittance;
  out.cos_incidence = view.cos_incidence;
  out.length = view.length;
  return out;
}

double KinectAxialSigma(double z, double theta, double angle_threshold) {
  double sigma = 0.0012 + 0.0019 * (z - 0.4) * (z - 0.4);
  if (theta > angle_threshold) {
    const double rest = std::max(std::numbers::pi / 2.0 - theta, 1e-3);
    sigma += 0.0001 / std::sqrt(z) * theta * theta / (rest * rest);
  }
  return sigma;
}

double DepthQuantisationStep(double z, double focal_px, double baseline, double subpixel) {
  return z * z * subpixel / (focal_px * baseline);
}

double QuantiseDepth(double z, double focal_px, double baseline, double subpixel) {
  if (!(z > 0.0)) return 0.0;
  const double fb = focal_px * baseline;
  const double d = std::round(fb / z / subpixel) * subpixel;
  return d > 0.0 ? fb / d : 0.0;
}

SensorDepthImages RenderSensorDepth(const RayTracer& tracer, const Scene& scene, std::uint64_t seed,
                                    const DepthModelOptions& options, DepthWorkspace* workspace) {
  const DepthSensorOptions& sensor = scene.sensor.depth;
  const CameraIntrinsics& camera = scene.sensor.camera;
  ThrowIfInvalid(sensor, camera, options);
  Rig rig;
  rig.camera = camera;
  rig.world_from_cam = scene.world_from_cam;
  rig.world_from_second = scene.world_from_cam;
  rig.world_from_second.translation += sensor.baseline * scene.world_from_cam.rotation.col(0);
  rig.focal = camera.fx;
  rig.baseline = sensor.baseline;
  const int width = camera.width, height = camera.height;

  std::optional<DepthWorkspace> temporary;
  if (workspace == nullptr) workspace = &temporary.emplace();
  // Every record is assigned by the geometric pass, every relief sample by its pass: what a
  // previous frame left in the workspace is never read.
  std::vector<PixelRecord>& records = workspace->buffers().records;
  records.resize(static_cast<std::size_t>(width) * height);
  datasets::ParallelForRanges(0, height, [&](int rows_begin, int rows_end) {
    internal::ScopedFlushToZero ftz;
    for (int y = rows_begin; y < rows_end; ++y) {
      for (int x = 0; x < width; ++x) {
        records[static_cast<std::size_t>(y) * width + x] =
            GeometricPass(tracer, rig, scene, x, y, sensor, options);
      }
    }
  });
  if (sensor.kind == DepthSensorKind::kActiveStereo && options.relief_min_normal_scatter > 0.0) {
    std::vector<ReliefSample>& samples = workspace->buffers().samples;
    samples.resize(records.size());
    datasets::ParallelForRanges(0, height, [&](int rows_begin, int rows_end) {
      internal::ScopedFlushToZero ftz;
      for (int y = rows_begin; y < rows_end; ++y) {
        for (int x = 0; x < width; ++x)
          samples[static_cast<std::size_t>(y) * width + x] = SampleRelief(tracer, rig, x, y);
      }
    });
    MeasureRelief(tracer, rig, samples, width, height, sensor, options, records);
  }
  MarkOcclusionBands(records, width, height, sensor.OcclusionBandPx(), options.jump_px);

  SensorDepthImages images;
  images.depth = cv::Mat(height, width, CV_32FC1, cv::Scalar(0.0));
  images.fail_reason = cv::Mat(height, width, CV_8UC1, cv::Scalar(0));
  images.ir = cv::Mat(height, width, CV_32FC1, cv::Scalar(0.0));
  images.disparity = cv::Mat(height, width, CV_32FC1, cv::Scalar(0.0));
  const double fb = rig.focal * rig.baseline;
  const double nguyen_angle = options.nguyen_angle_deg * std::numbers::pi / 180.0;
  datasets::ParallelForRanges(0, height, [&](int rows_begin, int rows_end) {
    internal::ScopedFlushToZero ftz;
    for (int y = rows_begin; y < rows_end; ++y) {
      for (int x = 0; x < width; ++x) {
        PixelRecord& record = records[static_cast<std::size_t>(y) * width + x];
        images.ir.at<float>(y, x) = record.ir;
        if (record.has_disparity)
          images.disparity.at<float>(y, x) = static_cast<float>(record.disparity);
        if (record.reason == DepthFailReason::kValid) {
          double d = record.disparity;
          if (sensor.noise && d > 0.0) {
            const double z = fb / d;
            const double sigma_d =
                sensor.kind == DepthSensorKind::kStructuredLight
                    ? KinectAxialSigma(z, record.theta, nguyen_angle) * fb / (z * z)
                    : sensor.noise_subpixel_rms;
            const std::uint64_t pixel_key = static_cast<std::uint64_t>(y) * width + x;
            d += sigma_d * HashGaussian(seed, pixel_key, 0, 0, kDepthNoise);
          }
          d = std::round(d / sensor.subpixel) * sensor.subpixel;
          const double z = d > 0.0 ? fb / d : 0.0;
          if (!(z >= sensor.z_min && z <= sensor.z_max)) {
            record.reason = DepthFailReason::kOutOfRange;
          } else {
            images.depth.at<float>(y, x) = static_cast<float>(z);
          }
        }
        images.fail_reason.at<unsigned char>(y, x) = static_cast<unsigned char>(record.reason);
      }
    }
  });
  return images;
}

}  // namespace glassbench::sim
