#include "glassbench/simulator/ray_scene.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>

#include "glassbench/datasets/error.h"
#include "glassbench/simulator/optics.h"
#include "glassbench/simulator/texture.h"

namespace glassbench::sim {
namespace {

void EmbreeError(void* user, RTCError code, const char* text) {
  auto* last = static_cast<std::string*>(user);
  *last = "embree error " + std::to_string(static_cast<int>(code)) + ": " + (text ? text : "");
}

// Moller-Trumbore in double precision: Embree finds the triangle in float, this gives t and the
// barycentrics of that triangle to double precision (an exact plane depth for analytic tests, and
// hit points that do not wobble with the float rounding of the BVH traversal).
// `e1` = b - a and `e2` = c - a, the triangle's edges from its first vertex a.
bool RefineTriangle(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& a,
                    const Eigen::Vector3d& e1, const Eigen::Vector3d& e2, double* t, double* u,
                    double* v) {
  const Eigen::Vector3d p = d.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-300) return false;
  const double inv = 1.0 / det;
  const Eigen::Vector3d s = o - a;
  const Eigen::Vector3d q = s.cross(e1);
  *u = s.dot(p) * inv;
  *v = d.dot(q) * inv;
  *t = e2.dot(q) * inv;
  return true;
}

void InitRay(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min, double t_max,
             RTCRay* ray) {
  ray->org_x = static_cast<float>(o.x());
  ray->org_y = static_cast<float>(o.y());
  ray->org_z = static_cast<float>(o.z());
  ray->dir_x = static_cast<float>(d.x());
  ray->dir_y = static_cast<float>(d.y());
  ray->dir_z = static_cast<float>(d.z());
  ray->tnear = static_cast<float>(t_min);
  ray->tfar = static_cast<float>(std::min(t_max, 3.0e38));
  ray->time = 0.0f;
  ray->mask = ~0u;  // LIBRARIES.md: masks are on; a zero mask hits nothing
  ray->id = 0;
  ray->flags = 0;
}

// Lane i of a 16-ray packet with the conversions of InitRay, so each lane is the ray the single-ray
// call would trace. An invalid lane gets a harmless ray (it is masked out anyway).
void InitRayLane(const Eigen::Vector3d& o, const Eigen::Vector3d& d, bool valid, float t_min,
                 float t_max, int i, RTCRay16* ray) {
  const Eigen::Vector3d origin = valid ? o : Eigen::Vector3d::Zero();
  const Eigen::Vector3d direction = valid ? d : Eigen::Vector3d::UnitZ();
  ray->org_x[i] = static_cast<float>(origin.x());
  ray->org_y[i] = static_cast<float>(origin.y());
  ray->org_z[i] = static_cast<float>(origin.z());
  ray->dir_x[i] = static_cast<float>(direction.x());
  ray->dir_y[i] = static_cast<float>(direction.y());
  ray->dir_z[i] = static_cast<float>(direction.z());
  ray->tnear[i] = t_min;
  ray->tfar[i] = t_max;
  ray->time[i] = 0.0f;
  ray->mask[i] = ~0u;
  ray->id[i] = static_cast<unsigned>(i);
  ray->flags[i] = 0;
}

}  // namespace

datasets::Material SurfaceMaterial(const std::string& name, const SurfaceTexture& texture) {
  datasets::Material m;
  m.name = name;
  m.kind = datasets::SurfaceKind::kDiffuse;
  m.albedo = texture.color;
  m.ir_albedo = texture.ir_albedo;
  m.specular = 0.02;
  m.shininess = 10.0;
  return m;
}

struct RayScene::Impl {
  const std::vector<datasets::ObjectModel>* models = nullptr;
  RTCDevice device = nullptr;
  std::string last_error;
  std::vector<RTCScene> model_scenes;  // by index into *models
  // Per model and face, computed once: the unit object-frame normal of FillHit (the same
  // expression, so the same bits), the material and whether it is a dielectric one.
  struct FaceData {
    Eigen::Vector3d e1, e2;  // b - a, c - a of the face's vertices a, b, c
    Eigen::Vector3d normal;
    const datasets::Material* material;
    bool dielectric;
  };
  std::vector<std::vector<FaceData>> faces;  // by index into *models
  std::map<int, int> model_index_of_id;
  RTCScene top = nullptr;
  Scene scene;
  std::vector<int> instance_model;      // model index per instance
  std::vector<Rigid3d> obj_from_world;  // per instance
  unsigned table_geom = RTC_INVALID_GEOMETRY_ID, wall_geom = RTC_INVALID_GEOMETRY_ID;
  datasets::Material table_material, wall_material;
  TextureSampler table_texture{SurfaceTexture{}}, wall_texture{SurfaceTexture{}};

