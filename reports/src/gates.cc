#include "glassbench/reports/gates.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <tuple>
#include <utility>

#include <nlohmann/json.hpp>

#include "glassbench/datasets/atomic_file.h"
#include "glassbench/datasets/error.h"
#include "glassbench/datasets/library_message.h"
#include "glassbench/datasets/random.h"
#include "glassbench/reports/criteria.h"
#include "glassbench/reports/scores.h"
#include "glassbench/reports/unmeasurable_report.h"
#include "svg_plots.h"

namespace glassbench::reports {
namespace {

using Json = nlohmann::ordered_json;

constexpr double kZ95 = 1.959964;  // as Wilson95
constexpr const char* kAll = "all";
constexpr int kBootstrapResamples = 200;
constexpr uint64_t kBootstrapSeed = 0x676c617373626e63ULL;  // fixed: the AUC interval is a value
constexpr double kRelativeTolerance = 1e-9;

// ---- names and numbers --------------------------------------------------------------------------

struct MetricName {
  SuiteMetric metric;
  std::string_view name;
  bool higher_is_better;
  bool unit_interval;  // values in [0, 1]; else >= 0
};
// The one table of suite metrics. New metrics go at the end: results.json lists them in this
// order, and older files must stay comparable.
constexpr MetricName kMetricNames[] = {
    {SuiteMetric::kSuccessRate, "success_rate", true, true},
    {SuiteMetric::kMeanAbsTranslationErrorM, "mean_abs_translation_error_m", false, false},
    {SuiteMetric::kMeanAbsTranslationErrorFoundM, "mean_abs_translation_error_found_m", false,
     false},
    {SuiteMetric::kMeanRelTranslationErrorM, "mean_rel_translation_error_m", false, false},
    {SuiteMetric::kRecognitionRate, "recognition_rate", true, true},
    {SuiteMetric::kAddsAccuracy, "adds_accuracy", true, true},
    {SuiteMetric::kAddsAuc, "adds_auc", true, true},
    {SuiteMetric::kMeanImageTimeS, "mean_image_time_s", false, false},
    {SuiteMetric::kBop19Ar, "bop19_ar", true, true},
    {SuiteMetric::kBop19ArMssd, "bop19_ar_mssd", true, true},
    {SuiteMetric::kBop19ArMspd, "bop19_ar_mspd", true, true},
    {SuiteMetric::kBop24Map, "bop24_map", true, true},
    {SuiteMetric::kBop24MapMssd, "bop24_map_mssd", true, true},
    {SuiteMetric::kBop24MapMspd, "bop24_map_mspd", true, true},
    {SuiteMetric::kAddsRotationAccuracy, "adds_rotation_accuracy", true, true},
    {SuiteMetric::kBop19ArVsd, "bop19_ar_vsd", true, true},
    {SuiteMetric::kBop19ArMssdMspd, "bop19_ar_mssd_mspd", true, true},
    {SuiteMetric::kClassificationRate, "classification_rate", true, true},
};

const MetricName& Entry(SuiteMetric m) {
  for (const MetricName& e : kMetricNames) {
    if (e.metric == m) return e;
  }
  GB_CHECK_MSG(false, "SuiteMetric " << static_cast<int>(m) << " missing from kMetricNames");
  return kMetricNames[0];
}

// The shortest text that reads back to the same double (bounds in Describe).
std::string Exact(double v) {
  if (std::isnan(v)) return "nan";
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), v);
  return std::string(buffer, result.ptr);
}

// Six significant digits: enough to read, short enough for one line.
std::string Short(double v) {
  if (std::isnan(v)) return "undefined";
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.6g", v);
  return buffer;
}

// A failing value printed beside its bound: when six digits would make them look equal
// ("0.95 < 0.95"), the exact form.
std::string ShortAgainst(double v, double bound) {
  std::string text = Short(v);
  if (text == Short(bound) && v != bound) text = Exact(v);
  return text;
}

std::string IntervalText(double lo, double hi) {
  if (std::isnan(lo) || std::isnan(hi)) return "";
  return " [" + Short(lo) + ", " + Short(hi) + "]";
}

std::string ValueText(const MetricValue& v) {
  if (std::isnan(v.value)) return "undefined (n " + std::to_string(v.n) + ")";
  return Short(v.value) + IntervalText(v.ci_low, v.ci_high);
}

// ---- intervals ----------------------------------------------------------------------------------

MetricValue FromRate(const std::string& method, const std::string& object, SuiteMetric metric,
                     const Rate& rate) {
  return {method, object, metric, rate.value, rate.ci.lo, rate.ci.hi, rate.trials};
}

// `mean` is the scorer's; the values are the ones it averaged, for the spread.
MetricValue FromMean(const std::string& method, const std::string& object, SuiteMetric metric,
                     double mean, const std::vector<double>& values) {
  MetricValue v{method, object, metric, mean, kNaN, kNaN, static_cast<int>(values.size())};
  if (values.size() >= 2 && std::isfinite(mean)) {
    double squares = 0.0;
    for (double x : values) squares += (x - mean) * (x - mean);
    const double n = static_cast<double>(values.size());
    const double half = kZ95 * std::sqrt(squares / (n - 1.0)) / std::sqrt(n);
    v.ci_low = mean - half;
    v.ci_high = mean + half;
  }
  return v;
}

