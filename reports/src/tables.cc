#include "glassbench/reports/tables.h"

#include <cmath>
#include <cstdio>
#include <set>
#include <utility>

#include "glassbench/datasets/error.h"

namespace glassbench::reports {
namespace {

constexpr double kCmPerM = 100.0;

std::string ObjectName(const ObjectInfos& objects, int obj_id) {
  const auto it = objects.find(obj_id);
  if (it != objects.end() && !it->second.name.empty()) return it->second.name;
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "obj_%06d", obj_id);
  return buffer;
}

std::string Format(const char* format, double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, v);
  return buffer;
}

// A number, or a missing cell for NaN (an empty set has no mean).
Cell Number(double v, int decimals = 3) {
  return std::isnan(v) ? Cell{} : Cell::Number(v, decimals);
}

Cell RateCell(const Rate& r, int decimals = 3) {
  return r.trials == 0 ? Cell{} : Cell::Rate(r.value, r.ci, decimals);
}

Cell Count(int n) { return Cell::Number(n, 0); }

double MeanIgnoringNaN(const std::vector<double>& values) {
  double sum = 0.0;
  int n = 0;
  for (double v : values) {
    if (std::isnan(v)) continue;
    sum += v;
    ++n;
  }
  return n == 0 ? std::nan("") : sum / n;
}

}  // namespace

Table PoseAccuracyTable(const std::vector<LysenkovResult>& results, const ObjectInfos& objects) {
  Table table;
  table.id = "pose_accuracy";
  table.title = "Pose accuracy (Lysenkov 2012, Fig. 8)";
  const double success_cm = results.empty() ? 2.0 : results.front().success_te * kCmPerM;
  table.caption =
      "Success: translation error te between the object origins below " + Format("%g", success_cm) +
      " cm (missing estimates are failures), with the Wilson 95 % interval. Absolute te: to the "
      "ground truth; relative te: to the mean estimate of the same placement (scenes with camera "
      "poses; undefined otherwise). Fig. 8 does not say whether its means cover the successes "
      "only or every found instance, so both are given. 'all' pools the instances; 'mean' "
      "averages the object rows, as the paper's 'mean' row does (over the objects with a value: "
      "an object with no success has no mean te of successes).";
  table.columns = {"method",
                   "object",
                   "instances",
                   "found",
                   "success rate (te < " + Format("%g", success_cm) + " cm)",
                   "mean abs te, successes (cm)",
                   "mean abs te, all found (cm)",
                   "mean rel te, successes (cm)",
                   "mean rel te, all found (cm)"};
  const auto row = [&](const std::string& method, const std::string& object,
                       const TranslationAccuracy& a) {
    return std::vector<Cell>{Cell::Text(method),
                             Cell::Text(object),
                             Count(a.success.trials),
                             Count(a.found),
                             RateCell(a.success),
                             Number(a.mean_abs_te_successes * kCmPerM, 2),
                             Number(a.mean_abs_te_found * kCmPerM, 2),
                             Number(a.mean_rel_te_successes * kCmPerM, 2),
                             Number(a.mean_rel_te_found * kCmPerM, 2)};
  };
  for (const LysenkovResult& r : results) {
    std::vector<double> rates, abs_s, abs_f, rel_s, rel_f;
    for (const auto& [obj_id, a] : r.per_object) {
      table.rows.push_back(row(r.method, ObjectName(objects, obj_id), a));
      rates.push_back(a.success.value);
      abs_s.push_back(a.mean_abs_te_successes);
      abs_f.push_back(a.mean_abs_te_found);
      rel_s.push_back(a.mean_rel_te_successes);
      rel_f.push_back(a.mean_rel_te_found);
    }
    table.rows.push_back(row(r.method, "all", r.overall));
    table.rows.push_back(
        {Cell::Text(r.method), Cell::Text("mean"), Cell{}, Cell{}, Number(MeanIgnoringNaN(rates)),
         Number(MeanIgnoringNaN(abs_s) * kCmPerM, 2), Number(MeanIgnoringNaN(abs_f) * kCmPerM, 2),
         Number(MeanIgnoringNaN(rel_s) * kCmPerM, 2), Number(MeanIgnoringNaN(rel_f) * kCmPerM, 2)});
  }
  return table;
}

