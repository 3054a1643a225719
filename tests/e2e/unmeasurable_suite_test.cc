// papers/003's smoke suite end to end (scenarios/suites/unmeasurable/smoke.yaml): the learn stage
// renders its scenes and writes the table the learned variant reads through {learn:table}; both
// variants write pose-free detections; the report holds the Fig. 12 and Fig. 6 sections; a second
// run learns nothing again; its one expectation (classification_rate of one cell and object) is
// checked; 1 and 2 jobs give the same table and detections.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "glassbench/datasets/atomic_file.h"
#include "test_support.h"

namespace glassbench {
namespace {

namespace fs = std::filesystem;
using testing::RunGlassbench;

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(UnmeasurableSuite, SmokeLearnsEstimatesAndReportsDeterministically) {
  testing::ScratchDir dir("suite-unmeasurable");
  const fs::path suite = testing::SourceDir() / "scenarios/suites/unmeasurable/smoke.yaml";
  const auto one = RunGlassbench("run " + suite.string() + " --out " +
                                 (dir.path() / "one").string() + " --quiet --jobs 1");
  ASSERT_EQ(one.exit_code, 0) << one.output;
  EXPECT_TRUE(Contains(one.output, "learned table (unmeasurable_area) from 28 frames"))
      << one.output;
  const fs::path table = dir.path() / "one" / "learn" / "table" / "table.csv";
  ASSERT_TRUE(fs::exists(table));
  const std::string table_text = datasets::ReadFileToString(table);
  EXPECT_GT(std::count(table_text.begin(), table_text.end(), '\n'), 10) << table_text;
  for (const char* label : {"unmeasurable-area", "unmeasurable-area-analytic-table"}) {
    const fs::path detections =
        dir.path() / "one" / "results" / (std::string(label) + "_glassbench-test.detections.csv");
    ASSERT_TRUE(fs::exists(detections)) << label;
    const std::string text = datasets::ReadFileToString(detections);
    EXPECT_TRUE(Contains(text, ",opaque,") || Contains(text, ",partly_transparent,")) << label;
  }
  const std::string report = datasets::ReadFileToString(dir.path() / "one/report/report.md");
  for (const char* heading : {"## Classification per grid cell (papers/003, Fig. 12)",
                              "### Fig. 12 cells: unmeasurable-area",
                              "### Fig. 6 analog: unmeasured pixels g against R2 (table)"})
    EXPECT_TRUE(Contains(report, heading)) << heading;
  // The suite's expectation gates one cell of one object (the front-centre cube: 1 frame).
  const std::string results = datasets::ReadFileToString(dir.path() / "one/results.json");
  EXPECT_TRUE(Contains(one.output,
                       "PASS unmeasurable-area classification_rate >= 0 where "
                       "grid_col=1, grid_row=0, object=wooden_cube ("))
      << one.output;
  EXPECT_TRUE(Contains(results, "\"metric\": \"classification_rate\"")) << results;
  // Nothing changed: nothing is learned, rendered or estimated again.
  const auto again = RunGlassbench("run " + suite.string() + " --out " +
                                   (dir.path() / "one").string() + " --quiet --jobs 1");
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_FALSE(Contains(again.output, "learned ")) << again.output;
  EXPECT_FALSE(Contains(again.output, "estimated ")) << again.output;
  // Two jobs: the same table and detections.
  const auto two = RunGlassbench("run " + suite.string() + " --out " +
                                 (dir.path() / "two").string() + " --quiet --jobs 2");
  ASSERT_EQ(two.exit_code, 0) << two.output;
  EXPECT_EQ(datasets::ReadFileToString(dir.path() / "two" / "learn" / "table" / "table.csv"),
            table_text);
  const std::string name = "results/unmeasurable-area_glassbench-test.detections.csv";
  EXPECT_EQ(datasets::ReadFileToString(dir.path() / "two" / name),
            datasets::ReadFileToString(dir.path() / "one" / name));
}

}  // namespace
}  // namespace glassbench
