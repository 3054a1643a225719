// Props (simulator/props.h): the room's floor lies table_height below the table, clutter stands
// on the table clear of the objects and is drawn from the seed, props are rendered but not
// annotated, and the robot-head camera prior keeps the camera in its height band.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>

#include "glassbench/datasets/bop_dataset.h"
#include "glassbench/datasets/bop_gt_format.h"
#include "glassbench/datasets/error.h"
#include "glassbench/datasets/mesh_ops.h"
#include "glassbench/datasets/object_library.h"
#include "glassbench/scenarios/scene_yaml.h"
#include "glassbench/simulator/camera_path.h"
#include "glassbench/simulator/props.h"
#include "glassbench/simulator/renderer.h"
#include "glassbench/simulator/sampler.h"
#include "test_support.h"

namespace glassbench::sim {
namespace {

const char* kScene = R"(name: props
objects: [glass, middle_cup]
frames: 6
seed: 3
table: {size: [1.2, 0.8]}
placement: {pose: upright, region: [[-0.1, -0.1], [0.1, 0.1]], yaw: random, per_frame: true}
camera: {elevation_deg: [20, 35], height_m: [0.45, 0.75]}
sensor: {preset: kinect_v1, resolution: [160, 120]}
room: {table_height_m: 0.75, walls_m: [2.0, 2.0, 3.5, 1.0], furniture: 3}
clutter: {count: [2, 4], radius_m: [0.12, 0.3]}
)";

std::vector<datasets::ObjectModel> Models(const SceneDescription& d) {
  return scenarios::SceneModels(d.ModelNames(), nullptr);
}

TEST(Props, RoomFloorLiesTableHeightBelowTheTable) {
  SceneDescription d = scenarios::ParseSceneYaml(kScene, "props.yaml");
  d.clutter = ClutterOptions{};
  const std::vector<datasets::ObjectModel> models = Models(d);
  const SceneSampler sampler(models, d);
  ASSERT_EQ(sampler.prop_models().size(), 1u);  // the room
  Scene scene = sampler.Sample(0);
  // Looking straight down from 1 m over the table top, beside the table (x = 1.2 m; the table
  // ends at 0.6 m and the furniture stands against the walls).
  scene.world_from_cam = LookAt(Eigen::Vector3d(1.2, -0.3, 1.0), Eigen::Vector3d(1.2, -0.3, -1.0),
                                Eigen::Vector3d::UnitY());
  std::vector<datasets::ObjectModel> drawn = models;
  drawn.insert(drawn.end(), sampler.prop_models().begin(), sampler.prop_models().end());
  RenderOptions options;
  options.render_rgb = false;
  options.threads = 1;
  const Renderer renderer(drawn, options);
  const RenderedFrame frame = renderer.Render(scene, 1, 0, 1);
  const cv::Mat& ideal = frame.ground_truth.depth_ideal;
  EXPECT_NEAR(ideal.at<float>(60, 80), 1.75, 1e-4);
  // The Kinect measures it (1.75 m is in its range), within its quantisation and noise.
  EXPECT_NEAR(frame.observation.depth.at<float>(60, 80), 1.75, 0.03);
}

TEST(Props, ClutterStandsOnTheTableClearOfTheObjectsAndIsNotAnnotated) {
  const SceneDescription d = scenarios::ParseSceneYaml(kScene, "props.yaml");
  const std::vector<datasets::ObjectModel> models = Models(d);
  const SceneSampler sampler(models, d);
  ASSERT_EQ(sampler.prop_models().size(), 4u);  // room + three kinds
  for (int f = 0; f < d.frames; ++f) {
    const Scene scene = sampler.Sample(f);
    std::vector<Footprint> objects, clutter;
    for (const PlacedObject& o : scene.objects) {
      if (o.obj_id == kFirstPropId) continue;  // the room
      const auto& pool = IsProp(o.obj_id) ? sampler.prop_models() : models;
      const auto m = std::find_if(pool.begin(), pool.end(),
                                  [&](const datasets::ObjectModel& x) { return x.id == o.obj_id; });
      ASSERT_NE(m, pool.end());
      (IsProp(o.obj_id) ? clutter : objects).push_back(FootprintOf(*m, o.world_from_obj));
      // Standing on the table: the lowest vertex kContactGap over it (StablePose).
      double lowest = 1e9;
      for (const Eigen::Vector3d& v : m->mesh.vertices)
        lowest = std::min(lowest, (o.world_from_obj * v).z());
      EXPECT_NEAR(lowest, kContactGap, 1e-6);
    }
    EXPECT_EQ(objects.size(), 2u);
    EXPECT_GE(clutter.size(), 1u);
    EXPECT_LE(clutter.size(), 4u);
    for (const Footprint& c : clutter) {
      EXPECT_LE(std::abs(c.centre.x()) + c.radius, 0.6 + 1e-9);
      EXPECT_LE(std::abs(c.centre.y()) + c.radius, 0.4 + 1e-9);
      for (const Footprint& o : objects)
        EXPECT_GE((c.centre - o.centre).norm(), c.radius + o.radius + d.clutter.min_gap - 1e-9);
    }
    // The robot-head prior: the camera 0.45-0.75 m over the table top, 20-35 deg elevation.
    EXPECT_GE(scene.world_from_cam.translation.z(), 0.45 - 1e-9);
    EXPECT_LE(scene.world_from_cam.translation.z(), 0.75 + 1e-9);
  }
  // A pure function of the seed.
  EXPECT_EQ(sampler.Sample(2).objects.size(), SceneSampler(models, d).Sample(2).objects.size());

  // Rendered into a dataset: only the two objects are annotated.
  testing::ScratchDir dir("props");
  SceneDescription two = d;
  two.frames = 1;
  datasets::WriteModels(dir.path(), models);
  scenarios::RenderSceneOptions options;
  options.samples_per_pixel = 1;
  options.progress = false;
  std::ostringstream progress;
  scenarios::RenderSceneFrames(two, dir.path(), options, progress);
  const datasets::SceneGt gt = datasets::ReadSceneGt(dir / "test/000001/scene_gt.json");
  ASSERT_EQ(gt.at(0).size(), 2u);
  for (const datasets::GtPose& p : gt.at(0)) EXPECT_FALSE(IsProp(p.obj_id));
}

TEST(Props, FixedPropsStandWhereTheLayoutPutsThem) {
  // The desk kinds at fixed places (the WG desk's layout): each upright, its own origin over
  // `at`, turned by yaw_deg, in every frame; one that meets an object's footprint is left out of
  // that frame; one off the table is an error naming it.
  const std::string layout = std::string(kScene) +
                             "  fixed:\n"
                             "    - {kind: keyboard, at: [0.4, -0.1], yaw_deg: 90}\n"
                             "    - {kind: monitor, at: [-0.3, 0.28]}\n"
                             "    - {kind: legal_pad, at: [0.0, 0.0]}\n";
  std::string text = layout;
  text.replace(text.find("clutter: {count: [2, 4], radius_m: [0.12, 0.3]}"),
               std::string("clutter: {count: [2, 4], radius_m: [0.12, 0.3]}").size(),
               "clutter:\n  count: [0, 0]");
  const SceneDescription d = scenarios::ParseSceneYaml(text, "layout.yaml");
  ASSERT_EQ(d.clutter.fixed.size(), 3u);
  const std::vector<datasets::ObjectModel> models = Models(d);
  const SceneSampler sampler(models, d);
  ASSERT_EQ(sampler.prop_models().size(), 1u + 3u + 3u);  // room, the default kinds, the desk's
  int pads = 0;
  for (int f = 0; f < d.frames; ++f) {
    const Scene scene = sampler.Sample(f);
    bool keyboard = false, monitor = false;
    for (const PlacedObject& o : scene.objects) {
      const auto& props = sampler.prop_models();
      const auto m = std::find_if(props.begin(), props.end(),
                                  [&](const datasets::ObjectModel& x) { return x.id == o.obj_id; });
      if (m == props.end() || o.obj_id == kFirstPropId) continue;
      const Eigen::Vector3d origin = o.world_from_obj * Eigen::Vector3d::Zero();
      if (m->name == "prop/keyboard") {
        keyboard = true;
        EXPECT_NEAR(origin.x(), 0.4, 1e-9);
        EXPECT_NEAR(origin.y(), -0.1, 1e-9);
        // Turned by 90 deg: its long side (own x) along the table's y.
        const Eigen::Vector3d x_axis = o.world_from_obj.rotation * Eigen::Vector3d::UnitX();
        EXPECT_NEAR(std::abs(x_axis.y()), 1.0, 1e-9);
      }
      if (m->name == "prop/monitor") monitor = true;
      if (m->name == "prop/legal_pad") ++pads;
    }
    EXPECT_TRUE(keyboard && monitor) << f;  // clear of the objects (region +-0.1 m)
  }
  // The pad at the table centre lies under the objects' region: left out whenever it meets one.
  EXPECT_LT(pads, d.frames);
  // A prop may overhang the table's edge when its origin lies over the table (the pad's middle at
  // 0.55 m of the table's 0.6 m half-width, its side 0.05 m beyond the edge)...
  std::string over = text;
  over.replace(over.find("at: [0.0, 0.0]"), std::string("at: [0.0, 0.0]").size(),
               "at: [0.55, 0.0], height_m: 0.02");
  const SceneSampler overhang(models, scenarios::ParseSceneYaml(over, "over.yaml"));
  bool pad_found = false;
  for (const PlacedObject& o : overhang.Sample(0).objects) {
    const auto& props = overhang.prop_models();
    const auto m = std::find_if(props.begin(), props.end(),
                                [&](const datasets::ObjectModel& x) { return x.id == o.obj_id; });
    if (m == props.end() || m->name != "prop/legal_pad") continue;
    pad_found = true;
    double lowest = 1e9, right = -1e9;
    for (const Eigen::Vector3d& v : m->mesh.vertices) {
      lowest = std::min(lowest, (o.world_from_obj * v).z());
      right = std::max(right, (o.world_from_obj * v).x());
    }
    EXPECT_NEAR(lowest, 0.02 + kContactGap, 1e-9);  // its base height_m over the table top
    EXPECT_NEAR(right, 0.55 + 0.108, 1e-9);
  }
  EXPECT_TRUE(pad_found);
  // ...but one whose origin is off the table, or that reaches behind the wall, is an error.
  std::string off = text;
  off.replace(off.find("at: [-0.3, 0.28]"), std::string("at: [-0.3, 0.28]").size(),
              "at: [-0.62, 0.28]");
  GB_EXPECT_ERROR((void)SceneSampler(models, scenarios::ParseSceneYaml(off, "off.yaml")),
                  "clutter.fixed[1]", "monitor", "does not stand on the table");
  std::string behind = text;
  behind.replace(behind.find("table: {size: [1.2, 0.8]}"),
                 std::string("table: {size: [1.2, 0.8]}").size(),
                 "table: {size: [1.2, 0.8]}\nbackground: {wall: true, distance: 0.3}");
  GB_EXPECT_ERROR((void)SceneSampler(models, scenarios::ParseSceneYaml(behind, "behind.yaml")),
                  "clutter.fixed[1]", "monitor", "reaches behind the wall");
  std::string missing = text;
  missing.replace(missing.find("kind: monitor, "), std::string("kind: monitor, ").size(), "");
  GB_EXPECT_ERROR(scenarios::ParseSceneYaml(missing, "missing.yaml"), "missing.yaml",
                  "clutter.fixed[1].kind", "missing");
}

TEST(Props, EveryProceduralKindStandsOnItsOriginWithOutwardFaces) {
  // Each kind: faces outward (positive signed volume; boxes and prisms each closed), none
  // degenerate, every face a material of its own list, standing on z = 0 over its origin.
  ClutterOptions all;
  all.kinds = ProceduralClutterKinds();
  all.count_max = 1;
  const std::vector<datasets::ObjectModel> models = MakePropModels(RoomOptions{}, all, 1);
  ASSERT_EQ(models.size(), all.kinds.size());
  for (const datasets::ObjectModel& m : models) {
    SCOPED_TRACE(m.name);
    const datasets::MeshTopologyReport t = datasets::AnalyzeTopology(m.mesh, 0.0);
    EXPECT_EQ(t.degenerate_faces, 0);
    EXPECT_GT(t.volume, 0.0);
    ASSERT_EQ(m.mesh.face_materials.empty() ? m.mesh.faces.size() : m.mesh.face_materials.size(),
              m.mesh.faces.size());
    for (const int material : m.mesh.face_materials)
      EXPECT_LT(material, static_cast<int>(m.materials.size()));
    const datasets::Aabb box = datasets::ComputeBounds(m.mesh.vertices);
    EXPECT_NEAR(box.min.z(), 0.0, 1e-12);
    EXPECT_TRUE(box.min.x() < 0.0 && box.max.x() > 0.0 && box.min.y() < 0.0 && box.max.y() > 0.0);
    if (m.name == "prop/monitor_v_foot") {
      // Its boxes and two prongs (0.06 m wide, 0.012 m thick, from the neck to tips 0.13 m aside
      // and 0.15 m forward): an inward-facing prong would take twice its volume off.
      const double prong = 0.06 * std::hypot(0.13, 0.15) * 0.012;
      const double boxes = 0.07 * 0.04 * 0.238 + 0.56 * 0.05 * 0.37 + 0.52 * 0.002 * 0.32 +
                           0.52 * 0.0001 * 0.012 + 14 * 0.008 * 0.0001 * 0.008;
      EXPECT_NEAR(t.volume, 2.0 * prong + boxes, 1e-9);
    }
  }
}

TEST(Props, BadKeysAreErrors) {
  const std::string scene = kScene;
  auto with = [&](const std::string& from, const std::string& to) {
    std::string text = scene;
    text.replace(text.find(from), from.size(), to);
    return text;
  };
  GB_EXPECT_ERROR(
      scenarios::ParseSceneYaml(with("radius_m: [0.12, 0.3]", "kinds: [teapot]"), "bad.yaml"),
      "bad.yaml:10: clutter.kinds", "unknown kind \"teapot\"");
  GB_EXPECT_ERROR(
      scenarios::ParseSceneYaml(with("radius_m: [0.12, 0.3]", "kinds: [glass]"), "bad.yaml"),
      "clutter.kinds", "not opaque");
  GB_EXPECT_ERROR(scenarios::ParseSceneYaml(with("furniture: 3", "sofa: 1"), "bad.yaml"),
                  "bad.yaml:9: room", "sofa");
  GB_EXPECT_ERROR(scenarios::ParseSceneYaml(with("[2, 4]", "[4, 2]"), "bad.yaml"),
                  "bad.yaml:10: clutter.count");
}

}  // namespace
}  // namespace glassbench::sim
