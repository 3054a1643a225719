#pragma once
// The report `glassbench report` writes: every score and criterion of reports/ computed from one
// EvaluationData, laid out as a paper-style ReportDocument (BOP scores, papers/000 pose accuracy
// and recognition, material classification (papers/001 Table 1, papers/003; only when a method has
// material labels), papers/002 ADD-S accuracy and curves, papers/004 detection table (with mean
// fitness when a method has fitness values), timing (with per-stage rows when a method has stage
// times), per-factor success, example overlays), with the published tables asked for printed
// beside the measured ones.

#include <filesystem>
#include <string>
#include <vector>

#include "glassbench/reports/criteria.h"
#include "glassbench/reports/evaluation.h"
#include "glassbench/reports/references.h"
#include "glassbench/reports/report_document.h"

namespace glassbench::reports {

struct StandardReportOptions {
  std::string title = "glassbench evaluation";
  // Published tables to print (LoadReferenceTable, e.g. of "papers/000/fig8"); papers/000/fig8 also
  // adds published columns to the pose-accuracy table.
  std::vector<ReferenceTable> references;
  // Example overlays (ground-truth and estimated contours on the RGB image) for the first images
  // that have image files; 0 for none. They need the dataset (EvaluationData::dataset, or
  // `dataset_root`).
  int overlays = 4;
  std::filesystem::path dataset_root;
  // Fail-reason maps in the depth-failure section (depth_failures.h): the first images that have
  // fail_reason/; 0 for none.
  int fail_reason_maps = 3;
  FactorOptions factors;  // distance bins of the per-factor charts
  // The sections to keep, by key (StandardReportSections); empty = all. An unknown key is an Error.
  std::vector<std::string> sections;
  // The folder the report is written to: when given, every text names the dataset by its path
  // relative to it (DatasetLabel), never by the machine's absolute path.
  std::filesystem::path report_dir;
};

// `dataset` as a path relative to `report_dir` ("../dataset"; both made absolute first), or
// `dataset` unchanged when `report_dir` is empty or either cannot be resolved.
std::string DatasetLabel(const std::string& dataset, const std::filesystem::path& report_dir);

// The keys of the report's sections, in its order (the registration table of report_sections.h):
// overview, bop, pose_accuracy, recognition, material, adds, detection, teng, xu2020, labels,
// papers001, timing, factors, classification, depth_failures (only when the dataset has depth_gt/
// and material/), examples.
const std::vector<std::string>& StandardReportSections();

// A dataset folder that cannot be opened only drops the
// overlays (an evaluation folder stays reportable when the dataset has moved); the report says so.
ReportDocument BuildStandardReport(const EvaluationData& data,
                                   const StandardReportOptions& options = {});

}  // namespace glassbench::reports
