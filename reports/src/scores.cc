#include "glassbench/reports/scores.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <tuple>
#include <utility>

#include "glassbench/datasets/error.h"

namespace glassbench::reports {
namespace {

using ImageKey = std::pair<int, int>;              // (scene_id, im_id)
using ImageObjectKey = std::tuple<int, int, int>;  // (scene_id, im_id, obj_id)

const MethodResults& FindMethod(const EvaluationData& data, const std::string& method,
                                const char* where) {
  for (const MethodResults& m : data.methods) {
    if (m.name == method) return m;
  }
  throw Error(where, "unknown method (got '" + method + "')");
}

double DiameterOf(const EvaluationData& data, int obj_id, const char* where) {
  const auto it = data.objects.find(obj_id);
  if (it == data.objects.end() || !(it->second.diameter > 0.0)) {
    throw Error(where,
                "object without a positive diameter (got obj_id " + std::to_string(obj_id) + ")");
  }
  return it->second.diameter;
}

bool NeedsDiameter(ErrorKind kind) {
  return kind == ErrorKind::kAdd || kind == ErrorKind::kAddS || kind == ErrorKind::kMssd;
}

PoseErrors InfiniteErrors() {
  PoseErrors e;
  e.add = e.adds = e.mssd = e.mspd_px = e.re_deg = e.te = e.up_angle_deg = e.adds_rotation =
      kInfiniteError;
  return e;
}

// Indices of `scores` by score descending, ties in index order (Python's stable
// sorted(reverse=True)).
std::vector<int> StableOrderByScore(const std::vector<double>& scores) {
  std::vector<int> order(scores.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return scores[a] > scores[b]; });
  return order;
}

// The normalised error matrix [estimate][gt] of one view.
std::vector<std::vector<double>> NormalizedErrors(const ImageObjectView& view, ErrorKind kind,
                                                  double diameter) {
  std::vector<std::vector<double>> errors(view.estimates.size());
  for (size_t e = 0; e < view.estimates.size(); ++e) {
    errors[e].resize(view.gts.size());
    for (size_t g = 0; g < view.gts.size(); ++g) {
      errors[e][g] =
          BopNormalizedError(view.estimates[e].errors[g], kind, diameter, view.gts[g]->image_width);
    }
  }
  return errors;
}

std::vector<double> ScoresOf(const ImageObjectView& view) {
  std::vector<double> scores;
  scores.reserve(view.estimates.size());
  for (const EstimateView& e : view.estimates) scores.push_back(e.score);
  return scores;
}

double Mean(const std::vector<double>& values) {
  if (values.empty()) return 0.0;
  return std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
}

void FinishRecall(RecallCurve& curve) {
  curve.recalls.resize(curve.thresholds.size());
  for (size_t t = 0; t < curve.thresholds.size(); ++t) {
    curve.recalls[t] = curve.target_count == 0
                           ? 0.0
                           : static_cast<double>(curve.tp_counts[t]) / curve.target_count;
  }
  curve.average_recall = Mean(curve.recalls);
}

}  // namespace

// ---- errors -------------------------------------------------------------------------------------

std::string_view ToString(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::kAdd:
      return "add";
    case ErrorKind::kAddS:
      return "adds";
    case ErrorKind::kMssd:
      return "mssd";
    case ErrorKind::kMspd:
      return "mspd";
    case ErrorKind::kRe:
      return "re";
    case ErrorKind::kTe:
      return "te";
    case ErrorKind::kUpAngle:
      return "up_angle";
    case ErrorKind::kAddSRotation:
      return "adds_rotation";
  }
  return "unknown";
}

ErrorKind ParseErrorKind(std::string_view text) {
  for (ErrorKind k :
       {ErrorKind::kAdd, ErrorKind::kAddS, ErrorKind::kMssd, ErrorKind::kMspd, ErrorKind::kRe,
        ErrorKind::kTe, ErrorKind::kUpAngle, ErrorKind::kAddSRotation}) {
    if (ToString(k) == text) return k;
  }
  throw Error("error kind",
              "expected add, adds, mssd, mspd, re, te, up_angle or adds_rotation (got '" +
                  std::string(text) + "')");
}

