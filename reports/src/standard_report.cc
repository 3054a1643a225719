#include "glassbench/reports/standard_report.h"

#include <algorithm>
#include <map>
#include <set>
#include <sstream>

#include "glassbench/datasets/bop_dataset.h"
#include "glassbench/datasets/error.h"
#include "glassbench/reports/detection_labels.h"
#include "glassbench/reports/overlay.h"
#include "glassbench/reports/papers_001.h"
#include "glassbench/reports/references.h"
#include "glassbench/reports/report_sections.h"
#include "glassbench/reports/report_writers.h"
#include "glassbench/reports/scores.h"
#include "glassbench/reports/tables.h"

namespace glassbench::reports {
namespace {

// Reference rows name objects as the papers print them ("wine glass"); ours are library names.
std::map<std::string, double> PublishedColumn(const ReferenceTable& ref,
                                              const std::string& column) {
  std::map<std::string, double> values;
  for (const ReferenceRow& row : ref.rows) {
    if (const std::optional<double> v = ref.Number(row.key, column)) {
      std::string key = row.key;
      std::replace(key.begin(), key.end(), ' ', '_');
      values[key] = *v;
    }
  }
  return values;
}

// Which paper's section a reference table belongs to: "papers/000/fig8" -> "papers/000".
std::string PaperOf(const std::string& reference_id) {
  const auto second_slash = reference_id.find('/', reference_id.find('/') + 1);
  return reference_id.substr(0, second_slash);
}

std::vector<std::string> MethodNames(const EvaluationData& data) {
  std::vector<std::string> names;
  for (const MethodResults& m : data.methods) names.push_back(m.name);
  return names;
}

std::string Overview(const EvaluationData& data, const std::string& dataset_label) {
  std::ostringstream text;
  std::set<std::pair<int, int>> images;
  for (const GtRecord& g : data.gt) images.insert({g.scene_id, g.im_id});
  text << "Dataset " << dataset_label << ": " << images.size() << " images, " << data.gt.size()
       << " ground-truth instances of " << data.objects.size() << " objects, "
       << data.targets.size() << " BOP19 targets. Methods:";
  for (const MethodResults& m : data.methods)
    text << " " << m.name << " (" << m.estimates.size() << " estimates)";
  text << ". Every number below is computed from the per-estimate errors in errors.csv of the "
          "evaluation "
          "folder; rates carry Wilson 95 % intervals, so two methods differ beyond noise only "
          "where their "
          "intervals do not overlap. Published numbers (marked) are the papers' own, not "
          "recomputed.";
  return text.str();
}

void AddOverlays(const EvaluationData& data, const StandardReportOptions& options,
                 Section& section) {
  const std::filesystem::path root =
      options.dataset_root.empty() ? std::filesystem::path(data.dataset) : options.dataset_root;
  std::optional<datasets::BopDataset> dataset;
  try {
    dataset = datasets::BopDataset::Open(root);
  } catch (const Error& e) {
    section.text += " The overlays are left out: the dataset could not be opened (" +
                    std::string(e.what()) + ").";
    return;
  }
  std::map<int, datasets::ObjectModel> models;
  auto model = [&](int obj_id) -> const datasets::ObjectModel* {
    auto it = models.find(obj_id);
    if (it == models.end()) it = models.emplace(obj_id, dataset->LoadModel(obj_id)).first;
    return &it->second;
  };
  // The best (highest-score, first in file order) estimate per (image, object) of the first
  // method that has estimates.
  const auto overlay_method =
      std::find_if(data.methods.begin(), data.methods.end(),
                   [](const MethodResults& m) { return !m.estimates.empty(); });
  if (overlay_method == data.methods.end()) {
    section.text += " No method has estimates to draw.";
    return;
  }
  std::set<std::pair<int, int>> images;
  for (const GtRecord& g : data.gt) images.insert({g.scene_id, g.im_id});
  int drawn = 0;
  for (const auto& [scene_id, im_id] : images) {
    if (drawn >= options.overlays) break;
    if (!dataset->HasImageFiles(scene_id, im_id)) continue;
    const datasets::Observation obs = dataset->LoadObservation(scene_id, im_id);
    std::vector<std::pair<const datasets::ObjectModel*, Rigid3d>> gt, est;
    for (const GtRecord& g : data.gt) {
      if (g.scene_id == scene_id && g.im_id == im_id)
        gt.emplace_back(model(g.obj_id), g.cam_from_obj);
    }
    const MethodResults& method = *overlay_method;
    std::map<int, const datasets::Estimate*> best;
    for (const datasets::Estimate& e : method.estimates) {
      if (e.scene_id != scene_id || e.im_id != im_id) continue;
      auto [it, inserted] = best.emplace(e.obj_id, &e);
      if (!inserted && e.score > it->second->score) it->second = &e;
    }
    for (const auto& [obj_id, e] : best) {
      if (data.objects.contains(obj_id)) est.emplace_back(model(obj_id), e->cam_from_obj);
    }
    Figure figure;
    figure.id = "overlay_" + std::to_string(scene_id) + "_" + std::to_string(im_id);
    figure.caption = "Scene " + std::to_string(scene_id) + ", image " + std::to_string(im_id) +
                     ": ground truth (green) and the best estimate of " + method.name +
                     " per object (red).";
    figure.image = DrawPoseOverlay(obs.rgb, obs.intrinsics, gt, est);
    section.figures.push_back(std::move(figure));
    ++drawn;
  }
  if (drawn == 0 && options.overlays > 0)
    section.text += " No image of the dataset has its image files here (" + root.string() + ").";
}

// Every text of `doc` with `from` replaced by `to`.
void ReplaceInTexts(const std::string& from, const std::string& to, ReportDocument* doc) {
  if (from.empty() || from == to) return;
  const auto replace = [&](std::string& text) {
    for (std::size_t at = text.find(from); at != std::string::npos;
         at = text.find(from, at + to.size()))
      text.replace(at, from.size(), to);
  };
  replace(doc->title);
  replace(doc->subtitle);
  for (Section& section : doc->sections) {
    replace(section.title);
    replace(section.text);
    for (Table& table : section.tables) {
      replace(table.title);
      replace(table.caption);
      for (auto& row : table.rows) {
        for (Cell& cell : row) replace(cell.text);
      }
    }
    for (Figure& figure : section.figures) replace(figure.caption);
  }
}

}  // namespace

std::string DatasetLabel(const std::string& dataset, const std::filesystem::path& report_dir) {
  if (report_dir.empty()) return dataset;
  std::error_code ec;
  const std::filesystem::path from = std::filesystem::weakly_canonical(report_dir, ec);
  if (ec) return dataset;
  const std::filesystem::path to = std::filesystem::weakly_canonical(dataset, ec);
  if (ec) return dataset;
  const std::filesystem::path relative = to.lexically_relative(from);
  return relative.empty() ? dataset : relative.generic_string();
}

const std::vector<std::string>& StandardReportSections() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> out;
    for (const ReportSectionSpec& spec : RegisteredReportSections()) out.push_back(spec.key);
    return out;
  }();
  return keys;
}

