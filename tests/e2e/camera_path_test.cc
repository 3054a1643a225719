// Camera paths and splits end to end: a papers/001-like path (burst, side views, reference) with a
// train split through `glassbench render`, read back as a BOP dataset: the roles reach the
// observations, the targets file names the reference images only, the train split holds the
// training-view grid, resume keeps both splits, and a suite renders the same train split.

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "glassbench/datasets/atomic_file.h"
#include "glassbench/datasets/bop_dataset.h"
#include "glassbench/datasets/ground_truth.h"
#include "test_support.h"

namespace glassbench {
namespace {

namespace fs = std::filesystem;
using testing::RunGlassbench;

constexpr const char* kScene = R"(name: p001
objects: [goblet, wooden_cube]
seed: 3
sensor: {preset: kinect_v1, resolution: [160, 120]}
camera:
  segments:
    - {path: burst, frames: 3, eye: [0, -0.9, 0.45], target: [0, 0, 0.08], step: 0.01, role: detect}
    - path: views
      role: locate
      views:
        - {eye: [-0.9, 0, 0.15], target: [0, 0, 0.08]}
        - {eye: [0.9, 0, 0.15], target: [0, 0, 0.08]}
    - {path: fixed, eye: [0, -0.9, 0.45], target: [0, 0, 0.08], role: reference}
train: {elevation_deg: [30, 50], azimuths: 2, distance: 0.9}
)";

TEST(CameraPathRender, RolesTargetsAndTheTrainSplit) {
  testing::ScratchDir dir("camera-path");
  testing::WriteText(dir / "p001.yaml", kScene);
  const std::string render =
      "render " + (dir / "p001.yaml").string() + " --out " + (dir / "out").string() + " --spp 1";
  const testing::CommandResult r = RunGlassbench(render);
  ASSERT_EQ(r.exit_code, 0) << r.output;

  const datasets::BopDataset test = datasets::BopDataset::Open(dir / "out", "test");
  const datasets::BopScene& scene = test.scene(1);
  ASSERT_EQ(scene.image_ids.size(), 6u);  // the path's length
  EXPECT_EQ(test.LoadObservation(1, 0).role, "detect");
  EXPECT_EQ(test.LoadObservation(1, 3).role, "locate");
  EXPECT_EQ(test.LoadObservation(1, 5).role, "reference");
  // The burst moves 1 cm along the camera's x per image, the reference is the burst's start.
  const datasets::Rigid3d w0 = *test.LoadObservation(1, 0).world_from_cam;
  const datasets::Rigid3d w2 = *test.LoadObservation(1, 2).world_from_cam;
  const datasets::Rigid3d w5 = *test.LoadObservation(1, 5).world_from_cam;
  EXPECT_NEAR((w0.rotation.transpose() * (w2.translation - w0.translation)).x(), 0.02, 1e-6);
  EXPECT_NEAR((w5.translation - w0.translation).norm(), 0.0, 1e-6);
  // Only the reference image is a target (the rest of the path is the method's input).
  ASSERT_TRUE(test.test_targets().has_value());
  ASSERT_FALSE(test.test_targets()->empty());
  for (const datasets::TestTarget& t : *test.test_targets()) EXPECT_EQ(t.im_id, 5);

  // The train split: one scene per model (scene_id = obj_id), 2 x 2 views each.
  const datasets::AnnotatedDataset train = datasets::AnnotatedDataset::Open(dir / "out", "train");
  ASSERT_EQ(train.dataset().scenes().size(), 2u);
  for (const auto& [scene_id, s] : train.dataset().scenes()) {
    EXPECT_EQ(s.image_ids.size(), 4u);
    const datasets::SceneGt& gt = train.annotations(scene_id).gt;
    for (int im_id : s.image_ids) {
      ASSERT_EQ(gt.at(im_id).size(), 1u);
      EXPECT_EQ(gt.at(im_id)[0].obj_id, scene_id);
    }
  }

  // A second render resumes both splits without rendering anything.
  const testing::CommandResult again = RunGlassbench(render);
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("rendered 0 frames of"), std::string::npos) << again.output;
  EXPECT_EQ(again.output.find("afresh"), std::string::npos) << again.output;
  EXPECT_TRUE(fs::exists(dir / "out/test_targets_bop19.json"));

  // `inspect` shows the splits, the path and the roles.
  const testing::CommandResult inspect = RunGlassbench("inspect " + (dir / "out").string());
  ASSERT_EQ(inspect.exit_code, 0) << inspect.output;
  EXPECT_NE(inspect.output.find("train (2 scenes, 8 images)"), std::string::npos) << inspect.output;
  EXPECT_NE(inspect.output.find("burst x3 (detect), views x2 (locate), fixed x1 (reference)"),
            std::string::npos)
      << inspect.output;
  EXPECT_NE(inspect.output.find("reference"), std::string::npos);

  // --frames beyond the path is an error naming the flag.
  const testing::CommandResult beyond = RunGlassbench(render + " --frames 7");
  EXPECT_EQ(beyond.exit_code, 2);
  EXPECT_NE(beyond.output.find("--frames"), std::string::npos) << beyond.output;
}

TEST(CameraPathRender, ASuiteRendersItsTrainSplit) {
  testing::ScratchDir dir("camera-path-suite");
  testing::WriteText(dir / "suite.yaml", R"(suite: train_split
seed: 5
render: {samples_per_pixel: 1}
sensor: {preset: kinect_v1, resolution: [160, 120]}
train: {elevation_deg: [40], azimuths: 3, distance: 0.9}
scenes:
  - {name: one, objects: [wooden_cube], frames: 1}
  - {name: two, objects: [wooden_cube, glass], frames: 1}
variants: [depth_icp]
)");
  const testing::CommandResult r = RunGlassbench("run " + (dir / "suite.yaml").string() +
                                                 " --out " + (dir / "run").string() + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const datasets::BopDataset train = datasets::BopDataset::Open(dir / "run/dataset", "train");
  ASSERT_EQ(train.scenes().size(), 2u);  // the cube and the glass
  for (const auto& [scene_id, s] : train.scenes()) EXPECT_EQ(s.image_ids.size(), 3u);
  EXPECT_TRUE(fs::exists(dir / "run/dataset/test_targets_bop19.json"));
}

}  // namespace
}  // namespace glassbench
