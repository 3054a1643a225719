// papers/001's smoke suite (scenarios/suites/sift_motion/smoke.yaml) through `glassbench run`: the
// sequence method and its baseline run on one scene's camera path, their per-candidate labels are
// matched and scored, and the report holds Table 1 with the published numbers beside; the
// baseline (every invalid-depth candidate transparent) calls at least as many instances
// transparent as the method. Two job counts give the same results.json.
#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "glassbench/datasets/atomic_file.h"
#include "test_support.h"

namespace glassbench {
namespace {

namespace fs = std::filesystem;

TEST(SiftMotionSuite, SmokeRunsScoresAndReportsTable1) {
  testing::ScratchDir dir("suite-sift-motion");
  const fs::path suite = testing::SourceDir() / "scenarios/suites/sift_motion/smoke.yaml";
  const auto one = testing::RunGlassbench("run " + suite.string() + " --out " +
                                          (dir.path() / "one").string() + " --quiet --jobs 1");
  ASSERT_EQ(one.exit_code, 0) << one.output;
  for (const char* file : {"results/sift-motion_glassbench-test.csv",
                           "results/sift-motion_glassbench-test.detections.csv",
                           "results/sift-motion-invalid-depth-only_glassbench-test.detections.csv",
                           "report/report.md", "evaluation/detection_matches.csv"}) {
    EXPECT_TRUE(fs::exists(dir.path() / "one" / file)) << file;
  }
  const std::string report = datasets::ReadFileToString(dir.path() / "one/report/report.md");
  EXPECT_NE(report.find("papers/001 Table 1"), std::string::npos);
  EXPECT_NE(report.find("*87.64*"), std::string::npos);  // the published number beside ours
  EXPECT_NE(report.find("| sift-motion-invalid-depth-only |"), std::string::npos);
  // The Table 1 CSV: the baseline's accuracy is at least the method's (it calls every candidate
  // transparent), and both count the same instances.
  const std::string csv =
      datasets::ReadFileToString(dir.path() / "one/report/tables/papers001_table1.csv");
  EXPECT_NE(csv.find("\nsift-motion,3,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\nsift-motion-invalid-depth-only,3,"), std::string::npos) << csv;
  auto accuracy = [&](const std::string& method) {
    const std::size_t at = csv.find("\n" + method + ",");
    const std::size_t first = csv.find(',', at + 1);
    const std::size_t second = csv.find(',', first + 1);
    return std::stod(csv.substr(second + 1, csv.find(',', second + 1) - second - 1));
  };
  EXPECT_GE(accuracy("sift-motion-invalid-depth-only"), accuracy("sift-motion"));
  // Location: the baseline locates every candidate from the side views; in this scene at least 2
  // of the 3 glasses lie within 2 cm of their true origin (before the side-view silhouettes lost
  // the stereo occlusion band and the suite's wall reached past the outer objects, 1 did), and
  // each located object's profile is a PLY file the report plots.
  const std::string grasp =
      datasets::ReadFileToString(dir.path() / "one/report/tables/papers001_grasp.csv");
  const std::size_t row = grasp.find("\nsift-motion-invalid-depth-only,");
  ASSERT_NE(row, std::string::npos) << grasp;
  std::vector<std::string> cells;
  {
    std::string line = grasp.substr(row + 1, grasp.find('\n', row + 1) - row - 1);
    std::size_t at = 0;
    while (at <= line.size()) {
      const std::size_t comma = std::min(line.find(',', at), line.size());
      cells.push_back(line.substr(at, comma - at));
      at = comma + 1;
    }
  }
  ASSERT_GE(cells.size(), 6u) << grasp;
  EXPECT_GE(std::stod(cells[5]), 0.66) << grasp;  // origin within 2 cm
  EXPECT_TRUE(
      fs::exists(dir.path() / "one/profiles/sift-motion-invalid-depth-only/000001_000000_1.ply"));
  EXPECT_NE(report.find("Reconstructed profiles: sift-motion-invalid-depth-only"),
            std::string::npos);
  const auto two = testing::RunGlassbench("run " + suite.string() + " --out " +
                                          (dir.path() / "two").string() + " --quiet --jobs 2");
  ASSERT_EQ(two.exit_code, 0) << two.output;
  EXPECT_EQ(datasets::ReadFileToString(dir.path() / "one/results.json"),
            datasets::ReadFileToString(dir.path() / "two/results.json"));
  EXPECT_EQ(datasets::ReadFileToString(dir.path() /
                                       "one/results/sift-motion_glassbench-test.detections.csv"),
            datasets::ReadFileToString(dir.path() /
                                       "two/results/sift-motion_glassbench-test.detections.csv"));
}

}  // namespace
}  // namespace glassbench
