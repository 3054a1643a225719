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

Eigen::Matrix3d RotationTaking(const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  return Eigen::Quaterniond::FromTwoVectors(from.normalized(), to.normalized()).toRotationMatrix();
}

void CheckRange(const Eigen::Vector2d& r, double lo, double hi, const std::string& field) {
  if (!(r[0] <= r[1]) || r[0] < lo || r[1] > hi) {
    throw Error(field, "needs " + std::to_string(lo) + " <= min <= max <= " + std::to_string(hi) +
                           " (got [" + std::to_string(r[0]) + ", " + std::to_string(r[1]) + "])");
  }
}

void Validate(const SceneDescription& d) {
  if (d.objects.empty()) throw Error("objects", "a scene needs at least one object (got none)");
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
  const CameraSamplingOptions& c = d.camera;
  CheckRange(c.distance, 1e-3, 1e3, "camera.distance");
  CheckRange(c.elevation_deg, 0.0, 89.0, "camera.elevation_deg");
  CheckRange(c.azimuth_deg, -360.0, 360.0, "camera.azimuth_deg");
  if (c.look_at_jitter < 0.0) throw Error("camera.look_at_jitter", "must be >= 0");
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
  for (std::size_t i = 0; i < description_.objects.size(); ++i) {
    const std::string& name = description_.objects[i];
    auto it = std::find_if(models.begin(), models.end(),
                           [&](const datasets::ObjectModel& m) { return m.name == name; });
    if (it == models.end()) {
      throw Error("objects[" + std::to_string(i) + "]", "no model named \"" + name + "\"");
    }
    model_index_.push_back(static_cast<int>(it - models.begin()));
  }
}

const datasets::ObjectModel& SceneSampler::ModelOf(int obj_id) const {
  for (const datasets::ObjectModel& m : *models_) {
    if (m.id == obj_id) return m;
  }
  throw Error("SceneSampler", "no model with obj_id " + std::to_string(obj_id));
}

std::vector<PlacedObject> SceneSampler::PlaceObjects(int frame) const {
  const PlacementOptions& p = description_.placement;
  const auto arrangement = static_cast<std::uint64_t>(p.per_frame ? frame : 0);
  std::vector<PlacedObject> placed;
  std::vector<Footprint> footprints;
  for (std::size_t k = 0; k < model_index_.size(); ++k) {
    const datasets::ObjectModel& model = (*models_)[model_index_[k]];
    const RandomStream rng(description_.seed, "placement", {arrangement, k});
    bool lying = p.pose == PlacementPose::kLying;
    if (p.pose == PlacementPose::kMixed) lying = rng.Uniform(0) < p.lying_probability;
    const Rigid3d stable = StablePose(model, lying);
    const double radius = FootprintOf(model, stable).radius;
    bool done = false;
    for (int a = 0; a < p.max_attempts && !done; ++a) {
      const auto base = static_cast<std::uint64_t>(1 + 3 * a);
      const Eigen::Vector2d centre(rng.Uniform(base, p.region_min.x(), p.region_max.x()),
                                   rng.Uniform(base + 1, p.region_min.y(), p.region_max.y()));
      bool overlaps = false;
      for (const Footprint& other : footprints) {
        if ((other.centre - centre).norm() < other.radius + radius + p.min_gap) overlaps = true;
      }
      if (overlaps) continue;
      const double yaw = p.random_yaw ? rng.Uniform(base + 2, -std::numbers::pi, std::numbers::pi)
                                      : p.yaw_deg * kDegToRad;
      const Rigid3d world_from_stable(datasets::AxisAngle(Eigen::Vector3d::UnitZ(), yaw),
                                      Eigen::Vector3d(centre.x(), centre.y(), 0.0));
      placed.push_back(PlacedObject{model.id, world_from_stable * stable});
      footprints.push_back(Footprint{centre, radius});
      done = true;
    }
    if (!done) {
      throw Error("placement", "could not place object " + std::to_string(k) + " (" + model.name +
                                   ") without overlap in the region after " +
                                   std::to_string(p.max_attempts) +
                                   " attempts (enlarge placement.region or use fewer objects)");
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
  const double distance = rng.Uniform(0, c.distance[0], c.distance[1]);
  // Uniform over the area of the spherical zone: sin(elevation) uniform.
  const double s0 = std::sin(c.elevation_deg[0] * kDegToRad);
  const double s1 = std::sin(c.elevation_deg[1] * kDegToRad);
  const double elevation = std::asin(rng.Uniform(1, s0, s1));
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
  return scene;
}

SceneDescription TrainingSceneOf(const SceneDescription& test, const std::string& name) {
  GB_CHECK_MSG(test.train.has_value(), "TrainingSceneOf: the scene has no training views");
  const TrainingViewGrid& grid = *test.train;
  SceneDescription d = test;
  d.name = test.name + "/train/" + name;
  d.train.reset();
  d.placement.per_frame = false;  // frame 0's arrangement in every view
  if (!grid.clutter) {
    d.objects = {name};
    d.placement.pose = PlacementPose::kUpright;
    d.placement.region_min = d.placement.region_max = Eigen::Vector2d::Zero();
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