Table Bop19Table(const std::vector<Bop19Summary>& results, const ObjectInfos& objects) {
  Table table;
  table.id = "bop19";
  table.title = "BOP19 6D localisation";
  table.caption =
      "Average recall as the BOP toolkit computes it: AR_VSD over tau 0.05-0.50 of the object "
      "diameter and VSD thresholds 0.05-0.50 (delta 15 mm, the eval models rendered with Embree, "
      "the dataset's depth), AR_MSSD over thresholds 0.05-0.50 of the diameter, AR_MSPD over 5-50 "
      "px (MSPD scaled to 640 px image width); the inst_count most visible instances of each "
      "target are valid. 'all' pools every target. BOP19 AR = mean of AR_VSD, AR_MSSD, AR_MSPD "
      "(the leaderboard's number; '-' where an image has no depth for VSD); the mean of AR_MSSD "
      "and AR_MSPD alone is what glassbench reported as the BOP19 AR before VSD.";
  table.columns = {"method",  "object",  "targets",  "AR_VSD",
                   "AR_MSSD", "AR_MSPD", "BOP19 AR", "mean of AR_MSSD, AR_MSPD"};
  for (const Bop19Summary& r : results) {
    const auto row = [&](const std::string& object, std::optional<int> obj_id,
                         const RecallCurve& mssd, const RecallCurve& mspd) {
      const double vsd = r.ArVsd(obj_id);
      const double two = 0.5 * (mssd.average_recall + mspd.average_recall);
      return std::vector<Cell>{Cell::Text(r.method),
                               Cell::Text(object),
                               Count(mssd.target_count),
                               Cell::Number(vsd),
                               Cell::Number(mssd.average_recall),
                               Cell::Number(mspd.average_recall),
                               Cell::Number((vsd + 2.0 * two) / 3.0),
                               Cell::Number(two)};
    };
    table.rows.push_back(row("all", std::nullopt, r.mssd.overall, r.mspd.overall));
    for (const auto& [obj_id, mssd] : r.mssd.per_object) {
      const auto mspd = r.mspd.per_object.find(obj_id);
      table.rows.push_back(row(ObjectName(objects, obj_id), obj_id, mssd,
                               mspd == r.mspd.per_object.end() ? RecallCurve{} : mspd->second));
    }
  }
  return table;
}

Table Bop24Table(const std::vector<Bop24Summary>& results, const ObjectInfos& objects) {
  Table table;
  table.id = "bop24";
  table.title = "BOP24 6D detection";
  table.caption =
      "Average precision as the BOP toolkit computes it (101-point COCO interpolation), averaged "
      "over the thresholds 0.05-0.50 d (MSSD) or 5-50 px (MSPD at 640 px width); 'all' is the "
      "mean over objects (mAP). At most 100 estimates per image; instances with visib_fract < "
      "0.1 are no targets and matches to them are ignored.";
  table.columns = {"method", "object", "targets", "AP_MSSD", "AP_MSPD", "mean of AP_MSSD, AP_MSPD"};
  for (const Bop24Summary& r : results) {
    int targets = 0;
    for (const auto& [obj_id, ap] : r.mssd.per_object) targets += ap.target_count;
    table.rows.push_back({Cell::Text(r.method), Cell::Text("all"), Count(targets),
                          Cell::Number(r.mssd.map), Cell::Number(r.mspd.map),
                          Cell::Number(0.5 * (r.mssd.map + r.mspd.map))});
    for (const auto& [obj_id, mssd] : r.mssd.per_object) {
      const auto mspd = r.mspd.per_object.find(obj_id);
      const double mspd_ap = mspd == r.mspd.per_object.end() ? 0.0 : mspd->second.mean_ap;
      table.rows.push_back({Cell::Text(r.method), Cell::Text(ObjectName(objects, obj_id)),
                            Count(mssd.target_count), Cell::Number(mssd.mean_ap),
                            Cell::Number(mspd_ap), Cell::Number(0.5 * (mssd.mean_ap + mspd_ap))});
    }
  }
  return table;
}

