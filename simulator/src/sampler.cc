#include "glassbench/simulator/sampler.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include <Eigen/Geometry>

#include "glassbench/datasets/error.h"
#include "glassbench/simulator/random.h"

namespace glassbench::sim {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr int kMaxCopies = 1000;  // ObjectEntry::copies.max: a guard against typos, not physics

// A uniform whole number in [r.min, r.max] from the uniform `u` in [0, 1).
int UniformCount(const CountRange& r, double u) {
  const int span = r.max - r.min;
  return r.min + std::min(span, static_cast<int>(std::floor(u * (span + 1))));
}

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

using Polygon = std::vector<Eigen::Vector2d>;  // convex, counter-clockwise

// Two convex polygons whose interiors intersect (touching along an edge or at a corner is not
// overlapping): no edge normal of either separates them (the separating axis theorem).
bool Overlap(const Polygon& a, const Polygon& b) {
  for (const Polygon* poly : {&a, &b}) {
    const Polygon& p = *poly;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Eigen::Vector2d edge = p[(i + 1) % p.size()] - p[i];
      const Eigen::Vector2d normal(edge.y(), -edge.x());  // outward for counter-clockwise
      double a_max = -std::numeric_limits<double>::infinity();
      double b_min = std::numeric_limits<double>::infinity();
      for (const Eigen::Vector2d& v : (poly == &a ? a : b)) a_max = std::max(a_max, normal.dot(v));
      for (const Eigen::Vector2d& v : (poly == &a ? b : a)) b_min = std::min(b_min, normal.dot(v));
      if (b_min >= a_max) return false;
    }
  }
  return true;
}

double SegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                       const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

// The distance of two disjoint convex polygons: the nearest pair always has a vertex of one.
double Distance(const Polygon& a, const Polygon& b) {
  double d = std::numeric_limits<double>::infinity();
  for (int pass = 0; pass < 2; ++pass) {
    const Polygon& p = pass == 0 ? a : b;
    const Polygon& q = pass == 0 ? b : a;
    for (const Eigen::Vector2d& v : p) {
      for (std::size_t i = 0; i < q.size(); ++i) {
        d = std::min(d, SegmentDistance(v, q[i], q[(i + 1) % q.size()]));
      }
    }
  }
  return d;
}

// `a` keeps at least `gap` from `b` without overlapping it.
bool Clear(const Polygon& a, const Polygon& b, double gap) {
  return !Overlap(a, b) && (gap <= 0.0 || Distance(a, b) >= gap);
}

Polygon Moved(const Polygon& p, const Eigen::Vector2d& by) {
  Polygon out = p;
  for (Eigen::Vector2d& v : out) v += by;
  return out;
}

// How far `a` may move along the unit `direction`, at most `limit`, before it comes within `gap`
// of `b` (`a` is clear of `b` where it is). The distance of two convex sets is a convex function
// of a translation, so the clear part of the path is [0, t1] plus perhaps (t2, limit]: a golden
// section search finds a point of the blocked part when there is one, a bisection its start.
double FreeTravel(const Polygon& a, const Polygon& b, const Eigen::Vector2d& direction,
                  double limit, double gap) {
  const auto clear_at = [&](double t) { return Clear(Moved(a, t * direction), b, gap); };
  // A signed clearance for the search: the distance less the gap, -1 m where they overlap.
  const auto clearance = [&](double t) {
    const Polygon m = Moved(a, t * direction);
    return Overlap(m, b) ? -1.0 : Distance(m, b) - gap;
  };
  double blocked = -1.0;
  if (!clear_at(limit)) {
    blocked = limit;
  } else {
    double lo = 0.0, hi = limit;
    const double r = 0.5 * (std::sqrt(5.0) - 1.0);
    double x1 = hi - r * (hi - lo), x2 = lo + r * (hi - lo);
    double f1 = clearance(x1), f2 = clearance(x2);
    for (int i = 0; i < 60 && blocked < 0.0; ++i) {
      if (f1 < 0.0)
        blocked = x1;
      else if (f2 < 0.0)
        blocked = x2;
      else if (f1 < f2) {
        hi = x2;
        x2 = x1;
        f2 = f1;
        x1 = hi - r * (hi - lo);
        f1 = clearance(x1);
      } else {
        lo = x1;
        x1 = x2;
        f1 = f2;
        x2 = lo + r * (hi - lo);
        f2 = clearance(x2);
      }
    }
    if (blocked < 0.0) return limit;
  }
  double lo = 0.0, hi = blocked;  // clear at lo, blocked at hi
  while (hi - lo > 1e-12) {
    const double mid = 0.5 * (lo + hi);
    (clear_at(mid) ? lo : hi) = mid;
  }
  return lo;
}

