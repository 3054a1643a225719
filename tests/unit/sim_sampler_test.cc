// The scene sampler (sampler.h) and the scene file parser (scenarios/scene_yaml.h).

#include <cmath>
#include <limits>
#include <numbers>
#include <set>

#include <gtest/gtest.h>

#include "glassbench/datasets/error.h"
#include "glassbench/datasets/object_library.h"
#include "glassbench/scenarios/scene_yaml.h"
#include "glassbench/simulator/sampler.h"
#include "test_support.h"

namespace glassbench::sim {
namespace {

std::vector<datasets::ObjectModel> Models() {
  return {datasets::MakeLibraryObject("glass"), datasets::MakeLibraryObject("wine_glass"),
          datasets::MakeLibraryObject("bottle")};
}

SceneDescription ThreeObjects(std::uint64_t seed) {
  SceneDescription d;
  d.objects = {"glass", "wine_glass", "bottle"};
  d.seed = seed;
  d.placement.per_frame = true;
  return d;
}

double MinZ(const datasets::ObjectModel& m, const Rigid3d& world_from_obj) {
  double z = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& v : m.mesh.vertices) z = std::min(z, (world_from_obj * v).z());
  return z;
}

TEST(SceneSampler, ObjectsStandOnTheTableWithoutOverlap) {
  const std::vector<datasets::ObjectModel> models = Models();
  for (PlacementPose pose :
       {PlacementPose::kUpright, PlacementPose::kLying, PlacementPose::kMixed}) {
    SceneDescription d = ThreeObjects(5);
    d.placement.pose = pose;
    d.placement.region_min = Eigen::Vector2d(-0.25, -0.2);
    d.placement.region_max = Eigen::Vector2d(0.25, 0.2);
    const SceneSampler sampler(models, d);
    for (int frame = 0; frame < 10; ++frame) {
      const std::vector<PlacedObject> placed = sampler.PlaceObjects(frame);
      ASSERT_EQ(placed.size(), 3u);
      std::vector<Footprint> footprints;
      for (const PlacedObject& p : placed) {
        const datasets::ObjectModel& m = sampler.ModelOf(p.obj_id);
        EXPECT_NEAR(MinZ(m, p.world_from_obj), kContactGap, 1e-9) << ToString(pose);
        EXPECT_TRUE(datasets::IsRotation(p.world_from_obj.rotation));
        const Eigen::Vector3d up = p.world_from_obj.rotation * m.up_axis_in_obj;
        if (pose == PlacementPose::kUpright) {
          EXPECT_NEAR(up.z(), 1.0, 1e-9);
        } else if (pose == PlacementPose::kLying) {
          EXPECT_NEAR(up.z(), 0.0, 1e-9);
        }
        footprints.push_back(FootprintOf(m, p.world_from_obj));
        const Eigen::Vector2d c = footprints.back().centre;
        EXPECT_TRUE((c.array() >= d.placement.region_min.array() - 1e-9).all());
        EXPECT_TRUE((c.array() <= d.placement.region_max.array() + 1e-9).all());
      }
      for (std::size_t i = 0; i < footprints.size(); ++i) {
        for (std::size_t j = i + 1; j < footprints.size(); ++j) {
          EXPECT_GE((footprints[i].centre - footprints[j].centre).norm(),
                    footprints[i].radius + footprints[j].radius + d.placement.min_gap - 1e-9)
              << "frame " << frame;
        }
      }
    }
  }
}

TEST(SceneSampler, YawVariesAndIsDeterministicPerSeed) {
  const std::vector<datasets::ObjectModel> models = Models();
  const SceneSampler a(models, ThreeObjects(1)), a2(models, ThreeObjects(1)),
      b(models, ThreeObjects(2));
  std::set<long> yaws;
  for (int frame = 0; frame < 8; ++frame) {
    const Scene s1 = a.Sample(frame), s2 = a2.Sample(frame), s3 = b.Sample(frame);
    for (std::size_t i = 0; i < s1.objects.size(); ++i) {
      EXPECT_EQ(s1.objects[i].world_from_obj.ToMatrix(), s2.objects[i].world_from_obj.ToMatrix());
      EXPECT_NE(s1.objects[i].world_from_obj.ToMatrix(), s3.objects[i].world_from_obj.ToMatrix());
      const Eigen::Matrix3d& r = s1.objects[i].world_from_obj.rotation;
      yaws.insert(std::lround(std::atan2(r(1, 0), r(0, 0)) * 100.0));
    }
    EXPECT_EQ(s1.world_from_cam.ToMatrix(), s2.world_from_cam.ToMatrix());
  }
  EXPECT_GT(yaws.size(), 20u);  // 24 draws, all different
  // Frame 5 does not depend on whether frames 0-4 were sampled.
  const SceneSampler fresh(models, ThreeObjects(1));
  EXPECT_EQ(fresh.Sample(5).world_from_cam.ToMatrix(), a.Sample(5).world_from_cam.ToMatrix());
}

TEST(SceneSampler, CameraLooksAtTheObjectsFromTheHemisphere) {
  const std::vector<datasets::ObjectModel> models = Models();
  SceneDescription d = ThreeObjects(3);
  d.camera.look_at_jitter = 0.0;
  const SceneSampler sampler(models, d);
  for (int frame = 0; frame < 20; ++frame) {
    const Scene scene = sampler.Sample(frame);
    const Rigid3d cam_from_world = scene.world_from_cam.Inverse();
    // The centre of the objects' bounding box projects to the principal point.
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
    for (const PlacedObject& p : scene.objects) {
      for (const Eigen::Vector3d& v : sampler.ModelOf(p.obj_id).mesh.vertices) {
        lo = lo.cwiseMin(p.world_from_obj * v);
        hi = hi.cwiseMax(p.world_from_obj * v);
      }
    }
    const Eigen::Vector3d target = 0.5 * (lo + hi);
    const Eigen::Vector3d t_in_cam = cam_from_world * target;
    const Eigen::Vector2d uv = scene.sensor.camera.Project(t_in_cam);
    EXPECT_NEAR(uv.x(), scene.sensor.camera.cx, 1e-6);
    EXPECT_NEAR(uv.y(), scene.sensor.camera.cy, 1e-6);
    const double distance = t_in_cam.norm();
    EXPECT_GE(distance, d.camera.distance[0] - 1e-9);
    EXPECT_LE(distance, d.camera.distance[1] + 1e-9);
    const Eigen::Vector3d offset = scene.world_from_cam.translation - target;
    const double elevation = std::asin(offset.z() / offset.norm()) * 180.0 / std::numbers::pi;
    EXPECT_GE(elevation, d.camera.elevation_deg[0] - 1e-6);
    EXPECT_LE(elevation, d.camera.elevation_deg[1] + 1e-6);
    const double azimuth = std::atan2(offset.x(), -offset.y()) * 180.0 / std::numbers::pi;
    EXPECT_GE(azimuth, d.camera.azimuth_deg[0] - 1e-6);
    EXPECT_LE(azimuth, d.camera.azimuth_deg[1] + 1e-6);
    // Image "up" is world up: the camera's y axis (down) points below the horizon.
    EXPECT_LT(scene.world_from_cam.rotation.col(1).z(), 0.0);
  }
}

TEST(SceneSampler, TooManyObjectsForTheRegionIsAnError) {
  const std::vector<datasets::ObjectModel> models = Models();
  SceneDescription d = ThreeObjects(1);
  d.placement.region_min = d.placement.region_max = Eigen::Vector2d::Zero();
  d.placement.max_attempts = 20;
  const SceneSampler sampler(models, d);
  GB_EXPECT_ERROR(sampler.PlaceObjects(0), "placement", "could not place");
  d.objects.push_back("bank");
  GB_EXPECT_ERROR(SceneSampler s(models, d), "objects[3]", "bank");
}

TEST(SceneSampler, FixedPlacesPutTheFootprintsThereOrNameTheOneThatCannotStand) {
  // placement.at: each object's footprint centre where given, in every frame; the yaw still
  // drawn; a wrong count, an overlap, an overhang or the wall is an error naming the place.
  const std::vector<datasets::ObjectModel> models = Models();
  SceneDescription d = ThreeObjects(4);
  d.placement.at = {{-0.2, 0.05}, {0.0, -0.1}, {0.2, 0.1}};
  const SceneSampler sampler(models, d);
  for (int frame = 0; frame < 3; ++frame) {
    const std::vector<PlacedObject> placed = sampler.PlaceObjects(frame);
    ASSERT_EQ(placed.size(), 3u);
    for (std::size_t k = 0; k < placed.size(); ++k) {
      const Footprint f = FootprintOf(sampler.ModelOf(placed[k].obj_id), placed[k].world_from_obj);
      EXPECT_NEAR((f.centre - d.placement.at[k]).norm(), 0.0, 1e-9) << k;
      EXPECT_NEAR(MinZ(sampler.ModelOf(placed[k].obj_id), placed[k].world_from_obj), kContactGap,
                  1e-9);
    }
  }
  SceneDescription two = d;
  two.placement.at.pop_back();
  GB_EXPECT_ERROR(SceneSampler(models, two).PlaceObjects(0), "placement.at",
                  "2 places for 3 objects");
  SceneDescription overlap = d;
  overlap.placement.at[2] = {0.01, -0.1};
  GB_EXPECT_ERROR(SceneSampler(models, overlap).PlaceObjects(0), "placement.at[2]", "bottle",
                  "within placement.min_gap");
  SceneDescription edge = d;
  edge.table.size = Eigen::Vector2d(0.42, 1.0);
  GB_EXPECT_ERROR(SceneSampler(models, edge).PlaceObjects(0), "placement.at[0]", "glass",
                  "over the table's edge");
  SceneDescription wall = d;
  wall.wall.enabled = true;
  wall.wall.distance = 0.12;
  GB_EXPECT_ERROR(SceneSampler(models, wall).PlaceObjects(0), "placement.at[2]",
                  "reaches the wall");
  // In a scene file: a place off the table names its line.
  const std::string yaml =
      "name: at\nobjects: [glass]\ntable: {size: [0.6, 0.6]}\n"
      "placement:\n  at: [[0.0, 0.1], [0.4, 0.0]]\n";
  GB_EXPECT_ERROR(scenarios::ParseSceneYaml(yaml, "at.yaml"), "at.yaml:5", "placement.at[1]",
                  "must lie on the table");
}

constexpr const char* kSceneYaml = R"(name: demo
objects: [glass, wine_glass]
frames: 12
seed: 99
table: {size: [1.0, 0.7], texture: wood, color: [0.5, 0.4, 0.3]}
background: {wall: true, distance: 0.5, texture: painting}
lighting: {preset: studio, intensity_scale: 1.5}
placement: {pose: mixed, region: [[-0.1, -0.1], [0.1, 0.1]], yaw: 30}
camera:
  distance: [0.7, 0.9]
  elevation_deg: [30, 50]
  azimuth_deg: [-20, 20]
  look_at_jitter: 0.01
sensor:
  preset: realsense_d435
  z_max: 3.0
  occlusion_band_px: 2
  glint_cos: 0.99
  surface_return_cos: 0.97
  max_window_warp_px: 3
  max_layer_gap_px: 6
  max_glass_interfaces: 4
  scatter_coverage: 0
  scatter_albedo: 0.2
  scatter_spot_size: 0.01
  ideal_depth: true
)";