Heatmap ConfusionHeatmap(const ConfusionMatrix& matrix, ConfusionValues values, std::string id,
                         std::string title) {
  Heatmap h;
  h.id = std::move(id);
  h.title = std::move(title);
  h.x_label = "predicted";
  h.y_label = "actual";
  h.row_labels = matrix.row_labels;
  h.col_labels = matrix.col_labels;
  const bool counts = values == ConfusionValues::kCounts;
  for (size_t r = 0; r < matrix.counts.size(); ++r) {
    for (size_t c = 0; c < matrix.counts[r].size(); ++c) {
      h.values.push_back(counts ? static_cast<double>(matrix.counts[r][c])
                                : matrix.normalized[r][c]);
    }
  }
  h.decimals = counts ? 0 : 2;
  if (!counts) {
    h.v_min = 0.0;
    h.v_max = 1.0;
  }
  return h;
}

Table TransparencyRecognitionTable(const std::vector<TransparencyRecognition>& results) {
  Table table;
  table.id = "transparency_recognition";
  table.title = "Transparent-object recognition (accuracy and miss)";
  table.caption =
      "Accuracy: transparent instances recognised as transparent / all transparent instances. "
      "Miss: opaque instances taken for transparent / all opaque instances. Wilson 95 % "
      "intervals.";
  table.columns = {"method", "transparent instances", "accuracy", "opaque instances", "miss"};
  for (const TransparencyRecognition& r : results) {
    table.rows.push_back({Cell::Text(r.method), Count(r.accuracy.trials), RateCell(r.accuracy),
                          Count(r.miss.trials), RateCell(r.miss)});
  }
  return table;
}

Table AddSAccuracyTable(const std::vector<AddSResult>& results, const ObjectInfos& objects) {
  Table table;
  table.id = "adds_accuracy";
  table.title = "Pose accuracy, ADD-S (Xu 2020, Table 1)";
  const double rel = results.empty() ? 0.1 : results.front().relative_threshold;
  const double max_m = results.empty() ? 0.10 : results.front().curve_max;
  table.caption =
      "Correct when ADD-S < " + Format("%g", rel) +
      " x the object diameter (missing estimates are failures), Wilson 95 % interval. AUC: area "
      "under accuracy against an absolute ADD-S threshold from 0 to " +
      Format("%.2f", max_m) +
      " m divided by that range (glassbench computes it; the BOP toolkit has no absolute AUC).";
  table.columns = {"method", "object", "instances",
                   "accuracy (ADD-S < " + Format("%g", rel) + " d)",
                   "AUC (ADD-S 0-" + Format("%.2f", max_m) + " m)"};
  for (const AddSResult& r : results) {
    for (const auto& [obj_id, rate] : r.per_object) {
      const auto curve = r.per_object_curve.find(obj_id);
      table.rows.push_back(
          {Cell::Text(r.method), Cell::Text(ObjectName(objects, obj_id)), Count(rate.trials),
           RateCell(rate),
           Number(curve == r.per_object_curve.end() ? std::nan("") : curve->second.auc)});
    }
    table.rows.push_back({Cell::Text(r.method), Cell::Text("all"), Count(r.overall.trials),
                          RateCell(r.overall), Number(r.overall_curve.auc)});
  }
  return table;
}

LinePlot AccuracyThresholdPlot(const std::vector<AddSResult>& results, std::optional<int> obj_id,
                               std::string id, std::string title) {
  LinePlot plot;
  plot.id = std::move(id);
  plot.title = std::move(title);
  plot.x_label = "ADD-S threshold (m)";
  plot.y_label = "accuracy";
  plot.y_min = 0.0;
  plot.y_max = 1.0;
  for (const AddSResult& r : results) {
    const AccuracyCurve* curve = &r.overall_curve;
    if (obj_id) {
      const auto it = r.per_object_curve.find(*obj_id);
      if (it == r.per_object_curve.end()) continue;
      curve = &it->second;
    }
    Series s;
    s.name = r.method + " (AUC " +
             (std::isnan(curve->auc) ? std::string("n/a") : Format("%.2f", curve->auc)) + ")";
    s.x = curve->thresholds;
    s.y = curve->accuracy;
    plot.series.push_back(std::move(s));
  }
  return plot;
}

