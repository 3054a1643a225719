#pragma once
// The papers' own success criteria (../shared/METRICS.md "The papers' criteria"), computed from an
// EvaluationData, each returning plain structs:
//  - papers/000 (Lysenkov 2012, Fig. 8): success rate te < 2 cm, mean absolute and relative
//    translation error;
//  - papers/000 Fig. 9: recognition confusion matrix; material-class confusion likewise;
//  - papers/001 Table 1: accuracy and miss of transparent-object recognition;
//  - papers/002 (Xu 2020, Tables 1 and 3, Fig. 8): ADD-S accuracy at 10 % of the diameter, the
//    accuracy-threshold curve over 0-0.10 m and its AUC; Table 2: time per image and per instance;
//  - papers/003 Fig. 12: success per grid cell (any criterion, grouped by the factors grid_row /
//    grid_col);
//  - papers/004 (Teng 2014, Table I): instances, correct / wrong pose, missing, mean fitness.
// Every rate carries its Wilson 95 % score interval. Every per-instance outcome carries its
// GtRecord, so that any criterion can be grouped by object, method or factor (GroupBy,
// SuccessRateBy).

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "glassbench/datasets/object_model.h"
#include "glassbench/reports/evaluation.h"
#include "glassbench/reports/report_document.h"
#include "glassbench/reports/scores.h"