ReportContext::ReportContext(const EvaluationData& data_in, const StandardReportOptions& options_in)
    : data(data_in),
      options(options_in),
      dataset_label(DatasetLabel(data_in.dataset, options_in.report_dir)) {
  for (const MethodResults& results : data.methods) {
    const std::string& method = results.name;
    bop19.push_back(ScoreBop19Summary(data, method));
    bop24.push_back(ScoreBop24Summary(data, method));
    lysenkov.push_back(ScoreLysenkov(data, method));
    adds.push_back(ScoreAddS(data, method));
    detection.push_back(ScoreDetection(data, method, results.fitness_mm));
    timing.push_back(ScoreTiming(data, method, StageSeconds(results)));
    judged.insert(judged.end(), lysenkov.back().instances.begin(), lysenkov.back().instances.end());
  }
  for (const MethodResults& m : data.methods) {
    if (!m.detections.empty()) label_scores.push_back(ScoreDetectionLabels(data, m.name));
  }
  // Only methods that labelled their estimates: without labels every instance would count as
  // "none", which reads as a recognition rate of 0 rather than "not reported".
  any_labels = std::any_of(data.methods.begin(), data.methods.end(),
                           [](const MethodResults& m) { return !m.labels.empty(); });
}

bool ReportContext::Named(std::string_view key) const {
  return std::find(options.sections.begin(), options.sections.end(), key) != options.sections.end();
}

bool ReportContext::Kept(std::string_view key) const {
  return options.sections.empty() || Named(key);
}

std::filesystem::path ReportContext::DatasetRoot() const {
  return options.dataset_root.empty() ? std::filesystem::path(data.dataset) : options.dataset_root;
}