TEST(SceneYaml, ParsesEveryKey) {
  const SceneDescription d = scenarios::ParseSceneYaml(kSceneYaml, "demo.yaml");
  EXPECT_EQ(d.name, "demo");
  EXPECT_EQ(d.objects, (std::vector<ObjectEntry>{"glass", "wine_glass"}));
  EXPECT_EQ(d.frames, 12);
  EXPECT_EQ(d.seed, 99u);
  EXPECT_EQ(d.table.size, Eigen::Vector2d(1.0, 0.7));
  EXPECT_EQ(d.table.texture.kind, TextureKind::kWood);
  EXPECT_TRUE(d.wall.enabled);
  EXPECT_EQ(d.wall.texture.kind, TextureKind::kPainting);
  EXPECT_EQ(d.lighting.preset, LightingPreset::kStudio);
  EXPECT_EQ(d.placement.pose, PlacementPose::kMixed);
  EXPECT_FALSE(d.placement.random_yaw);
  EXPECT_DOUBLE_EQ(d.placement.yaw_deg, 30.0);
  EXPECT_EQ(d.camera.distance, Eigen::Vector2d(0.7, 0.9));
  EXPECT_EQ(d.sensor.name, "realsense_d435");
  EXPECT_DOUBLE_EQ(d.sensor.depth.z_max, 3.0);
  EXPECT_DOUBLE_EQ(d.sensor.depth.baseline, 0.05);
  const DepthSensorOptions& s = d.sensor.depth;
  EXPECT_DOUBLE_EQ(s.glint_cos, 0.99);
  EXPECT_DOUBLE_EQ(s.surface_return_cos, 0.97);
  EXPECT_DOUBLE_EQ(s.max_window_warp_px, 3.0);
  EXPECT_DOUBLE_EQ(s.max_layer_gap_px, 6.0);
  EXPECT_EQ(s.OcclusionBandPx(), 2);
  EXPECT_EQ(MakeSensorPreset("realsense_d435").depth.OcclusionBandPx(), 4);  // half the 9 px window
  EXPECT_EQ(s.max_glass_interfaces, 4);
  EXPECT_DOUBLE_EQ(s.scatter_coverage, 0.0);
  EXPECT_DOUBLE_EQ(s.scatter_albedo, 0.2);
  EXPECT_DOUBLE_EQ(s.scatter_spot_size, 0.01);
  EXPECT_TRUE(s.ideal_depth);
  // The resolved description serialises.
  const std::vector<datasets::ObjectModel> models = Models();
  const std::string json = scenarios::SceneDescriptionToJson(d, SceneSampler(models, d).Sample(0));
  EXPECT_NE(json.find("\"preset\":\"studio\""), std::string::npos);
  EXPECT_NE(json.find("\"max_glass_interfaces\":4"), std::string::npos) << json;
  EXPECT_NE(json.find("\"realsense_d435\""), std::string::npos);
}