  void Check(const std::string& what) {
    if (!last_error.empty()) {
      const std::string e = last_error;
      last_error.clear();
      throw Error("embree", what + ": " + e);
    }
  }

  RTCGeometry NewQuad(const Eigen::Vector3d corners[4]) {
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), 4));
    for (int i = 0; i < 4; ++i) {
      for (int k = 0; k < 3; ++k) vb[3 * i + k] = static_cast<float>(corners[i][k]);
    }
    auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), 2));
    const unsigned idx[6] = {0, 1, 2, 0, 2, 3};
    std::copy(idx, idx + 6, ib);
    rtcCommitGeometry(g);
    return g;
  }

  // Whether the surface of a hit (Embree's ids) is a dielectric one: only object faces can be.
  bool IsDielectric(unsigned inst_id, unsigned prim_id) const {
    if (inst_id == RTC_INVALID_GEOMETRY_ID) return false;
    return faces[instance_model[inst_id]][prim_id].dielectric;
  }

  // The query state of VisitDielectricHits; `context` first, so that the filter finds the rest
  // behind the context pointer Embree passes it.
  struct CollectedHit {
    unsigned inst_id, geom_id, prim_id;
    float t, u, v;
  };
  struct CollectContext {
    RTCIntersectContext context;
    const Impl* impl = nullptr;
    int max_hits = 0;
    int count = 0;
    CollectedHit hits[kMaxDielectricHits];
  };

  // Context filter of VisitDielectricHits: a glass hit is recorded (once) and rejected, so that
  // the traversal goes on; an opaque hit, or one glass hit too many, is kept and ends the query.
  static void CollectDielectricHits(const RTCFilterFunctionNArguments* args) {
    auto* c = reinterpret_cast<CollectContext*>(args->context);
    for (unsigned i = 0; i < args->N; ++i) {
      if (args->valid[i] == 0) continue;
      const unsigned inst = RTCHitN_instID(args->hit, args->N, i, 0);
      const unsigned geom = RTCHitN_geomID(args->hit, args->N, i);
      const unsigned prim = RTCHitN_primID(args->hit, args->N, i);
      if (!c->impl->IsDielectric(inst, prim)) continue;
      bool seen = false;
      for (int k = 0; k < c->count && !seen; ++k) {
        seen = c->hits[k].inst_id == inst && c->hits[k].prim_id == prim;
      }
      if (!seen) {
        if (c->count == c->max_hits) {
          c->count = c->max_hits + 1;  // too many: keep the hit, the ray counts as blocked
          continue;
        }
        c->hits[c->count++] = CollectedHit{inst,
                                           geom,
                                           prim,
                                           RTCRayN_tfar(args->ray, args->N, i),
                                           RTCHitN_u(args->hit, args->N, i),
                                           RTCHitN_v(args->hit, args->N, i)};
      }
      args->valid[i] = 0;
    }
  }

  void FillHit(const Eigen::Vector3d& o, const Eigen::Vector3d& d, unsigned inst_id,
               unsigned geom_id, unsigned prim_id, float t_embree, float u_embree, float v_embree,
               SurfaceHit* hit) const {
    *hit = SurfaceHit{};
    if (geom_id == RTC_INVALID_GEOMETRY_ID) return;
    if (inst_id != RTC_INVALID_GEOMETRY_ID) {
      const int instance = static_cast<int>(inst_id);
      const datasets::ObjectModel& model = (*models)[instance_model[instance]];
      const Rigid3d& ofw = obj_from_world[instance];
      const Eigen::Vector3d o_obj = ofw * o, d_obj = ofw.rotation * d;
      const Eigen::Vector3i f = model.mesh.faces[prim_id];
      const FaceData& face = faces[instance_model[instance]][prim_id];
      const Eigen::Vector3d& a = model.mesh.vertices[f[0]];
      double t = t_embree, u = u_embree, v = v_embree;
      if (!RefineTriangle(o_obj, d_obj, a, face.e1, face.e2, &t, &u, &v)) {
        t = t_embree;
        u = u_embree;
        v = v_embree;
      }
      const Eigen::Matrix3d& r_wo = scene.objects[instance].world_from_obj.rotation;
      hit->kind = HitKind::kObject;
      hit->t = t;
      hit->point = o + t * d;
      const Eigen::Vector3d& n_obj = face.normal;
      hit->normal = r_wo * n_obj;
      Eigen::Vector3d sn_obj = n_obj;
      if (model.mesh.normals.size() == model.mesh.vertices.size()) {
        const Eigen::Vector3d s = (1.0 - u - v) * model.mesh.normals[f[0]] +
                                  u * model.mesh.normals[f[1]] + v * model.mesh.normals[f[2]];
        if (s.squaredNorm() > 1e-20) sn_obj = s.normalized();
      }
      hit->shading_normal = r_wo * sn_obj;
      hit->instance = instance;
      hit->primitive = static_cast<int>(prim_id);
      hit->material = face.material;
      if (model.mesh.uvs.size() == model.mesh.vertices.size()) {
        const Eigen::Vector2f uv =
            (1.0f - static_cast<float>(u) - static_cast<float>(v)) * model.mesh.uvs[f[0]] +
            static_cast<float>(u) * model.mesh.uvs[f[1]] +
            static_cast<float>(v) * model.mesh.uvs[f[2]];
        hit->uv = uv.cast<double>();
      }
    } else if (geom_id == table_geom) {
      // The table is the plane z = 0: its depth is exact in double precision.
      hit->kind = HitKind::kTable;
      hit->t = std::abs(d.z()) > 1e-300 ? -o.z() / d.z() : static_cast<double>(t_embree);
      hit->point = o + hit->t * d;
      hit->point.z() = 0.0;
      hit->normal = hit->shading_normal = Eigen::Vector3d::UnitZ();
      hit->primitive = static_cast<int>(prim_id);
      hit->material = &table_material;
      hit->uv = hit->point.head<2>();
    } else if (geom_id == wall_geom) {
      const double y = scene.wall.distance;
      hit->kind = HitKind::kWall;
      hit->t = std::abs(d.y()) > 1e-300 ? (y - o.y()) / d.y() : static_cast<double>(t_embree);
      hit->point = o + hit->t * d;
      hit->point.y() = y;
      hit->normal = hit->shading_normal = -Eigen::Vector3d::UnitY();
      hit->primitive = static_cast<int>(prim_id);
      hit->material = &wall_material;
      hit->uv = Eigen::Vector2d(hit->point.x(), hit->point.z());
    } else {
      return;
    }
    hit->front_face = d.dot(hit->normal) < 0.0;
  }
};

