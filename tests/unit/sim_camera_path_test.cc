// Camera paths (camera_path.h): analytic poses of fixed, orbit, burst and scripted views, segments
// and roles, and their scene-file syntax (scene_yaml.h).

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "glassbench/datasets/error.h"
#include "glassbench/datasets/object_library.h"
#include "glassbench/scenarios/scene_yaml.h"
#include "glassbench/simulator/camera_path.h"
#include "glassbench/simulator/sampler.h"
#include "test_support.h"

namespace glassbench::sim {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

// The pixel a world point projects to, by the pinhole model written out (not the renderer's code).
Eigen::Vector2d Project(const Rigid3d& world_from_cam, const CameraIntrinsics& k,
                        const Eigen::Vector3d& p_in_world) {
  const Eigen::Vector3d p =
      world_from_cam.rotation.transpose() * (p_in_world - world_from_cam.translation);
  return {k.fx * p.x() / p.z() + k.cx, k.fy * p.y() / p.z() + k.cy};
}

std::vector<datasets::ObjectModel> Models() { return {datasets::MakeLibraryObject("glass")}; }

TEST(CameraPath, FixedCameraProjectsItsTargetToThePrincipalPointAndIgnoresTheObjects) {
  SceneDescription d;
  d.objects = {"glass"};
  d.frames = 3;
  d.placement.per_frame = true;  // the objects move, the camera must not
  CameraSegment fixed;
  fixed.kind = CameraPathKind::kFixed;
  fixed.view.eye = Eigen::Vector3d(0.3, -0.8, 0.6);
  fixed.view.target = Eigen::Vector3d(0.05, 0.1, 0.0);
  d.camera_path.segments = {fixed};
  const std::vector<datasets::ObjectModel> models = Models();
  const SceneSampler sampler(models, d);
  const CameraIntrinsics& k = d.sensor.camera;
  for (int f = 0; f < 3; ++f) {
    const Scene scene = sampler.Sample(f);
    EXPECT_TRUE(scene.world_from_cam.translation.isApprox(*&fixed.view.eye, 1e-12));
    const Eigen::Vector2d uv = Project(scene.world_from_cam, k, *fixed.view.target);
    EXPECT_NEAR(uv.x(), k.cx, 1e-9);
    EXPECT_NEAR(uv.y(), k.cy, 1e-9);
    // A known point above the target appears above the principal point (image up = world up),
    // and one to the right of the view (right = forward x up) on the right.
    const Eigen::Vector3d forward = (*fixed.view.target - fixed.view.eye).normalized();
    const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ()).normalized();
    EXPECT_LT(
        Project(scene.world_from_cam, k, *fixed.view.target + 0.05 * Eigen::Vector3d::UnitZ()).y(),
        k.cy);
    EXPECT_GT(Project(scene.world_from_cam, k, *fixed.view.target + 0.05 * right).x(), k.cx);
  }
  EXPECT_FALSE(sampler.PlaceObjects(0)[0].world_from_obj.translation.isApprox(
      sampler.PlaceObjects(1)[0].world_from_obj.translation));
}

TEST(CameraPath, OrbitPosesLieOnTheCircleAtTheirAzimuths) {
  CameraSegment orbit;
  orbit.kind = CameraPathKind::kOrbit;
  orbit.start_azimuth_deg = -30.0;
  orbit.azimuth_step_deg = 40.0;
  orbit.elevation_deg = 35.0;
  orbit.distance = 0.9;
  orbit.view.target = Eigen::Vector3d(0.1, -0.05, 0.07);
  orbit.frames = 9;
  for (int i = 0; i < 9; ++i) {
    const Rigid3d world_from_cam = SegmentCamera(orbit, i, Eigen::Vector3d::Zero());
    const Eigen::Vector3d offset = world_from_cam.translation - *orbit.view.target;
    EXPECT_NEAR(offset.norm(), 0.9, 1e-12);
    EXPECT_NEAR(std::asin(offset.z() / offset.norm()), 35.0 * kDegToRad, 1e-12);
    // Azimuth 0 = from -y, counter-clockwise seen from above.
    const double azimuth = std::atan2(offset.x(), -offset.y());
    const double want = std::remainder((-30.0 + 40.0 * i) * kDegToRad, 2.0 * std::numbers::pi);
    EXPECT_NEAR(std::remainder(azimuth - want, 2.0 * std::numbers::pi), 0.0, 1e-12) << i;
    // Looking at the target.
    EXPECT_TRUE(world_from_cam.rotation.col(2).isApprox(-offset.normalized(), 1e-12));
    EXPECT_TRUE(datasets::IsRotation(world_from_cam.rotation));
  }
}

