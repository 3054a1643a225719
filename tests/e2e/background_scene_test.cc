// Scenes without objects (background images, `objects: []`) and with random object counts, end to
// end: render, inspect, oracle, evaluate, report, and a suite run that mixes them with objects.

#include <filesystem>
#include <map>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "glassbench/datasets/atomic_file.h"
#include "test_support.h"

namespace glassbench {
namespace {

namespace fs = std::filesystem;

using testing::RunGlassbench;
using RunResult = testing::CommandResult;

nlohmann::json ReadJson(const fs::path& path) {
  return nlohmann::json::parse(datasets::ReadFileToString(path));
}

TEST(BackgroundScene, RendersAndEvaluatesWithoutObjects) {
  testing::ScratchDir dir("background-scene");
  testing::WriteText(dir / "empty.yaml", R"(name: background
objects: []
frames: 2
table: {texture: wood}
background: {wall: true, distance: 0.5, texture: painting}
sensor: {preset: kinect_v1, resolution: [160, 120]}
)");
  const fs::path ds = dir / "ds";
  const RunResult render = RunGlassbench("render " + (dir / "empty.yaml").string() + " --out " +
                                         ds.string() + " --spp 1 --quiet --preview");
  ASSERT_EQ(render.exit_code, 0) << render.output;
  EXPECT_NE(render.output.find("0 objects"), std::string::npos) << render.output;
  const nlohmann::json gt = ReadJson(ds / "test/000001/scene_gt.json");
  ASSERT_EQ(gt.size(), 2u);
  for (const auto& [im, list] : gt.items()) EXPECT_TRUE(list.empty()) << im;
  EXPECT_TRUE(ReadJson(ds / "test/000001/scene_gt_info.json").at("0").empty());
  EXPECT_TRUE(ReadJson(ds / "models/models_info.json").empty());
  EXPECT_TRUE(fs::exists(ds / "test/000001/rgb/000001.png"));
  EXPECT_TRUE(fs::exists(ds / "test/000001/depth/000001.png"));

  const RunResult inspect = RunGlassbench("inspect " + ds.string());
  EXPECT_EQ(inspect.exit_code, 0) << inspect.output;
  const fs::path results = dir / "oracle_ds-test.csv";
  const RunResult oracle =
      RunGlassbench("oracle --dataset " + ds.string() + " --out " + results.string());
  ASSERT_EQ(oracle.exit_code, 0) << oracle.output;
  const RunResult evaluate = RunGlassbench("evaluate --dataset " + ds.string() + " --results " +
                                           results.string() + " --out " + (dir / "ev").string());
  ASSERT_EQ(evaluate.exit_code, 0) << evaluate.output;
  EXPECT_NE(evaluate.output.find("0 ground-truth instances"), std::string::npos) << evaluate.output;
  const RunResult report = RunGlassbench("report " + (dir / "ev").string() + " --format md,json");
  EXPECT_EQ(report.exit_code, 0) << report.output;
  // An estimator has nothing to look for: a clear error, not a crash.
  const RunResult estimate = RunGlassbench("estimate --dataset " + ds.string() + " --out " +
                                           (dir / "lysenkov2012_ds-test.csv").string());
  EXPECT_EQ(estimate.exit_code, 2) << estimate.output;
  EXPECT_NE(estimate.output.find("lists none"), std::string::npos) << estimate.output;
}

TEST(BackgroundScene, SuiteMixesBackgroundAndRandomCountScenes) {
  testing::ScratchDir dir("background-suite");
  testing::WriteText(dir / "suite.yaml", R"(suite: background_mix
seed: 5
sensor: {preset: kinect_v1, resolution: [160, 120]}
render: {samples_per_pixel: 1}
scenes:
  - name: glass
    objects: [glass]
    frames: 1
    placement: {region: [[-0.05, -0.05], [0.05, 0.05]]}
  - name: background
    objects: []
    frames: 2
  - name: boxes
    objects:
      - {choose: [cereal_box, cup_noodle, milk_box_1, milk_box_2], count: [1, 2]}
      - {name: cup, copies: [0, 2]}
    frames: 4
    placement: {pose: mixed, footprint: hull, min_gap: 0.001, contact: true, per_frame: true}
variants:
  - lysenkov2012
reports:
  formats: [md]
)");
  const fs::path run = dir / "run";
  const RunResult r =
      RunGlassbench("run " + (dir / "suite.yaml").string() + " --out " + run.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // The models folder holds every model that may appear.
  const nlohmann::json info = ReadJson(run / "dataset/models/models_info.json");
  std::set<std::string> ids;
  for (const auto& [id, unused] : info.items()) ids.insert(id);
  EXPECT_EQ(ids, (std::set<std::string>{"4", "13", "25", "26", "27", "28"}));
  const nlohmann::json background = ReadJson(run / "dataset/test/000002/scene_gt.json");
  EXPECT_EQ(background.size(), 2u);
  for (const auto& [im, list] : background.items()) EXPECT_TRUE(list.empty()) << im;
  // scene_gt lists exactly the instances drawn for each frame: 1-2 boxes and 0-2 cups.
  std::set<std::size_t> sizes;
  const nlohmann::json boxes_gt = ReadJson(run / "dataset/test/000003/scene_gt.json");
  EXPECT_EQ(boxes_gt.size(), 4u);
  for (const auto& [im, list] : boxes_gt.items()) {
    int boxes = 0, cups = 0;
    for (const auto& inst : list) (inst.at("obj_id").get<int>() == 13 ? cups : boxes) += 1;
    EXPECT_GE(boxes, 1) << im;
    EXPECT_LE(boxes, 2) << im;
    EXPECT_LE(cups, 2) << im;
    sizes.insert(list.size());
  }
  EXPECT_GT(sizes.size(), 1u);  // the counts vary per frame
  EXPECT_TRUE(fs::exists(run / "evaluation/evaluation.json"));
}

}  // namespace
}  // namespace glassbench