// Why attempts to place an object failed, for the Error.
struct Rejections {
  int overlap = 0;
  int table_edge = 0;
  int wall = 0;
};

// Where a hull breaks the table or wall bound: 0 fine, 1 over the table's edge, 2 at the wall.
int OutOfBounds(const Polygon& hull, const Table& table, const Wall& wall, double gap) {
  const Eigen::Vector2d half = 0.5 * table.size;
  for (const Eigen::Vector2d& v : hull) {
    if (std::abs(v.x()) > half.x() || std::abs(v.y()) > half.y()) return 1;
  }
  for (const Eigen::Vector2d& v : hull) {
    if (wall.enabled && v.y() > wall.distance - gap) return 2;
  }
  return 0;
}

Eigen::Matrix3d RotationTaking(const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  return Eigen::Quaterniond::FromTwoVectors(from.normalized(), to.normalized()).toRotationMatrix();
}

void CheckRange(const Eigen::Vector2d& r, double lo, double hi, const std::string& field) {
  if (!(r[0] <= r[1]) || r[0] < lo || r[1] > hi) {
    throw Error(field, "needs " + std::to_string(lo) + " <= min <= max <= " + std::to_string(hi) +
                           " (got [" + std::to_string(r[0]) + ", " + std::to_string(r[1]) + "])");
  }
}

void CheckCount(const CountRange& r, int hi, const std::string& field) {
  if (r.min < 0 || r.min > r.max || r.max > hi) {
    throw Error(field, "needs 0 <= min <= max <= " + std::to_string(hi) + " (got [" +
                           std::to_string(r.min) + ", " + std::to_string(r.max) + "])");
  }
}

void Validate(const SceneDescription& d) {
  for (std::size_t i = 0; i < d.objects.size(); ++i) {
    const ObjectEntry& e = d.objects[i];
    const std::string where = "objects[" + std::to_string(i) + "]";
    if (e.names.empty()) throw Error(where, "names no object (got an empty list)");
    for (std::size_t j = 0; j < e.names.size(); ++j) {
      if (std::find(e.names.begin(), e.names.begin() + static_cast<std::ptrdiff_t>(j),
                    e.names[j]) != e.names.begin() + static_cast<std::ptrdiff_t>(j)) {
        throw Error(where + ".choose[" + std::to_string(j) + "]",
                    "\"" + e.names[j] + "\" is listed twice (the picks are distinct)");
      }
    }
    CheckCount(e.count, static_cast<int>(e.names.size()), where + ".count");
    CheckCount(e.copies, kMaxCopies, where + ".copies");
  }
  if (d.frames < 1) throw Error("frames", "must be >= 1 (got " + std::to_string(d.frames) + ")");
  const PlacementOptions& p = d.placement;
  if (!(p.region_min.array() <= p.region_max.array()).all()) {
    throw Error("placement.region", "min must not exceed max");
  }
  if (p.lying_probability < 0.0 || p.lying_probability > 1.0) {
    throw Error("placement.lying_probability",
                "must lie in [0, 1] (got " + std::to_string(p.lying_probability) + ")");
  }
  if (p.min_gap < 0.0) throw Error("placement.min_gap", "must be >= 0");
  if (p.max_attempts < 1) throw Error("placement.max_attempts", "must be >= 1");
  if (p.contact && p.footprint != FootprintShape::kHull) {
    throw Error("placement.contact",
                "needs footprint: hull (circles touching is not objects touching)");
  }
  if (p.contact && !p.at.empty()) {
    throw Error("placement.contact",
                "slides the objects toward each other; with placement.at they stand where given");
  }
  const CameraSamplingOptions& c = d.camera;
  CheckRange(c.distance, 1e-3, 1e3, "camera.distance");
  CheckRange(c.elevation_deg, 0.0, 89.0, "camera.elevation_deg");
  CheckRange(c.azimuth_deg, -360.0, 360.0, "camera.azimuth_deg");
  if (c.look_at_jitter < 0.0) throw Error("camera.look_at_jitter", "must be >= 0");
  CheckRange(c.height, 0.0, 10.0, "camera.height");
  if (d.room.enabled) {
    if (!(d.room.table_height > 0.0 && d.room.table_height < d.room.height)) {
      throw Error("room.table_height",
                  "must lie in (0, room.height) (got " + std::to_string(d.room.table_height) + ")");
    }
    for (int k = 0; k < 4; ++k) {
      if (!(d.room.wall_distance[k] >= 0.5 && d.room.wall_distance[k] <= 50.0))
        throw Error("room.walls", "each distance must lie in [0.5, 50] m");
    }
    if (d.wall.enabled && d.wall.distance > d.room.wall_distance[3]) {
      throw Error("room.walls", "the +y wall must not stand before background.wall's distance");
    }
    if (d.room.furniture < 0 || d.room.furniture > 30)
      throw Error("room.furniture", "must lie in [0, 30]");
  }
  const ClutterOptions& clutter = d.clutter;
  if (clutter.count_min < 0 || clutter.count_min > clutter.count_max || clutter.count_max > 50)
    throw Error("clutter.count", "needs 0 <= min <= max <= 50");
  if (clutter.enabled() && clutter.kinds.empty())
    throw Error("clutter.kinds", "names no kind (got an empty list)");
  CheckRange(clutter.radius, 0.0, 5.0, "clutter.radius");
  std::string error;
  if (!d.camera_path.IsValid(&error)) {
    const std::size_t colon = error.find(": ");
    throw Error(error.substr(0, colon), error.substr(colon + 2));
  }
  const int length = d.camera_path.Length();
  if (length > 0 && d.frames > length) {
    throw Error("frames", "the camera path has " + std::to_string(length) + " images (got " +
                              std::to_string(d.frames) + " frames)");
  }
  if (!d.sensor.camera.IsValid(&error)) throw Error("sensor.camera", error);
}

}  // namespace