Table DetectionTable(const std::vector<DetectionResult>& results, const ObjectInfos& objects) {
  Table table;
  table.id = "detection";
  table.title = "Detection and pose estimation (Teng 2014, Table I)";
  table.caption = "Per ground-truth instance: correct pose (" +
                  (results.empty() ? std::string("adds < 0.1 d") : results.front().criterion) +
                  "), wrong pose (an estimate that is not correct), missing (no estimate). Mean "
                  "fitness (eq. 1) over the correct instances whose estimate has a fitness value.";
  table.columns = {"method",     "object",  "instances",         "correct pose",
                   "wrong pose", "missing", "correct pose rate", "mean fitness (mm)"};
  const auto row = [&](const std::string& method, const std::string& object,
                       const DetectionCounts& c) {
    return std::vector<Cell>{Cell::Text(method),
                             Cell::Text(object),
                             Count(c.instances),
                             Count(c.correct),
                             Count(c.wrong),
                             Count(c.missing),
                             RateCell(MakeRate(c.correct, c.instances)),
                             Number(c.mean_fitness_mm, 1)};
  };
  for (const DetectionResult& r : results) {
    for (const auto& [obj_id, c] : r.per_object) {
      table.rows.push_back(row(r.method, ObjectName(objects, obj_id), c));
    }
    table.rows.push_back(row(r.method, "all", r.overall));
  }
  return table;
}

Table TimingTable(const std::vector<TimingSummary>& results) {
  Table table;
  table.id = "timing";
  table.title = "Run time (Xu 2020, Table 2)";
  table.caption =
      "Wall time of the BOP results file: per image (unknown times, -1, left out); per instance "
      "= the image's time divided by its number of estimates, one value per estimate; per stage "
      "as the method reported it.";
  table.columns = {"method", "quantity", "count", "mean (s)", "median (s)", "min (s)", "max (s)"};
  const auto row = [](const std::string& method, const std::string& quantity, const TimeStats& t) {
    return std::vector<Cell>{Cell::Text(method),  Cell::Text(quantity),  Count(t.count),
                             Number(t.mean_s, 4), Number(t.median_s, 4), Number(t.min_s, 4),
                             Number(t.max_s, 4)};
  };
  for (const TimingSummary& r : results) {
    table.rows.push_back(row(r.method, "per image", r.per_image));
    table.rows.push_back(row(r.method, "per instance", r.per_instance));
    for (const auto& [stage, t] : r.per_stage)
      table.rows.push_back(row(r.method, "stage: " + stage, t));
  }
  return table;
}

Table ObjectFactorTable(const std::vector<JudgedInstance>& instances, const std::string& key,
                        const FactorOptions& options, std::string id, std::string title) {
  Table table;
  table.id = std::move(id);
  table.title = std::move(title);
  table.caption = "Success rate (te < 2 cm) per object and " + key +
                  ", with Wilson 95 % intervals; 'all' pools every " + key + ".";
  std::set<std::string> values;
  for (const JudgedInstance& j : instances) values.insert(FactorValue(j.outcome, key, options));
  std::vector<std::string> columns(values.begin(), values.end());
  std::stable_sort(columns.begin(), columns.end(), NaturalLess);
  table.columns = {"method", "object"};
  for (const std::string& c : columns) table.columns.push_back(key + " = " + c);
  table.columns.push_back("all");
  for (const auto& by_method :
       GroupBy(instances, [](const JudgedInstance& j) { return j.outcome.method; })) {
    for (const auto& by_object : GroupBy(by_method.items, [](const JudgedInstance& j) {
           return std::to_string(j.outcome.gt.obj_id);
         })) {
      std::vector<Cell> row = {Cell::Text(by_method.key),
                               Cell::Text(by_object.items.front().outcome.object_name)};
      const std::vector<FactorRate> rates = SuccessRateBy(by_object.items, key, options);
      for (const std::string& c : columns) {
        const auto it = std::find_if(rates.begin(), rates.end(),
                                     [&](const FactorRate& r) { return r.value == c; });
        row.push_back(it == rates.end() ? Cell::Text("") : RateCell(it->rate));
      }
      int successes = 0;
      for (const JudgedInstance& j : by_object.items) successes += j.success ? 1 : 0;
      row.push_back(RateCell(MakeRate(successes, static_cast<int>(by_object.items.size()))));
      table.rows.push_back(std::move(row));
    }
  }
  return table;
}

