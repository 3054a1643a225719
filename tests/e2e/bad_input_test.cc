// Bad command lines end with exit code 2 and a message naming the option or file, before any file
// is touched: what a CLI audit (session 6) found ignored, wrapped or found too late.

#include <filesystem>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "test_support.h"

namespace glassbench {
namespace {

namespace fs = std::filesystem;

using testing::RunGlassbench;
using RunResult = testing::CommandResult;

// Exit code 2 and every one of `parts` in the output.
void ExpectBadInput(const std::string& args, std::initializer_list<const char*> parts) {
  const RunResult r = RunGlassbench(args);
  EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.output;
  for (const char* part : parts)
    EXPECT_NE(r.output.find(part), std::string::npos) << args << ": no '" << part << "' in\n"
                                                      << r.output;
}

TEST(BadInput, RenderChecksEverythingBeforeItTouchesTheDataset) {
  testing::ScratchDir dir("bad-input-render");
  const std::string scene = R"(objects: [glass]
frames: 2
sensor: {preset: kinect_v1, resolution: [160, 120]}
)";
  testing::WriteText(dir / "scene.yaml", scene);
  testing::WriteText(dir / "big.yaml", R"(objects: [glass]
frames: 1
sensor: {preset: kinect_v1, resolution: [320, 240]}
)");
  const std::string out = " --out " + (dir / "data").string();
  const std::string render = "render " + (dir / "scene.yaml").string() + " --spp 1" + out;
  ASSERT_EQ(RunGlassbench(render).exit_code, 0);
  const std::map<std::string, std::string> before = testing::FilesUnder(dir / "data");

  // Another camera: refused, the 2 frames stay (the resume would have removed the scene folder).
  ExpectBadInput("render " + (dir / "big.yaml").string() + out,
                 {"camera.json", "160x120", "320x240", "nothing was changed"});
  // Options that would have started afresh (another seed, fewer frames) and then failed.
  ExpectBadInput(render + " --frames 1 --threads -1", {"--threads"});
  ExpectBadInput(render + " --seed -1", {"--seed", "whole number"});
  ExpectBadInput(render + " --seed 18446744073709551616", {"--seed"});
  ExpectBadInput(render + " --frames 2000000", {"--frames", "1000000"});
  ExpectBadInput(render + " --scene-id -3", {"--scene-id"});
  ExpectBadInput(render + " --shard 0/2", {"--shard", "suite files only"});
  EXPECT_EQ(testing::FilesUnder(dir / "data"), before);