uint64_t Fnv1a(std::string_view text, uint64_t hash = 0xcbf29ce484222325ULL) {
  for (const char c : text) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

// Linear interpolation between order statistics of sorted `x` at fraction p.
double Percentile(const std::vector<double>& x, double p) {
  const double position = p * static_cast<double>(x.size() - 1);
  const size_t below = static_cast<size_t>(std::floor(position));
  const size_t above = std::min(below + 1, x.size() - 1);
  const double fraction = position - static_cast<double>(below);
  return x[below] + fraction * (x[above] - x[below]);
}

// The percentile-bootstrap interval of a statistic of `items` into v.ci_low / v.ci_high (left
// NaN for fewer than 2 items): kBootstrapResamples resamples with replacement, each given to
// `statistic`, the 2.5 and 97.5 % percentiles of the results. The stream is seeded by (method,
// object) only, so one entry's interval does not depend on which other entries were computed.
template <typename Statistic>
void BootstrapInterval(MetricValue& v, const std::vector<double>& items, Statistic statistic) {
  v.ci_low = v.ci_high = kNaN;
  if (items.size() < 2) return;
  const uint64_t key =
      kBootstrapSeed ^ Fnv1a(v.object, Fnv1a(std::string_view("\0", 1), Fnv1a(v.method)));
  const uint64_t n = items.size();
  uint64_t draw = 0;  // the counter of the draws: draw k is Mix64(key + k * golden ratio)
  std::vector<double> values;
  std::vector<double> resample(items.size());
  for (int b = 0; b < kBootstrapResamples; ++b) {
    for (double& e : resample) {
      // 53 random bits scaled to [0, n): exact IEEE arithmetic, no platform distributions.
      const double u = datasets::ToUnit(datasets::Mix64(key + draw++ * 0x9e3779b97f4a7c15ULL));
      const uint64_t index = std::min(n - 1, static_cast<uint64_t>(u * static_cast<double>(n)));
      e = items[index];
    }
    values.push_back(statistic(resample));
  }
  std::sort(values.begin(), values.end());
  v.ci_low = Percentile(values, 0.025);
  v.ci_high = Percentile(values, 0.975);
}

// The AUC and its percentile-bootstrap interval over the instances' ADD-S errors.
MetricValue FromAuc(const std::string& method, const std::string& object,
                    const AccuracyCurve& curve, const std::vector<double>& errors,
                    const AddSOptions& options) {
  MetricValue v{method, object, SuiteMetric::kAddsAuc, curve.auc, kNaN, kNaN, curve.instances};
  BootstrapInterval(v, errors, [&](const std::vector<double>& resample) {
    return MakeAccuracyCurve(resample, options.curve_max, options.curve_points).auc;
  });
  return v;
}

// A BOP19 AR (the scorer's `value`) with the bootstrap interval over its valid instances, each
// given as its share: the fraction of the thresholds at which it was a true positive (the AR is
// the mean share). NaN, n = 0 when there is no instance.
MetricValue FromAr(const std::string& method, const std::string& object, SuiteMetric metric,
                   double value, const std::vector<double>& shares) {
  const int n = static_cast<int>(shares.size());
  MetricValue v{method, object, metric, n == 0 ? kNaN : value, kNaN, kNaN, n};
  BootstrapInterval(v, shares, [](const std::vector<double>& resample) {
    double sum = 0.0;
    for (const double s : resample) sum += s;
    return sum / static_cast<double>(resample.size());
  });
  return v;
}

// The share of one instance in a BOP19 AR: thresholds matched / thresholds.
double Share(const Bop19Instance& instance, const Bop19Score& score) {
  return static_cast<double>(instance.tp_thresholds) /
         static_cast<double>(score.overall.thresholds.size());
}

// The per-image times ScoreTiming averages (its rule: the first estimate's time of each image,
// unknown ones left out), for the spread only; the mean is ScoreTiming's.
std::vector<double> PerImageTimes(const EvaluationData& data, const std::string& method) {
  std::map<std::pair<int, int>, double> first;
  for (const MethodResults& m : data.methods) {
    if (m.name != method) continue;
    for (const datasets::Estimate& e : m.estimates)
      first.emplace(std::pair(e.scene_id, e.im_id), e.time_s);
  }
  std::vector<double> times;
  for (const auto& [image, t] : first) {
    if (!std::isnan(t) && t >= 0.0) times.push_back(t);
  }
  return times;
}

// The values behind the Lysenkov means of one group of instances (criteria.cc's Accumulate).
struct LysenkovValues {
  std::vector<double> abs_successes, abs_found, rel_successes;
};

LysenkovValues Collect(const LysenkovResult& r, std::optional<int> obj_id) {
  LysenkovValues v;
  for (size_t i = 0; i < r.instances.size(); ++i) {
    const JudgedInstance& j = r.instances[i];
    if (obj_id && j.outcome.gt.obj_id != *obj_id) continue;
    if (!j.outcome.estimate) continue;
    v.abs_found.push_back(j.value);
    if (j.success) {
      v.abs_successes.push_back(j.value);
      if (!std::isnan(r.relative_te[i])) v.rel_successes.push_back(r.relative_te[i]);
    }
  }
  return v;
}

// ---- expectations -------------------------------------------------------------------------------

std::string MethodList(const std::set<std::string>& methods) {
  std::string list;
  for (const std::string& m : methods) list += (list.empty() ? "" : ", ") + m;
  return list.empty() ? "none" : list;
}

// The violated bound of a value, as " < 0.95"; empty when it holds. NaN violates every bound.
std::string Violation(const Expectation& e, double value) {
  if (e.at_least && !(value >= *e.at_least)) {
    return std::isnan(value) ? "" : " < " + Exact(*e.at_least);
  }
  if (e.at_most && !(value <= *e.at_most)) {
    return std::isnan(value) ? "" : " > " + Exact(*e.at_most);
  }
  return "";
}

bool Holds(const Expectation& e, double value) {
  if (std::isnan(value)) return false;
  if (e.at_least && !(value >= *e.at_least)) return false;
  if (e.at_most && !(value <= *e.at_most)) return false;
  return true;
}

ExpectationOutcome Check(const std::vector<MetricValue>& metrics, const Expectation& e) {
  ExpectationOutcome out;
  out.expectation = e;
  const std::string description = Describe(e);
  const auto fail = [&](const std::string& why) {
    out.passed = false;
    out.summary = "FAIL " + description + ": " + why;
    return out;
  };
  if (!e.at_least && !e.at_most)
    return fail("the expectation has neither a lower nor an upper bound");

  std::set<std::string> methods;
  bool method_known = false;
  for (const MetricValue& v : metrics) {
    methods.insert(v.method);
    if (v.method != e.method) continue;
    method_known = true;
    if (v.metric != e.metric) continue;
    if (e.per_object == (v.object == kAll)) continue;
    out.checked.push_back(v);
  }
  if (!method_known) {
    return fail("method '" + e.method + "' is not in the results (methods: " + MethodList(methods) +
                ")");
  }
  if (out.checked.empty()) {
    std::string why = std::string("no ") + (e.per_object ? "per-object " : "") +
                      std::string(ToString(e.metric)) + " values for method '" + e.method + "'";
    if (IsTimingMetric(e.metric)) why += " (timing computed? it is given for \"all\" only)";
    if (e.metric == SuiteMetric::kClassificationRate)
      why += " (it is given for a method with pose-free detections only)";
    return fail(why);
  }

  std::string failures;
  for (const MetricValue& v : out.checked) {
    if (Holds(e, v.value)) continue;
    const double bound = e.at_least && !(v.value >= *e.at_least) ? *e.at_least
                         : e.at_most                             ? *e.at_most
                                                                 : kNaN;
    std::string value_text = std::isnan(v.value)
                                 ? ValueText(v)
                                 : ShortAgainst(v.value, bound) + IntervalText(v.ci_low, v.ci_high);
    failures +=
        (failures.empty() ? "" : "; ") + v.object + " " + value_text + Violation(e, v.value);
  }
  if (!failures.empty()) return fail(failures);

  out.passed = true;
  if (!e.per_object) {
    out.summary = "PASS " + description + " (" + ValueText(out.checked.front()) + ")";
    return out;
  }
  // Per object: the value nearest each bound, and whose it is (first in order on ties).
  const MetricValue* lowest = &out.checked.front();
  const MetricValue* highest = &out.checked.front();
  for (const MetricValue& v : out.checked) {
    if (v.value < lowest->value) lowest = &v;
    if (v.value > highest->value) highest = &v;
  }
  std::string detail;
  if (e.at_least) detail = "min " + Short(lowest->value) + " " + lowest->object;
  if (e.at_most) {
    detail += (detail.empty() ? "" : ", ") + std::string("max ") + Short(highest->value) + " " +
              highest->object;
  }
  out.summary = "PASS " + description + " (" + detail + ")";
  return out;
}

// ---- baseline -----------------------------------------------------------------------------------

BaselineComparison Compare(const MetricValue& baseline, const MetricValue& current) {
  BaselineComparison c{baseline, current, false, ""};
  const bool higher = HigherIsBetter(current.metric);
  const double b = baseline.value;
  const double x = current.value;
  std::string why;
  if (std::isnan(b)) {
    c.regressed = false;
  } else if (std::isnan(x)) {
    c.regressed = true;
  } else {
    // The interval's edge, but never inside the baseline's own value: a run equal to its baseline
    // does not regress, whatever the rounding of the interval.
    const double side = higher ? baseline.ci_low : baseline.ci_high;
    if (!std::isnan(side)) {
      const double edge = higher ? std::min(side, b) : std::max(side, b);
      c.regressed = higher ? x < edge : x > edge;
    } else {
      const double worsening = higher ? b - x : x - b;
      c.regressed = worsening > kRelativeTolerance * std::abs(b);
    }
  }
  const std::string name =
      current.method + " " + std::string(ToString(current.metric)) + " " + current.object;
  const std::string baseline_text = "baseline " + ValueText(baseline);
  if (c.regressed) {
    c.summary = "REGRESSED " + name + ": " + ValueText(current) +
                (std::isnan(x) ? ", " : (higher ? " below " : " above ")) + baseline_text;
  } else {
    c.summary = "OK " + name + ": " + ValueText(current) + " (" + baseline_text + ")";
  }
  return c;
}

// ---- JSON ---------------------------------------------------------------------------------------

Json Number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

Json IntervalJson(double lo, double hi) { return Json::array({Number(lo), Number(hi)}); }

const Json& Field(const Json& object, const char* key, const std::string& where) {
  if (!object.is_object()) throw Error(where, "expected an object (got " + object.dump() + ")");
  const auto it = object.find(key);
  if (it == object.end()) throw Error(where, std::string("missing key '") + key + "'");
  return *it;
}

std::string StringField(const Json& object, const char* key, const std::string& where) {
  const Json& v = Field(object, key, where);
  if (!v.is_string()) {
    throw Error(where, std::string("key '") + key + "': expected a string (got " + v.dump() + ")");
  }
  return v.get<std::string>();
}

double NumberOrNull(const Json& v, const std::string& where, const std::string& key) {
  if (v.is_null()) return kNaN;
  if (!v.is_number()) {
    throw Error(where, "key '" + key + "': expected a number or null (got " + v.dump() + ")");
  }
  return v.get<double>();
}

// ---- XML ----------------------------------------------------------------------------------------

void TestCase(std::string& xml, const std::string& classname, const std::string& name,
              const std::optional<std::string>& failure, const std::string& body) {
  xml += "    <testcase classname=\"" + svg::EscapeXml(classname) + "\" name=\"" +
         svg::EscapeXml(name) + "\" time=\"0\"";
  if (!failure) {
    xml += "/>\n";
    return;
  }
  xml += ">\n      <failure message=\"" + svg::EscapeXml(*failure) + "\">" + svg::EscapeXml(body) +
         "</failure>\n    </testcase>\n";
}

}  // namespace