void ReportContext::AddReferences(const std::string& paper, Section* section) const {
  for (const ReferenceTable& ref : options.references) {
    if (PaperOf(ref.id) == paper) section->tables.push_back(ReferenceAsTable(ref));
  }
}

void AddOverviewSection(const ReportContext& c, ReportDocument* doc) {
  doc->sections.push_back({"Overview", Overview(c.data, c.dataset_label), {}, {}, {}, {}, {}});
}

void AddBopSection(const ReportContext& c, ReportDocument* doc) {
  doc->sections.push_back(
      {"BOP scores",
       "BOP19 6D localisation (AR_VSD, AR_MSSD, AR_MSPD: mean recall over the toolkit's "
       "thresholds; BOP19 AR their mean) and BOP24 6D detection (mAP), exactly as the BOP toolkit.",
       {Bop19Table(c.bop19, c.data.objects), Bop24Table(c.bop24, c.data.objects)},
       {},
       {},
       {},
       {}});
}

void AddPoseAccuracySection(const ReportContext& c, ReportDocument* doc) {
  Section pose{
      "Pose accuracy (papers/000, Fig. 8)",
      "Success: the estimated object origin lies closer than 2 cm to the ground truth (a missing "
      "estimate is a failure). Relative error: distance to the mean estimate of the same physical "
      "placement (defined when the dataset gives camera poses).",
      {PoseAccuracyTable(c.lysenkov, c.data.objects)},
      {},
      {},
      {},
      {}};
  for (const ReferenceTable& ref : c.options.references) {
    if (ref.id != "papers/000/fig8") continue;
    AppendPublishedColumn(pose.tables.front(), "published success rate",
                          PublishedColumn(ref, "success rate"));
    AppendPublishedColumn(pose.tables.front(), "published mean abs te (cm)",
                          PublishedColumn(ref, "mean translation error, absolute"), "object", 1);
    AppendPublishedColumn(pose.tables.front(), "published mean rel te (cm)",
                          PublishedColumn(ref, "mean translation error, relative"), "object", 1);
  }
  c.AddReferences("papers/000", &pose);
  pose.bar_charts.push_back(FactorBarChart(c.judged, "object", c.options.factors,
                                           "success_by_object",
                                           "Success rate (te < 2 cm) by object"));
  doc->sections.push_back(std::move(pose));
}

void AddRecognitionSection(const ReportContext& c, ReportDocument* doc) {
  if (c.data.objects.size() <= 1) return;
  Section recognition{
      "Recognition (papers/000, Fig. 9)",
      "Rows: actual object; columns: the object of the method's best estimate in the image "
      "(meaningful for one object per image), row-normalised.",
      {},
      {},
      {},
      {},
      {}};
  for (const std::string& method : MethodNames(c.data)) {
    const ObjectConfusion confusion = ScoreObjectConfusion(c.data, method);
    recognition.heatmaps.push_back(
        ConfusionHeatmap(confusion.matrix, ConfusionValues::kRowNormalized,
                         "confusion_" + IdSafe(method), "Recognition confusion: " + method));
  }
  doc->sections.push_back(std::move(recognition));
}

void AddMaterialSection(const ReportContext& c, ReportDocument* doc) {
  if (!c.any_labels) return;
  Section material{
      "Material classification (papers/001 Table 1, papers/003)",
      "Rows: the object's material class (the model's); columns: the class the method gave the "
      "estimate assigned to the instance (its labels side file), row-normalised; \"none\": no "
      "estimate, or an estimate without a label. Accuracy: transparent instances recognised as "
      "transparent; miss: opaque instances taken for transparent (partly transparent instances "
      "count in neither). Methods without labels are left out.",
      {},
      {},
      {},
      {},
      {}};
  std::vector<TransparencyRecognition> recognition;
  for (const MethodResults& method : c.data.methods) {
    if (method.labels.empty()) continue;
    const MaterialConfusion confusion = ScoreMaterialConfusion(c.data, method.name, method.labels);
    material.heatmaps.push_back(ConfusionHeatmap(confusion.matrix, ConfusionValues::kRowNormalized,
                                                 "material_confusion_" + IdSafe(method.name),
                                                 "Material confusion: " + method.name));
    recognition.push_back(ScoreTransparencyRecognition(confusion));
  }
  material.tables.push_back(TransparencyRecognitionTable(recognition));
  c.AddReferences("papers/001", &material);
  doc->sections.push_back(std::move(material));
}

