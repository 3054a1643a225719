// A depth-only sensor with the IR camera's image, end to end: `glassbench render` writes no rgb/,
// writes ir_pattern/ and the IR camera's keys; inspect reads the dataset; a depth-only variant
// estimates on it, one that reads RGB says which scene lacks it.

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "glassbench/datasets/atomic_file.h"
#include "glassbench/datasets/bop_dataset.h"
#include "test_support.h"

namespace glassbench {
namespace {

namespace fs = std::filesystem;

using testing::RunGlassbench;

TEST(Sensors, DepthOnlySceneRendersInspectsAndEstimates) {
  testing::ScratchDir dir("sensors-depth-only");
  testing::WriteText(dir / "scene.yaml", R"(objects: [glass]
frames: 1
camera: {distance: [0.9, 0.9]}
sensor:
  preset: kinect_v1
  resolution: [160, 120]
  rgb: false
  ir_camera: {image: true, ambient: 0.02}
)");
  const testing::CommandResult render = RunGlassbench(
      "render " + (dir / "scene.yaml").string() + " --out " + (dir / "ds").string() + " --quiet");
  ASSERT_EQ(render.exit_code, 0) << render.output;
  const fs::path scene = dir / "ds/test/000001";
  EXPECT_FALSE(fs::exists(scene / "rgb"));
  EXPECT_TRUE(fs::exists(scene / "depth/000000.png"));
  EXPECT_TRUE(fs::exists(scene / "ir/000000.exr"));
  EXPECT_TRUE(fs::exists(scene / "ir_pattern/000000.png"));
  const std::string cameras = datasets::ReadFileToString(scene / "scene_camera.json");
  EXPECT_NE(cameras.find("ir_t_rgb2ir"), std::string::npos);
  const std::string meta = datasets::ReadFileToString(scene / "scene_meta.json");
  EXPECT_NE(meta.find("\"rgb\": false"), std::string::npos) << meta;
  const datasets::Observation obs = datasets::BopDataset::Open(dir / "ds").LoadObservation(1, 0);
  EXPECT_TRUE(obs.rgb.empty());
  EXPECT_FALSE(obs.depth.empty());
  ASSERT_FALSE(obs.ir_pattern.empty());
  EXPECT_DOUBLE_EQ(obs.rgb_from_ir->translation.x(), -0.025);

  const testing::CommandResult inspect = RunGlassbench("inspect " + (dir / "ds").string());
  EXPECT_EQ(inspect.exit_code, 0) << inspect.output;
  EXPECT_NE(inspect.output.find("1 with image files"), std::string::npos) << inspect.output;

  const testing::CommandResult depth_icp =
      RunGlassbench("estimate --dataset " + (dir / "ds").string() + " --variant depth_icp --out " +
                    (dir / "depth_icp_ds-test.csv").string() + " --quiet");
  EXPECT_EQ(depth_icp.exit_code, 0) << depth_icp.output;
  const testing::CommandResult lysenkov = RunGlassbench(
      "estimate --dataset " + (dir / "ds").string() + " --variant lysenkov2012 --out " +
      (dir / "lysenkov2012_ds-test.csv").string() + " --quiet");
  EXPECT_EQ(lysenkov.exit_code, 2);
  EXPECT_NE(lysenkov.output.find("scene 1 has no RGB image"), std::string::npos) << lysenkov.output;
}

// papers/003's depth-only frames in a suite: the render stage writes no rgb/, a depth-only variant
// runs, a variant that reads RGB is an error of the suite file naming the scene, before anything is
// rendered (not deep inside the method).
TEST(Sensors, DepthOnlySuiteRunsDepthVariantsAndNamesTheSceneForRgbOnes) {
  testing::ScratchDir dir("sensors-depth-only-suite");
  const std::string suite = R"(suite: depth_only
description: a depth-only sensor
seed: 3
sensor: {preset: kinect_v1, resolution: [160, 120], rgb: false}
render: {samples_per_pixel: 1}
scenes:
  - name: single
    objects: [milk_box_1]
    frames: 1
    camera: {distance: [0.9, 0.9]}
reports: {title: depth only, formats: [md], sections: [overview]}
variants:
)";
  testing::WriteText(dir / "depth.yaml", suite + "  - depth_icp\n");
  const testing::CommandResult depth = RunGlassbench(
      "run " + (dir / "depth.yaml").string() + " --out " + (dir / "depth").string() + " --quiet");
  EXPECT_EQ(depth.exit_code, 0) << depth.output;
  testing::WriteText(dir / "rgb.yaml", suite + "  - lysenkov2012\n");
  const testing::CommandResult rgb = RunGlassbench("run " + (dir / "rgb.yaml").string() +
                                                   " --out " + (dir / "rgb").string() + " --quiet");
  EXPECT_EQ(rgb.exit_code, 2) << rgb.output;
  EXPECT_NE(rgb.output.find("rgb.yaml:13: lysenkov2012 reads RGB images, and scene single"),
            std::string::npos)
      << rgb.output;
  EXPECT_FALSE(fs::exists(dir / "rgb" / "dataset")) << "rendered before the error";
}

}  // namespace
}  // namespace glassbench