RayScene::RayScene(const std::vector<datasets::ObjectModel>& models, const RayOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.models = &models;
  std::string config;
  if (options.threads > 0) {
    config.append("threads=");
    config.append(std::to_string(options.threads));
  }
  if (!options.isa.empty()) {
    if (!config.empty()) config.push_back(',');
    config.append("isa=");
    config.append(options.isa);
  }
  m.device = rtcNewDevice(config.empty() ? nullptr : config.c_str());
  if (!m.device) {
    throw Error("embree", "rtcNewDevice(\"" + config + "\") failed (error " +
                              std::to_string(static_cast<int>(rtcGetDeviceError(nullptr))) + ")");
  }
  rtcSetDeviceErrorFunction(m.device, EmbreeError, &m.last_error);
  m.model_scenes.assign(models.size(), nullptr);
  m.faces.resize(models.size());
  for (std::size_t i = 0; i < models.size(); ++i) {
    const datasets::ObjectModel& model = models[i];
    std::vector<Impl::FaceData>& faces = m.faces[i];
    faces.reserve(model.mesh.faces.size());
    for (std::size_t f = 0; f < model.mesh.faces.size(); ++f) {
      const Eigen::Vector3i& face = model.mesh.faces[f];
      const Eigen::Vector3d& a = model.mesh.vertices[face[0]];
      const Eigen::Vector3d& b = model.mesh.vertices[face[1]];
      const Eigen::Vector3d& c = model.mesh.vertices[face[2]];
      const auto m_index = static_cast<std::size_t>(model.mesh.MaterialOfFace(f));
      const datasets::Material* material =
          m_index < model.materials.size() ? &model.materials[m_index] : nullptr;
      faces.push_back(Impl::FaceData{
          b - a, c - a, (b - a).cross(c - a).normalized(), material,
          material != nullptr && material->kind == datasets::SurfaceKind::kDielectric});
    }
    if (m.model_index_of_id.count(model.id)) {
      throw Error("models", "two models have obj_id " + std::to_string(model.id));
    }
    m.model_index_of_id[model.id] = static_cast<int>(i);
    RTCScene s = rtcNewScene(m.device);
    // LIBRARIES.md: without ROBUST, rays along shared edges slip through closed meshes. The
    // context filter (VisitDielectricHits) must be enabled in instanced scenes too.
    rtcSetSceneFlags(s, static_cast<RTCSceneFlags>(RTC_SCENE_FLAG_ROBUST |
                                                   RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION));
    rtcSetSceneBuildQuality(s, RTC_BUILD_QUALITY_HIGH);
    if (!model.mesh.faces.empty()) {
      RTCGeometry g = rtcNewGeometry(m.device, RTC_GEOMETRY_TYPE_TRIANGLE);
      auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0,
                                                             RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                             model.mesh.vertices.size()));
      for (std::size_t v = 0; v < model.mesh.vertices.size(); ++v) {
        for (int k = 0; k < 3; ++k) vb[3 * v + k] = static_cast<float>(model.mesh.vertices[v][k]);
      }
      auto* ib = static_cast<unsigned*>(
          rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                  3 * sizeof(unsigned), model.mesh.faces.size()));
      for (std::size_t f = 0; f < model.mesh.faces.size(); ++f) {
        for (int k = 0; k < 3; ++k) ib[3 * f + k] = static_cast<unsigned>(model.mesh.faces[f][k]);
      }
      rtcCommitGeometry(g);
      rtcAttachGeometryByID(s, g, 0);
      rtcReleaseGeometry(g);
    }
    rtcCommitScene(s);
    m.model_scenes[i] = s;
    m.Check("building the BVH of model " + model.name);
  }
}