// ---- metrics ------------------------------------------------------------------------------------

std::string_view ToString(SuiteMetric m) { return Entry(m).name; }

SuiteMetric ParseSuiteMetric(std::string_view text) {
  std::string known;
  for (const MetricName& e : kMetricNames) {
    if (e.name == text) return e.metric;
    known += (known.empty() ? "" : ", ") + std::string(e.name);
  }
  throw Error("suite metric", "expected one of " + known + " (got '" + std::string(text) + "')");
}

bool HigherIsBetter(SuiteMetric m) { return Entry(m).higher_is_better; }

bool IsTimingMetric(SuiteMetric m) { return m == SuiteMetric::kMeanImageTimeS; }

const std::vector<SuiteMetric>& AllSuiteMetrics() {
  static const std::vector<SuiteMetric> all = [] {
    std::vector<SuiteMetric> v;
    for (const MetricName& e : kMetricNames) v.push_back(e.metric);
    return v;
  }();
  return all;
}

bool IsUnitIntervalMetric(SuiteMetric m) { return Entry(m).unit_interval; }

std::vector<MetricValue> ComputeSuiteMetrics(const EvaluationData& data, bool include_timing) {
  std::set<int> obj_ids;
  for (const GtRecord& gt : data.gt) obj_ids.insert(gt.obj_id);
  std::vector<std::pair<int, std::string>> objects;
  for (const int obj_id : obj_ids) objects.emplace_back(obj_id, ObjectLabel(data, obj_id));

  std::vector<MetricValue> out;
  for (const MethodResults& method_results : data.methods) {
    const std::string& method = method_results.name;
    const LysenkovResult lysenkov = ScoreLysenkov(data, method);
    const ObjectConfusion confusion = ScoreObjectConfusion(data, method);
    const AddSOptions adds_options;
    const AddSResult adds = ScoreAddS(data, method, adds_options);
    AddSOptions rotation_options;
    rotation_options.rotation_only = true;
    const AddSResult adds_rotation = ScoreAddS(data, method, rotation_options);
    // papers/003's classification, for a method with pose-free detections only.
    const std::vector<JudgedInstance> classified = method_results.detections.empty()
                                                       ? std::vector<JudgedInstance>{}
                                                       : ScoreClassification(data, method);
    const auto classification_of = [&](std::optional<int> obj_id) {
      int successes = 0, trials = 0;
      for (const JudgedInstance& j : classified) {
        if (obj_id && j.outcome.gt.obj_id != *obj_id) continue;
        ++trials;
        successes += j.success ? 1 : 0;
      }
      return MakeRate(successes, trials);
    };

    const auto accuracy_of = [&](std::optional<int> obj_id) {
      if (!obj_id) return lysenkov.overall;
      const auto it = lysenkov.per_object.find(*obj_id);
      return it == lysenkov.per_object.end() ? TranslationAccuracy{} : it->second;
    };
    const auto recognition_of = [&](std::optional<int> obj_id) {
      int successes = 0, trials = 0;
      for (const JudgedInstance& j : confusion.instances) {
        if (obj_id && j.outcome.gt.obj_id != *obj_id) continue;
        ++trials;
        successes += j.success ? 1 : 0;
      }
      return MakeRate(successes, trials);
    };
    const auto adds_errors_of = [&](std::optional<int> obj_id) {
      std::vector<double> errors;
      for (const JudgedInstance& j : adds.instances) {
        if (!obj_id || j.outcome.gt.obj_id == *obj_id) errors.push_back(j.value);
      }
      return errors;
    };

    // BOP scores, as the report's tables take them (standard_report.cc).
    const Bop19Summary bop19 = ScoreBop19Summary(data, method);
    const Bop24Summary bop24 = ScoreBop24Summary(data, method);
    // Both errors score the same valid instances in the same order.
    GB_CHECK(bop19.mssd.instances.size() == bop19.mspd.instances.size());
    const auto average_recall_of = [](const Bop19Score& score, std::optional<int> obj_id) {
      if (!obj_id) return score.overall.average_recall;
      const auto it = score.per_object.find(*obj_id);
      return it == score.per_object.end() ? kNaN : it->second.average_recall;
    };
    // The instances' shares: of AR_VSD (`vsd`: over every tau and threshold), of AR_MSSD
    // (`mssd`), of AR_MSPD (`mspd`), or the mean of those asked for.
    const auto shares_of = [&](std::optional<int> obj_id, bool vsd, bool mssd, bool mspd) {
      std::vector<double> shares;
      for (size_t i = 0; i < bop19.mssd.instances.size(); ++i) {
        const Bop19Instance& a = bop19.mssd.instances[i];
        const Bop19Instance& b = bop19.mspd.instances[i];
        GB_CHECK(a.scene_id == b.scene_id && a.im_id == b.im_id && a.obj_id == b.obj_id &&
                 a.gt_id == b.gt_id);
        if (obj_id && a.obj_id != *obj_id) continue;
        double sum = 0.0;
        int terms = 0;
        if (vsd && bop19.vsd.computed) {
          double v = 0.0;
          for (const Bop19Score& per_tau : bop19.vsd.per_tau)
            v += Share(per_tau.instances[i], per_tau);
          sum += v / static_cast<double>(bop19.vsd.per_tau.size());
          ++terms;
        }
        if (mssd) sum += Share(a, bop19.mssd), ++terms;
        if (mspd) sum += Share(b, bop19.mspd), ++terms;
        shares.push_back(sum / terms);
      }
      return shares;
    };
    const auto bop19_value = [&](SuiteMetric metric, const std::string& object,
                                 std::optional<int> obj_id) {
      const double mssd = average_recall_of(bop19.mssd, obj_id);
      const double mspd = average_recall_of(bop19.mspd, obj_id);
      const bool all = metric == SuiteMetric::kBop19Ar;
      const bool of_vsd = all || metric == SuiteMetric::kBop19ArVsd;
      const bool of_mssd =
          all || metric == SuiteMetric::kBop19ArMssd || metric == SuiteMetric::kBop19ArMssdMspd;
      const bool of_mspd =
          all || metric == SuiteMetric::kBop19ArMspd || metric == SuiteMetric::kBop19ArMssdMspd;
      const double value = all                                       ? bop19.Ar(obj_id)
                           : metric == SuiteMetric::kBop19ArVsd      ? bop19.ArVsd(obj_id)
                           : metric == SuiteMetric::kBop19ArMssdMspd ? 0.5 * (mssd + mspd)
                           : of_mssd                                 ? mssd
                                                                     : mspd;
      // Without VSD the AR terms with VSD have no value (and no interval); n stays the targets.
      const bool vsd_missing = of_vsd && !bop19.vsd.computed;
      MetricValue v = FromAr(method, object, metric, value,
                             shares_of(obj_id, of_vsd, of_mssd || vsd_missing, of_mspd));
      if (vsd_missing) v.value = v.ci_low = v.ci_high = kNaN;
      const auto curve = obj_id ? bop19.mssd.per_object.find(*obj_id) : bop19.mssd.per_object.end();
      const int targets = !obj_id                                ? bop19.mssd.overall.target_count
                          : curve == bop19.mssd.per_object.end() ? 0
                                                                 : curve->second.target_count;
      GB_CHECK_MSG(v.n == targets, "BOP19 instances " << v.n << " vs targets " << targets);
      return v;
    };
    // (mean AP, targets) of one object, or (mAP, all targets) for "all"; (NaN, 0) without target.
    const auto ap_of = [](const Bop24Score& score, std::optional<int> obj_id) {
      if (!obj_id) {
        int targets = 0;
        for (const auto& [id, ap] : score.per_object) targets += ap.target_count;
        return std::pair(targets == 0 ? kNaN : score.map, targets);
      }
      const auto it = score.per_object.find(*obj_id);
      return it == score.per_object.end() ? std::pair(kNaN, 0)
                                          : std::pair(it->second.mean_ap, it->second.target_count);
    };
    const auto bop24_value = [&](SuiteMetric metric, const std::string& object,
                                 std::optional<int> obj_id) {
      const auto [mssd, targets] = ap_of(bop24.mssd, obj_id);
      const auto [mspd, mspd_targets] = ap_of(bop24.mspd, obj_id);
      GB_CHECK(targets == mspd_targets);  // the targets do not depend on the error
      const double value = metric == SuiteMetric::kBop24Map       ? 0.5 * (mssd + mspd)
                           : metric == SuiteMetric::kBop24MapMssd ? mssd
                                                                  : mspd;
      return MetricValue{method, object, metric, targets == 0 ? kNaN : value, kNaN, kNaN, targets};
    };

    for (const SuiteMetric metric : AllSuiteMetrics()) {
      if (IsTimingMetric(metric)) {
        if (!include_timing) continue;
        const TimingSummary timing = ScoreTiming(data, method);
        const std::vector<double> times = PerImageTimes(data, method);
        GB_CHECK_MSG(
            static_cast<int>(times.size()) == timing.per_image.count,
            "per-image times " << times.size() << " vs ScoreTiming " << timing.per_image.count);
        out.push_back(FromMean(method, kAll, metric, timing.per_image.mean_s, times));
        continue;
      }
      if (metric == SuiteMetric::kClassificationRate && method_results.detections.empty()) continue;
      // "all" (no obj_id), then each object.
      std::vector<std::pair<std::optional<int>, std::string>> groups = {{std::nullopt, kAll}};
      for (const auto& [obj_id, name] : objects) groups.emplace_back(obj_id, name);
      for (const auto& [obj_id, object] : groups) {
        switch (metric) {
          case SuiteMetric::kSuccessRate:
            out.push_back(FromRate(method, object, metric, accuracy_of(obj_id).success));
            break;
          case SuiteMetric::kMeanAbsTranslationErrorM: {
            const std::vector<double> values = Collect(lysenkov, obj_id).abs_successes;
            GB_CHECK(static_cast<int>(values.size()) == accuracy_of(obj_id).success.successes);
            out.push_back(FromMean(method, object, metric,
                                   accuracy_of(obj_id).mean_abs_te_successes, values));
            break;
          }
          case SuiteMetric::kMeanAbsTranslationErrorFoundM: {
            const std::vector<double> values = Collect(lysenkov, obj_id).abs_found;
            GB_CHECK(static_cast<int>(values.size()) == accuracy_of(obj_id).found);
            out.push_back(
                FromMean(method, object, metric, accuracy_of(obj_id).mean_abs_te_found, values));
            break;
          }
          case SuiteMetric::kMeanRelTranslationErrorM:
            out.push_back(FromMean(method, object, metric,
                                   accuracy_of(obj_id).mean_rel_te_successes,
                                   Collect(lysenkov, obj_id).rel_successes));
            break;
          case SuiteMetric::kRecognitionRate:
            out.push_back(FromRate(method, object, metric, recognition_of(obj_id)));
            break;
          case SuiteMetric::kAddsAccuracy: {
            Rate rate = adds.overall;
            if (obj_id) {
              const auto it = adds.per_object.find(*obj_id);
              rate = it == adds.per_object.end() ? MakeRate(0, 0) : it->second;
            }
            out.push_back(FromRate(method, object, metric, rate));
            break;
          }
          case SuiteMetric::kAddsRotationAccuracy: {
            Rate rate = adds_rotation.overall;
            if (obj_id) {
              const auto it = adds_rotation.per_object.find(*obj_id);
              rate = it == adds_rotation.per_object.end() ? MakeRate(0, 0) : it->second;
            }
            out.push_back(FromRate(method, object, metric, rate));
            break;
          }
          case SuiteMetric::kAddsAuc: {
            AccuracyCurve curve = adds.overall_curve;
            if (obj_id) {
              const auto it = adds.per_object_curve.find(*obj_id);
              curve = it == adds.per_object_curve.end()
                          ? MakeAccuracyCurve({}, adds_options.curve_max, adds_options.curve_points)
                          : it->second;
            }
            out.push_back(FromAuc(method, object, curve, adds_errors_of(obj_id), adds_options));
            break;
          }
          case SuiteMetric::kClassificationRate:
            out.push_back(FromRate(method, object, metric, classification_of(obj_id)));
            break;
          case SuiteMetric::kMeanImageTimeS:
            break;  // above
          case SuiteMetric::kBop19Ar:
          case SuiteMetric::kBop19ArMssd:
          case SuiteMetric::kBop19ArMspd:
          case SuiteMetric::kBop19ArVsd:
          case SuiteMetric::kBop19ArMssdMspd:
            out.push_back(bop19_value(metric, object, obj_id));
            break;
          case SuiteMetric::kBop24Map:
          case SuiteMetric::kBop24MapMssd:
          case SuiteMetric::kBop24MapMspd:
            out.push_back(bop24_value(metric, object, obj_id));
            break;
        }
      }
    }
  }
  return out;
}

