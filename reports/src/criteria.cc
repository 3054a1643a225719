#include "glassbench/reports/criteria.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numeric>
#include <set>
#include <tuple>

#include "glassbench/datasets/error.h"

namespace glassbench::reports {
namespace {

constexpr double kZ95 = 1.959964;

const MethodResults& FindMethod(const EvaluationData& data, const std::string& method,
                                const char* where) {
  for (const MethodResults& m : data.methods) {
    if (m.name == method) return m;
  }
  throw Error(where, "unknown method (got '" + method + "')");
}

double ObjectDiameter(const EvaluationData& data, int obj_id) {
  const auto it = data.objects.find(obj_id);
  return it == data.objects.end() ? 0.0 : it->second.diameter;
}

double RequireDiameter(const InstanceOutcome& o, const char* where) {
  if (!(o.diameter > 0.0)) {
    throw Error(where, "object without a positive diameter (got obj_id " +
                           std::to_string(o.gt.obj_id) + ")");
  }
  return o.diameter;
}

double MeanOf(const std::vector<double>& values) {
  if (values.empty()) return kNaN;
  return std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
}

// Sets rows' normalised values: each row divided by its sum.
void Normalize(ConfusionMatrix& m) {
  m.normalized.assign(m.counts.size(), {});
  for (size_t r = 0; r < m.counts.size(); ++r) {
    const int total = std::accumulate(m.counts[r].begin(), m.counts[r].end(), 0);
    m.normalized[r].resize(m.counts[r].size());
    for (size_t c = 0; c < m.counts[r].size(); ++c) {
      m.normalized[r][c] = total == 0 ? kNaN : static_cast<double>(m.counts[r][c]) / total;
    }
  }
}

std::string FormatMetres(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.2f", v);
  return buffer;
}

// Fig. 8 over the instances `indices` of a Lysenkov result.
TranslationAccuracy Accumulate(const LysenkovResult& r, const std::vector<size_t>& indices) {
  TranslationAccuracy acc;
  std::vector<double> abs_success, abs_found, rel_success, rel_found;
  int successes = 0;
  for (size_t i : indices) {
    const JudgedInstance& j = r.instances[i];
    if (!j.outcome.estimate) continue;
    ++acc.found;
    abs_found.push_back(j.value);
    const double rel = r.relative_te[i];
    if (!std::isnan(rel)) rel_found.push_back(rel);
    if (j.success) {
      ++successes;
      abs_success.push_back(j.value);
      if (!std::isnan(rel)) rel_success.push_back(rel);
    }
  }
  acc.success = MakeRate(successes, static_cast<int>(indices.size()));
  acc.mean_abs_te_successes = MeanOf(abs_success);
  acc.mean_abs_te_found = MeanOf(abs_found);
  acc.mean_rel_te_successes = MeanOf(rel_success);
  acc.mean_rel_te_found = MeanOf(rel_found);
  acc.relative_defined = static_cast<int>(rel_found.size());
  return acc;
}

DetectionCounts CountDetection(const std::vector<const JudgedInstance*>& instances,
                               const std::map<int, double>& fitness_mm) {
  DetectionCounts c;
  std::vector<double> fitness;
  for (const JudgedInstance* j : instances) {
    ++c.instances;
    if (!j->outcome.estimate) {
      ++c.missing;
    } else if (j->success) {
      ++c.correct;
      const auto f = fitness_mm.find(j->outcome.estimate->est_id);
      if (f != fitness_mm.end()) fitness.push_back(f->second);
    } else {
      ++c.wrong;
    }
  }
  c.mean_fitness_mm = MeanOf(fitness);
  c.fitness_count = static_cast<int>(fitness.size());
  return c;
}

}  // namespace

// ---- rates --------------------------------------------------------------------------------------

Interval Wilson95(int successes, int trials) {
  GB_CHECK_MSG(successes >= 0 && successes <= trials,
               "successes = " << successes << ", trials = " << trials);
  if (trials == 0) return {0.0, 1.0};
  const double n = trials;
  const double p = successes / n;
  const double z2 = kZ95 * kZ95;
  const double denominator = 1.0 + z2 / n;
  const double centre = (p + z2 / (2.0 * n)) / denominator;
  const double half = kZ95 * std::sqrt(p * (1.0 - p) / n + z2 / (4.0 * n * n)) / denominator;
  // Exactly 0 and 1 at the ends (centre - half rounds to about 1e-18 for 0 successes).
  return {successes == 0 ? 0.0 : std::max(0.0, centre - half),
          successes == trials ? 1.0 : std::min(1.0, centre + half)};
}

Rate MakeRate(int successes, int trials) {
  Rate r;
  r.successes = successes;
  r.trials = trials;
  r.value = trials == 0 ? kNaN : static_cast<double>(successes) / trials;
  r.ci = Wilson95(successes, trials);
  return r;
}

// ---- association --------------------------------------------------------------------------------

std::vector<InstanceOutcome> AssociateInstances(const EvaluationData& data,
                                                const std::string& method,
                                                const AssociationOptions& options) {
  const MethodResults& results = FindMethod(data, method, "AssociateInstances");
  std::vector<InstanceOutcome> outcomes;
  for (const ImageObjectView& view : CollectImageObjects(data, method)) {
    if (view.gts.empty()) continue;
    std::vector<double> scores;
    for (const EstimateView& e : view.estimates) scores.push_back(e.score);
    std::vector<int> order(scores.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return scores[a] > scores[b]; });
    const size_t k = std::min(order.size(), view.gts.size());
    std::vector<int> estimate_of_gt(view.gts.size(), -1);
    for (size_t i = 0; i < k; ++i) {
      const int e = order[i];
      // No threshold: the best estimates are the method's answer even when far off (a failure, not
      // a missing estimate); +inf (pre-filtered) errors still take the first free instance.
      int best = -1;
      double best_error = 0.0;
      for (size_t g = 0; g < view.gts.size(); ++g) {
        if (estimate_of_gt[g] != -1) continue;
        double err = ErrorOf(view.estimates[e].errors[g], options.assign_by);
        if (std::isnan(err)) err = kInfiniteError;
        if (best == -1 || err < best_error) {
          best = static_cast<int>(g);
          best_error = err;
        }
      }
      if (best >= 0) estimate_of_gt[best] = e;
    }
    for (size_t g = 0; g < view.gts.size(); ++g) {
      const GtRecord& gt = *view.gts[g];
      if (gt.visib_fract < options.min_visib_fract) continue;
      InstanceOutcome o;
      o.method = method;
      o.gt = gt;
      o.object_name = ObjectLabel(data, gt.obj_id);
      o.diameter = ObjectDiameter(data, gt.obj_id);
      if (estimate_of_gt[g] >= 0) {
        const EstimateView& e = view.estimates[estimate_of_gt[g]];
        if (e.est_id < 0 || e.est_id >= static_cast<int>(results.estimates.size())) {
          throw Error("AssociateInstances",
                      "error record of method '" + method +
                          "' names an estimate it does not have (got est_id " +
                          std::to_string(e.est_id) + ")");
        }
        o.estimate = AssignedEstimate{e.est_id, e.score, e.time_s,
                                      results.estimates[e.est_id].cam_from_obj, e.errors[g]};
      }
      outcomes.push_back(std::move(o));
    }
  }
  std::stable_sort(outcomes.begin(), outcomes.end(),
                   [](const InstanceOutcome& a, const InstanceOutcome& b) {
                     return std::tie(a.gt.scene_id, a.gt.im_id, a.gt.gt_id) <
                            std::tie(b.gt.scene_id, b.gt.im_id, b.gt.gt_id);
                   });
  return outcomes;
}

