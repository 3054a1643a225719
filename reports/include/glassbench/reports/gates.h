#pragma once
// The CI gates of a scenario suite: the metrics a suite's expectations and baselines speak of,
// computed from an EvaluationData with the existing scorers (criteria.h), the check of the suite's
// expectations against them, the comparison with a baseline run, and the run's results.json and
// JUnit XML. Every function here is a pure function of its arguments except the file reader
// (ReadSuiteMetrics); nothing is logged, results go to the strings returned.

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "glassbench/reports/evaluation.h"

namespace glassbench::reports {

// ---- metrics ------------------------------------------------------------------------------------

// The metrics of a suite (ToString / ParseSuiteMetric names in brackets):
enum class SuiteMetric {
  // [success_rate] papers/000 Fig. 8: te < 2 cm, a missing estimate is a failure
  // (ScoreLysenkov, TranslationAccuracy::success).
  kSuccessRate,
  // [mean_abs_translation_error_m] mean te of the successes, metres (mean_abs_te_successes).
  kMeanAbsTranslationErrorM,
  // [mean_abs_translation_error_found_m] mean te of every found instance, metres
  // (mean_abs_te_found).
  kMeanAbsTranslationErrorFoundM,
  // [mean_rel_translation_error_m] papers/000 Fig. 8 (b) relative error of the successes whose
  // relative error is defined, metres (mean_rel_te_successes).
  kMeanRelTranslationErrorM,
  // [recognition_rate] papers/000 Fig. 9: the predicted object is the actual one
  // (ScoreObjectConfusion).
  kRecognitionRate,
  // [adds_accuracy] papers/002: ADD-S < 0.1 d, missing = failure (ScoreAddS rate).
  kAddsAccuracy,
  // [adds_auc] papers/002 Fig. 8: area under the ADD-S accuracy-threshold curve over 0-0.10 m,
  // divided by the range (ScoreAddS curve AUC), in [0, 1].
  kAddsAuc,
  // [mean_image_time_s] papers/002 Table 2: mean time per image, seconds (ScoreTiming per_image).
  // The only timing metric.
  kMeanImageTimeS,
  // The BOP scores the report's "BOP scores" section shows (tables.h Bop19Table, Bop24Table), the
  // numbers of ScoreBop19Summary / ScoreBop24Summary (scores.h, as the BOP toolkit computes them),
  // in [0, 1]. Per object: the toolkit's per-object recall (BOP19) or AP (BOP24) of that object's
  // targets. Appended after the metrics above so that older results.json files keep their order.
  // [bop19_ar] The BOP leaderboard's BOP19 AR: (AR_VSD + AR_MSSD + AR_MSPD) / 3 (Bop19Summary::Ar).
  // NaN where VSD is not computed (an image without depth); bop19_ar_mssd_mspd is then the
  // number. Before VSD this name meant (AR_MSSD + AR_MSPD) / 2.
  kBop19Ar,
  // [bop19_ar_mssd] BOP19 AR_MSSD: recall averaged over MSSD < 0.05 .. 0.50 d (Bop19Score
  // overall / per_object average_recall).
  kBop19ArMssd,
  // [bop19_ar_mspd] BOP19 AR_MSPD: recall averaged over MSPD < 5 .. 50 px at 640 px width.
  kBop19ArMspd,
  // [bop24_map] (mAP_MSSD + mAP_MSPD) / 2, the report's "mean of AP_MSSD, AP_MSPD" (per object:
  // (AP_MSSD + AP_MSPD) / 2 of that object).
  kBop24Map,
  // [bop24_map_mssd] BOP24 mAP_MSSD (Bop24Score::map; per object ObjectAp::mean_ap).
  kBop24MapMssd,
  // [bop24_map_mspd] BOP24 mAP_MSPD.
  kBop24MapMspd,
  // [adds_rotation_accuracy] papers/002 section 4.5's 3DoF accuracy: ADD-S < 0.1 d with the
  // estimated translation replaced by the ground truth's (ScoreAddS rotation_only). Appended.
  kAddsRotationAccuracy,
  // [bop19_ar_vsd] BOP19 AR_VSD: recall averaged over tau 0.05 .. 0.50 d and VSD < 0.05 .. 0.50
  // (Bop19VsdScore). NaN where VSD is not computed. Appended.
  kBop19ArVsd,
  // [bop19_ar_mssd_mspd] (AR_MSSD + AR_MSPD) / 2: what bop19_ar meant before VSD. Appended.
  kBop19ArMssdMspd,
  // [classification_rate] papers/003 Fig. 12 (specs/003.md section 5): the pose-free detection
  // nearest the instance's axis in the table plane, within 0.10 m, has the instance's material
  // class; none there is a failure (unmeasurable_report.h ScoreClassification with its default
  // options). Given only for a method with pose-free detections (MethodResults::detections).
  // Appended.
  kClassificationRate,
};
std::string_view ToString(SuiteMetric m);
// Throws Error listing the known names on an unknown one.
SuiteMetric ParseSuiteMetric(std::string_view text);
// Rates, the AUC, AR and mAP: true; errors and times: false.
bool HigherIsBetter(SuiteMetric m);
// Whether every defined value lies in [0, 1] (rates, the AUC, AR, mAP); the others are >= 0
// (errors in metres, times in seconds). What a suite's bounds are checked against.
bool IsUnitIntervalMetric(SuiteMetric m);
// Timing depends on the machine: it is left out of ComputeSuiteMetrics unless asked for and is
// never compared with a baseline.
bool IsTimingMetric(SuiteMetric m);
// Every metric, in declaration order (the order of ComputeSuiteMetrics).
const std::vector<SuiteMetric>& AllSuiteMetrics();

// One value of one metric for one method and one object (or all objects).
struct MetricValue {
  std::string method;  // MethodResults::name
  std::string object;  // "all", or the object's ObjectInfo::name ("obj_000001" when it has none)
  SuiteMetric metric = SuiteMetric::kSuccessRate;
  double value = 0.0;  // in the metric's unit; NaN when undefined (no trials, no successes, ...)
  // The 95 % interval, [ci_low, ci_high]:
  //  - rates: the Wilson score interval (Wilson95; [0, 1] when n = 0);
  //  - means (errors, time): mean -+ 1.959964 s / sqrt(n), s the sample standard deviation (n - 1
  //    denominator), a normal interval without the t correction; NaN when n < 2;
  //  - adds_auc: the percentile bootstrap: 200 resamples (with replacement) of the instances'
  //    ADD-S errors, each scored by MakeAccuracyCurve, the 2.5 and 97.5 % percentiles of their
  //    AUCs (linear interpolation between order statistics); the resampling is a pure function of
  //    (a fixed seed, method, object), so the interval is deterministic; NaN when n < 2;
  //  - bop19_ar, bop19_ar_mssd, bop19_ar_mspd: the same bootstrap (same seed rule, 200 resamples,
  //    same percentiles) over the valid target instances (Bop19Score::instances), each keeping its
  //    true-positive outcome at every threshold, the AR of a resample being the mean over its
  //    instances of (thresholds matched / thresholds) (for bop19_ar the mean of the MSSD and MSPD
  //    shares); the matching is not redone per resample. NaN when n < 2;
  //  - bop24_map, bop24_map_mssd, bop24_map_mspd: NaN. AP is no mean over instances (false
  //    positives belong to no instance and the precision-recall curve depends on the score order
  //    over all images), so an instance bootstrap does not apply; a bootstrap over images would,
  //    at 200 re-scorings of every object. A baseline comparison of them therefore counts any
  //    worsening (CompareToBaseline).
  double ci_low = 0.0, ci_high = 0.0;
  // What is behind the value: the instances (rates, AUC), the values averaged (means: e.g. the
  // successes for mean_abs_translation_error_m, the timed images for mean_image_time_s), the valid
  // BOP19 target instances (bop19_*) or the BOP24 targets, instances with visib_fract >= 0.1
  // (bop24_*).
  int n = 0;
};

// Every metric for every method of `data`: per method (order of data.methods), per metric
// (AllSuiteMetrics order), "all" first, then one value per object that has ground truth in `data`
// (obj_id order). mean_image_time_s is given only when include_timing, and only for "all" (an
// image's time is not split between its objects). The scorers run with their default options
// (te < 2 cm, ADD-S < 0.1 d, curve 0-0.10 m with 101 points; the BOP toolkit's thresholds). The
// bop19_* and bop24_* values are ScoreBop19Summary's and ScoreBop24Summary's bit for bit (the
// means of two computed as the report's tables do, 0.5 * (a + b)), except where nothing was
// scored (n = 0: no target at all, or an object with ground truth but no target), where they are
// NaN (undefined) rather than the toolkit's 0. Deterministic: the same data gives
// the same values, bit for bit. Throws what the scorers throw (e.g. ScoreAddS for an object
// without a positive diameter).
std::vector<MetricValue> ComputeSuiteMetrics(const EvaluationData& data,
                                             bool include_timing = false);

// The part of `data` on the scenes whose scenario factors (GtRecord::factors, the suite's
// `factors:`, sweeps and for_each_object's `object`) hold every (name, value) of `factors`: their
// ground truth and targets, and each method's estimates, detections, stage times, errors and
// detection matches of those scenes, the estimates' and detections' ids renumbered in file order
// (labels, fitness and the ids of errors and matches follow). Objects and methods are kept (a
// method with nothing left has no estimates). An empty `factors` gives `data` unchanged.
EvaluationData SelectScenes(const EvaluationData& data,
                            const std::map<std::string, std::string>& factors);

// ---- expectations -------------------------------------------------------------------------------

// One expectation of a suite file, e.g. "lysenkov2012: success_rate >= 0.95 for every object".
struct Expectation {
  std::string method;  // a method name of the evaluation
  SuiteMetric metric = SuiteMetric::kSuccessRate;
  bool per_object = false;  // true: must hold for every object; false: for "all"
  // Inclusive bounds (value >= at_least, value <= at_most); at least one should be set (an
  // expectation without either fails, saying so).
  std::optional<double> at_least, at_most;
  std::string where;  // where it was written, e.g. "suite.yaml:41" (for messages); may be empty
  // The scenes it speaks of (the suite's `where:`): only the scenes whose factors hold every
  // (name, value), SelectScenes; empty: every scene. E.g. {object: plastic_bottle, grid_row: 0,
  // grid_col: 1}, one cell of papers/003's grid for one object.
  std::map<std::string, std::string> factors;
};
// "lysenkov2012 success_rate >= 0.95 per object", "m adds_auc >= 0.5 and <= 0.9",
// "m classification_rate >= 0.9 where grid_col=1, grid_row=0, object=wooden_cube"; bounds in the
// shortest form that reads back exactly, factors in name order.
std::string Describe(const Expectation& e);

struct ExpectationOutcome {
  Expectation expectation;
  bool passed = false;
  std::vector<MetricValue> checked;  // the values it looked at (in the metrics' order)
  // One line, e.g. "PASS lysenkov2012 success_rate >= 0.95 per object (min 0.96 glass)" or
  // "FAIL lysenkov2012 success_rate >= 0.95 per object: wine_glass 0.91 [0.84, 0.95] < 0.95"
  // (every failing object, separated by "; "). A NaN value fails ("undefined").
  std::string summary;
};

// One outcome per expectation, in order. A method, or a metric of a method, that `metrics` does
// not contain (e.g. timing not computed) is a failed outcome saying so, not an exception.
std::vector<ExpectationOutcome> CheckExpectations(const std::vector<MetricValue>& metrics,
                                                  const std::vector<Expectation>& expectations);
// The same, with the expectations that have `factors` checked against ComputeSuiteMetrics of
// SelectScenes(data, factors) (timing included for a timing metric); the others against
// `metrics` (ComputeSuiteMetrics(data), as above). An expectation whose factors select no ground
// truth of `data` fails, saying so.
std::vector<ExpectationOutcome> CheckExpectations(const EvaluationData& data,
                                                  const std::vector<MetricValue>& metrics,
                                                  const std::vector<Expectation>& expectations);

// ---- baseline -----------------------------------------------------------------------------------

// A regression is a current value worse than the baseline's by more than the baseline's
// interval: for higher-is-better metrics current < baseline.ci_low, for lower-is-better ones
// current > baseline.ci_high. When the baseline's interval is undefined (NaN) any worsening by
// more than 1e-9 * |baseline| counts. A current NaN where the baseline was defined regressed (e.g.
// no success left to average); a NaN baseline has nothing to regress from.
struct BaselineComparison {
  MetricValue baseline, current;
  bool regressed = false;
  // One line, e.g. "REGRESSED m success_rate all: 0.8 [0.7, 0.87] below baseline 0.95 [0.9, 0.98]"
  // ("above" for lower-is-better metrics) or "OK m success_rate all: 0.94 [0.89, 0.97] (baseline
  // 0.95 [0.9, 0.98])".
  std::string summary;
};
// Compares every (method, object, metric) present in both, in the order of `current`; entries
// missing on either side and timing metrics are left out (listed nowhere).
std::vector<BaselineComparison> CompareToBaseline(const std::vector<MetricValue>& baseline,
                                                  const std::vector<MetricValue>& current);

// ---- results files ------------------------------------------------------------------------------

struct SuiteResults {
  std::string suite, version;  // the suite's name, the glassbench version that ran it
  std::vector<MetricValue> metrics;
  std::vector<ExpectationOutcome> expectations;
  std::vector<BaselineComparison> baseline;  // empty: no --baseline
  bool Passed() const;                       // every expectation passed and no regression
};

// results.json (2-space indent, keys in this order):
//   {"suite", "glassbench_version",
//    "metrics": [{"method", "object", "metric", "value", "ci": [lo, hi], "n"}, ...],
//    "expectations": [{"expectation": Describe(), "where", "passed", "summary"}, ...],
//    "baseline": [{"method", "object", "metric", "baseline", "baseline_ci": [lo, hi], "current",
//                  "current_ci": [lo, hi], "regressed", "summary"}, ...]  (only when not empty),
//    "passed": Passed()}
// Non-finite numbers are written as null (NaN reads back as NaN; an infinite value, which only an
// infinite error in the evaluation could give, would read back as NaN too); finite ones in the
// shortest form that reads back to the same double.
std::string SuiteResultsJson(const SuiteResults& results);

// The "metrics" of a results.json (for --baseline), exactly as written (null -> NaN). Throws Error
// naming the file (and the entry, "FILE: metrics[3]") for a file that cannot be read, is not JSON,
// lacks "metrics", or has an entry with a missing key, a wrong type or an unknown metric name.
std::vector<MetricValue> ReadSuiteMetrics(const std::filesystem::path& results_json);

// JUnit XML (read by Jenkins, GitLab and GitHub test reporters): <testsuites> holding one
// <testsuite name=SUITE tests= failures=>, with one <testcase classname="SUITE.expectations"
// name=Describe(e)> per expectation (with <failure message=summary> when it failed) and one
// <testcase classname="SUITE.baseline" name="METHOD METRIC OBJECT"> per comparison given (failure
// when regressed). Every text is XML-escaped (& < > " '; characters XML 1.0 forbids become '?').
// `seconds`: the run's wall time, the time attribute of <testsuites> and <testsuite> (a testcase,
// a check of metrics already computed, has time="0"). Not in results.json, which stays the same
// from run to run.
std::string JUnitXml(const SuiteResults& results, double seconds = 0.0);

}  // namespace glassbench::reports