EvaluationData SelectScenes(const EvaluationData& data,
                            const std::map<std::string, std::string>& factors) {
  if (factors.empty()) return data;
  std::set<int> scenes;
  for (const GtRecord& g : data.gt) {
    const bool match = std::all_of(factors.begin(), factors.end(), [&](const auto& f) {
      const auto it = g.factors.find(f.first);
      return it != g.factors.end() && it->second == f.second;
    });
    if (match) scenes.insert(g.scene_id);
  }
  const auto kept = [&](int scene_id) { return scenes.contains(scene_id); };
  EvaluationData out;
  out.dataset = data.dataset;
  out.objects = data.objects;
  for (const GtRecord& g : data.gt)
    if (kept(g.scene_id)) out.gt.push_back(g);
  for (const datasets::TestTarget& t : data.targets)
    if (kept(t.scene_id)) out.targets.push_back(t);
  // Per method: the new ids of its kept estimates and detections (old id -> new id).
  std::map<std::string, std::map<int, int>> estimate_ids, detection_ids;
  for (const MethodResults& m : data.methods) {
    MethodResults r;
    r.name = m.name;
    std::map<int, int>& ids = estimate_ids[m.name];
    for (size_t i = 0; i < m.estimates.size(); ++i) {
      if (!kept(m.estimates[i].scene_id)) continue;
      ids[static_cast<int>(i)] = static_cast<int>(r.estimates.size());
      r.estimates.push_back(m.estimates[i]);
    }
    for (const auto& [id, label] : m.labels)
      if (ids.contains(id)) r.labels[ids.at(id)] = label;
    for (const auto& [id, fitness] : m.fitness_mm)
      if (ids.contains(id)) r.fitness_mm[ids.at(id)] = fitness;
    std::map<int, int>& det_ids = detection_ids[m.name];
    for (size_t i = 0; i < m.detections.size(); ++i) {
      if (!kept(m.detections[i].scene_id)) continue;
      det_ids[static_cast<int>(i)] = static_cast<int>(r.detections.size());
      r.detections.push_back(m.detections[i]);
    }
    for (const datasets::StageTime& t : m.stage_times)
      if (kept(t.scene_id)) r.stage_times.push_back(t);
    out.methods.push_back(std::move(r));
  }
  for (const ErrorRecord& e : data.errors) {
    if (!kept(e.scene_id)) continue;
    ErrorRecord r = e;
    r.est_id = estimate_ids.at(e.method).at(e.est_id);
    out.errors.push_back(std::move(r));
  }
  for (const DetectionMatch& d : data.detection_matches) {
    if (!kept(d.scene_id)) continue;
    DetectionMatch r = d;
    r.det_id = detection_ids.at(d.method).at(d.det_id);
    out.detection_matches.push_back(std::move(r));
  }
  return out;
}