double ErrorOf(const PoseErrors& errors, ErrorKind kind) {
  switch (kind) {
    case ErrorKind::kAdd:
      return errors.add;
    case ErrorKind::kAddS:
      return errors.adds;
    case ErrorKind::kMssd:
      return errors.mssd;
    case ErrorKind::kMspd:
      return errors.mspd_px;
    case ErrorKind::kRe:
      return errors.re_deg;
    case ErrorKind::kTe:
      return errors.te;
    case ErrorKind::kUpAngle:
      return errors.up_angle_deg;
    case ErrorKind::kAddSRotation:
      return errors.adds_rotation;
  }
  return kInfiniteError;
}

double BopNormalizedError(const PoseErrors& errors, ErrorKind kind, double diameter,
                          int image_width) {
  const double e = ErrorOf(errors, kind);
  if (NeedsDiameter(kind)) return e / diameter;
  // eval_calc_scores.py: factor = 640.0 / im_width; error = factor * e.
  if (kind == ErrorKind::kMspd) return (640.0 / static_cast<double>(image_width)) * e;
  return e;
}

std::vector<double> NumpyArange(double start, double stop, double step) {
  std::vector<double> values;
  if (!(step > 0.0) || !(stop > start)) return values;
  const auto n = static_cast<long>(std::ceil((stop - start) / step));
  const double delta = (start + step) - start;  // numpy fills start + i * (buffer[1] - buffer[0])
  for (long i = 0; i < n; ++i) {
    if (i == 0) {
      values.push_back(start);
    } else if (i == 1) {
      values.push_back(start + step);
    } else {
      values.push_back(start + static_cast<double>(i) * delta);
    }
  }
  return values;
}

std::vector<double> BopThresholds(ErrorKind kind) {
  if (NeedsDiameter(kind)) return NumpyArange(0.05, 0.51, 0.05);
  if (kind == ErrorKind::kMspd) return NumpyArange(5.0, 51.0, 5.0);
  throw Error("BopThresholds", "the toolkit defines no default thresholds for this error (got '" +
                                   std::string(ToString(kind)) + "'); give them explicitly");
}

// ---- matching -----------------------------------------------------------------------------------

MatchResult MatchOneToOne(const std::vector<double>& scores,
                          const std::vector<std::vector<double>>& errors, int num_gt,
                          double threshold, int max_estimates, const std::vector<bool>& gt_valid) {
  GB_CHECK(errors.size() == scores.size());
  GB_CHECK(gt_valid.empty() || static_cast<int>(gt_valid.size()) == num_gt);
  MatchResult result;
  result.gt_of_estimate.assign(scores.size(), -1);
  result.estimate_of_gt.assign(num_gt, -1);
  std::vector<int> order = StableOrderByScore(scores);
  if (max_estimates > 0 && static_cast<int>(order.size()) > max_estimates)
    order.resize(max_estimates);
  for (int e : order) {
    GB_CHECK(static_cast<int>(errors[e].size()) == num_gt);
    int best_gt = -1;
    double best_error = threshold;  // pose_matching.py starts from the threshold: strict "<"
    for (int g = 0; g < num_gt; ++g) {
      if (!gt_valid.empty() && !gt_valid[g]) continue;
      if (result.estimate_of_gt[g] != -1) continue;
      if (errors[e][g] < best_error) {  // NaN never compares below
        best_gt = g;
        best_error = errors[e][g];
      }
    }
    if (best_gt >= 0) {
      result.gt_of_estimate[e] = best_gt;
      result.estimate_of_gt[best_gt] = e;
    }
  }
  return result;
}

// ---- views --------------------------------------------------------------------------------------