TEST(SceneYaml, MalformedFilesNameFileLineAndKey) {
  GB_EXPECT_ERROR(scenarios::ParseSceneYaml("objects: [glass]\nframse: 3\n", "s.yaml"), "s.yaml:2",
                  "framse", "unknown key");
  GB_EXPECT_ERROR(scenarios::ParseSceneYaml("objects: [glass]\ncamera:\n  distance: [0.5, 0.9]\n"
                                            "  elevation: [1, 2]\n",
                                            "s.yaml"),
                  "s.yaml:4", "camera.elevation", "unknown key");
  GB_EXPECT_ERROR(scenarios::ParseSceneYaml("objects: [glass]\nframes: many\n", "s.yaml"),
                  "s.yaml:2", "frames", "integer", "many");
  GB_EXPECT_ERROR(
      scenarios::ParseSceneYaml("objects: [glass]\n\ncamera: {distance: [0.5, 90]}\n", "s.yaml"),
      "s.yaml:3", "camera.distance[1]", "90");
  GB_EXPECT_ERROR(
      scenarios::ParseSceneYaml("objects: [glass]\ntable: {color: [0.5, 2, 0.5]}\n", "s.yaml"),
      "s.yaml:2", "table.color[1]");
  GB_EXPECT_ERROR(scenarios::ParseSceneYaml("frames: 2\nobjects: [glass, teapot]\n", "s.yaml"),
                  "s.yaml:2", "objects[1]", "teapot");
  GB_EXPECT_ERROR(
      scenarios::ParseSceneYaml("objects: [glass]\nsensor: {preset: kinect_v9}\n", "s.yaml"),
      "s.yaml:2", "sensor.preset", "kinect_v9");
  GB_EXPECT_ERROR(
      scenarios::ParseSceneYaml("objects: [glass]\nplacement: {pose: flying}\n", "s.yaml"),
      "s.yaml:2", "placement.pose", "flying");
  GB_EXPECT_ERROR(
      scenarios::ParseSceneYaml("objects: [glass]\nbackground: {wall: maybe}\n", "s.yaml"),
      "s.yaml:2", "background.wall", "maybe");
  GB_EXPECT_ERROR(scenarios::ParseSceneYaml("frames: 2\n", "s.yaml"), "s.yaml", "objects");
  GB_EXPECT_ERROR(scenarios::LoadSceneFile("/nonexistent/scene.yaml"), "/nonexistent/scene.yaml");
}

}  // namespace
}  // namespace glassbench::sim