// ---- expectations -------------------------------------------------------------------------------

std::string Describe(const Expectation& e) {
  std::string text = e.method + " " + std::string(ToString(e.metric));
  if (e.at_least) text += " >= " + Exact(*e.at_least);
  if (e.at_least && e.at_most) text += " and";
  if (e.at_most) text += " <= " + Exact(*e.at_most);
  if (!e.at_least && !e.at_most) text += " (no bound)";
  if (e.per_object) text += " per object";
  std::string factors;
  for (const auto& [name, value] : e.factors)
    factors += (factors.empty() ? " where " : ", ") + name + "=" + value;
  return text + factors;
}

std::vector<ExpectationOutcome> CheckExpectations(const std::vector<MetricValue>& metrics,
                                                  const std::vector<Expectation>& expectations) {
  std::vector<ExpectationOutcome> outcomes;
  for (const Expectation& e : expectations) outcomes.push_back(Check(metrics, e));
  return outcomes;
}

std::vector<ExpectationOutcome> CheckExpectations(const EvaluationData& data,
                                                  const std::vector<MetricValue>& metrics,
                                                  const std::vector<Expectation>& expectations) {
  // The metrics of each selection, computed once (with timing when one of its expectations
  // needs it).
  std::map<std::map<std::string, std::string>, bool> timing_of;
  for (const Expectation& e : expectations) {
    if (!e.factors.empty()) timing_of[e.factors] |= IsTimingMetric(e.metric);
  }
  std::map<std::map<std::string, std::string>, std::pair<bool, std::vector<MetricValue>>> selected;
  for (const auto& [factors, timing] : timing_of) {
    const EvaluationData part = SelectScenes(data, factors);
    selected[factors] = {!part.gt.empty(), ComputeSuiteMetrics(part, timing)};
  }
  std::vector<ExpectationOutcome> outcomes;
  for (const Expectation& e : expectations) {
    if (e.factors.empty()) {
      outcomes.push_back(Check(metrics, e));
      continue;
    }
    const auto& [any, values] = selected.at(e.factors);
    if (!any) {
      ExpectationOutcome out;
      out.expectation = e;
      out.summary = "FAIL " + Describe(e) + ": no ground truth on the scenes it selects";
      outcomes.push_back(std::move(out));
      continue;
    }
    outcomes.push_back(Check(values, e));
  }
  return outcomes;
}

