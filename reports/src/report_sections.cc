// The one registration table of the standard report's sections (report_sections.h): key, the
// metrics its numbers need, builder; in the report's order.

#include "glassbench/reports/report_sections.h"

#include "glassbench/reports/depth_failures.h"
#include "glassbench/reports/teng_tables.h"
#include "glassbench/reports/unmeasurable_report.h"
#include "glassbench/reports/xu2020_tables.h"

namespace glassbench::reports {

const std::vector<ReportSectionSpec>& RegisteredReportSections() {
  static const std::vector<ReportSectionSpec> sections = {
      {"overview", nullptr, AddOverviewSection},
      {"bop", [](const ErrorMetrics& m) { return m.mssd && m.mspd; }, AddBopSection},
      {"pose_accuracy", nullptr, AddPoseAccuracySection},
      {"recognition", nullptr, AddRecognitionSection},
      {"material", nullptr, AddMaterialSection},
      {"adds", [](const ErrorMetrics& m) { return m.adds; }, AddAddSSection},
      {"detection", [](const ErrorMetrics& m) { return m.adds; }, AddDetectionSection},
      {"teng", [](const ErrorMetrics& m) { return m.add && m.adds && m.mssd; },
       [](const ReportContext& c, ReportDocument* doc) {  // papers/004 (teng_tables.h)
         AddTengSection(c.data, c.options.references, c.options.dataset_root, doc);
       }},
      {"xu2020", [](const ErrorMetrics& m) { return m.adds && m.adds_rotation; },
       [](const ReportContext& c, ReportDocument* doc) {  // papers/002 (xu2020_tables.h)
         AddXu2020Section(c.data, c.options.references, c.Named("xu2020"), doc);
       }},
      {"labels", nullptr, AddLabelsSection},
      {"papers001", nullptr, AddPapers001TableSection},
      {"timing", nullptr, AddTimingSection},
      {"factors", nullptr, AddFactorsSection},
      {"classification", nullptr,
       [](const ReportContext& c, ReportDocument* doc) {  // papers/003 (unmeasurable_report.h)
         AddUnmeasurableSection(c.data, c.options.references, doc);
       }},
      {"depth_failures", nullptr,
       [](const ReportContext& c, ReportDocument* doc) {  // SENSORS.md (depth_failures.h)
         // It reads every image: only when the section is kept.
         if (c.Kept("depth_failures"))
           AddDepthFailureSection(c.data, c.DatasetRoot(), c.options.fail_reason_maps, doc);
       }},
      {"examples", nullptr, AddExamplesSection},
  };
  return sections;
}

}  // namespace glassbench::reports
