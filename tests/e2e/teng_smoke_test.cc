// papers/004's suite in CI size (scenarios/suites/teng/table1_smoke.yaml) through `glassbench run`:
// teng_surface trains on the rendered train split, estimates the clutter, and its segment side
// file reaches the Table I and segment-labelling tables of the report.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "glassbench/datasets/atomic_file.h"
#include "test_support.h"

namespace glassbench {
namespace {

namespace fs = std::filesystem;

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(TengSmokeSuite, RunsEndToEndAndReportsTableIAndSegmentLabels) {
  testing::ScratchDir dir("suite-teng");
  const fs::path run = dir.path() / "run";
  const testing::CommandResult r = testing::RunGlassbench(
      "run " + (testing::SourceDir() / "scenarios/suites/teng/table1_smoke.yaml").string() +
      " --out " + run.string() + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::is_directory(run / "dataset" / "train"));
  const std::string report = datasets::ReadFileToString(run / "report" / "report.md");
  EXPECT_TRUE(Contains(report, "## papers/004 Table I and segment labelling")) << report;
  EXPECT_TRUE(Contains(
      report,
      "| Teng & Xiao 2014 (published) | all | *53* | *45* | *2* | *6* | 0.849 [0.729, 0.921] |"));
  EXPECT_TRUE(Contains(report, "| teng-surface | all |")) << report;
  EXPECT_TRUE(Contains(report, "| teng-surface | cereal\\_box | 10 |")) << report;
  // The segments are the method's pose-free side file, one per surface segment.
  EXPECT_TRUE(fs::exists(run / "evaluation" / "extras" / "teng-surface.detections.csv"));
}

}  // namespace
}  // namespace glassbench