// ---- aggregation --------------------------------------------------------------------------------

std::string FactorValue(const InstanceOutcome& outcome, const std::string& key,
                        const FactorOptions& options) {
  if (key == "object") return outcome.object_name;
  if (key == "method") return outcome.method;
  if (key == "scene") return std::to_string(outcome.gt.scene_id);
  if (key == "distance") {
    const double d = outcome.gt.cam_from_obj.translation.norm();
    const std::vector<double>& edges = options.distance_edges_m;
    if (edges.empty()) return FormatMetres(d) + " m";
    if (d < edges.front()) return FormatMetres(0.0) + "-" + FormatMetres(edges.front()) + " m";
    for (size_t i = 0; i + 1 < edges.size(); ++i) {
      if (d >= edges[i] && d < edges[i + 1]) {
        return FormatMetres(edges[i]) + "-" + FormatMetres(edges[i + 1]) + " m";
      }
    }
    return FormatMetres(edges.back()) + "-inf m";
  }
  const auto it = outcome.gt.factors.find(key);
  return it == outcome.gt.factors.end() ? "(unset)" : it->second;
}

bool NaturalLess(const std::string& a, const std::string& b) {
  char* end_a = nullptr;
  char* end_b = nullptr;
  const double na = std::strtod(a.c_str(), &end_a);
  const double nb = std::strtod(b.c_str(), &end_b);
  const bool a_number = end_a != a.c_str() && !std::isnan(na);
  const bool b_number = end_b != b.c_str() && !std::isnan(nb);
  if (a_number && b_number && na != nb) return na < nb;
  if (a_number != b_number) return a_number;
  return a < b;
}