RayScene::~RayScene() {
  if (!impl_) return;
  if (impl_->top) rtcReleaseScene(impl_->top);
  for (RTCScene s : impl_->model_scenes) {
    if (s) rtcReleaseScene(s);
  }
  if (impl_->device) rtcReleaseDevice(impl_->device);
}

void RayScene::SetScene(const Scene& scene) {
  Impl& m = *impl_;
  std::vector<int> instance_model;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    auto it = m.model_index_of_id.find(scene.objects[i].obj_id);
    if (it == m.model_index_of_id.end()) {
      throw Error("scene.objects[" + std::to_string(i) + "]",
                  "no model has obj_id " + std::to_string(scene.objects[i].obj_id));
    }
    instance_model.push_back(it->second);
  }
  if (m.top) rtcReleaseScene(m.top);
  m.top = rtcNewScene(m.device);
  rtcSetSceneFlags(m.top, static_cast<RTCSceneFlags>(RTC_SCENE_FLAG_ROBUST |
                                                     RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION));
  m.scene = scene;
  m.instance_model = std::move(instance_model);
  m.obj_from_world.clear();
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const Rigid3d& wfo = scene.objects[i].world_from_obj;
    m.obj_from_world.push_back(wfo.Inverse());
    RTCGeometry g = rtcNewGeometry(m.device, RTC_GEOMETRY_TYPE_INSTANCE);
    rtcSetGeometryInstancedScene(g, m.model_scenes[m.instance_model[i]]);
    rtcSetGeometryTimeStepCount(g, 1);
    float xfm[12];
    for (int c = 0; c < 3; ++c) {
      for (int r = 0; r < 3; ++r) xfm[3 * c + r] = static_cast<float>(wfo.rotation(r, c));
    }
    for (int r = 0; r < 3; ++r) xfm[9 + r] = static_cast<float>(wfo.translation[r]);
    rtcSetGeometryTransform(g, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, xfm);
    rtcCommitGeometry(g);
    rtcAttachGeometryByID(m.top, g, static_cast<unsigned>(i));
    rtcReleaseGeometry(g);
  }
  const auto n = static_cast<unsigned>(scene.objects.size());
  {
    const double hx = 0.5 * scene.table.size.x(), hy = 0.5 * scene.table.size.y();
    const Eigen::Vector3d c[4] = {{-hx, -hy, 0.0}, {hx, -hy, 0.0}, {hx, hy, 0.0}, {-hx, hy, 0.0}};
    RTCGeometry g = m.NewQuad(c);
    rtcAttachGeometryByID(m.top, g, n);
    rtcReleaseGeometry(g);
    m.table_geom = n;
  }
  m.wall_geom = RTC_INVALID_GEOMETRY_ID;
  if (scene.wall.enabled) {
    const double hx = 0.5 * scene.wall.width, y = scene.wall.distance, h = scene.wall.height;
    const Eigen::Vector3d c[4] = {{-hx, y, 0.0}, {-hx, y, h}, {hx, y, h}, {hx, y, 0.0}};
    RTCGeometry g = m.NewQuad(c);
    rtcAttachGeometryByID(m.top, g, n + 1);
    rtcReleaseGeometry(g);
    m.wall_geom = n + 1;
  }
  m.table_material = SurfaceMaterial("table", scene.table.texture);
  m.wall_material = SurfaceMaterial("wall", scene.wall.texture);
  m.table_texture = TextureSampler(scene.table.texture);
  m.wall_texture = TextureSampler(scene.wall.texture);
  rtcCommitScene(m.top);
  m.Check("committing the scene");
}