// ---- baseline -----------------------------------------------------------------------------------

std::vector<BaselineComparison> CompareToBaseline(const std::vector<MetricValue>& baseline,
                                                  const std::vector<MetricValue>& current) {
  std::map<std::tuple<std::string, std::string, SuiteMetric>, const MetricValue*> index;
  for (const MetricValue& b : baseline) index.emplace(std::tie(b.method, b.object, b.metric), &b);
  std::vector<BaselineComparison> comparisons;
  for (const MetricValue& c : current) {
    if (IsTimingMetric(c.metric)) continue;
    const auto it = index.find(std::tie(c.method, c.object, c.metric));
    if (it == index.end()) continue;
    comparisons.push_back(Compare(*it->second, c));
  }
  return comparisons;
}

// ---- results files ------------------------------------------------------------------------------

bool SuiteResults::Passed() const {
  for (const ExpectationOutcome& e : expectations) {
    if (!e.passed) return false;
  }
  for (const BaselineComparison& c : baseline) {
    if (c.regressed) return false;
  }
  return true;
}

std::string SuiteResultsJson(const SuiteResults& results) {
  Json json = Json::object();
  json["suite"] = results.suite;
  json["glassbench_version"] = results.version;
  Json metrics = Json::array();
  for (const MetricValue& v : results.metrics) {
    Json m = Json::object();
    m["method"] = v.method;
    m["object"] = v.object;
    m["metric"] = std::string(ToString(v.metric));
    m["value"] = Number(v.value);
    m["ci"] = IntervalJson(v.ci_low, v.ci_high);
    m["n"] = v.n;
    metrics.push_back(std::move(m));
  }
  json["metrics"] = std::move(metrics);
  Json expectations = Json::array();
  for (const ExpectationOutcome& o : results.expectations) {
    Json e = Json::object();
    e["expectation"] = Describe(o.expectation);
    e["where"] = o.expectation.where;
    e["passed"] = o.passed;
    e["summary"] = o.summary;
    expectations.push_back(std::move(e));
  }
  json["expectations"] = std::move(expectations);
  if (!results.baseline.empty()) {
    Json baseline = Json::array();
    for (const BaselineComparison& c : results.baseline) {
      Json b = Json::object();
      b["method"] = c.current.method;
      b["object"] = c.current.object;
      b["metric"] = std::string(ToString(c.current.metric));
      b["baseline"] = Number(c.baseline.value);
      b["baseline_ci"] = IntervalJson(c.baseline.ci_low, c.baseline.ci_high);
      b["current"] = Number(c.current.value);
      b["current_ci"] = IntervalJson(c.current.ci_low, c.current.ci_high);
      b["regressed"] = c.regressed;
      b["summary"] = c.summary;
      baseline.push_back(std::move(b));
    }
    json["baseline"] = std::move(baseline);
  }
  json["passed"] = results.Passed();
  return json.dump(2) + "\n";
}

