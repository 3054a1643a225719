#pragma once
// The ray-tracing layer of the simulator: one Embree BVH per object model (built once), instanced
// per placement, plus the table and the optional back wall. Embree stays out of this header
// (STYLE.md, after Mitsuba's accel_embree.h): RayScene owns it behind a pointer to an
// implementation.
//
// Frames: rays and hits are in the world frame (metres). Normals are geometric normals of the
// closed meshes, pointing out of the solid, never flipped toward the ray; `front_face` tells from
// which side a ray came.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "glassbench/datasets/object_model.h"
#include "glassbench/datasets/rigid.h"
#include "glassbench/simulator/scene.h"

namespace glassbench::sim {

// What a ray hit.
enum class HitKind : std::int8_t { kNone = -1, kObject = 0, kTable = 1, kWall = 2 };

// The material of the table and the wall: diffuse with a faint Phong lobe, the albedo (and IR
// albedo) from the texture's colour (the texture modulates it per point).
datasets::Material SurfaceMaterial(const std::string& name, const SurfaceTexture& texture);

struct SurfaceHit {
  HitKind kind = HitKind::kNone;
  double t = 0.0;  // ray parameter (ray directions are unit: metres)
  Eigen::Vector3d point = Eigen::Vector3d::Zero();    // world
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // world, unit, out of the solid (geometric)
  Eigen::Vector3d shading_normal =
      Eigen::Vector3d::UnitZ();                  // interpolated vertex normal, out of the solid
  bool front_face = true;                        // dot(direction, normal) < 0
  int instance = -1;                             // index into Scene::objects for kObject
  int primitive = -1;                            // triangle index of the model mesh
  const datasets::Material* material = nullptr;  // never null when kind != kNone
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();  // texture coordinates ([0,1] for objects)

  bool hit() const { return kind != HitKind::kNone; }
};

// The normal of a hit on the side a ray of `direction` arrives from: the shading normal when it
// agrees with the geometric one (what the sensor's projector and cameras see of a surface).
inline Eigen::Vector3d FacingNormal(const SurfaceHit& hit, const Eigen::Vector3d& direction) {
  const Eigen::Vector3d geometric =
      hit.normal.dot(direction) < 0.0 ? hit.normal : Eigen::Vector3d(-hit.normal);
  const Eigen::Vector3d shading = hit.shading_normal.dot(geometric) > 0.0
                                      ? hit.shading_normal
                                      : Eigen::Vector3d(-hit.shading_normal);
  return shading.dot(direction) < 0.0 ? shading : geometric;
}

struct RayOptions {
  // Embree ISA selection ("" = Embree's default; "avx2" is faster than AVX-512 on this EPYC for
  // incoherent rays, see LIBRARIES.md). Passed to rtcNewDevice as "isa=...".
  std::string isa;
  int threads = 0;  // 0 = all cores (rtcNewDevice "threads=N" caps every TBB pool of the process)
};

class RayScene {
 public:
  // Builds one BVH per model (by obj_id). The models must outlive the RayScene.
  RayScene(const std::vector<datasets::ObjectModel>& models, const RayOptions& options = {});
  ~RayScene();
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;

  // Sets the instances (objects), the table and the wall of `scene` and commits. Throws Error for
  // an object whose obj_id has no model.
  void SetScene(const Scene& scene);

  // Closest hit along origin + t * direction (direction unit) with t in (t_min, t_max).
  SurfaceHit Intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                       double t_min = 1e-6, double t_max = 1e30) const;
  // True when anything lies along the ray with t in (t_min, t_max).
  bool Occluded(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_min,
                double t_max) const;
  // 16 coherent rays at once (rtcIntersect16): the primary pass. `valid[i]` false skips ray i.
  // `coherent`: Embree's coherent intersect context (RTC_INTERSECT_CONTEXT_FLAG_COHERENT), faster
  // for camera rays that share their origin; a ray along a shared edge may hit the other triangle.
  void Intersect16(const Eigen::Vector3d origins[16], const Eigen::Vector3d directions[16],
                   const bool valid[16], SurfaceHit hits[16], bool coherent = false) const;

  const Scene& scene() const;
  const datasets::ObjectModel& ModelOfInstance(int instance) const;

  // ---- additions of the scene/ground-truth work (the declarations above are stable) ----
  // Table and wall hits carry their plane coordinates in `uv`, metres (table: world x, y; wall:
  // world x, z), and a diffuse material whose albedo is the texture's mean colour; use these two
  // functions for the textured value at the hit. For objects they return the material's albedo
  // (times its texture at uv when it has one) and its ir_albedo.
  Eigen::Vector3d Albedo(const SurfaceHit& hit) const;  // linear RGB in [0, 1]
  double IrAlbedo(const SurfaceHit& hit) const;         // in [0, 1]
  // 16 rays against one instance alone (all other geometry ignored): whether each ray hits it with
  // t in (t_min, t_max). Ground truth uses it for the full silhouette of a partly hidden object.
  void OccludedInstance16(int instance, const Eigen::Vector3d origins[16],
                          const Eigen::Vector3d directions[16], const bool valid[16],
                          bool occluded[16], double t_min = 0.0, double t_max = 1e30) const;
  int NumInstances() const;
  // ---- additions of the render-speed work ----
  // 16 shadow rays at once (rtcOccluded16): whether anything lies along ray i with t in
  // (t_min, t_max[i]); the same test as Occluded(origins[i], directions[i], t_min, t_max[i]).
  // `valid[i]` false skips ray i (occluded[i] = false).
  void Occluded16(const Eigen::Vector3d origins[16], const Eigen::Vector3d directions[16],
                  const double t_max[16], const bool valid[16], bool occluded[16],
                  double t_min = 0.0) const;
  // The Embree scene of the current SetScene (an RTCScene), for benchmarks that time raw Embree
  // calls; nullptr before the first SetScene.
  void* RawEmbreeScene() const;
  // ---- additions of the glass-path speed work ----
  // The most surfaces VisitDielectricHits collects.
  static constexpr int kMaxDielectricHits = 64;
  using HitVisitor = void (*)(const SurfaceHit& hit, void* user);
  // Shadow rays through glass in one BVH traversal (an Embree context filter that collects the
  // glass surfaces and stops at the first opaque one) instead of one Intersect per interface.
  // When every surface along origin + t * direction with t in (t_min, t_max) is a dielectric one
  // and there are at most `max_hits` (<= kMaxDielectricHits) of them, calls visit(hit, user) for
  // each in order of increasing t (t and the hit measured from `origin`, as Intersect would give
  // it) and returns true; returns false, without visiting, when an opaque surface lies on the
  // segment or more than max_hits glass ones do. A triangle that Embree reports twice (it sits in
  // two BVH leaves) counts once.
  bool VisitDielectricHits(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                           double t_min, double t_max, int max_hits, HitVisitor visit,
                           void* user) const;
  // ---- additions of the VSD work ----
  // 16 rays against the model of obj_id alone, in the model's own frame (no SetScene needed; safe
  // to call from several threads): t[i] of the closest hit with t > t_min (directions unit, so
  // metres), recomputed in double precision on the triangle Embree found, or +inf when the ray
  // misses or valid[i] is false. Throws Error for an obj_id without a model.
  void IntersectModel16(int obj_id, const Eigen::Vector3d origins_in_obj[16],
                        const Eigen::Vector3d directions_in_obj[16], const bool valid[16],
                        double t[16], double t_min = 1e-6) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace glassbench::sim