std::vector<ImageObjectView> CollectImageObjects(const EvaluationData& data,
                                                 const std::string& method) {
  FindMethod(data, method, "CollectImageObjects");
  std::map<ImageObjectKey, ImageObjectView> views;
  std::map<ImageObjectKey, std::map<int, int>> gt_index;  // gt_id -> index in view.gts
  for (const GtRecord& gt : data.gt) {
    ImageObjectView& view = views[{gt.scene_id, gt.im_id, gt.obj_id}];
    view.scene_id = gt.scene_id;
    view.im_id = gt.im_id;
    view.obj_id = gt.obj_id;
    view.gts.push_back(&gt);
  }
  for (auto& [key, view] : views) {
    std::stable_sort(view.gts.begin(), view.gts.end(),
                     [](const GtRecord* a, const GtRecord* b) { return a->gt_id < b->gt_id; });
    for (size_t g = 0; g < view.gts.size(); ++g)
      gt_index[key][view.gts[g]->gt_id] = static_cast<int>(g);
  }
  // est_id -> position in its view, per view.
  std::map<ImageObjectKey, std::map<int, int>> est_index;
  for (const ErrorRecord& r : data.errors) {
    if (r.method != method) continue;
    const ImageObjectKey key{r.scene_id, r.im_id, r.obj_id};
    ImageObjectView& view = views[key];
    view.scene_id = r.scene_id;
    view.im_id = r.im_id;
    view.obj_id = r.obj_id;
    auto [it, inserted] = est_index[key].emplace(r.est_id, static_cast<int>(view.estimates.size()));
    if (inserted) {
      EstimateView est;
      est.est_id = r.est_id;
      est.score = r.score;
      est.time_s = r.time_s;
      est.errors.assign(view.gts.size(), InfiniteErrors());
      view.estimates.push_back(std::move(est));
    }
    if (r.gt_id < 0) continue;
    const auto g = gt_index[key].find(r.gt_id);
    if (g == gt_index[key].end()) {
      throw Error("CollectImageObjects", "error record of method '" + method + "' for scene " +
                                             std::to_string(r.scene_id) + ", image " +
                                             std::to_string(r.im_id) + " names a ground truth " +
                                             "that has no GtRecord of that object (got gt_id " +
                                             std::to_string(r.gt_id) + ")");
    }
    view.estimates[it->second].errors[g->second] = r.errors;
  }
  std::vector<ImageObjectView> result;
  result.reserve(views.size());
  for (auto& [key, view] : views) {
    std::stable_sort(
        view.estimates.begin(), view.estimates.end(),
        [](const EstimateView& a, const EstimateView& b) { return a.est_id < b.est_id; });
    result.push_back(std::move(view));
  }
  return result;
}

// ---- BOP19 --------------------------------------------------------------------------------------

namespace {

// The error matrix [estimate][gt] of one view that a BOP19 score thresholds.
using ViewErrors =
    std::function<std::vector<std::vector<double>>(const ImageObjectView& view, double diameter)>;

Bop19Score ScoreBop19With(const EvaluationData& data, const std::string& method, ErrorKind error,
                          const std::vector<double>& thresholds, bool needs_diameter,
                          const ViewErrors& errors_of);

}  // namespace

Bop19Score ScoreBop19(const EvaluationData& data, const std::string& method, ErrorKind error,
                      const BopScoreOptions& options) {
  const std::vector<double> thresholds =
      options.thresholds.empty() ? BopThresholds(error) : options.thresholds;
  return ScoreBop19With(data, method, error, thresholds, NeedsDiameter(error),
                        [error](const ImageObjectView& view, double diameter) {
                          return NormalizedErrors(view, error, diameter);
                        });
}

