#include "glassbench/reports/teng_tables.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include <opencv2/core.hpp>

#include "glassbench/datasets/bop_dataset.h"
#include "glassbench/datasets/bop_format.h"
#include "glassbench/datasets/error.h"
#include "glassbench/reports/criteria.h"

namespace glassbench::reports {
namespace {

Cell CountCell(int n) { return Cell::Number(n, 0); }
Cell MaybeNumber(double v, int decimals) {
  return std::isnan(v) ? Cell{} : Cell::Number(v, decimals);
}
Cell RateOf(int successes, int trials) {
  if (trials == 0) return Cell{};
  const Rate r = MakeRate(successes, trials);
  return Cell::Rate(r.value, r.ci, 3);
}

// The fitness of each estimate (est_id -> mm): the method's side values, or teng_surface's score.
std::map<int, double> FitnessOf(const MethodResults& method) {
  if (!method.fitness_mm.empty() || !method.name.starts_with("teng-surface"))
    return method.fitness_mm;
  std::map<int, double> fitness;
  for (std::size_t e = 0; e < method.estimates.size(); ++e) {
    const double score = method.estimates[e].score;
    if (score > 0.0 && score <= 1.0) fitness[static_cast<int>(e)] = 1.0 / score - 1.0;
  }
  return fitness;
}

// The paper's object names as the library's ("cup noodles" is the library's cup_noodle).
std::string ObjectKey(std::string name) {
  std::replace(name.begin(), name.end(), ' ', '_');
  return name == "cup_noodles" ? "cup_noodle" : name;
}

}  // namespace

Table TengTable1(const EvaluationData& data, const std::optional<ReferenceTable>& published) {
  Table table;
  table.id = "teng_table1";
  table.title = "Table I (Teng 2014): detection and pose estimation per object";
  table.caption =
      "Per ground-truth instance (visib_fract >= 0.1): correct pose = ADD < 0.1 d (these boxes are "
      "not symmetric; the paper judged by eye), wrong pose = an estimate assigned whose pose is "
      "not "
      "correct, missing = no estimate. Rate with its Wilson 95 % interval. Mean fitness (eq. 1, "
      "mm) "
      "over the correct instances (teng_surface: the fitness its score encodes). ADD-S and MSSD "
      "columns: the instances correct by ADD-S < 0.1 d and MSSD < 0.1 d. Published rows (Teng & "
      "Xiao 2014, Table I, k = 10) are the paper's counts; their rate interval is computed from "
      "them.";
  table.columns = {
      "method",           "object",         "instances",  "correct pose (ADD)", "wrong pose",
      "missing",          "correct rate",   "wrong rate", "missing rate",       "mean fitness (mm)",
      "correct by ADD-S", "correct by MSSD"};
  if (published) {
    int n = 0, c = 0, w = 0, m = 0;
    for (const ReferenceRow& row : published->rows) {
      const auto v = [&](const char* col) {
        return published->Number(row.key, col).value_or(kNaN);
      };
      const double ni = v("instances"), ci = v("correct PE"), wi = v("wrong PE"), mi = v("missing");
      n += static_cast<int>(ni);
      c += static_cast<int>(ci);
      w += static_cast<int>(wi);
      m += static_cast<int>(mi);
      table.rows.push_back({Cell::Text("Teng & Xiao 2014 (published)"),
                            Cell::Text(ObjectKey(row.key)), Cell::Published(ni, 0),
                            Cell::Published(ci, 0), Cell::Published(wi, 0), Cell::Published(mi, 0),
                            RateOf(static_cast<int>(ci), static_cast<int>(ni)),
                            RateOf(static_cast<int>(wi), static_cast<int>(ni)),
                            RateOf(static_cast<int>(mi), static_cast<int>(ni)),
                            Cell::Published(v("mean fitness"), 1), Cell{}, Cell{}});
    }
    table.rows.push_back({Cell::Text("Teng & Xiao 2014 (published)"), Cell::Text("all"),
                          Cell::Published(n, 0), Cell::Published(c, 0), Cell::Published(w, 0),
                          Cell::Published(m, 0), RateOf(c, n), RateOf(w, n), RateOf(m, n),
                          Cell::Text("2.9-6.1"), Cell{}, Cell{}});
  }
  for (const MethodResults& method : data.methods) {
    const std::map<int, double> fitness = FitnessOf(method);
    DetectionOptions add;
    add.error = ErrorKind::kAdd;
    DetectionOptions adds;
    adds.error = ErrorKind::kAddS;
    DetectionOptions mssd;
    mssd.error = ErrorKind::kMssd;
    // Instances under 10 % visible are no targets (BOP's rule; the paper counts what it could see).
    for (DetectionOptions* o : {&add, &adds, &mssd}) o->association.min_visib_fract = 0.1;
    const DetectionResult by_add = ScoreDetection(data, method.name, fitness, add);
    const DetectionResult by_adds = ScoreDetection(data, method.name, fitness, adds);
    const DetectionResult by_mssd = ScoreDetection(data, method.name, fitness, mssd);
    auto row = [&](const std::string& object, const DetectionCounts& c, int c_adds, int c_mssd) {
      table.rows.push_back({Cell::Text(method.name), Cell::Text(object), CountCell(c.instances),
                            CountCell(c.correct), CountCell(c.wrong), CountCell(c.missing),
                            RateOf(c.correct, c.instances), RateOf(c.wrong, c.instances),
                            RateOf(c.missing, c.instances), MaybeNumber(c.mean_fitness_mm, 1),
                            CountCell(c_adds), CountCell(c_mssd)});
    };
    for (const auto& [obj_id, c] : by_add.per_object) {
      const auto a = by_adds.per_object.find(obj_id);
      const auto s = by_mssd.per_object.find(obj_id);
      row(ObjectLabel(data, obj_id), c, a == by_adds.per_object.end() ? 0 : a->second.correct,
          s == by_mssd.per_object.end() ? 0 : s->second.correct);
    }
    row("all", by_add.overall, by_adds.overall.correct, by_mssd.overall.correct);
  }
  return table;
}

namespace {

struct SegmentLabels {
  int scene_id = 0, im_id = 0;
  const cv::Mat* mask = nullptr;
  std::map<int, int> label_at_k;  // k -> obj_id (0 background)
};

std::map<int, int> ParseSegmentLabel(const std::string& label, const std::string& where) {
  std::istringstream in(label);
  std::string word;
  in >> word;
  std::map<int, int> out;
  std::string k_text;
  int value = 0;
  while (in >> k_text) {
    if (k_text.size() < 2 || k_text[0] != 'k' || !(in >> value))
      throw Error(where,
                  "malformed segment label '" + label + "' (expected: segment k1 L k3 L ...)");
    out[std::stoi(k_text.substr(1))] = value;
  }
  if (out.empty()) throw Error(where, "segment label without k values ('" + label + "')");
  return out;
}

}  // namespace

Table TengSegmentLabelTable(const EvaluationData& data, const std::filesystem::path& dataset_root,
                            std::vector<LinePlot>* plots) {
  Table table;
  table.id = "teng_segment_labels";
  table.title = "Segment labelling against k (Teng 2014, Fig. 8-9)";
  table.caption =
      "Every surface segment of every test image (the method's segment side file): its true label "
      "is "
      "the object whose visible mask covers >= 50 % of it, else background. Per object and k: "
      "precision = segments labelled right / segments labelled as the object, recall = segments "
      "labelled right / segments of the object, with Wilson 95 % intervals. The paper (Fig. 8-9, "
      "curves only): both high at k = 5-10, recall falling towards 0 for large k as background "
      "segments dominate the votes.";
  table.columns = {"method", "object", "k", "segments", "labelled as it", "precision", "recall"};
  std::optional<datasets::BopDataset> dataset;
  std::map<std::tuple<int, int, int>, cv::Mat> masks;  // (scene, image, gt_id)
  for (const MethodResults& method : data.methods) {
    // (k, object) -> (true, predicted, right)
    std::map<std::pair<int, int>, std::array<int, 3>> counts;
    bool any = false;
    for (std::size_t d = 0; d < method.detections.size(); ++d) {
      const datasets::Detection& det = method.detections[d];
      if (!det.label.starts_with("segment")) continue;
      any = true;
      const std::string where = method.name + " detection " + std::to_string(d);
      if (det.mask.empty()) throw Error(where, "a segment detection needs its mask");
      if (!dataset) dataset = datasets::BopDataset::Open(dataset_root);
      const std::map<int, int> labels = ParseSegmentLabel(det.label, where);
      const int area = cv::countNonZero(det.mask);
      int truth = 0;
      for (const GtRecord& g : data.gt) {
        if (g.scene_id != det.scene_id || g.im_id != det.im_id) continue;
        const auto key = std::make_tuple(g.scene_id, g.im_id, g.gt_id);
        auto it = masks.find(key);
        if (it == masks.end()) {
          const std::filesystem::path path =
              dataset->MaskFile(g.scene_id, "mask_visib", g.im_id, g.gt_id);
          cv::Mat m;
          if (std::filesystem::exists(path)) m = datasets::ReadGrayImage(path, &g.intrinsics);
          it = masks.emplace(key, m).first;
        }
        if (it->second.empty() || it->second.size() != det.mask.size()) continue;
        if (2 * cv::countNonZero(it->second & det.mask) >= area) truth = g.obj_id;
      }
      for (const auto& [k, predicted] : labels) {
        for (const auto& [obj_id, info] : data.objects) {
          std::array<int, 3>& c = counts[{k, obj_id}];
          c[0] += truth == obj_id;
          c[1] += predicted == obj_id;
          c[2] += truth == obj_id && predicted == obj_id;
        }
      }
    }
    if (!any) continue;
    std::map<int, LinePlot> precision_plot, recall_plot;
    for (const auto& [obj_id, info] : data.objects) {
      Series p, r;
      p.name = r.name = ObjectLabel(data, obj_id);
      for (const auto& [key, c] : counts) {
        if (key.second != obj_id) continue;
        table.rows.push_back({Cell::Text(method.name), Cell::Text(ObjectLabel(data, obj_id)),
                              CountCell(key.first), CountCell(c[0]), CountCell(c[1]),
                              RateOf(c[2], c[1]), RateOf(c[2], c[0])});
        if (c[1] > 0) {
          p.x.push_back(key.first);
          p.y.push_back(static_cast<double>(c[2]) / c[1]);
        }
        if (c[0] > 0) {
          r.x.push_back(key.first);
          r.y.push_back(static_cast<double>(c[2]) / c[0]);
        }
      }
      if (plots != nullptr) {
        precision_plot[0].series.push_back(std::move(p));
        recall_plot[0].series.push_back(std::move(r));
      }
    }
    if (plots != nullptr) {
      LinePlot& pp = precision_plot[0];
      pp.id = "teng_precision_k_" + method.name;
      pp.title = "Segment precision against k: " + method.name + " (Fig. 8)";
      pp.x_label = "k";
      pp.y_label = "precision";
      pp.y_min = 0.0;
      pp.y_max = 1.0;
      LinePlot& rp = recall_plot[0];
      rp.id = "teng_recall_k_" + method.name;
      rp.title = "Segment recall against k: " + method.name + " (Fig. 9)";
      rp.x_label = "k";
      rp.y_label = "recall";
      rp.y_min = 0.0;
      rp.y_max = 1.0;
      plots->push_back(std::move(pp));
      plots->push_back(std::move(rp));
    }
  }
  return table;
}

void AddTengSection(const EvaluationData& data, const std::vector<ReferenceTable>& references,
                    const std::filesystem::path& dataset_root, ReportDocument* doc) {
  std::optional<ReferenceTable> published;
  for (const ReferenceTable& r : references)
    if (r.id == "papers/004/table1") published = r;
  bool segments = false;
  for (const MethodResults& m : data.methods)
    for (const datasets::Detection& d : m.detections)
      segments = segments || d.label.starts_with("segment");
  if (!published && !segments) return;
  Section section;
  section.title = "papers/004 Table I and segment labelling (Teng 2014)";
  section.text =
      "Table I with the published numbers beside (correct = ADD < 0.1 d), and the segment-level "
      "labelling precision and recall against k of Fig. 8-9.";
  section.tables.push_back(TengTable1(data, published));
  if (segments) {
    const std::filesystem::path root =
        dataset_root.empty() ? std::filesystem::path(data.dataset) : dataset_root;
    section.tables.push_back(TengSegmentLabelTable(data, root, &section.line_plots));
  }
  doc->sections.push_back(std::move(section));
}

}  // namespace glassbench::reports