std::vector<FactorRate> SuccessRateBy(const std::vector<JudgedInstance>& instances,
                                      const std::string& key, const FactorOptions& options) {
  std::vector<FactorRate> rates;
  for (const auto& group : GroupBy(instances, [&](const JudgedInstance& j) {
         return FactorValue(j.outcome, key, options);
       })) {
    int successes = 0;
    for (const JudgedInstance& j : group.items) successes += j.success ? 1 : 0;
    rates.push_back({group.key, MakeRate(successes, static_cast<int>(group.items.size()))});
  }
  return rates;
}

// ---- papers/000 Fig. 8 --------------------------------------------------------------------------

LysenkovResult ScoreLysenkov(const EvaluationData& data, const std::string& method,
                             const LysenkovOptions& options) {
  LysenkovResult result;
  result.method = method;
  result.success_te = options.success_te;
  const std::vector<InstanceOutcome> outcomes =
      AssociateInstances(data, method, options.association);

  // A scene is a multi-view sequence of fixed placements only when every image of it has a camera
  // pose.
  std::map<int, bool> scene_has_world;
  for (const GtRecord& gt : data.gt) {
    auto [it, inserted] = scene_has_world.emplace(gt.scene_id, true);
    it->second = it->second && gt.world_from_cam.has_value();
  }
  std::map<std::pair<int, int>, std::pair<Eigen::Vector3d, int>> placement_sum;
  const auto world_position = [](const InstanceOutcome& o) -> Eigen::Vector3d {
    return *o.gt.world_from_cam * o.estimate->cam_from_obj.translation;
  };
  for (const InstanceOutcome& o : outcomes) {
    if (!o.estimate || !scene_has_world[o.gt.scene_id]) continue;
    auto [it, inserted] = placement_sum.emplace(std::make_pair(o.gt.scene_id, o.gt.gt_id),
                                                std::make_pair(Eigen::Vector3d::Zero().eval(), 0));
    it->second.first += world_position(o);
    it->second.second += 1;
  }

  for (const InstanceOutcome& o : outcomes) {
    JudgedInstance j;
    j.outcome = o;
    double relative = kNaN;
    if (o.estimate) {
      j.value = o.estimate->errors.te;
      j.success = j.value < options.success_te;
      if (scene_has_world[o.gt.scene_id]) {
        const auto& [sum, count] = placement_sum.at({o.gt.scene_id, o.gt.gt_id});
        if (count >= 2) relative = (world_position(o) - sum / count).norm();
      }
    }
    result.instances.push_back(std::move(j));
    result.relative_te.push_back(relative);
  }

  std::map<int, std::vector<size_t>> by_object;
  std::vector<size_t> all(result.instances.size());
  std::iota(all.begin(), all.end(), 0);
  for (size_t i : all) by_object[result.instances[i].outcome.gt.obj_id].push_back(i);
  for (const auto& [obj_id, indices] : by_object)
    result.per_object[obj_id] = Accumulate(result, indices);
  result.overall = Accumulate(result, all);
  return result;
}

// ---- papers/000 Fig. 9 --------------------------------------------------------------------------