Bop19VsdScore ScoreBop19Vsd(const EvaluationData& data, const std::string& method) {
  Bop19VsdScore score;
  // VSD is known when every error record of the method has it (an image without depth, or an
  // evaluation without a renderer, leaves it NaN).
  bool any = false;
  for (const ErrorRecord& r : data.errors) {
    if (r.method != method) continue;
    any = true;
    if (!IsComputed(r.errors.vsd)) return score;
  }
  if (!any) {
    bool computed_elsewhere = false;
    for (const ErrorRecord& r : data.errors) computed_elsewhere |= IsComputed(r.errors.vsd);
    if (!computed_elsewhere) return score;
  }
  score.computed = true;
  // eval_bop19_pose.py: one score per tau over the thresholds 0.05 ... 0.50 (VSD is already a
  // fraction), AR_VSD the mean recall over every (tau, threshold).
  const std::vector<double> thresholds = NumpyArange(0.05, 0.51, 0.05);
  std::vector<double> recalls;
  std::map<int, std::vector<double>> object_recalls;
  for (int tau = 0; tau < kVsdTauCount; ++tau) {
    score.per_tau.push_back(ScoreBop19With(data, method, ErrorKind::kMssd, thresholds, false,
                                           [tau](const ImageObjectView& view, double) {
                                             std::vector<std::vector<double>> errors(
                                                 view.estimates.size());
                                             for (size_t e = 0; e < view.estimates.size(); ++e) {
                                               for (const PoseErrors& pe : view.estimates[e].errors)
                                                 errors[e].push_back(pe.vsd[tau]);
                                             }
                                             return errors;
                                           }));
    const Bop19Score& s = score.per_tau.back();
    recalls.insert(recalls.end(), s.overall.recalls.begin(), s.overall.recalls.end());
    for (const auto& [obj_id, curve] : s.per_object) {
      auto& r = object_recalls[obj_id];
      r.insert(r.end(), curve.recalls.begin(), curve.recalls.end());
    }
  }
  score.average_recall = Mean(recalls);
  for (const auto& [obj_id, r] : object_recalls) score.per_object_average_recall[obj_id] = Mean(r);
  return score;
}