namespace glassbench::reports {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---- rates --------------------------------------------------------------------------------------

// The Wilson score interval for `successes` out of `trials` at z = 1.959964 (95 %): (p + z^2/2n -+
// z sqrt(p(1-p)/n + z^2/4n^2)) / (1 + z^2/n). trials = 0 gives [0, 1] (no information).
// Precondition: 0 <= successes <= trials.
Interval Wilson95(int successes, int trials);

// A success rate: value = successes / trials (NaN when trials = 0) with its Wilson interval.
struct Rate {
  int successes = 0;
  int trials = 0;
  double value = kNaN;
  Interval ci{0.0, 1.0};
};
Rate MakeRate(int successes, int trials);

// The name reports give object `obj_id`: ObjectInfo::name, or "obj_000001" when it has none.
std::string ObjectLabel(const EvaluationData& data, int obj_id);

// ---- per-instance outcomes ----------------------------------------------------------------------

// The estimate a ground-truth instance was given.
struct AssignedEstimate {
  int est_id = 0;  // index in MethodResults::estimates
  double score = 0.0;
  double time_s = -1.0;
  Rigid3d cam_from_obj;  // the estimated pose (from MethodResults::estimates)
  PoseErrors errors;     // against this instance
};

// One ground-truth instance and what one method returned for it.
struct InstanceOutcome {
  std::string method;
  GtRecord gt;
  std::string object_name;                   // ObjectInfo::name, or "obj_000001" when it has none
  double diameter = 0.0;                     // metres (ObjectInfo::diameter)
  std::optional<AssignedEstimate> estimate;  // empty: missing
};

struct AssociationOptions {
  // The error the estimates of one object in one image are assigned to its instances by.
  ErrorKind assign_by = ErrorKind::kTe;
  // Instances less visible are left out (0: every instance, as the papers count them).
  double min_visib_fract = 0.0;
};

// The method's best estimate per ground-truth instance (papers/000 "the final pose"; papers/002,
// 004 one pose per instance): per image and object the k highest-scoring estimates (stable: ties in
// file order), k = the number of instances, are assigned one to one, each in turn taking the still
// unassigned instance with the lowest `assign_by` error (no threshold; ties by gt_id). Instances
// left without one are missing. Sorted by (scene_id, im_id, gt_id). Throws Error for an unknown
// method.
std::vector<InstanceOutcome> AssociateInstances(const EvaluationData& data,
                                                const std::string& method,
                                                const AssociationOptions& options = {});

// An instance judged by one criterion.
struct JudgedInstance {
  InstanceOutcome outcome;
  bool success = false;  // missing estimates are failures
  double value = kNaN;   // the criterion's error of the estimate (te, ADD-S, ...), NaN when missing
};

// ---- aggregation --------------------------------------------------------------------------------

struct FactorOptions {
  // Bin edges of the built-in factor "distance" = |t_gt| (camera to object origin), metres,
  // increasing. The default covers the working range of the papers' sensors (Kinect, RealSense:
  // 0.5-1.5 m) in 0.25 m steps.
  std::vector<double> distance_edges_m = {0.0, 0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0};
};

// The value of factor `key` for an outcome: the built-ins "object" (object_name), "method", "scene"
// (scene_id) and "distance" (the bin label "0.50-0.75 m"; "0.00-e0 m" below the first edge e0,
// "2.00-inf m" at or above the last), else GtRecord::factors[key], "(unset)" when the scene does
// not set it.
std::string FactorValue(const InstanceOutcome& outcome, const std::string& key,
                        const FactorOptions& options = {});

// Orders labels as a person reads them: when both start with a number (strtod), by that number
// first ("2" < "10", "0.50-0.75 m" < "0.75-1.00 m"), numbers before words, then as strings.
bool NaturalLess(const std::string& a, const std::string& b);

template <typename T>
struct Group {
  std::string key;
  std::vector<T> items;  // in input order
};

// Groups `items` by key_of(item) (a std::string), groups ordered by NaturalLess of their keys.
template <typename T, typename KeyFn>
std::vector<Group<T>> GroupBy(const std::vector<T>& items, KeyFn key_of) {
  std::vector<Group<T>> groups;
  std::map<std::string, size_t> index;
  for (const T& item : items) {
    std::string key = key_of(item);
    auto [it, inserted] = index.emplace(key, groups.size());
    if (inserted) groups.push_back({std::move(key), {}});
    groups[it->second].items.push_back(item);
  }
  std::stable_sort(groups.begin(), groups.end(),
                   [](const Group<T>& a, const Group<T>& b) { return NaturalLess(a.key, b.key); });
  return groups;
}

// The success rate of judged instances per value of factor `key` (see FactorValue), in NaturalLess
// order.
struct FactorRate {
  std::string value;
  Rate rate;
};
std::vector<FactorRate> SuccessRateBy(const std::vector<JudgedInstance>& instances,
                                      const std::string& key, const FactorOptions& options = {});

// ---- papers/000 Fig. 8: translation accuracy ----------------------------------------------------

struct LysenkovOptions {
  double success_te = 0.02;  // metres; "closer than 2cm to the ground truth pose" (Fig. 8 caption)
  AssociationOptions association;
};

// Fig. 8 for one group of instances. The paper does not say whether its mean errors average the
// successes only or every found instance; both are given. "found" = an estimate was assigned
// (missing ones have no error). Means in metres, NaN when the set is empty.
struct TranslationAccuracy {
  Rate success;  // te < success_te; missing estimates are failures
  int found = 0;
  double mean_abs_te_successes = kNaN;
  double mean_abs_te_found = kNaN;
  // Relative error (Fig. 8 (b)): distance from the estimate to the mean of all estimates of the
  // same physical placement; means over the instances whose relative error is defined.
  double mean_rel_te_successes = kNaN;
  double mean_rel_te_found = kNaN;
  int relative_defined = 0;  // found instances with a defined relative error
};

struct LysenkovResult {
  std::string method;
  double success_te = 0.02;               // metres, the threshold used
  std::vector<JudgedInstance> instances;  // value = te (metres); order of AssociateInstances
  // Parallel to `instances`: the relative translation error, metres. A placement is (scene_id,
  // gt_id) when every GtRecord of the scene has world_from_cam (positions compared in the world
  // frame: world_from_cam * t_est), else each image is its own placement and the error is undefined
  // (NaN, not 0); NaN too for missing estimates and placements with fewer than 2 found estimates
  // (their mean is the estimate itself).
  std::vector<double> relative_te;
  std::map<int, TranslationAccuracy> per_object;  // by obj_id
  TranslationAccuracy overall;
};

LysenkovResult ScoreLysenkov(const EvaluationData& data, const std::string& method,
                             const LysenkovOptions& options = {});

// ---- papers/000 Fig. 9: confusion matrices ------------------------------------------------------

// Rows actual classes, columns predicted classes plus a last column "none" (no estimate).
struct ConfusionMatrix {
  std::vector<std::string> row_labels;
  std::vector<std::string> col_labels;          // the row labels, then "none"
  std::vector<std::vector<int>> counts;         // [row][col]
  std::vector<std::vector<double>> normalized;  // each row divided by its sum; NaN for an empty row
};

struct ObjectConfusion {
  std::string method;
  std::vector<int> obj_ids;  // row i (and column i) is obj_ids[i]; every object of the data, sorted
  ConfusionMatrix matrix;
  std::vector<JudgedInstance> instances;  // success = predicted object is the actual one
};

// Recognition (Fig. 9; "return the one with the lowest cost function"): for every ground-truth
// instance of an image the predicted object is the obj_id of the method's highest-score estimate in
// that image (ties in file order), "none" when the image has no estimate. Meant for single-object
// scenes, as in the paper.
ObjectConfusion ScoreObjectConfusion(const EvaluationData& data, const std::string& method);

// A predicted material class per estimate (est_id -> class); the BOP results file has no label
// column.
using MaterialLabels = std::map<int, datasets::MaterialClass>;

struct MaterialConfusion {
  std::string method;
  ConfusionMatrix matrix;  // rows and columns: opaque, transparent, partly_transparent (+ none)
  std::vector<JudgedInstance> instances;  // success = predicted class is the actual one
};

// Material-class confusion: per ground-truth instance the actual class is
// ObjectInfo::material_class, the predicted one the label of the estimate AssociateInstances
// assigns it; "none" when it has no estimate or its estimate no label.
MaterialConfusion ScoreMaterialConfusion(const EvaluationData& data, const std::string& method,
                                         const MaterialLabels& labels,
                                         const AssociationOptions& options = {});

// ---- papers/001 Table 1: accuracy and miss ------------------------------------------------------

struct TransparencyRecognition {
  std::string method;
  // correctly recognised transparent objects / all transparent objects
  Rate accuracy;
  // opaque objects taken for transparent / all opaque objects
  Rate miss;
};
// From the material confusion: "transparent" is kTransparent only; partly transparent instances
// count in neither rate.
TransparencyRecognition ScoreTransparencyRecognition(const MaterialConfusion& confusion);

// ---- papers/002: ADD-S accuracy and the accuracy-threshold curve --------------------------------

// Accuracy (fraction of instances with error < threshold, strict) at each threshold.
struct AccuracyCurve {
  std::vector<double> thresholds;  // metres
  std::vector<double> accuracy;
  int instances = 0;
  // Trapezoid area under accuracy over [thresholds.front(), thresholds.back()] divided by that
  // range, so in [0, 1] (papers/002 "AUC ... within the range from 0 to 0.1 m"; the toolkit has
  // none). NaN when empty.
  double auc = kNaN;
};

// The curve of `errors` (metres; +inf or NaN for a missing estimate) at `points` thresholds evenly
// spaced over [0, max_threshold]: threshold i = max_threshold * i / (points - 1). Precondition:
// points >= 2.
AccuracyCurve MakeAccuracyCurve(const std::vector<double>& errors, double max_threshold = 0.10,
                                int points = 101);

struct AddSOptions {
  // Correct when ADD-S < 0.1 d (papers/002 Sec. 4.2), compared as ADD-S / d < 0.1 like the toolkit.
  double relative_threshold = 0.1;
  double curve_max = 0.10;  // metres (papers/002 Fig. 8 x axis)
  int curve_points = 101;
  // Score the rotation-only ADD-S (PoseErrors::adds_rotation: t^ := t-, papers/002's 3DoF
  // accuracy) instead of ADD-S.
  bool rotation_only = false;
  AssociationOptions association;
};

struct AddSResult {
  std::string method;
  double relative_threshold = 0.1;  // the options used
  double curve_max = 0.10;
  std::vector<JudgedInstance>
      instances;                   // value = ADD-S (metres; +inf after the te >= d pre-filter)
  std::map<int, Rate> per_object;  // by obj_id
  Rate overall;
  std::map<int, AccuracyCurve> per_object_curve;
  AccuracyCurve overall_curve;
};

// Missing estimates are failures (ADD-S = +inf).
AddSResult ScoreAddS(const EvaluationData& data, const std::string& method,
                     const AddSOptions& options = {});

// ---- papers/004 Table I: detection and pose estimation ------------------------------------------

struct DetectionOptions {
  ErrorKind error = ErrorKind::kAddS;
  double relative_threshold = 0.1;           // correct when error / diameter < relative_threshold
  std::optional<double> absolute_threshold;  // when set: correct when error < this (error's unit)
  AssociationOptions association;
};

struct DetectionCounts {
  int instances = 0;
  int correct = 0;  // an estimate with a correct pose
  int wrong = 0;    // an estimate, pose not correct
  int missing = 0;  // no estimate
  // Mean fitness (eq. 1) in mm over the correct instances whose estimate has a fitness value ("the
  // average of fitness values ... that correctly detect the object"); NaN when none.
  double mean_fitness_mm = kNaN;
  int fitness_count = 0;
};

struct DetectionResult {
  std::string method;
  std::string criterion;  // what "correct" meant, e.g. "adds < 0.1 d" or "te < 0.05"
  std::vector<JudgedInstance> instances;      // success = correct pose; value = the error
  std::map<int, DetectionCounts> per_object;  // by obj_id
  DetectionCounts overall;
};

// fitness_mm: optional per-estimate fitness values (est_id -> mm), e.g. from the method's log.
DetectionResult ScoreDetection(const EvaluationData& data, const std::string& method,
                               const std::map<int, double>& fitness_mm = {},
                               const DetectionOptions& options = {});

// ---- papers/002 Table 2: timing -----------------------------------------------------------------

struct TimeStats {
  int count = 0;
  double mean_s = kNaN, median_s = kNaN, min_s = kNaN, max_s = kNaN;
};
// Negative (unknown) and NaN values are ignored; the median of an even count is the mean of the
// middle two.
TimeStats SummarizeTimes(std::vector<double> seconds);

struct TimingSummary {
  std::string method;
  // One value per image with a known time (BOP results: the time of the image's first row; -1
  // ignored).
  TimeStats per_image;
  // One value per estimate of a timed image: image time / number of estimates in that image, so
  // mean_s = total time / total estimates (papers/002 "per instance").
  TimeStats per_instance;
  std::map<std::string, TimeStats> per_stage;  // from the stage times given
};

TimingSummary ScoreTiming(const EvaluationData& data, const std::string& method,
                          const std::map<std::string, std::vector<double>>& stage_seconds = {});

}  // namespace glassbench::reports