SurfaceHit RayScene::Intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                               double t_min, double t_max) const {
  GB_CHECK_MSG(impl_->top != nullptr, "RayScene::SetScene was not called");
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh;
  InitRay(origin, direction, t_min, t_max, &rh.ray);
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->top, &context, &rh);
  SurfaceHit hit;
  impl_->FillHit(origin, direction, rh.hit.instID[0], rh.hit.geomID, rh.hit.primID, rh.ray.tfar,
                 rh.hit.u, rh.hit.v, &hit);
  return hit;
}

bool RayScene::Occluded(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                        double t_min, double t_max) const {
  GB_CHECK_MSG(impl_->top != nullptr, "RayScene::SetScene was not called");
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay ray;
  InitRay(origin, direction, t_min, t_max, &ray);
  rtcOccluded1(impl_->top, &context, &ray);
  return ray.tfar == -std::numeric_limits<float>::infinity();
}

void RayScene::Intersect16(const Eigen::Vector3d origins[16], const Eigen::Vector3d directions[16],
                           const bool valid[16], SurfaceHit hits[16], bool coherent) const {
  GB_CHECK_MSG(impl_->top != nullptr, "RayScene::SetScene was not called");
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  if (coherent) context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  alignas(64) int valid_mask[16];
  alignas(64) RTCRayHit16 rh;
  for (int i = 0; i < 16; ++i) {
    valid_mask[i] = valid[i] ? -1 : 0;
    InitRayLane(origins[i], directions[i], valid[i], 1e-6f, 3.0e38f, i, &rh.ray);
    rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
  }
  rtcIntersect16(valid_mask, impl_->top, &context, &rh);
  for (int i = 0; i < 16; ++i) {
    if (!valid[i]) {
      hits[i] = SurfaceHit{};
      continue;
    }
    impl_->FillHit(origins[i], directions[i], rh.hit.instID[0][i], rh.hit.geomID[i],
                   rh.hit.primID[i], rh.ray.tfar[i], rh.hit.u[i], rh.hit.v[i], &hits[i]);
  }
}