namespace {

Bop19Score ScoreBop19With(const EvaluationData& data, const std::string& method, ErrorKind error,
                          const std::vector<double>& thresholds, bool needs_diameter,
                          const ViewErrors& errors_of) {
  const std::vector<ImageObjectView> views = CollectImageObjects(data, method);

  std::map<ImageObjectKey, int> inst_count;
  std::set<ImageKey> target_images;
  for (const datasets::TestTarget& t : data.targets) {
    inst_count[{t.scene_id, t.im_id, t.obj_id}] = t.inst_count;
    target_images.insert({t.scene_id, t.im_id});
  }

  // Valid instances (eval_calc_scores.py, visib_gt_min = -1): per image, instances by visib_fract
  // descending (stable, so ties by gt_id), the first inst_count of each target object are valid.
  std::map<ImageKey, std::vector<const GtRecord*>> image_gts;
  for (const GtRecord& gt : data.gt) image_gts[{gt.scene_id, gt.im_id}].push_back(&gt);
  std::set<const GtRecord*> valid;
  for (auto& [image, gts] : image_gts) {
    if (!target_images.count(image)) continue;
    std::stable_sort(gts.begin(), gts.end(),
                     [](const GtRecord* a, const GtRecord* b) { return a->gt_id < b->gt_id; });
    std::stable_sort(gts.begin(), gts.end(), [](const GtRecord* a, const GtRecord* b) {
      return a->visib_fract > b->visib_fract;
    });
    std::map<int, int> to_add;
    for (const GtRecord* gt : gts) {
      const auto it = inst_count.find({image.first, image.second, gt->obj_id});
      if (it == inst_count.end()) continue;
      int& added = to_add[gt->obj_id];
      if (added < it->second) {
        valid.insert(gt);
        ++added;
      }
    }
  }

  Bop19Score score;
  score.method = method;
  score.error = error;
  score.overall.thresholds = thresholds;
  score.overall.tp_counts.assign(thresholds.size(), 0);
  for (const ImageObjectView& view : views) {
    const auto target = inst_count.find({view.scene_id, view.im_id, view.obj_id});
    if (target == inst_count.end() || target->second <= 0 || view.gts.empty()) continue;
    std::vector<bool> gt_valid(view.gts.size());
    int valid_count = 0;
    for (size_t g = 0; g < view.gts.size(); ++g) {
      gt_valid[g] = valid.count(view.gts[g]) > 0;
      valid_count += gt_valid[g] ? 1 : 0;
    }
    RecallCurve& object_curve = score.per_object[view.obj_id];
    if (object_curve.thresholds.empty()) {
      object_curve.thresholds = thresholds;
      object_curve.tp_counts.assign(thresholds.size(), 0);
    }
    object_curve.target_count += valid_count;
    score.overall.target_count += valid_count;
    std::vector<size_t> instance_of_gt(view.gts.size(), 0);
    for (size_t g = 0; g < view.gts.size(); ++g) {
      if (!gt_valid[g]) continue;
      instance_of_gt[g] = score.instances.size();
      score.instances.push_back({view.scene_id, view.im_id, view.obj_id, view.gts[g]->gt_id, 0});
    }
    if (view.estimates.empty()) continue;
    const double diameter = needs_diameter ? DiameterOf(data, view.obj_id, "ScoreBop19") : 1.0;
    const std::vector<std::vector<double>> errors = errors_of(view, diameter);
    const std::vector<double> scores = ScoresOf(view);
    for (size_t t = 0; t < thresholds.size(); ++t) {
      // eval_calc_errors.py keeps the inst_count highest-scoring estimates (n_top = -1).
      const MatchResult m = MatchOneToOne(scores, errors, static_cast<int>(view.gts.size()),
                                          thresholds[t], target->second, gt_valid);
      int tp = 0;
      for (size_t g = 0; g < view.gts.size(); ++g) {
        if (!gt_valid[g] || m.estimate_of_gt[g] < 0) continue;
        ++tp;
        ++score.instances[instance_of_gt[g]].tp_thresholds;
      }
      object_curve.tp_counts[t] += tp;
      score.overall.tp_counts[t] += tp;
    }
  }
  FinishRecall(score.overall);
  for (auto& [obj_id, curve] : score.per_object) FinishRecall(curve);
  return score;
}

}  // namespace

Bop19Summary ScoreBop19Summary(const EvaluationData& data, const std::string& method) {
  return {method, ScoreBop19(data, method, ErrorKind::kMssd),
          ScoreBop19(data, method, ErrorKind::kMspd), ScoreBop19Vsd(data, method)};
}

double Bop19Summary::ArMssdMspd(std::optional<int> obj_id) const {
  const auto of = [&](const Bop19Score& score) {
    if (!obj_id) return score.overall.average_recall;
    const auto it = score.per_object.find(*obj_id);
    return it == score.per_object.end() ? std::numeric_limits<double>::quiet_NaN()
                                        : it->second.average_recall;
  };
  return 0.5 * (of(mssd) + of(mspd));
}

double Bop19Summary::ArVsd(std::optional<int> obj_id) const {
  if (!vsd.computed) return std::numeric_limits<double>::quiet_NaN();
  if (!obj_id) return vsd.average_recall;
  const auto it = vsd.per_object_average_recall.find(*obj_id);
  return it == vsd.per_object_average_recall.end() ? std::numeric_limits<double>::quiet_NaN()
                                                   : it->second;
}

double Bop19Summary::Ar(std::optional<int> obj_id) const {
  const double two = ArMssdMspd(obj_id);
  return (ArVsd(obj_id) + 2.0 * two) / 3.0;  // mean(AR_VSD, AR_MSSD, AR_MSPD); NaN without VSD
}

// ---- BOP24 --------------------------------------------------------------------------------------