  ExpectBadInput("render " + (dir / "scene.yaml").string() + " --out \"\"", {"--out", "empty"});
  EXPECT_FALSE(fs::exists(fs::current_path() / "camera.json"));
}

TEST(BadInput, SceneFilesRepeatedKeysFoldersAndEmptyFiles) {
  testing::ScratchDir dir("bad-input-scene");
  testing::WriteText(dir / "twice.yaml", "objects: [glass]\nframes: 1\nframes: 2\n");
  ExpectBadInput("render " + (dir / "twice.yaml").string() + " --out " + (dir / "a").string(),
                 {"twice.yaml:3: frames", "given twice", "line 2"});
  testing::WriteText(dir / "typo.yaml", "objectz: [glass]\n");
  ExpectBadInput("render " + (dir / "typo.yaml").string() + " --out " + (dir / "a").string(),
                 {"typo.yaml: objects", "missing", "'objectz' on line 1"});
  testing::WriteText(dir / "empty.yaml", "# nothing\n");
  ExpectBadInput("render " + (dir / "empty.yaml").string() + " --out " + (dir / "a").string(),
                 {"empty.yaml", "empty"});
  fs::create_directories(dir / "folder.yaml");
  ExpectBadInput("render " + (dir / "folder.yaml").string() + " --out " + (dir / "a").string(),
                 {"folder.yaml", "is a folder"});
  testing::WriteText(dir / "crowded.yaml", R"(objects: [bottle, bottle, bottle, bottle]
placement: {region: [[0, 0], [0.01, 0.01]], max_attempts: 10}
)");
  ExpectBadInput("render " + (dir / "crowded.yaml").string() + " --out " + (dir / "a").string(),
                 {"crowded.yaml: placement", "could not place"});
  EXPECT_FALSE(fs::exists(dir / "a" / "test"));
  ExpectBadInput("models export " + (dir / "m").string() + " glass glass", {"glass", "twice"});
  EXPECT_FALSE(fs::exists(dir / "m"));
  // A point cloud (the real sample's PLY) has nothing to render.
  testing::WriteText(
      dir / "cloud.yaml",
      "models: [{name: cloud, file: " +
          (testing::RealDataDir() / "wg_transparent_objects_kinect_sample" / "trainObject_2.ply")
              .string() +
          ", scale: 1.0, material: glass}]\nobjects: [cloud]\n");
  ExpectBadInput("render " + (dir / "cloud.yaml").string() + " --out " + (dir / "a").string(),
                 {"cloud.yaml: objects: cloud", "no faces", "point cloud"});
}

// An annotated image with only one of its two images: the estimate names the missing file first.
TEST(BadInput, EstimateNamesAMissingImageFile) {
  testing::ScratchDir dir("bad-input-estimate");
  testing::WriteText(dir / "scene.yaml", R"(objects: [glass]
frames: 2
sensor: {preset: kinect_v1, resolution: [160, 120]}
)");
  ASSERT_EQ(RunGlassbench("render " + (dir / "scene.yaml").string() + " --spp 1 --out " +
                          (dir / "data").string())
                .exit_code,
            0);
  fs::remove(dir / "data/test/000001/depth/000001.png");
  ExpectBadInput("estimate --dataset " + (dir / "data").string() +
                     " --variant lysenkov2012 --out " + (dir / "r.csv").string(),
                 {"depth/000001.png", "missing", "lysenkov2012 reads it"});
  EXPECT_FALSE(fs::exists(dir / "r.csv"));
}

TEST(BadInput, SuiteStagesRefuseTheOptionsTheSuiteSets) {
  const std::string suite = (testing::SourceDir() / "scenarios/suites/smoke.yaml").string();
  testing::ScratchDir dir("bad-input-suite");
  const std::string out = " --out " + (dir / "run").string();
  ExpectBadInput("render " + suite + out + " --spp 64", {"--spp", "suite file"});
  ExpectBadInput("render " + suite + out + " --frames 3", {"--frames", "suite file"});
  ExpectBadInput("render " + suite + out + " --preview", {"--preview"});
  ExpectBadInput("estimate " + suite + out + " --variant lysenkov2012/no-plane", {"--variant"});
  ExpectBadInput("estimate " + suite + out + " --dataset x", {"--dataset"});
  ExpectBadInput("evaluate " + suite + out + " --dataset x", {"--dataset"});
  ExpectBadInput("report " + suite + out + " --format tex", {"--format", "evaluation folder"});
  // --baseline and --junit are checked before the run renders anything.
  ExpectBadInput("run " + suite + out + " --baseline " + (dir / "none.json").string(),
                 {"none.json", "cannot open"});
  ExpectBadInput("run " + suite + out + " --baseline " + dir.path().string(),
                 {"--baseline", "is a folder"});
  ExpectBadInput("run " + suite + out + " --junit " + (dir / "no/such/j.xml").string(),
                 {"--junit", "does not exist"});
  EXPECT_FALSE(fs::exists(dir / "run"));
  // merge would replace OUT's dataset: OUT must not be one of its shards.
  fs::create_directories(dir / "shard0");
  testing::WriteText(dir / "shard0" / "keep.txt", "x");
  ExpectBadInput("merge " + suite + " " + (dir / "shard0").string() + " " +
                     (dir / "shard1").string() + " --out " + (dir / "shard0").string(),
                 {"--out", "is the shard folder", "nothing was changed"});
  EXPECT_TRUE(fs::exists(dir / "shard0" / "keep.txt"));
}

}  // namespace
}  // namespace glassbench