std::vector<MetricValue> ReadSuiteMetrics(const std::filesystem::path& results_json) {
  const std::string file = results_json.string();
  Json json;
  try {
    json = Json::parse(datasets::ReadFileToString(results_json));
  } catch (const nlohmann::json::exception& e) {
    throw Error(file, "not valid JSON: " + WithoutLibraryTag(e.what()));
  }
  const Json& metrics = Field(json, "metrics", file);
  if (!metrics.is_array()) throw Error(file, "key 'metrics': expected an array");
  std::vector<MetricValue> out;
  for (size_t i = 0; i < metrics.size(); ++i) {
    const std::string where = file + ": metrics[" + std::to_string(i) + "]";
    const Json& entry = metrics[i];
    MetricValue v;
    v.method = StringField(entry, "method", where);
    v.object = StringField(entry, "object", where);
    const std::string metric = StringField(entry, "metric", where);
    try {
      v.metric = ParseSuiteMetric(metric);
    } catch (const Error& e) {
      throw Error(where, std::string("key 'metric': ") + e.what());
    }
    v.value = NumberOrNull(Field(entry, "value", where), where, "value");
    const Json& ci = Field(entry, "ci", where);
    if (!ci.is_array() || ci.size() != 2) {
      throw Error(where, "key 'ci': expected [low, high] (got " + ci.dump() + ")");
    }
    v.ci_low = NumberOrNull(ci[0], where, "ci");
    v.ci_high = NumberOrNull(ci[1], where, "ci");
    const Json& n = Field(entry, "n", where);
    if (!n.is_number_integer() || n.get<int64_t>() < 0 ||
        n.get<int64_t>() > std::numeric_limits<int>::max()) {
      throw Error(where, "key 'n': expected an integer >= 0 (got " + n.dump() + ")");
    }
    v.n = n.get<int>();
    out.push_back(std::move(v));
  }
  return out;
}