void AddAddSSection(const ReportContext& c, ReportDocument* doc) {
  Section adds_section{
      "ADD-S accuracy (papers/002)",
      "Correct when ADD-S < 10 % of the object diameter; the accuracy-threshold curve runs over "
      "absolute ADD-S thresholds 0-0.10 m (AUC normalised to [0, 1]; the BOP toolkit has no "
      "absolute AUC, glassbench computes it).",
      {AddSAccuracyTable(c.adds, c.data.objects)},
      {AccuracyThresholdPlot(c.adds)},
      {},
      {},
      {}};
  c.AddReferences("papers/002", &adds_section);
  doc->sections.push_back(std::move(adds_section));
}

void AddDetectionSection(const ReportContext& c, ReportDocument* doc) {
  Section detection_section{
      "Detection (papers/004, Table I)",
      "Per object: instances, estimates with a correct pose (ADD-S < 0.1 d), with a wrong "
      "pose, and missing ones; mean fitness over the correct ones whose method gave fitness "
      "values (its labels side file).",
      {DetectionTable(c.detection, c.data.objects)},
      {},
      {},
      {},
      {}};
  c.AddReferences("papers/004", &detection_section);
  // papers/001 Table 1 is printed beside ours in the material section when there is one.
  if (!c.any_labels) c.AddReferences("papers/001", &detection_section);
  doc->sections.push_back(std::move(detection_section));
}

// Pose-free detections (labels, masks, positions), only for methods that give them.
void AddLabelsSection(const ReportContext& c, ReportDocument* doc) {
  if (c.label_scores.empty()) return;
  doc->sections.push_back({"Labels of pose-free detections",
                           "Methods that label or segment objects without a pose: each "
                           "ground-truth instance scored by the label of the detection matched "
                           "to it.",
                           {DetectionLabelTable(c.label_scores)},
                           {},
                           {},
                           {},
                           {}});
}

// papers/001 Table 1, grasp proxy and Fig. 11 (papers_001.h), for methods with detections, when
// the report asks for papers/001's table or names the section.
void AddPapers001TableSection(const ReportContext& c, ReportDocument* doc) {
  const ReferenceTable* table1 = nullptr;
  for (const ReferenceTable& ref : c.options.references) {
    if (ref.id == "papers/001/table1") table1 = &ref;
  }
  if (c.label_scores.empty() || (table1 == nullptr && !c.Named("papers001"))) return;
  try {
    doc->sections.push_back(Papers001Section(c.data, c.DatasetRoot(), table1));
  } catch (const Error& e) {
    doc->sections.push_back(
        {"papers/001 Table 1: transparent object recognition",
         "Left out: the dataset could not be opened (" + std::string(e.what()) + ").",
         {},
         {},
         {},
         {},
         {}});
  }
}

void AddTimingSection(const ReportContext& c, ReportDocument* doc) {
  doc->sections.push_back({"Timing",
                           "Wall time per image (the results file's time column), per estimate, "
                           "and per stage when the method gave a stages side file.",
                           {TimingTable(c.timing)},
                           {},
                           {},
                           {},
                           {}});
}

void AddFactorsSection(const ReportContext& c, ReportDocument* doc) {
  Section factors{
      "By factor", "Success rate (te < 2 cm) by camera distance and by every scenario factor.",
      {},          {},
      {},          {},
      {}};
  factors.bar_charts.push_back(FactorBarChart(c.judged, "distance", c.options.factors,
                                              "success_by_distance", "Success rate by distance"));
  std::set<std::string> keys;
  for (const GtRecord& g : c.data.gt) {
    for (const auto& [key, value] : g.factors) keys.insert(key);
  }
  for (const std::string& key : keys) {
    if (key == "grid_row" || key == "grid_col") continue;
    // The built-in factors (FactorValue) have their charts already; a scene factor of the same
    // name (a suite's for_each_object writes "object") is the same grouping.
    if (key == "object" || key == "method" || key == "scene" || key == "distance") continue;
    factors.bar_charts.push_back(FactorBarChart(c.judged, key, c.options.factors,
                                                "success_by_" + key, "Success rate by " + key));
    factors.tables.push_back(ObjectFactorTable(c.judged, key, c.options.factors,
                                               "success_by_object_and_" + key,
                                               "Success rate by object and " + key));
  }
  if (keys.contains("grid_row") && keys.contains("grid_col")) {
    for (const std::string& method : MethodNames(c.data)) {
      factors.heatmaps.push_back(GridSuccessHeatmap(
          c.judged, "grid_" + IdSafe(method), "Success rate per grid cell: " + method, method));
    }
  }
  c.AddReferences("papers/003", &factors);
  doc->sections.push_back(std::move(factors));
}