double AveragePrecisionCoco101(const std::vector<double>& recalls,
                               const std::vector<double>& precisions) {
  GB_CHECK(recalls.size() == precisions.size());
  // mrec = [0, rec..., 1], mpre = [0, pre..., 0]; the interpolated precision at r is the largest
  // mpre with mrec >= r (the toolkit's monotone envelope does not change that maximum).
  std::vector<double> mrec{0.0}, mpre{0.0};
  mrec.insert(mrec.end(), recalls.begin(), recalls.end());
  mpre.insert(mpre.end(), precisions.begin(), precisions.end());
  mrec.push_back(1.0);
  mpre.push_back(0.0);
  double sum = 0.0;
  for (int i = 0; i <= 100; ++i) {
    // numpy.linspace(0, 1, 101): i * 0.01 + 0.0, the last value set to exactly 1.
    const double rt = i == 100 ? 1.0 : static_cast<double>(i) * (1.0 / 100.0) + 0.0;
    double best = 0.0;
    bool any = false;
    for (size_t k = 0; k < mrec.size(); ++k) {
      if (mrec[k] >= rt) {
        best = any ? std::max(best, mpre[k]) : mpre[k];
        any = true;
      }
    }
    sum += any ? best : 0.0;
  }
  return sum / 101.0;
}