TEST(CameraPath, BurstStepsAlongACameraAxisWithTheOrientationHeld) {
  CameraSegment burst;
  burst.kind = CameraPathKind::kBurst;
  burst.view.eye = Eigen::Vector3d(0.0, -0.7, 0.4);
  burst.view.target = Eigen::Vector3d(0.0, 0.0, 0.05);
  burst.step = 0.01;
  burst.axis_in_cam = Eigen::Vector3d(2.0, 0.0, 0.0);  // normalised: the camera's x
  burst.frames = 5;
  const Rigid3d first = SegmentCamera(burst, 0, Eigen::Vector3d::Zero());
  for (int i = 1; i < 5; ++i) {
    const Rigid3d cam = SegmentCamera(burst, i, Eigen::Vector3d::Zero());
    EXPECT_TRUE(cam.rotation.isApprox(first.rotation, 1e-15));
    const Eigen::Vector3d move_in_first =
        first.rotation.transpose() * (cam.translation - first.translation);
    EXPECT_NEAR(move_in_first.x(), 0.01 * i, 1e-12);
    EXPECT_NEAR(move_in_first.y(), 0.0, 1e-12);
    EXPECT_NEAR(move_in_first.z(), 0.0, 1e-12);
  }
}

TEST(CameraPath, SegmentsGiveFramesTheirCamerasAndRoles) {
  SceneDescription d;
  d.objects = {"glass"};
  CameraSegment burst;
  burst.kind = CameraPathKind::kBurst;
  burst.frames = 3;
  burst.role = "detect";
  burst.view.eye = Eigen::Vector3d(0.0, -0.8, 0.5);
  CameraSegment side;
  side.kind = CameraPathKind::kViews;
  side.role = "locate";
  for (double x : {-0.5, 0.5})
    side.views.push_back({Eigen::Vector3d(x, -0.5, 0.05), {}, Eigen::Vector3d::UnitZ()});
  CameraSegment reference;
  reference.kind = CameraPathKind::kFixed;
  reference.frames = 1;
  reference.role = "reference";
  reference.view.eye = Eigen::Vector3d(0.0, -0.8, 0.5);
  d.camera_path.segments = {burst, side, reference};
  d.frames = 6;
  EXPECT_EQ(d.camera_path.Length(), 6);
  EXPECT_EQ(d.camera_path.Locate(4), std::make_pair(1, 1));
  EXPECT_EQ(d.camera_path.RoleOf(0), "detect");
  EXPECT_EQ(d.camera_path.RoleOf(3), "locate");
  EXPECT_EQ(d.camera_path.RoleOf(5), "reference");
  const std::vector<datasets::ObjectModel> models = Models();
  const SceneSampler sampler(models, d);
  // Views without a target look at the objects' bounding-box centre: at the image centre.
  const Scene s4 = sampler.Sample(4);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
  for (const Eigen::Vector3d& v : models[0].mesh.vertices) {
    const Eigen::Vector3d w = s4.objects[0].world_from_obj * v;
    lo = lo.cwiseMin(w);
    hi = hi.cwiseMax(w);
  }
  const Eigen::Vector2d uv = Project(s4.world_from_cam, d.sensor.camera, 0.5 * (lo + hi));
  EXPECT_NEAR(uv.x(), d.sensor.camera.cx, 1e-6);
  EXPECT_NEAR(uv.y(), d.sensor.camera.cy, 1e-6);
  EXPECT_TRUE(s4.world_from_cam.translation.isApprox(Eigen::Vector3d(0.5, -0.5, 0.05)));
  // The burst's last image and the reference differ by two steps along x.
  EXPECT_NEAR(
      (sampler.Sample(2).world_from_cam.translation - sampler.Sample(5).world_from_cam.translation)
          .norm(),
      0.02, 1e-12);
  // More frames than the path holds: an error naming frames.
  d.frames = 7;
  GB_EXPECT_ERROR(SceneSampler(models, d), "frames", "6 images");
}

