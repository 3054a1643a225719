#pragma once
// Matching and scores exactly as the BOP toolkit computes them (../shared/METRICS.md "Matching and
// scores"; bop_toolkit_lib/pose_matching.py, score.py, scripts/eval_calc_scores.py), computed from
// the errors of an EvaluationData (errors are computed and saved first and scored here, as the
// toolkit does):
//  - BOP19 6D localisation: recall, AR_MSSD and AR_MSPD (ScoreBop19);
//  - BOP24 6D detection: AP per object, mAP_MSSD and mAP_MSPD (ScoreBop24);
//  - the greedy one-to-one matching behind both, usable with any error and threshold
//    (MatchOneToOne).
// Every function is a pure function of its arguments; results are ordered by ids, never by hash
// order.

#include <limits>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "glassbench/reports/evaluation.h"
#include "glassbench/reports/pose_error.h"

namespace glassbench::reports {

// ---- errors -------------------------------------------------------------------------------------

// One field of PoseErrors.
enum class ErrorKind { kAdd, kAddS, kMssd, kMspd, kRe, kTe, kUpAngle, kAddSRotation };
// "add", "adds", "mssd", "mspd", "re", "te", "up_angle", "adds_rotation"
std::string_view ToString(ErrorKind kind);
ErrorKind ParseErrorKind(std::string_view text);  // throws Error on an unknown name
// The field `kind` of `errors` in its PoseErrors unit (metres, pixels or degrees).
double ErrorOf(const PoseErrors& errors, ErrorKind kind);

// The error the BOP toolkit thresholds (eval_calc_scores.py): ADD, ADD-S and MSSD divided by the
// object diameter (metres / metres), MSPD multiplied by 640 / image width (px), the others
// unchanged.
double BopNormalizedError(const PoseErrors& errors, ErrorKind kind, double diameter,
                          int image_width);

// numpy.arange(start, stop, step) value for value: start + i * ((start + step) - start) for i = 0,
// 1, ... while below stop (numpy's fill), so that 0.15000000000000002 is the third threshold, as in
// the toolkit.
std::vector<double> NumpyArange(double start, double stop, double step);

// The toolkit's correctness thresholds on the normalised error: arange(0.05, 0.51, 0.05) for ADD,
// ADD-S and MSSD (fractions of the diameter), arange(5, 51, 5) for MSPD (px at 640 px image width).
// Throws Error for the other kinds (give thresholds explicitly for those).
std::vector<double> BopThresholds(ErrorKind kind);

// ---- matching -----------------------------------------------------------------------------------

struct MatchResult {
  std::vector<int>
      gt_of_estimate;  // per estimate (input order): the matched ground truth, -1 = none
  std::vector<int> estimate_of_gt;  // per ground truth: the matched estimate, -1 = none
};

// Greedy one-to-one matching (METRICS.md; pose_matching.match_poses): estimates are visited by
// score descending, ties in input order (a stable sort); only the first `max_estimates` are visited
// (0 = all); each takes the valid, still unmatched ground truth with the lowest error if that error
// is strictly below `threshold` (on equal errors the lower ground-truth index wins). errors[e][g]
// is the error of estimate e against ground truth g (+inf or NaN: never matched); every row has
// num_gt entries. gt_valid: one flag per ground truth, empty = all valid.
MatchResult MatchOneToOne(const std::vector<double>& scores,
                          const std::vector<std::vector<double>>& errors, int num_gt,
                          double threshold, int max_estimates = 0,
                          const std::vector<bool>& gt_valid = {});

// ---- the errors of one method, organised per image and object -----------------------------------

// One estimate with its errors against every instance of its object in its image.
struct EstimateView {
  int est_id = 0;  // index in MethodResults::estimates (file order)
  double score = 0.0;
  double time_s = -1.0;
  std::vector<PoseErrors>
      errors;  // parallel to ImageObjectView::gts; every field +inf where none recorded
};

// The instances of one object in one image and the estimates of one method for it.
struct ImageObjectView {
  int scene_id = 0, im_id = 0, obj_id = 0;
  std::vector<const GtRecord*> gts;     // into EvaluationData::gt, by gt_id; empty: object absent
  std::vector<EstimateView> estimates;  // by est_id (file order); may be empty
};

// Every (scene, image, object) that has ground truth or an estimate of `method`, sorted by
// (scene_id, im_id, obj_id). The views point into `data`, which must outlive them. Throws Error
// when `method` is not one of data.methods.
std::vector<ImageObjectView> CollectImageObjects(const EvaluationData& data,
                                                 const std::string& method);

// ---- BOP19 localisation -------------------------------------------------------------------------

struct BopScoreOptions {
  // Thresholds on the normalised error (BopNormalizedError); empty = BopThresholds(error), the
  // toolkit's.
  std::vector<double> thresholds;
};

// Recall at each threshold: TP / targets, pooled over all images (and objects, for the overall
// curve).
struct RecallCurve {
  std::vector<double> thresholds;
  std::vector<int> tp_counts;
  std::vector<double> recalls;  // 0 when there is no target (the toolkit's calc_recall)
  int target_count = 0;         // valid instances
  double average_recall = 0.0;  // mean of `recalls`: AR_MSSD, AR_MSPD, ...
};

// One valid instance of a BOP19 target and the thresholds at which it was a true positive (for
// intervals over instances; the recalls above are the pooled counts, not computed from these).
struct Bop19Instance {
  int scene_id = 0, im_id = 0, obj_id = 0, gt_id = 0;
  int tp_thresholds = 0;  // how many of the thresholds matched it, 0 .. thresholds.size()
};

struct Bop19Score {
  std::string method;
  ErrorKind error = ErrorKind::kMssd;
  RecallCurve overall;                    // pooled: the BOP19 AR_<error>
  std::map<int, RecallCurve> per_object;  // objects with at least one target, by obj_id
  // Every valid instance, sorted by (scene_id, im_id, obj_id, gt_id); per threshold t, the
  // instances' true positives sum to overall.tp_counts[t] (and per object to its curve's).
  std::vector<Bop19Instance> instances;
};

// BOP19 localisation (METRICS.md; eval_calc_errors.py with n_top = -1, eval_calc_scores.py with
// visib_gt_min = -1): per target (scene, image, object, inst_count) the inst_count estimates with
// the highest scores (stable) are matched one to one against the instances of the object in the
// image; only the inst_count instances with the highest visib_fract are valid (ties by gt_id);
// recall = TP / valid instances. Estimates of (image, object) pairs without a target are not
// scored. Throws Error for an unknown method or an object without diameter (normalisation by
// diameter).
Bop19Score ScoreBop19(const EvaluationData& data, const std::string& method, ErrorKind error,
                      const BopScoreOptions& options = {});

// AR_MSSD and AR_MSPD of one method (AR_VSD needs rendering; glassbench does not compute it).
// BOP19 AR_VSD (eval_bop19_pose.py): a Bop19Score per tau of VsdTaus() with the thresholds
// 0.05 ... 0.50 on VSD, AR_VSD = the mean recall over every (tau, threshold). `computed` is false
// when some error record of the method has no VSD (an image without depth, no renderer).
struct Bop19VsdScore {
  bool computed = false;
  std::vector<Bop19Score> per_tau;
  double average_recall = std::numeric_limits<double>::quiet_NaN();
  std::map<int, double> per_object_average_recall;  // objects with a target
};
Bop19VsdScore ScoreBop19Vsd(const EvaluationData& data, const std::string& method);

struct Bop19Summary {
  std::string method;
  Bop19Score mssd, mspd;
  Bop19VsdScore vsd;
  // The leaderboard's BOP19 AR = mean(AR_VSD, AR_MSSD, AR_MSPD); NaN where VSD is not computed.
  double Ar(std::optional<int> obj_id = std::nullopt) const;
  // The mean of AR_MSSD and AR_MSPD alone (what glassbench reported as "bop19_ar" before VSD).
  double ArMssdMspd(std::optional<int> obj_id = std::nullopt) const;
  double ArVsd(std::optional<int> obj_id = std::nullopt) const;  // NaN where not computed
};
Bop19Summary ScoreBop19Summary(const EvaluationData& data, const std::string& method);

// ---- BOP24 detection ----------------------------------------------------------------------------

struct Bop24Options {
  std::vector<double> thresholds;  // on the normalised error; empty = BopThresholds(error)
  int max_estimates_per_image =
      100;                    // the toolkit's cap (highest scores per image, over all objects)
  double visib_gt_min = 0.1;  // instances less visible are no targets (matches to them ignored)
};

// AP of one object at every threshold.
struct ObjectAp {
  int target_count = 0;        // instances with visib_fract >= visib_gt_min, over all images
  std::vector<double> ap;      // per threshold, 101-point COCO interpolation
  std::vector<int> tp_counts;  // per threshold
  std::vector<int> fp_counts;  // per threshold
  std::vector<int>
      ignored_counts;    // per threshold: estimates matched to an instance below visib_gt_min
  double mean_ap = 0.0;  // mean over thresholds
};

struct Bop24Score {
  std::string method;
  ErrorKind error = ErrorKind::kMssd;
  std::vector<double> thresholds;
  std::map<int, ObjectAp> per_object;     // objects with at least one target, by obj_id
  std::vector<double> map_per_threshold;  // mean over objects at each threshold
  double map = 0.0;                       // mean over thresholds, then over objects: mAP_<error>
};

// BOP24 6D detection (METRICS.md; inout.load_bop_results with max_num_estimates_per_image,
// eval_calc_scores.py in detection mode, score.calc_pose_detection_scores): per image at most 100
// estimates (highest scores, stable); estimates of an object without an instance in the image are
// dropped; per image and object every estimate is matched (all instances may be matched); a match
// to an instance with visib_fract < 0.1 is ignored (neither TP nor FP); other matches are TP,
// unmatched estimates FP. Per object the estimates are sorted by score descending, ties in image
// order of the targets file, then in file order (est_id); AP is the 101-point COCO-interpolated
// area under that precision-recall curve. Images are those with ground truth. Objects without
// target are left out of the mean. Throws Error as ScoreBop19.
Bop24Score ScoreBop24(const EvaluationData& data, const std::string& method, ErrorKind error,
                      const Bop24Options& options = {});

struct Bop24Summary {
  std::string method;
  Bop24Score mssd, mspd;
};
Bop24Summary ScoreBop24Summary(const EvaluationData& data, const std::string& method);

// The toolkit's calc_ap (score.py): recall and precision points (any order) padded with (0, 0) and
// (1, 0); AP = mean over the 101 recall thresholds r = 0, 0.01, ..., 1 (numpy.linspace values) of
// the highest precision at a recall >= r.
double AveragePrecisionCoco101(const std::vector<double>& recalls,
                               const std::vector<double>& precisions);

}  // namespace glassbench::reports