BarChart FactorBarChart(const std::vector<JudgedInstance>& instances, const std::string& key,
                        const FactorOptions& options, std::string id, std::string title) {
  BarChart chart;
  chart.id = std::move(id);
  chart.title = std::move(title);
  chart.y_label = "success rate";
  std::vector<std::string> methods;
  for (const JudgedInstance& j : instances) {
    if (std::find(methods.begin(), methods.end(), j.outcome.method) == methods.end()) {
      methods.push_back(j.outcome.method);
    }
  }
  std::vector<std::vector<FactorRate>> rates;
  std::set<std::string> values;
  for (const std::string& m : methods) {
    std::vector<JudgedInstance> of_method;
    for (const JudgedInstance& j : instances) {
      if (j.outcome.method == m) of_method.push_back(j);
    }
    rates.push_back(SuccessRateBy(of_method, key, options));
    for (const FactorRate& r : rates.back()) values.insert(r.value);
  }
  chart.categories.assign(values.begin(), values.end());
  std::stable_sort(chart.categories.begin(), chart.categories.end(), NaturalLess);
  chart.series_names = methods;
  for (const std::vector<FactorRate>& method_rates : rates) {
    std::vector<double> v(chart.categories.size(), std::nan(""));
    std::vector<std::optional<Interval>> ci(chart.categories.size());
    for (const FactorRate& r : method_rates) {
      const size_t c =
          static_cast<size_t>(std::find(chart.categories.begin(), chart.categories.end(), r.value) -
                              chart.categories.begin());
      v[c] = r.rate.value;
      ci[c] = r.rate.ci;
    }
    chart.values.push_back(std::move(v));
    chart.intervals.push_back(std::move(ci));
  }
  return chart;
}

Heatmap GridSuccessHeatmap(const std::vector<JudgedInstance>& instances, std::string id,
                           std::string title, const std::string& method) {
  Heatmap h;
  h.id = std::move(id);
  h.title = std::move(title);
  h.x_label = "grid_col";
  h.y_label = "grid_row";
  h.v_min = 0.0;
  h.v_max = 1.0;
  std::map<std::pair<std::string, std::string>, std::pair<int, int>> cells;  // successes, trials
  std::set<std::string> rows, cols;
  for (const JudgedInstance& j : instances) {
    if (!method.empty() && j.outcome.method != method) continue;
    const auto r = j.outcome.gt.factors.find("grid_row");
    const auto c = j.outcome.gt.factors.find("grid_col");
    if (r == j.outcome.gt.factors.end() || c == j.outcome.gt.factors.end()) continue;
    auto& cell = cells[{r->second, c->second}];
    cell.first += j.success ? 1 : 0;
    cell.second += 1;
    rows.insert(r->second);
    cols.insert(c->second);
  }
  h.row_labels.assign(rows.begin(), rows.end());
  h.col_labels.assign(cols.begin(), cols.end());
  std::stable_sort(h.row_labels.begin(), h.row_labels.end(), NaturalLess);
  std::stable_sort(h.col_labels.begin(), h.col_labels.end(), NaturalLess);
  for (const std::string& r : h.row_labels) {
    for (const std::string& c : h.col_labels) {
      const auto it = cells.find({r, c});
      h.values.push_back(it == cells.end()
                             ? std::nan("")
                             : static_cast<double>(it->second.first) / it->second.second);
    }
  }
  return h;
}

void AppendPublishedColumn(Table& table, const std::string& column,
                           const std::map<std::string, double>& values,
                           const std::string& key_column, int decimals) {
  const auto key = std::find(table.columns.begin(), table.columns.end(), key_column);
  if (key == table.columns.end()) {
    throw Error("AppendPublishedColumn", "table '" + table.id + "' has no column '" + key_column +
                                             "' to key the published values by");
  }
  const size_t k = static_cast<size_t>(key - table.columns.begin());
  table.columns.push_back(column);
  for (std::vector<Cell>& row : table.rows) {
    const auto it = k < row.size() ? values.find(row[k].text) : values.end();
    row.push_back(it == values.end() ? Cell{} : Cell::Published(it->second, decimals));
  }
}

}  // namespace glassbench::reports