std::string JUnitXml(const SuiteResults& results, double seconds) {
  int tests = 0, failures = 0;
  for (const ExpectationOutcome& o : results.expectations) {
    ++tests;
    failures += o.passed ? 0 : 1;
  }
  for (const BaselineComparison& c : results.baseline) {
    ++tests;
    failures += c.regressed ? 1 : 0;
  }
  char time[32];
  std::snprintf(time, sizeof time, "%.3f", std::max(0.0, seconds));
  const std::string counts = " tests=\"" + std::to_string(tests) + "\" failures=\"" +
                             std::to_string(failures) + "\" time=\"" + time + "\"";
  std::string xml = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  xml += "<testsuites name=\"" + svg::EscapeXml(results.suite) + "\"" + counts + ">\n";
  xml += "  <testsuite name=\"" + svg::EscapeXml(results.suite) + "\"" + counts +
         " errors=\"0\" skipped=\"0\">\n";
  for (const ExpectationOutcome& o : results.expectations) {
    std::string body = o.summary;
    if (!o.expectation.where.empty()) body += "\nat " + o.expectation.where;
    TestCase(xml, results.suite + ".expectations", Describe(o.expectation),
             o.passed ? std::nullopt : std::optional<std::string>(o.summary), body);
  }
  for (const BaselineComparison& c : results.baseline) {
    TestCase(
        xml, results.suite + ".baseline",
        c.current.method + " " + std::string(ToString(c.current.metric)) + " " + c.current.object,
        c.regressed ? std::optional<std::string>(c.summary) : std::nullopt, c.summary);
  }
  xml += "  </testsuite>\n</testsuites>\n";
  return xml;
}

}  // namespace glassbench::reports