void AddExamplesSection(const ReportContext& c, ReportDocument* doc) {
  if (c.options.overlays <= 0 || c.data.methods.empty()) return;
  Section examples{"Examples", "Projected model contours of the ground truth and of the estimates.",
                   {},         {},
                   {},         {},
                   {}};
  AddOverlays(c.data, c.options, examples);
  doc->sections.push_back(std::move(examples));
}

ReportDocument BuildStandardReport(const EvaluationData& data,
                                   const StandardReportOptions& options) {
  const std::vector<ReportSectionSpec>& registered = RegisteredReportSections();
  for (const std::string& key : options.sections) {
    const auto known = std::find_if(registered.begin(), registered.end(),
                                    [&](const ReportSectionSpec& s) { return s.key == key; });
    if (known == registered.end()) {
      std::string list;
      for (const ReportSectionSpec& s : registered) list += (list.empty() ? "" : ", ") + s.key;
      throw Error("sections", "unknown report section \"" + key + "\" (known: " + list + ")");
    }
  }

  const ReportContext context(data, options);
  ReportDocument doc;
  doc.title = options.title;
  std::ostringstream subtitle;
  subtitle << "dataset " << context.dataset_label << "; methods:";
  for (const std::string& name : MethodNames(data)) subtitle << " " << name;
  doc.subtitle = subtitle.str();

  // Every section in the table's order, each tagged with its spec.
  std::vector<const ReportSectionSpec*> spec_of;
  for (const ReportSectionSpec& spec : registered) {
    spec.build(context, &doc);
    spec_of.resize(doc.sections.size(), &spec);
  }
  std::vector<bool> keep(doc.sections.size(), true);
  // An evaluation of some metrics (evaluate --metrics): the sections built on the others would
  // score NaN errors as failures, so they are left out, and the overview says so.
  if (!(data.metrics == ErrorMetrics{})) {
    std::string left_out;
    for (std::size_t i = 0; i < doc.sections.size(); ++i) {
      if (spec_of[i]->computable == nullptr || spec_of[i]->computable(data.metrics)) continue;
      keep[i] = false;
      left_out += (left_out.empty() ? "" : ", ") + doc.sections[i].title;
    }
    doc.sections.front().text += " The evaluation computed only " + ErrorMetricsList(data.metrics) +
                                 " (evaluate --metrics)" +
                                 (left_out.empty() ? "." : "; left out: " + left_out + ".");
  }
  for (std::size_t i = 0; i < doc.sections.size(); ++i) {
    if (!context.Kept(spec_of[i]->key)) keep[i] = false;
  }
  std::vector<Section> kept;
  for (std::size_t i = 0; i < doc.sections.size(); ++i) {
    if (keep[i]) kept.push_back(std::move(doc.sections[i]));
  }
  doc.sections = std::move(kept);
  // The dataset by its path from the report's folder, in every text (messages of a dataset that
  // could not be opened included): a shipped report names no folder of the machine it ran on.
  if (!options.report_dir.empty()) {
    const std::string& label = context.dataset_label;
    for (const std::filesystem::path& root :
         {std::filesystem::path(data.dataset), options.dataset_root}) {
      if (root.empty()) continue;
      std::error_code ec;
      const std::filesystem::path canonical = std::filesystem::weakly_canonical(root, ec);
      // The longest spellings first, so that a shorter one never cuts into a longer one.
      // Only absolute spellings: a relative one may be as short as "." or "D".
      std::vector<std::string> spellings;
      if (root.is_absolute()) spellings.push_back(root.string());
      if (!ec) spellings.push_back(canonical.string());
      std::sort(spellings.begin(), spellings.end(),
                [](const std::string& a, const std::string& b) { return a.size() > b.size(); });
      for (const std::string& spelling : spellings) ReplaceInTexts(spelling, label, &doc);
    }
  }
  return doc;
}

}  // namespace glassbench::reports