std::string_view ToString(PlacementPose p) {
  switch (p) {
    case PlacementPose::kUpright:
      return "upright";
    case PlacementPose::kLying:
      return "lying";
    case PlacementPose::kMixed:
      return "mixed";
  }
  return "upright";
}

PlacementPose ParsePlacementPose(std::string_view text) {
  for (PlacementPose p : {PlacementPose::kUpright, PlacementPose::kLying, PlacementPose::kMixed}) {
    if (ToString(p) == text) return p;
  }
  throw Error("placement.pose",
              "unknown pose \"" + std::string(text) + "\" (known: upright, lying, mixed)");
}

std::string_view ToString(FootprintShape f) {
  return f == FootprintShape::kHull ? "hull" : "circle";
}

FootprintShape ParseFootprintShape(std::string_view text) {
  for (FootprintShape f : {FootprintShape::kCircle, FootprintShape::kHull}) {
    if (ToString(f) == text) return f;
  }
  throw Error("placement.footprint",
              "unknown footprint \"" + std::string(text) + "\" (known: circle, hull)");
}

Rigid3d GroundTruthBiasOf(const SceneDescription& description, int frame, int instance) {
  const GroundTruthBias& bias = description.ground_truth_bias;
  if (!bias.enabled()) return Rigid3d();
  const std::uint64_t arrangement =
      description.placement.per_frame ? static_cast<std::uint64_t>(frame) : 0;
  const RandomStream random(description.seed, "ground-truth-bias",
                            {arrangement, static_cast<std::uint64_t>(instance)});
  // Box-Muller: draws 2k and 2k + 1 give normal k (and k + 1 of the pair unused: one per pair).
  auto normal = [&](std::uint64_t k) {
    const double u1 = std::max(random.Uniform(2 * k), std::numeric_limits<double>::min());
    const double u2 = random.Uniform(2 * k + 1);
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  };
  const Eigen::Vector3d t(normal(0), normal(1), normal(2));
  const Eigen::Vector3d w(normal(3), normal(4), normal(5));
  const Eigen::Vector3d rotation_vector = bias.rotation_sigma_deg * std::numbers::pi / 180.0 * w;
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  if (rotation_vector.norm() > 0.0) {
    r = Eigen::AngleAxisd(rotation_vector.norm(), rotation_vector.normalized()).toRotationMatrix();
  }
  return Rigid3d(r, bias.translation_sigma * t);
}

