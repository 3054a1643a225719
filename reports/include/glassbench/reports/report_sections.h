#pragma once
// The sections of the standard report (standard_report.h), one registration each: a section is
// its builder's files plus one line in reports/src/report_sections.cc, whose table is also the
// report's order and the list of keys `report --sections` and a suite's `report.sections` accept.
//
// A builder appends its section(s) to the document, or nothing when they do not apply (no
// labels, one object, no grid factors ...); BuildStandardReport tags what it appended with the
// section's key, leaves out the sections whose metrics a partial evaluation did not compute
// (`computable`, the overview says which) and keeps only the keys asked for.

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "glassbench/reports/criteria.h"
#include "glassbench/reports/detection_labels.h"
#include "glassbench/reports/evaluation.h"
#include "glassbench/reports/report_document.h"
#include "glassbench/reports/scores.h"
#include "glassbench/reports/standard_report.h"

namespace glassbench::reports {

// What every builder sees: the evaluation, the options and the per-method scores that several
// sections share (computed once per report, in the order of data.methods).
struct ReportContext {
  const EvaluationData& data;
  const StandardReportOptions& options;
  std::string dataset_label;  // the dataset as the report names it (DatasetLabel)
  std::vector<Bop19Summary> bop19;
  std::vector<Bop24Summary> bop24;
  std::vector<LysenkovResult> lysenkov;
  std::vector<AddSResult> adds;
  std::vector<DetectionResult> detection;
  std::vector<TimingSummary> timing;
  std::vector<JudgedInstance> judged;             // papers/000 success per instance, every method
  std::vector<DetectionLabelScore> label_scores;  // methods with pose-free detections
  bool any_labels = false;                        // a method labelled its estimates

  ReportContext(const EvaluationData& data, const StandardReportOptions& options);
  // The section is named in options.sections (sections that cost a pass over the images, or
  // only apply to a paper's suite, are built only then).
  bool Named(std::string_view key) const;
  // The section is kept: options.sections is empty or names it.
  bool Kept(std::string_view key) const;
  // options.dataset_root, or the dataset the evaluation names.
  std::filesystem::path DatasetRoot() const;
  // The published tables of `paper` ("papers/000") asked for, appended to `section`.
  void AddReferences(const std::string& paper, Section* section) const;
};

struct ReportSectionSpec {
  std::string key;
  // Whether a partial evaluation (evaluate --metrics) computed what the section's numbers need;
  // nullptr: the section needs none of the optional metrics.
  bool (*computable)(const ErrorMetrics&) = nullptr;
  void (*build)(const ReportContext&, ReportDocument*) = nullptr;
};

// Every section, in the report's order (report_sections.cc).
const std::vector<ReportSectionSpec>& RegisteredReportSections();

// The core sections' builders (standard_report.cc).
void AddOverviewSection(const ReportContext& context, ReportDocument* doc);
void AddBopSection(const ReportContext& context, ReportDocument* doc);
void AddPoseAccuracySection(const ReportContext& context, ReportDocument* doc);
void AddRecognitionSection(const ReportContext& context, ReportDocument* doc);
void AddMaterialSection(const ReportContext& context, ReportDocument* doc);
void AddAddSSection(const ReportContext& context, ReportDocument* doc);
void AddDetectionSection(const ReportContext& context, ReportDocument* doc);
void AddLabelsSection(const ReportContext& context, ReportDocument* doc);
void AddPapers001TableSection(const ReportContext& context, ReportDocument* doc);
void AddTimingSection(const ReportContext& context, ReportDocument* doc);
void AddFactorsSection(const ReportContext& context, ReportDocument* doc);
void AddExamplesSection(const ReportContext& context, ReportDocument* doc);

}  // namespace glassbench::reports