TEST(CameraPath, TheDefaultHemisphereIsUnchanged) {
  // The default path draws exactly what the sampler drew before paths existed: the camera of a
  // frame depends on (seed, frame) alone, looks at the objects, and an explicit hemisphere segment
  // is the same path.
  SceneDescription d;
  d.objects = {"glass"};
  d.frames = 4;
  d.seed = 7;
  const std::vector<datasets::ObjectModel> models = Models();
  const SceneSampler a(models, d);
  d.camera_path.segments = {CameraSegment{.kind = CameraPathKind::kHemisphere, .frames = 4}};
  const SceneSampler b(models, d);
  for (int f = 0; f < 4; ++f) {
    EXPECT_EQ(a.Sample(f).world_from_cam.rotation, b.Sample(f).world_from_cam.rotation);
    EXPECT_EQ(a.Sample(f).world_from_cam.translation, b.Sample(f).world_from_cam.translation);
  }
}

TEST(CameraPath, TrainingViewsRingTheObjectWithoutTheWall) {
  SceneDescription test;
  test.objects = {"glass"};
  test.wall.enabled = true;  // at y = 0.6: the rings pass behind it
  test.train = TrainingViewGrid{.elevations_deg = {20.0, 50.0}, .azimuths = 6, .distance = 0.9};
  const SceneDescription train = TrainingSceneOf(test, "glass");
  EXPECT_FALSE(train.wall.enabled);
  EXPECT_EQ(train.frames, 12);
  const std::vector<datasets::ObjectModel> models = Models();
  const SceneSampler sampler(models, train);
  for (int f = 0; f < train.frames; ++f) {
    const Scene scene = sampler.Sample(f);
    ASSERT_EQ(scene.objects.size(), 1u);
    // The object stands at the table centre; the camera is on ring f / 6 at azimuth 60 (f % 6)
    // degrees, 0.9 m from the object's box centre, which it sees at the principal point.
    EXPECT_NEAR(scene.objects[0].world_from_obj.translation.head<2>().norm(), 0.0, 1e-9);
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
    for (const Eigen::Vector3d& v : models[0].mesh.vertices) {
      lo = lo.cwiseMin(scene.objects[0].world_from_obj * v);
      hi = hi.cwiseMax(scene.objects[0].world_from_obj * v);
    }
    const Eigen::Vector3d centre = 0.5 * (lo + hi);
    const Eigen::Vector3d offset = scene.world_from_cam.translation - centre;
    EXPECT_NEAR(offset.norm(), 0.9, 1e-9);
    EXPECT_NEAR(std::asin(offset.z() / 0.9), (f < 6 ? 20.0 : 50.0) * kDegToRad, 1e-9);
    const double azimuth = std::atan2(offset.x(), -offset.y());
    EXPECT_NEAR(std::remainder(azimuth - 60.0 * (f % 6) * kDegToRad, 2.0 * std::numbers::pi), 0.0,
                1e-9);
    const Eigen::Vector2d uv = Project(scene.world_from_cam, train.sensor.camera, centre);
    EXPECT_NEAR(uv.x(), train.sensor.camera.cx, 1e-6);
    EXPECT_NEAR(uv.y(), train.sensor.camera.cy, 1e-6);
  }
}