std::vector<std::string> SceneDescription::ModelNames() const {
  std::vector<std::string> names;
  for (const ObjectEntry& e : objects) {
    for (const std::string& n : e.names) {
      if (std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
    }
  }
  return names;
}

CountRange SceneDescription::InstanceCount() const {
  CountRange r{0, 0};
  for (const ObjectEntry& e : objects) {
    r.min += e.count.min * e.copies.min;
    r.max += e.count.max * e.copies.max;
  }
  return r;
}

std::string_view ToString(LightingPreset p) {
  switch (p) {
    case LightingPreset::kOffice:
      return "office";
    case LightingPreset::kStudio:
      return "studio";
    case LightingPreset::kPoint:
      return "point";
  }
  return "office";
}

LightingPreset ParseLightingPreset(std::string_view text) {
  for (LightingPreset p :
       {LightingPreset::kOffice, LightingPreset::kStudio, LightingPreset::kPoint}) {
    if (ToString(p) == text) return p;
  }
  throw Error("lighting.preset",
              "unknown preset \"" + std::string(text) + "\" (known: office, studio, point)");
}

void ApplyLighting(const LightingOptions& options, Scene* scene) {
  scene->point_lights.clear();
  scene->area_lights.clear();
  Environment env;
  // Area lights are given with edge_u x edge_v pointing toward the table.
  switch (options.preset) {
    case LightingPreset::kOffice: {
      AreaLight ceiling;
      ceiling.corner = Eigen::Vector3d(-0.3, -0.3, 1.8);
      ceiling.edge_u = Eigen::Vector3d(0.0, 0.6, 0.0);
      ceiling.edge_v = Eigen::Vector3d(0.6, 0.0, 0.0);
      ceiling.radiance = Eigen::Vector3d::Constant(4.0);
      scene->area_lights.push_back(ceiling);
      PointLight side;
      side.position = Eigen::Vector3d(0.5, -0.5, 1.5);
      side.intensity = Eigen::Vector3d::Constant(1.0);
      scene->point_lights.push_back(side);
      env.ambient = Eigen::Vector3d::Constant(0.08);
      break;
    }
    case LightingPreset::kStudio: {
      for (double side : {-1.0, 1.0}) {
        AreaLight panel;
        // A vertical 0.5 m panel 0.8 m to the side, facing the table centre.
        panel.corner = Eigen::Vector3d(0.8 * side, -0.25 * side, 0.3);
        panel.edge_u = Eigen::Vector3d(0.0, 0.5 * side, 0.0);
        panel.edge_v = Eigen::Vector3d(0.0, 0.0, 0.5);
        panel.radiance = Eigen::Vector3d::Constant(6.0);
        scene->area_lights.push_back(panel);
      }
      env.ambient = Eigen::Vector3d::Constant(0.03);
      env.sky_color = Eigen::Vector3d(0.25, 0.25, 0.28);
      break;
    }
    case LightingPreset::kPoint: {
      PointLight p;
      p.position = Eigen::Vector3d(0.3, -0.6, 1.2);
      p.intensity = Eigen::Vector3d::Constant(2.0);
      scene->point_lights.push_back(p);
      env.ambient = Eigen::Vector3d::Constant(0.02);
      break;
    }
  }
  for (PointLight& p : scene->point_lights) p.intensity *= options.intensity_scale;
  for (AreaLight& a : scene->area_lights) a.radiance *= options.intensity_scale;
  env.ambient *= options.ambient_scale;
  scene->environment = env;
}

Footprint FootprintOf(const datasets::ObjectModel& model, const Rigid3d& world_from_obj) {
  Footprint f;
  if (model.mesh.vertices.empty()) return f;
  // Centred on the mean vertex (not the box centre): the mean moves with the object, so the circle
  // of a yawed object is the yawed circle and the overlap test does not depend on the yaw.
  for (const Eigen::Vector3d& v : model.mesh.vertices) f.centre += (world_from_obj * v).head<2>();
  f.centre /= static_cast<double>(model.mesh.vertices.size());
  for (const Eigen::Vector3d& v : model.mesh.vertices) {
    f.radius = std::max(f.radius, ((world_from_obj * v).head<2>() - f.centre).norm());
  }
  return f;
}

std::vector<Eigen::Vector2d> FootprintHull(const datasets::ObjectModel& model,
                                           const Rigid3d& world_from_obj) {
  std::vector<Eigen::Vector2d> points;
  points.reserve(model.mesh.vertices.size());
  for (const Eigen::Vector3d& v : model.mesh.vertices) {
    points.push_back((world_from_obj * v).head<2>());
  }
  std::sort(points.begin(), points.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  points.erase(std::unique(points.begin(), points.end()), points.end());
  if (points.size() < 3) return points;
  // Andrew's monotone chain: the lower hull left to right, then the upper hull back.
  std::vector<Eigen::Vector2d> hull(2 * points.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    while (k >= 2 && Cross(hull[k - 1] - hull[k - 2], points[i] - hull[k - 2]) <= 0.0) --k;
    hull[k++] = points[i];
  }
  for (std::size_t i = points.size() - 1, lower = k + 1; i > 0; --i) {
    while (k >= lower && Cross(hull[k - 1] - hull[k - 2], points[i - 1] - hull[k - 2]) <= 0.0) --k;
    hull[k++] = points[i - 1];
  }
  hull.resize(k - 1);  // the last point is the first
  return hull;
}

Rigid3d StablePose(const datasets::ObjectModel& model, bool lying) {
  Rigid3d pose;
  if (!lying) {
    pose.rotation = RotationTaking(model.up_axis_in_obj, Eigen::Vector3d::UnitZ());
    pose.translation = -(pose.rotation * model.base_point_in_obj);
  } else {
    pose.rotation = RotationTaking(model.up_axis_in_obj, Eigen::Vector3d::UnitX());
    double z_min = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3d& v : model.mesh.vertices) {
      z_min = std::min(z_min, (pose.rotation * v).z());
    }
    if (model.mesh.vertices.empty()) z_min = 0.0;
    pose.translation = Eigen::Vector3d(0.0, 0.0, -z_min);
  }
  pose.translation.z() += kContactGap;
  const Footprint f = FootprintOf(model, pose);
  pose.translation.x() -= f.centre.x();
  pose.translation.y() -= f.centre.y();
  return pose;
}

SceneSampler::SceneSampler(const std::vector<datasets::ObjectModel>& models,
                           SceneDescription description)
    : models_(&models), description_(std::move(description)) {
  Validate(description_);
  prop_models_ = MakePropModels(description_.room, description_.clutter,
                                HashValues({description_.seed, HashTag("props")}));
  if (!description_.clutter.fixed.empty()) {  // a fixed prop off the table: an Error now
    ClutterOptions fixed_only = description_.clutter;
    fixed_only.count_min = fixed_only.count_max = 0;
    (void)PlaceClutter(fixed_only, prop_models_, {}, Eigen::Vector2d::Zero(), description_.table,
                       description_.wall, 0);
  }
  bool glass = false;
  for (std::size_t i = 0; i < description_.objects.size(); ++i) {
    const std::vector<std::string>& names = description_.objects[i].names;
    for (std::size_t j = 0; j < names.size(); ++j) {
      auto it = std::find_if(models.begin(), models.end(),
                             [&](const datasets::ObjectModel& m) { return m.name == names[j]; });
      if (it == models.end()) {
        const std::string where = "objects[" + std::to_string(i) + "]" +
                                  (names.size() > 1 ? ".choose[" + std::to_string(j) + "]" : "");
        throw Error(where, "no model named \"" + names[j] + "\"");
      }
      model_index_[names[j]] = static_cast<int>(it - models.begin());
      glass = glass || it->material_class != datasets::MaterialClass::kOpaque;
    }
  }
  const PlacementOptions& p = description_.placement;
  if (glass && p.contact && p.min_gap < kContactGap) {
    throw Error("placement.min_gap",
                "must be >= " + std::to_string(kContactGap) +
                    " m with contact in a scene with glass (touching glass meshes confuse "
                    "refraction; got " +
                    std::to_string(p.min_gap) + ")");
  }
}

const datasets::ObjectModel& SceneSampler::ModelOf(int obj_id) const {
  for (const datasets::ObjectModel& m : *models_) {
    if (m.id == obj_id) return m;
  }
  throw Error("SceneSampler", "no model with obj_id " + std::to_string(obj_id));
}

std::vector<std::string> SceneSampler::DrawObjects(int frame) const {
  const auto arrangement = static_cast<std::uint64_t>(description_.placement.per_frame ? frame : 0);
  std::vector<std::string> out;
  for (std::size_t i = 0; i < description_.objects.size(); ++i) {
    const ObjectEntry& e = description_.objects[i];
    const RandomStream rng(description_.seed, "objects", {arrangement, i});
    const int count = UniformCount(e.count, rng.Uniform(0));
    // A uniform subset of `count` names: the first `count` of a partial Fisher-Yates shuffle,
    // back in list order (a plain name draws nothing: it is the whole list).
    std::vector<std::size_t> order(e.names.size());
    for (std::size_t j = 0; j < order.size(); ++j) order[j] = j;
    if (count < static_cast<int>(order.size())) {
      for (std::size_t j = 0; j < static_cast<std::size_t>(count); ++j) {
        const std::size_t rest = order.size() - j;
        const std::size_t pick =
            j + std::min(rest - 1, static_cast<std::size_t>(rng.Uniform(1 + j) * rest));
        std::swap(order[j], order[pick]);
      }
      order.resize(static_cast<std::size_t>(count));
      std::sort(order.begin(), order.end());
    }
    for (const std::size_t j : order) {
      const RandomStream copies_rng(description_.seed, "object_copies", {arrangement, i, j});
      const int copies = UniformCount(e.copies, copies_rng.Uniform(0));
      for (int c = 0; c < copies; ++c) out.push_back(e.names[j]);
    }
  }
  return out;
}

std::vector<PlacedObject> SceneSampler::PlaceObjects(int frame) const {
  const PlacementOptions& p = description_.placement;
  const auto arrangement = static_cast<std::uint64_t>(p.per_frame ? frame : 0);
  const bool hull_gap = p.footprint == FootprintShape::kHull;
  const std::vector<std::string> names = DrawObjects(frame);
  if (!p.at.empty() && p.at.size() != names.size()) {
    throw Error("placement.at", "gives " + std::to_string(p.at.size()) + " places for " +
                                    std::to_string(names.size()) + " objects (one per instance)");
  }
  std::vector<PlacedObject> placed;
  std::vector<Footprint> footprints;
  std::vector<Polygon> hulls;
  for (std::size_t k = 0; k < names.size(); ++k) {
    const datasets::ObjectModel& model = (*models_)[model_index_.at(names[k])];
    const RandomStream rng(description_.seed, "placement", {arrangement, k});
    bool lying = p.pose == PlacementPose::kLying;
    if (p.pose == PlacementPose::kMixed) lying = rng.Uniform(0) < p.lying_probability;
    const Rigid3d stable = StablePose(model, lying);
    const double radius = FootprintOf(model, stable).radius;
    const Polygon stable_hull = FootprintHull(model, stable);
    Rejections rejected;
    bool done = false;
    const int attempts = p.at.empty() ? p.max_attempts : 1;
    for (int a = 0; a < attempts && !done; ++a) {
      const auto base = static_cast<std::uint64_t>(1 + 3 * a);
      Eigen::Vector2d centre =
          p.at.empty() ? Eigen::Vector2d(rng.Uniform(base, p.region_min.x(), p.region_max.x()),
                                         rng.Uniform(base + 1, p.region_min.y(), p.region_max.y()))
                       : p.at[k];
      bool overlaps = false;
      if (!hull_gap) {
        for (const Footprint& other : footprints) {
          if ((other.centre - centre).norm() < other.radius + radius + p.min_gap) overlaps = true;
        }
      }
      if (overlaps) {
        ++rejected.overlap;
        continue;
      }
      const double yaw = p.random_yaw ? rng.Uniform(base + 2, -std::numbers::pi, std::numbers::pi)
                                      : p.yaw_deg * kDegToRad;
      const Eigen::Matrix2d rotation = Eigen::Rotation2Dd(yaw).toRotationMatrix();
      Polygon hull = stable_hull;
      for (Eigen::Vector2d& v : hull) v = rotation * v + centre;
      if (hull_gap) {
        for (const Polygon& other : hulls) overlaps = overlaps || !Clear(hull, other, p.min_gap);
        if (overlaps) {
          ++rejected.overlap;
          continue;
        }
      }
      if (p.contact && !hulls.empty()) {
        // Slide toward the nearest centre until the first hull met is min_gap away.
        std::size_t nearest = 0;
        for (std::size_t j = 1; j < footprints.size(); ++j) {
          if ((footprints[j].centre - centre).norm() < (footprints[nearest].centre - centre).norm())
            nearest = j;
        }
        const Eigen::Vector2d to_target = footprints[nearest].centre - centre;
        const double limit = to_target.norm();
        const Eigen::Vector2d direction = to_target / limit;
        double travel = limit;
        for (const Polygon& other : hulls) {
          travel = std::min(travel, FreeTravel(hull, other, direction, travel, p.min_gap));
        }
        centre += travel * direction;
        hull = Moved(hull, travel * direction);
      }
      const int bound = OutOfBounds(hull, description_.table, description_.wall, p.min_gap);
      if (bound != 0) {
        ++(bound == 1 ? rejected.table_edge : rejected.wall);
        continue;
      }
      const Rigid3d world_from_stable(datasets::AxisAngle(Eigen::Vector3d::UnitZ(), yaw),
                                      Eigen::Vector3d(centre.x(), centre.y(), 0.0));
      placed.push_back(PlacedObject{model.id, world_from_stable * stable});
      footprints.push_back(Footprint{centre, radius});
      hulls.push_back(std::move(hull));
      done = true;
    }
    if (!done && !p.at.empty()) {
      throw Error(
          "placement.at[" + std::to_string(k) + "]",
          "object " + std::to_string(k) + " (" + model.name + ") at (" +
              std::to_string(p.at[k].x()) + ", " + std::to_string(p.at[k].y()) + ") " +
              (rejected.overlap > 0 ? "comes within placement.min_gap of an object placed before it"
               : rejected.table_edge > 0 ? "hangs over the table's edge (table.size)"
                                         : "reaches the wall (background.distance)"));
    }
    if (!done) {
      throw Error("placement",
                  "could not place object " + std::to_string(k) + " (" + model.name + ") after " +
                      std::to_string(p.max_attempts) +
                      " attempts: " + std::to_string(rejected.overlap) +
                      " too near an object placed before it (placement.min_gap, "
                      "placement.region), " +
                      std::to_string(rejected.table_edge) +
                      " over the table's edge (table.size, placement.region), " +
                      std::to_string(rejected.wall) +
                      " at the wall (background.distance); enlarge the region or the table, "
                      "or use fewer objects");
    }
  }
  return placed;
}

Rigid3d SceneSampler::SampleCamera(const std::vector<PlacedObject>& objects, int frame) const {
  const auto [segment_index, index] = description_.camera_path.Locate(frame);
  const CameraSegment& segment =
      description_.camera_path.segments[static_cast<std::size_t>(segment_index)];
  // The look-at point: the centre of the bounding box of the objects (or of the first instance of
  // segment.target_object).
  int target_id = 0;
  if (!segment.target_object.empty()) {
    for (const datasets::ObjectModel& m : *models_) {
      if (m.name == segment.target_object) target_id = m.id;
    }
    if (target_id == 0) {
      throw Error("camera.target_object",
                  "no model named \"" + segment.target_object + "\" in the scene");
    }
  }
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const PlacedObject& o : objects) {
    if (target_id != 0 && o.obj_id != target_id) continue;
    for (const Eigen::Vector3d& v : ModelOf(o.obj_id).mesh.vertices) {
      const Eigen::Vector3d w = o.world_from_obj * v;
      lo = lo.cwiseMin(w);
      hi = hi.cwiseMax(w);
    }
    if (target_id != 0) break;
  }
  const Eigen::Vector3d centre =
      !std::isfinite(lo.x()) ? Eigen::Vector3d::Zero() : (0.5 * (lo + hi)).eval();
  if (segment.kind != CameraPathKind::kHemisphere) return SegmentCamera(segment, index, centre);

  const CameraSamplingOptions& c = description_.camera;
  const RandomStream rng(description_.seed, "camera", {static_cast<std::uint64_t>(frame)});
  Eigen::Vector3d target = centre;
  for (int k = 0; k < 3; ++k) target[k] += rng.Uniform(10 + k, -c.look_at_jitter, c.look_at_jitter);
  double distance = rng.Uniform(0, c.distance[0], c.distance[1]);
  // Uniform over the area of the spherical zone: sin(elevation) uniform.
  const double s0 = std::sin(c.elevation_deg[0] * kDegToRad);
  const double s1 = std::sin(c.elevation_deg[1] * kDegToRad);
  const double elevation = std::asin(rng.Uniform(1, s0, s1));
  if (c.height[1] > 0.0) {
    const double height = rng.Uniform(4, c.height[0], c.height[1]);
    distance = std::max(0.05, height - target.z()) / std::max(std::sin(elevation), 1e-3);
  }
  const double azimuth = rng.Uniform(2, c.azimuth_deg[0], c.azimuth_deg[1]) * kDegToRad;
  const Eigen::Vector3d eye =
      target + distance * Eigen::Vector3d(std::cos(elevation) * std::sin(azimuth),
                                          -std::cos(elevation) * std::cos(azimuth),
                                          std::sin(elevation));
  Rigid3d world_from_cam = LookAt(eye, target);
  if (c.roll_deg != 0.0) {
    const double roll = rng.Uniform(3, -c.roll_deg, c.roll_deg) * kDegToRad;
    world_from_cam.rotation =
        world_from_cam.rotation * datasets::AxisAngle(Eigen::Vector3d::UnitZ(), roll);
  }
  return world_from_cam;
}

