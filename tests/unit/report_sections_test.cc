// The standard report's section registry (report_sections.h): one table gives the keys, their
// order, what a partial evaluation leaves out and what `sections` keeps.

#include <algorithm>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "evaluation_builder.h"
#include "glassbench/datasets/error.h"
#include "glassbench/reports/report_sections.h"
#include "glassbench/reports/standard_report.h"
#include "test_support.h"

namespace glassbench::reports {
namespace {

// Two objects, one method "m": three images, every estimate 5 mm off (a success).
class SectionsFixture : public testing::EvaluationBuilder {
 public:
  SectionsFixture() {
    data.objects[1] = ObjectInfo{"bank", 0.1, datasets::MaterialClass::kTransparent, true};
    data.objects[2] = ObjectInfo{"glass", 0.2, datasets::MaterialClass::kTransparent, true};
    for (int im = 0; im < 3; ++im) {
      const int obj_id = 1 + im % 2;
      AddGt(1, im, 0, obj_id).cam_from_obj.translation = Eigen::Vector3d(0.0, 0.0, 1.0);
      Target(1, im, obj_id, 1);
      PoseErrors e;
      e.te = e.add = e.adds = e.mssd = e.adds_rotation = 0.005;
      e.mspd_px = 5.0;
      Error(Estimate(1, im, obj_id, 1.0, 0.1), 0, e);
    }
  }
  std::vector<std::string> Titles(const StandardReportOptions& options) const {
    std::vector<std::string> titles;
    for (const Section& s : BuildStandardReport(data, options).sections) titles.push_back(s.title);
    return titles;
  }
};

StandardReportOptions NoOverlays() {
  StandardReportOptions options;
  options.overlays = 0;
  return options;
}

TEST(ReportSections, TheTableIsTheKeyListWithUniqueKeysAndBuilders) {
  const std::vector<ReportSectionSpec>& registered = RegisteredReportSections();
  std::vector<std::string> keys;
  for (const ReportSectionSpec& spec : registered) {
    EXPECT_FALSE(spec.key.empty());
    EXPECT_NE(spec.build, nullptr) << spec.key;
    keys.push_back(spec.key);
  }
  EXPECT_EQ(keys, StandardReportSections());
  EXPECT_EQ(std::set<std::string>(keys.begin(), keys.end()).size(), keys.size());
  EXPECT_EQ(keys.front(), "overview");  // the partial-metrics note goes into the first section
}

TEST(ReportSections, KeptSectionsFollowTheTablesOrderNotTheList) {
  const SectionsFixture f;
  StandardReportOptions options = NoOverlays();
  options.sections = {"timing", "overview", "recognition"};
  EXPECT_EQ(f.Titles(options),
            (std::vector<std::string>{"Overview", "Recognition (papers/000, Fig. 9)", "Timing"}));
  options.sections = {"pose_accuracy"};
  EXPECT_EQ(f.Titles(options), (std::vector<std::string>{"Pose accuracy (papers/000, Fig. 8)"}));
}

TEST(ReportSections, APartialEvaluationLeavesOutWhatItCannotScoreAndSaysSo) {
  SectionsFixture f;
  const std::vector<std::string> all = f.Titles(NoOverlays());
  const auto has = [](const std::vector<std::string>& titles, const std::string& prefix) {
    return std::any_of(titles.begin(), titles.end(),
                       [&](const std::string& t) { return t.starts_with(prefix); });
  };
  ASSERT_TRUE(has(all, "ADD-S accuracy"));
  ASSERT_TRUE(has(all, "Detection"));
  ASSERT_TRUE(has(all, "BOP scores"));
  f.data.metrics = ErrorMetricsFromList("bop19");
  const ReportDocument doc = BuildStandardReport(f.data, NoOverlays());
  std::vector<std::string> titles;
  for (const Section& s : doc.sections) titles.push_back(s.title);
  EXPECT_FALSE(has(titles, "ADD-S accuracy"));
  EXPECT_FALSE(has(titles, "Detection"));
  EXPECT_TRUE(has(titles, "BOP scores"));
  EXPECT_TRUE(has(titles, "Pose accuracy"));
  const std::string& overview = doc.sections.front().text;
  EXPECT_NE(overview.find("computed only mssd,mspd,vsd"), std::string::npos) << overview;
  EXPECT_NE(overview.find("left out: ADD-S accuracy (papers/002), Detection (papers/004, Table I)"),
            std::string::npos)
      << overview;
}

TEST(ReportSections, AnUnknownKeyListsTheRegisteredOnes) {
  const SectionsFixture f;
  StandardReportOptions options = NoOverlays();
  options.sections = {"pose"};
  GB_EXPECT_ERROR(BuildStandardReport(f.data, options), "pose", "pose_accuracy", "depth_failures",
                  "classification", "examples");
}

}  // namespace
}  // namespace glassbench::reports