TEST(SceneYaml, ParsesCameraPaths) {
  const SceneDescription d = scenarios::ParseSceneYaml(R"(
objects: [glass]
camera:
  segments:
    - {path: burst, frames: 4, step: 0.02, axis: [1, 0, 0], eye: [0, -0.8, 0.5], role: detect}
    - path: views
      role: locate
      views:
        - {eye: [-0.6, 0, 0.05], target: [0, 0, 0.05]}
        - {eye: [0.6, 0, 0.05], target: [0, 0, 0.05]}
    - {path: orbit, frames: 3, start_azimuth_deg: 10, azimuth_step_deg: 120, elevation_deg: 40, distance: 0.9}
    - {path: fixed, eye: [0, -0.8, 0.5], target: [0, 0, 0], role: reference}
)",
                                                       "paths.yaml");
  EXPECT_EQ(d.frames, 10);  // the path's length
  ASSERT_EQ(d.camera_path.segments.size(), 4u);
  EXPECT_EQ(d.camera_path.segments[0].kind, CameraPathKind::kBurst);
  EXPECT_DOUBLE_EQ(d.camera_path.segments[0].step, 0.02);
  EXPECT_EQ(d.camera_path.segments[1].views.size(), 2u);
  EXPECT_EQ(*d.camera_path.segments[1].views[1].target, Eigen::Vector3d(0, 0, 0.05));
  EXPECT_DOUBLE_EQ(d.camera_path.segments[2].azimuth_step_deg, 120.0);
  EXPECT_EQ(d.camera_path.segments[3].frames, 1);
  EXPECT_EQ(d.camera_path.RoleOf(9), "reference");
  // The path is part of the resolved description (what suites hash and resume compares).
  const std::vector<datasets::ObjectModel> models = Models();
  const std::string json = scenarios::SceneDescriptionToJson(d, SceneSampler(models, d).Sample(0));
  EXPECT_NE(json.find("\"path\":\"burst\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"role\":\"reference\""), std::string::npos);

  // One segment over every frame.
  const SceneDescription o = scenarios::ParseSceneYaml(
      "objects: [glass]\nframes: 8\ncamera: {path: orbit, azimuth_step_deg: 45, distance: 1.1, "
      "elevation_deg: 20}\n",
      "o.yaml");
  EXPECT_EQ(o.frames, 8);
  EXPECT_EQ(o.camera_path.Length(), 0);
  EXPECT_DOUBLE_EQ(o.camera_path.segments[0].distance, 1.1);
}

TEST(SceneYaml, MalformedCameraPathsNameFileLineAndKey) {
  GB_EXPECT_ERROR(scenarios::ParseSceneYaml("objects: [glass]\ncamera: {path: spiral}\n", "c.yaml"),
                  "c.yaml:2", "camera.path", "spiral", "orbit");
  GB_EXPECT_ERROR(scenarios::ParseSceneYaml("objects: [glass]\ncamera: {path: fixed}\n", "c.yaml"),
                  "camera.eye", "missing");
  GB_EXPECT_ERROR(scenarios::ParseSceneYaml(
                      "objects: [glass]\ncamera:\n  segments:\n    - {frames: 2}\n", "c.yaml"),
                  "camera.segments[0].path", "missing");
  GB_EXPECT_ERROR(scenarios::ParseSceneYaml("objects: [glass]\ncamera:\n  path: views\n  views:\n  "
                                            "  - {eye: [0, 0, 1], target: [0, 0, 0]}\n",
                                            "c.yaml"),
                  "c.yaml:3", "parallel to up");
  GB_EXPECT_ERROR(scenarios::ParseSceneYaml(
                      "objects: [glass]\nframes: 5\ncamera:\n  segments:\n    - {path: fixed, "
                      "eye: [0, -1, 0.5], target: [0, 0, 0], frames: 2}\n",
                      "c.yaml"),
                  "c.yaml:2", "frames", "2 images");
  // An orbit's distance is a number; the hemisphere's keys are unknown on an orbit.
  GB_EXPECT_ERROR(scenarios::ParseSceneYaml(
                      "objects: [glass]\ncamera: {path: orbit, distance: [0.8, 0.9]}\n", "c.yaml"),
                  "c.yaml:2", "camera.distance", "a number");
  GB_EXPECT_ERROR(scenarios::ParseSceneYaml(
                      "objects: [glass]\ncamera: {path: orbit, look_at_jitter: 0.1}\n", "c.yaml"),
                  "c.yaml:2", "camera.look_at_jitter", "unknown key");
  GB_EXPECT_ERROR(
      scenarios::ParseSceneYaml(
          "objects: [glass]\ncamera: {path: fixed, eye: [0, -1, 0.5], role: \"a b\"}\n", "c.yaml"),
      "camera.role", "letters");
}

}  // namespace
}  // namespace glassbench::sim