Scene SceneSampler::Sample(int frame) const {
  Scene scene;
  scene.table = description_.table;
  scene.wall = description_.wall;
  // Textures without their own seed get one from the scene seed (the same in every frame).
  if (scene.table.texture.seed == 0) {
    scene.table.texture.seed = HashValues({description_.seed, HashTag("table_texture")});
  }
  if (scene.wall.texture.seed == 0) {
    scene.wall.texture.seed = HashValues({description_.seed, HashTag("wall_texture")});
  }
  ApplyLighting(description_.lighting, &scene);
  scene.sensor = description_.sensor;
  scene.objects = PlaceObjects(frame);
  scene.world_from_cam = SampleCamera(scene.objects, frame);
  // The props after the objects (their instances follow the objects', and the camera aims at the
  // objects alone): the room, then the arrangement's clutter.
  if (description_.room.enabled) scene.objects.push_back({kFirstPropId, Rigid3d()});
  if (description_.clutter.enabled()) {
    std::vector<Eigen::Vector3d> taken;
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    for (const PlacedObject& o : scene.objects) {
      if (IsProp(o.obj_id)) continue;
      const Footprint f = FootprintOf(ModelOf(o.obj_id), o.world_from_obj);
      taken.emplace_back(f.centre.x(), f.centre.y(), f.radius);
      centre += f.centre / static_cast<double>(scene.objects.size());
    }
    if (!taken.empty()) centre *= static_cast<double>(scene.objects.size()) / taken.size();
    const std::uint64_t arrangement =
        description_.placement.per_frame ? static_cast<std::uint64_t>(frame) : 0;
    const RandomStream random(description_.seed, "clutter", {arrangement});
    for (const PlacedObject& p : PlaceClutter(description_.clutter, prop_models_, taken, centre,
                                              scene.table, scene.wall, random.key()))
      scene.objects.push_back(p);
  }
  return scene;
}