void RayScene::IntersectModel16(int obj_id, const Eigen::Vector3d origins_in_obj[16],
                                const Eigen::Vector3d directions_in_obj[16], const bool valid[16],
                                double t[16], double t_min) const {
  const Impl& m = *impl_;
  const auto it = m.model_index_of_id.find(obj_id);
  if (it == m.model_index_of_id.end())
    throw Error("RayScene::IntersectModel16", "no model has obj_id " + std::to_string(obj_id));
  const datasets::TriangleMesh& mesh = (*m.models)[static_cast<std::size_t>(it->second)].mesh;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  alignas(64) int valid_mask[16];
  alignas(64) RTCRayHit16 rh;
  for (int i = 0; i < 16; ++i) {
    valid_mask[i] = valid[i] ? -1 : 0;
    InitRayLane(origins_in_obj[i], directions_in_obj[i], valid[i], static_cast<float>(t_min),
                3.0e38f, i, &rh.ray);
    rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
  }
  rtcIntersect16(valid_mask, m.model_scenes[static_cast<std::size_t>(it->second)], &context, &rh);
  for (int i = 0; i < 16; ++i) {
    t[i] = std::numeric_limits<double>::infinity();
    if (!valid[i] || rh.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) continue;
    // The ray's plane intersection with the hit triangle in double: Embree's float t is only good
    // to about 1e-7 of the distance.
    const Eigen::Vector3i& f = mesh.faces[rh.hit.primID[i]];
    const Eigen::Vector3d& a = mesh.vertices[f[0]];
    const Eigen::Vector3d n = (mesh.vertices[f[1]] - a).cross(mesh.vertices[f[2]] - a);
    const double denom = n.dot(directions_in_obj[i]);
    const double exact = denom != 0.0 ? n.dot(a - origins_in_obj[i]) / denom : 0.0;
    t[i] = std::isfinite(exact) && exact > 0.0 ? exact : static_cast<double>(rh.ray.tfar[i]);
  }
}

void RayScene::OccludedInstance16(int instance, const Eigen::Vector3d origins[16],
                                  const Eigen::Vector3d directions[16], const bool valid[16],
                                  bool occluded[16], double t_min, double t_max) const {
  const Impl& m = *impl_;
  GB_CHECK(instance >= 0 && instance < static_cast<int>(m.instance_model.size()));
  const Rigid3d& ofw = m.obj_from_world[instance];
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  alignas(64) int valid_mask[16];
  alignas(64) RTCRay16 ray;
  for (int i = 0; i < 16; ++i) {
    valid_mask[i] = valid[i] ? -1 : 0;
    // A rigid transform keeps unit directions unit, so t means the same in both frames.
    const Eigen::Vector3d o = valid[i] ? (ofw * origins[i]).eval() : Eigen::Vector3d::Zero().eval();
    const Eigen::Vector3d d =
        valid[i] ? (ofw.rotation * directions[i]).eval() : Eigen::Vector3d::UnitZ().eval();
    ray.org_x[i] = static_cast<float>(o.x());
    ray.org_y[i] = static_cast<float>(o.y());
    ray.org_z[i] = static_cast<float>(o.z());
    ray.dir_x[i] = static_cast<float>(d.x());
    ray.dir_y[i] = static_cast<float>(d.y());
    ray.dir_z[i] = static_cast<float>(d.z());
    ray.tnear[i] = static_cast<float>(t_min);
    ray.tfar[i] = static_cast<float>(std::min(t_max, 3.0e38));
    ray.time[i] = 0.0f;
    ray.mask[i] = ~0u;
    ray.id[i] = static_cast<unsigned>(i);
    ray.flags[i] = 0;
  }
  rtcOccluded16(valid_mask, m.model_scenes[m.instance_model[instance]], &context, &ray);
  for (int i = 0; i < 16; ++i) {
    occluded[i] = valid[i] && ray.tfar[i] == -std::numeric_limits<float>::infinity();
  }
}

void RayScene::Occluded16(const Eigen::Vector3d origins[16], const Eigen::Vector3d directions[16],
                          const double t_max[16], const bool valid[16], bool occluded[16],
                          double t_min) const {
  GB_CHECK_MSG(impl_->top != nullptr, "RayScene::SetScene was not called");
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  alignas(64) int valid_mask[16];
  alignas(64) RTCRay16 ray;
  for (int i = 0; i < 16; ++i) {
    valid_mask[i] = valid[i] ? -1 : 0;
    InitRayLane(origins[i], directions[i], valid[i], static_cast<float>(t_min),
                valid[i] ? static_cast<float>(std::min(t_max[i], 3.0e38)) : 0.0f, i, &ray);
  }
  rtcOccluded16(valid_mask, impl_->top, &context, &ray);
  for (int i = 0; i < 16; ++i) {
    occluded[i] = valid[i] && ray.tfar[i] == -std::numeric_limits<float>::infinity();
  }
}