Bop24Score ScoreBop24(const EvaluationData& data, const std::string& method, ErrorKind error,
                      const Bop24Options& options) {
  const std::vector<double> thresholds =
      options.thresholds.empty() ? BopThresholds(error) : options.thresholds;
  const std::vector<ImageObjectView> views = CollectImageObjects(data, method);

  // Image order: scenes by first appearance in the targets file, images of a scene likewise (the
  // toolkit's dict insertion order); images absent from the targets after them, by id.
  std::map<int, int> scene_rank;
  std::map<ImageKey, int> image_rank_in_scene;
  std::map<int, int> images_in_scene;
  for (const datasets::TestTarget& t : data.targets) {
    scene_rank.emplace(t.scene_id, static_cast<int>(scene_rank.size()));
    if (image_rank_in_scene.emplace(ImageKey{t.scene_id, t.im_id}, images_in_scene[t.scene_id])
            .second) {
      ++images_in_scene[t.scene_id];
    }
  }
  const auto image_order = [&](int scene_id, int im_id) {
    const auto s = scene_rank.find(scene_id);
    const auto i = image_rank_in_scene.find({scene_id, im_id});
    const long big = std::numeric_limits<int>::max();
    return std::tuple<long, long, int, int>(s == scene_rank.end() ? big : s->second,
                                            i == image_rank_in_scene.end() ? big : i->second,
                                            scene_id, im_id);
  };

  // The cap of inout.load_bop_results: per image the max_estimates_per_image highest scores
  // (stable, in file order), over all objects, before estimates of absent objects are dropped.
  std::set<std::tuple<int, int, int>> kept;  // (scene_id, im_id, est_id)
  {
    std::map<ImageKey, std::vector<std::pair<int, double>>> per_image;  // est_id, score
    for (const ImageObjectView& view : views) {
      for (const EstimateView& e : view.estimates) {
        per_image[{view.scene_id, view.im_id}].emplace_back(e.est_id, e.score);
      }
    }
    for (auto& [image, ests] : per_image) {
      std::sort(ests.begin(), ests.end());  // file order
      std::stable_sort(ests.begin(), ests.end(),
                       [](const auto& a, const auto& b) { return a.second > b.second; });
      const size_t n =
          options.max_estimates_per_image > 0
              ? std::min(ests.size(), static_cast<size_t>(options.max_estimates_per_image))
              : ests.size();
      for (size_t k = 0; k < n; ++k) kept.insert({image.first, image.second, ests[k].first});
    }
  }

  enum class Kind { kTp, kFp, kIgnored };
  struct Entry {
    std::tuple<long, long, int, int> image;
    int est_id;
    double score;
    Kind kind;
  };
  // per object, per threshold
  std::map<int, std::vector<std::vector<Entry>>> entries;
  std::map<int, int> targets;
  for (const ImageObjectView& view : views) {
    if (view.gts.empty()) continue;  // object absent from the image: its estimates are dropped
    int target_count = 0;
    for (const GtRecord* gt : view.gts) target_count += gt->visib_fract >= options.visib_gt_min;
    targets[view.obj_id] += target_count;
    auto& per_threshold = entries[view.obj_id];
    per_threshold.resize(thresholds.size());

    ImageObjectView kept_view;
    kept_view.gts = view.gts;
    for (const EstimateView& e : view.estimates) {
      if (kept.count({view.scene_id, view.im_id, e.est_id})) kept_view.estimates.push_back(e);
    }
    if (kept_view.estimates.empty()) continue;
    const double diameter =
        NeedsDiameter(error) ? DiameterOf(data, view.obj_id, "ScoreBop24") : 1.0;
    const std::vector<std::vector<double>> errors = NormalizedErrors(kept_view, error, diameter);
    const std::vector<double> scores = ScoresOf(kept_view);
    for (size_t t = 0; t < thresholds.size(); ++t) {
      const MatchResult m =
          MatchOneToOne(scores, errors, static_cast<int>(view.gts.size()), thresholds[t]);
      for (size_t e = 0; e < kept_view.estimates.size(); ++e) {
        const int g = m.gt_of_estimate[e];
        Kind kind = Kind::kFp;
        if (g >= 0) {
          kind = view.gts[g]->visib_fract >= options.visib_gt_min ? Kind::kTp : Kind::kIgnored;
        }
        per_threshold[t].push_back({image_order(view.scene_id, view.im_id),
                                    kept_view.estimates[e].est_id, kept_view.estimates[e].score,
                                    kind});
      }
    }
  }

  Bop24Score score;
  score.method = method;
  score.error = error;
  score.thresholds = thresholds;
  score.map_per_threshold.assign(thresholds.size(), 0.0);
  for (auto& [obj_id, per_threshold] : entries) {
    const int target_count = targets[obj_id];
    if (target_count == 0) continue;
    ObjectAp& ap = score.per_object[obj_id];
    ap.target_count = target_count;
    for (std::vector<Entry>& list : per_threshold) {
      std::sort(list.begin(), list.end(), [](const Entry& a, const Entry& b) {
        return std::tie(a.image, a.est_id) < std::tie(b.image, b.est_id);
      });
      std::stable_sort(list.begin(), list.end(),
                       [](const Entry& a, const Entry& b) { return a.score > b.score; });
      std::vector<double> recalls, precisions;
      int tp = 0, fp = 0, ignored = 0;
      for (const Entry& entry : list) {
        if (entry.kind == Kind::kIgnored) {
          ++ignored;
          continue;
        }
        (entry.kind == Kind::kTp ? tp : fp) += 1;
        recalls.push_back(static_cast<double>(tp) / static_cast<double>(target_count));
        precisions.push_back(static_cast<double>(tp) / static_cast<double>(tp + fp));
      }
      ap.ap.push_back(AveragePrecisionCoco101(recalls, precisions));
      ap.tp_counts.push_back(tp);
      ap.fp_counts.push_back(fp);
      ap.ignored_counts.push_back(ignored);
    }
    ap.mean_ap = Mean(ap.ap);
  }
  if (!score.per_object.empty()) {
    std::vector<double> means;
    for (const auto& [obj_id, ap] : score.per_object) {
      means.push_back(ap.mean_ap);
      for (size_t t = 0; t < thresholds.size(); ++t) score.map_per_threshold[t] += ap.ap[t];
    }
    for (double& v : score.map_per_threshold) v /= static_cast<double>(score.per_object.size());
    score.map = Mean(means);
  }
  return score;
}

Bop24Summary ScoreBop24Summary(const EvaluationData& data, const std::string& method) {
  return {method, ScoreBop24(data, method, ErrorKind::kMssd),
          ScoreBop24(data, method, ErrorKind::kMspd)};
}

}  // namespace glassbench::reports