SceneDescription TrainingSceneOf(const SceneDescription& test, const std::string& name) {
  GB_CHECK_MSG(test.train.has_value(), "TrainingSceneOf: the scene has no training views");
  const TrainingViewGrid& grid = *test.train;
  SceneDescription d = test;
  d.name = test.name + "/train/" + name;
  d.train.reset();
  d.placement.per_frame = false;  // frame 0's arrangement in every view
  // No back wall: the rings go all round the object, and the views from behind it would look at
  // the wall's back instead of the object.
  d.wall.enabled = false;
  if (!grid.clutter) {
    d.objects = {name};
    d.placement.pose = PlacementPose::kUpright;
    d.placement.region_min = d.placement.region_max = Eigen::Vector2d::Zero();
    d.placement.at.clear();
    d.placement.random_yaw = false;
    d.placement.yaw_deg = 0.0;
  }
  d.camera_path.segments.clear();
  for (double elevation : grid.elevations_deg) {
    CameraSegment ring;
    ring.kind = CameraPathKind::kOrbit;
    ring.frames = grid.azimuths;
    ring.start_azimuth_deg = grid.start_azimuth_deg;
    ring.azimuth_step_deg = 360.0 / grid.azimuths;
    ring.elevation_deg = elevation;
    ring.distance = grid.distance;
    ring.target_object = name;
    d.camera_path.segments.push_back(ring);
  }
  d.frames = grid.Frames();
  return d;
}

}  // namespace glassbench::sim