bool RayScene::VisitDielectricHits(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                   double t_min, double t_max, int max_hits, HitVisitor visit,
                                   void* user) const {
  GB_CHECK_MSG(impl_->top != nullptr, "RayScene::SetScene was not called");
  GB_CHECK(max_hits >= 0 && max_hits <= kMaxDielectricHits);
  Impl::CollectContext c;
  rtcInitIntersectContext(&c.context);
  c.context.filter = &Impl::CollectDielectricHits;
  c.impl = impl_.get();
  c.max_hits = max_hits;
  RTCRay ray;
  InitRay(origin, direction, t_min, t_max, &ray);
  rtcOccluded1(impl_->top, &c.context, &ray);
  if (ray.tfar == -std::numeric_limits<float>::infinity()) return false;
  // Embree reports the hits in traversal order: visit them along the ray instead (Embree's t,
  // then ids break ties), so that products over them do not depend on the BVH.
  std::sort(c.hits, c.hits + c.count, [](const Impl::CollectedHit& a, const Impl::CollectedHit& b) {
    if (a.t != b.t) return a.t < b.t;
    if (a.inst_id != b.inst_id) return a.inst_id < b.inst_id;
    return a.prim_id < b.prim_id;
  });
  SurfaceHit hit;
  for (int k = 0; k < c.count; ++k) {
    const Impl::CollectedHit& h = c.hits[k];
    impl_->FillHit(origin, direction, h.inst_id, h.geom_id, h.prim_id, h.t, h.u, h.v, &hit);
    visit(hit, user);
  }
  return true;
}

const Scene& RayScene::scene() const { return impl_->scene; }

const datasets::ObjectModel& RayScene::ModelOfInstance(int instance) const {
  GB_CHECK(instance >= 0 && instance < static_cast<int>(impl_->instance_model.size()));
  return (*impl_->models)[impl_->instance_model[instance]];
}

int RayScene::NumInstances() const { return static_cast<int>(impl_->instance_model.size()); }

void* RayScene::RawEmbreeScene() const { return impl_->top; }

Eigen::Vector3d RayScene::Albedo(const SurfaceHit& hit) const {
  switch (hit.kind) {
    case HitKind::kTable:
      return impl_->table_texture.Albedo(hit.uv);
    case HitKind::kWall:
      return impl_->wall_texture.Albedo(hit.uv);
    case HitKind::kObject: {
      const datasets::Material& mat = *hit.material;
      if (mat.texture.empty() || mat.texture.type() != CV_8UC3) return mat.albedo;
      // Bilinear, wrapping, sRGB-decoded: the same lookup as RayTracer's default (optics.h).
      const int w = mat.texture.cols, h = mat.texture.rows;
      const double fx = hit.uv.x() * w - 0.5, fy = hit.uv.y() * h - 0.5;
      const double x0 = std::floor(fx), y0 = std::floor(fy);
      const double ax = fx - x0, ay = fy - y0;
      auto wrap = [](long long i, int n) { return static_cast<int>(((i % n) + n) % n); };
      Eigen::Vector3d texel = Eigen::Vector3d::Zero();
      for (int dy = 0; dy < 2; ++dy) {
        for (int dx = 0; dx < 2; ++dx) {
          const cv::Vec3b bgr = mat.texture.at<cv::Vec3b>(wrap(static_cast<long long>(y0) + dy, h),
                                                          wrap(static_cast<long long>(x0) + dx, w));
          const double weight = (dx ? ax : 1.0 - ax) * (dy ? ay : 1.0 - ay);
          texel +=
              weight * Eigen::Vector3d(SrgbToLinear(bgr[2] / 255.0), SrgbToLinear(bgr[1] / 255.0),
                                       SrgbToLinear(bgr[0] / 255.0));
        }
      }
      return mat.albedo.cwiseProduct(texel);
    }
    case HitKind::kNone:
      break;
  }
  return Eigen::Vector3d::Zero();
}

double RayScene::IrAlbedo(const SurfaceHit& hit) const {
  switch (hit.kind) {
    case HitKind::kTable:
      return impl_->table_texture.IrAlbedo(hit.uv);
    case HitKind::kWall:
      return impl_->wall_texture.IrAlbedo(hit.uv);
    case HitKind::kObject:
      return hit.material->ir_albedo;
    case HitKind::kNone:
      break;
  }
  return 0.0;
}

}  // namespace glassbench::sim
