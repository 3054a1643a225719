// papers/002's suite in CI size (scenarios/suites/xu2020/smoke.yaml) through `glassbench run`: the
// oracle variant and the fully honest one estimate ClearGrasp-like scenes, the rotation-only ADD-S
// reaches errors.csv and results.json, and the papers/002 section prints our columns beside the
// published Tables 1 and 3.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "glassbench/datasets/atomic_file.h"
#include "test_support.h"

namespace glassbench {
namespace {

namespace fs = std::filesystem;

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(Xu2020SmokeSuite, RunsEndToEndAndReportsTables1And3) {
  testing::ScratchDir dir("suite-xu2020");
  const fs::path run = dir.path() / "run";
  const testing::CommandResult r = testing::RunGlassbench(
      "run " + (testing::SourceDir() / "scenarios/suites/xu2020/smoke.yaml").string() + " --out " +
      run.string() + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string report = datasets::ReadFileToString(run / "report" / "report.md");
  EXPECT_TRUE(Contains(report, "## papers/002 Tables 1 and 3 (Xu 2020)")) << report;
  EXPECT_TRUE(Contains(report, "| all | *16.4* | *39.1* | *64.0* | *68.4* | *85.4* |")) << report;
  EXPECT_TRUE(Contains(report, "| all | *33.8* | *68.8* | *71.5* | *85.4* |")) << report;
  EXPECT_TRUE(Contains(report, "xu2020-oracle-mask-oracle-normals")) << report;
  EXPECT_TRUE(Contains(report, "3DoF rotation accuracy")) << report;
  const std::string errors = datasets::ReadFileToString(run / "evaluation" / "errors.csv");
  EXPECT_TRUE(errors.starts_with("method,") &&
              Contains(errors.substr(0, errors.find('\n')), ",adds_rotation"));
  // On exact oracle masks and normals the fit finds most of the six instances; the rotation-only
  // accuracy is a metric of the run.
  const nlohmann::json results =
      nlohmann::json::parse(datasets::ReadFileToString(run / "results.json"));
  double adds = -1.0, rotation = -1.0;
  for (const auto& m : results.at("metrics")) {
    if (m.at("method") != "xu2020-oracle-mask-oracle-normals" || m.at("object") != "all") continue;
    if (m.at("metric") == "adds_accuracy") adds = m.at("value").get<double>();
    if (m.at("metric") == "adds_rotation_accuracy") rotation = m.at("value").get<double>();
  }
  EXPECT_GE(adds, 0.5);
  EXPECT_GE(rotation, 0.0);
}

}  // namespace
}  // namespace glassbench