ObjectConfusion ScoreObjectConfusion(const EvaluationData& data, const std::string& method) {
  const MethodResults& results = FindMethod(data, method, "ScoreObjectConfusion");
  ObjectConfusion conf;
  conf.method = method;

  std::set<int> obj_ids;
  for (const auto& [obj_id, info] : data.objects) obj_ids.insert(obj_id);
  for (const GtRecord& gt : data.gt) obj_ids.insert(gt.obj_id);

  // The highest-score estimate per image (ties: lowest est_id = file order).
  struct Top {
    int est_id = -1;
    double score = 0.0;
    int obj_id = 0;
    double time_s = -1.0;
  };
  std::map<std::pair<int, int>, Top> top;
  std::map<std::tuple<int, int, int, int>, PoseErrors> record_errors;  // scene, im, est_id, gt_id
  for (const ErrorRecord& r : data.errors) {
    if (r.method != method) continue;
    obj_ids.insert(r.obj_id);
    Top& t = top[{r.scene_id, r.im_id}];
    if (t.est_id == -1 || r.score > t.score || (r.score == t.score && r.est_id < t.est_id)) {
      t = {r.est_id, r.score, r.obj_id, r.time_s};
    }
    if (r.gt_id >= 0) record_errors[{r.scene_id, r.im_id, r.est_id, r.gt_id}] = r.errors;
  }
  conf.obj_ids.assign(obj_ids.begin(), obj_ids.end());
  std::map<int, size_t> index;
  for (size_t i = 0; i < conf.obj_ids.size(); ++i) {
    index[conf.obj_ids[i]] = i;
    conf.matrix.row_labels.push_back(ObjectLabel(data, conf.obj_ids[i]));
  }
  conf.matrix.col_labels = conf.matrix.row_labels;
  conf.matrix.col_labels.push_back("none");
  const size_t none = conf.obj_ids.size();
  conf.matrix.counts.assign(conf.obj_ids.size(), std::vector<int>(none + 1, 0));

  for (const GtRecord& gt : data.gt) {
    InstanceOutcome o;
    o.method = method;
    o.gt = gt;
    o.object_name = ObjectLabel(data, gt.obj_id);
    o.diameter = ObjectDiameter(data, gt.obj_id);
    size_t col = none;
    const auto t = top.find({gt.scene_id, gt.im_id});
    if (t != top.end()) {
      col = index.at(t->second.obj_id);
      AssignedEstimate a;
      a.est_id = t->second.est_id;
      a.score = t->second.score;
      a.time_s = t->second.time_s;
      if (a.est_id >= 0 && a.est_id < static_cast<int>(results.estimates.size())) {
        a.cam_from_obj = results.estimates[a.est_id].cam_from_obj;
      }
      const auto e = record_errors.find({gt.scene_id, gt.im_id, a.est_id, gt.gt_id});
      if (e != record_errors.end()) {
        a.errors = e->second;
      } else {
        a.errors.add = a.errors.adds = a.errors.mssd = a.errors.mspd_px = a.errors.re_deg =
            a.errors.te = a.errors.up_angle_deg = a.errors.adds_rotation = kInfiniteError;
      }
      o.estimate = a;
    }
    const size_t row = index.at(gt.obj_id);
    ++conf.matrix.counts[row][col];
    JudgedInstance j;
    j.outcome = std::move(o);
    j.success = col == row;
    conf.instances.push_back(std::move(j));
  }
  Normalize(conf.matrix);
  return conf;
}

MaterialConfusion ScoreMaterialConfusion(const EvaluationData& data, const std::string& method,
                                         const MaterialLabels& labels,
                                         const AssociationOptions& options) {
  MaterialConfusion conf;
  conf.method = method;
  for (int c = 0; c < datasets::kNumMaterialClasses; ++c) {
    conf.matrix.row_labels.emplace_back(ToString(static_cast<datasets::MaterialClass>(c)));
  }
  conf.matrix.col_labels = conf.matrix.row_labels;
  conf.matrix.col_labels.push_back("none");
  const int none = datasets::kNumMaterialClasses;
  conf.matrix.counts.assign(datasets::kNumMaterialClasses, std::vector<int>(none + 1, 0));
  for (InstanceOutcome& o : AssociateInstances(data, method, options)) {
    const auto info = data.objects.find(o.gt.obj_id);
    if (info == data.objects.end()) {
      throw Error("ScoreMaterialConfusion",
                  "ground truth of an object without ObjectInfo (got obj_id " +
                      std::to_string(o.gt.obj_id) + ")");
    }
    const int row = static_cast<int>(info->second.material_class);
    int col = none;
    if (o.estimate) {
      const auto label = labels.find(o.estimate->est_id);
      if (label != labels.end()) col = static_cast<int>(label->second);
    }
    ++conf.matrix.counts[row][col];
    JudgedInstance j;
    j.outcome = std::move(o);
    j.success = row == col;
    conf.instances.push_back(std::move(j));
  }
  Normalize(conf.matrix);
  return conf;
}

TransparencyRecognition ScoreTransparencyRecognition(const MaterialConfusion& confusion) {
  const auto& counts = confusion.matrix.counts;
  GB_CHECK(counts.size() == static_cast<size_t>(datasets::kNumMaterialClasses));
  const int transparent = static_cast<int>(datasets::MaterialClass::kTransparent);
  const int opaque = static_cast<int>(datasets::MaterialClass::kOpaque);
  const auto row_sum = [&](int r) {
    return std::accumulate(counts[r].begin(), counts[r].end(), 0);
  };
  TransparencyRecognition t;
  t.method = confusion.method;
  t.accuracy = MakeRate(counts[transparent][transparent], row_sum(transparent));
  t.miss = MakeRate(counts[opaque][transparent], row_sum(opaque));
  return t;
}

// ---- papers/002 ---------------------------------------------------------------------------------

AccuracyCurve MakeAccuracyCurve(const std::vector<double>& errors, double max_threshold,
                                int points) {
  GB_CHECK_MSG(points >= 2, "points = " << points);
  AccuracyCurve curve;
  curve.instances = static_cast<int>(errors.size());
  for (int i = 0; i < points; ++i) {
    curve.thresholds.push_back(max_threshold * static_cast<double>(i) / (points - 1));
  }
  if (errors.empty()) {
    curve.accuracy.assign(points, kNaN);
    return curve;
  }
  for (double t : curve.thresholds) {
    int below = 0;
    for (double e : errors) below += e < t ? 1 : 0;  // NaN and +inf never count
    curve.accuracy.push_back(static_cast<double>(below) / static_cast<double>(errors.size()));
  }
  double area = 0.0;
  for (int i = 0; i + 1 < points; ++i) {
    area += 0.5 * (curve.accuracy[i] + curve.accuracy[i + 1]) *
            (curve.thresholds[i + 1] - curve.thresholds[i]);
  }
  const double range = curve.thresholds.back() - curve.thresholds.front();
  curve.auc = range > 0.0 ? area / range : kNaN;
  return curve;
}

AddSResult ScoreAddS(const EvaluationData& data, const std::string& method,
                     const AddSOptions& options) {
  AddSResult result;
  result.method = method;
  result.relative_threshold = options.relative_threshold;
  result.curve_max = options.curve_max;
  std::map<int, std::vector<double>> object_errors;
  std::map<int, std::pair<int, int>> object_counts;  // successes, trials
  std::vector<double> all_errors;
  int successes = 0;
  for (InstanceOutcome& o : AssociateInstances(data, method, options.association)) {
    const double diameter = RequireDiameter(o, "ScoreAddS");
    JudgedInstance j;
    j.value = !o.estimate             ? kInfiniteError
              : options.rotation_only ? o.estimate->errors.adds_rotation
                                      : o.estimate->errors.adds;
    // Normalised first, as the toolkit's eval_calc_scores.py does (error / diameter < 0.1).
    j.success = j.value / diameter < options.relative_threshold;
    const int obj_id = o.gt.obj_id;
    object_errors[obj_id].push_back(j.value);
    all_errors.push_back(j.value);
    object_counts[obj_id].first += j.success ? 1 : 0;
    object_counts[obj_id].second += 1;
    successes += j.success ? 1 : 0;
    j.outcome = std::move(o);
    result.instances.push_back(std::move(j));
  }
  for (const auto& [obj_id, c] : object_counts)
    result.per_object[obj_id] = MakeRate(c.first, c.second);
  result.overall = MakeRate(successes, static_cast<int>(all_errors.size()));
  for (const auto& [obj_id, errs] : object_errors) {
    result.per_object_curve[obj_id] =
        MakeAccuracyCurve(errs, options.curve_max, options.curve_points);
  }
  result.overall_curve = MakeAccuracyCurve(all_errors, options.curve_max, options.curve_points);
  return result;
}

// ---- papers/004 Table I -------------------------------------------------------------------------

DetectionResult ScoreDetection(const EvaluationData& data, const std::string& method,
                               const std::map<int, double>& fitness_mm,
                               const DetectionOptions& options) {
  DetectionResult result;
  result.method = method;
  {
    char buffer[64];
    if (options.absolute_threshold) {
      std::snprintf(buffer, sizeof(buffer), " < %g", *options.absolute_threshold);
    } else {
      std::snprintf(buffer, sizeof(buffer), " < %g d", options.relative_threshold);
    }
    result.criterion = std::string(ToString(options.error)) + buffer;
  }
  for (InstanceOutcome& o : AssociateInstances(data, method, options.association)) {
    const double scale = options.absolute_threshold ? 1.0 : RequireDiameter(o, "ScoreDetection");
    const double threshold =
        options.absolute_threshold ? *options.absolute_threshold : options.relative_threshold;
    JudgedInstance j;
    if (o.estimate) {
      j.value = ErrorOf(o.estimate->errors, options.error);
      j.success = j.value / scale < threshold;  // normalised as the toolkit does
    }
    j.outcome = std::move(o);
    result.instances.push_back(std::move(j));
  }
  std::map<int, std::vector<const JudgedInstance*>> by_object;
  std::vector<const JudgedInstance*> all;
  for (const JudgedInstance& j : result.instances) {
    by_object[j.outcome.gt.obj_id].push_back(&j);
    all.push_back(&j);
  }
  for (const auto& [obj_id, list] : by_object)
    result.per_object[obj_id] = CountDetection(list, fitness_mm);
  result.overall = CountDetection(all, fitness_mm);
  return result;
}

// ---- timing -------------------------------------------------------------------------------------

TimeStats SummarizeTimes(std::vector<double> seconds) {
  std::erase_if(seconds, [](double s) { return std::isnan(s) || s < 0.0; });
  TimeStats stats;
  stats.count = static_cast<int>(seconds.size());
  if (seconds.empty()) return stats;
  std::sort(seconds.begin(), seconds.end());
  stats.mean_s = MeanOf(seconds);
  const size_t n = seconds.size();
  stats.median_s = n % 2 == 1 ? seconds[n / 2] : 0.5 * (seconds[n / 2 - 1] + seconds[n / 2]);
  stats.min_s = seconds.front();
  stats.max_s = seconds.back();
  return stats;
}

TimingSummary ScoreTiming(const EvaluationData& data, const std::string& method,
                          const std::map<std::string, std::vector<double>>& stage_seconds) {
  const MethodResults& results = FindMethod(data, method, "ScoreTiming");
  TimingSummary summary;
  summary.method = method;
  std::map<std::pair<int, int>, std::pair<double, int>> images;  // first time, estimate count
  for (const datasets::Estimate& e : results.estimates) {
    auto [it, inserted] =
        images.emplace(std::make_pair(e.scene_id, e.im_id), std::make_pair(e.time_s, 0));
    it->second.second += 1;
  }
  std::vector<double> per_image, per_instance;
  for (const auto& [image, entry] : images) {
    const auto& [time_s, count] = entry;
    if (std::isnan(time_s) || time_s < 0.0) continue;
    per_image.push_back(time_s);
    per_instance.insert(per_instance.end(), count, time_s / count);
  }
  summary.per_image = SummarizeTimes(per_image);
  summary.per_instance = SummarizeTimes(per_instance);
  for (const auto& [stage, values] : stage_seconds)
    summary.per_stage[stage] = SummarizeTimes(values);
  return summary;
}

std::string ObjectLabel(const EvaluationData& data, int obj_id) {
  const auto it = data.objects.find(obj_id);
  if (it != data.objects.end() && !it->second.name.empty()) return it->second.name;
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "obj_%06d", obj_id);
  return buffer;
}

}  // namespace glassbench::reports
