#include "glassbench/reports/gates.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "evaluation_builder.h"
#include "glassbench/datasets/error.h"
#include "glassbench/reports/criteria.h"
#include "glassbench/reports/scores.h"
#include "test_support.h"

namespace glassbench::reports {
namespace {

using datasets::MaterialClass;
using testing::ScratchDir;
using testing::WriteText;

constexpr double kZ = 1.959964;

// MSPD follows ADD-S at 1 px per mm.
PoseErrors Errors(double te, double adds) {
  PoseErrors e;
  e.te = te;
  e.adds = e.add = e.mssd = adds;
  e.mspd_px = 1000.0 * adds;
  return e;
}

// Two objects with known errors, one method "m" (GatesFixture::WithSecondMethod adds "n"):
//  - 1 "bank" (d = 0.1 m): images 0-9; te = ADD-S = 1..8 mm (successes of both criteria), 50 mm
//    (a failure of both), one missing: success 8/10, recognition 9/10, ADD-S 8/10;
//  - 2 "glass" (d = 0.2 m): images 10-14; te = ADD-S = 10, 12, 14, 16, 18 mm: every criterion
//    5/5. Every image takes 0.1 s, but image 0 takes 0.3 s.
// No camera poses: the relative error is undefined everywhere. Every instance is a BOP19 target
// (inst_count 1); MSSD = ADD-S, MSPD = 1 px per mm of ADD-S.
class GatesFixture : public testing::EvaluationBuilder {
 public:
  GatesFixture() {
    data.objects[1] = ObjectInfo{"bank", 0.1, MaterialClass::kTransparent, true};
    data.objects[2] = ObjectInfo{"glass", 0.2, MaterialClass::kTransparent, true};
    int im = 0;
    for (int k = 1; k <= 8; ++k) Instance(im++, 1, 0.001 * k);
    Instance(im++, 1, 0.05);
    Target(1, im, 1, 1);
    AddGt(1, im++, 0, 1);  // missing
    for (int k = 0; k < 5; ++k) Instance(im++, 2, 0.010 + 0.002 * k);
  }
  void Instance(int im_id, int obj_id, double error) {
    AddGt(1, im_id, 0, obj_id).cam_from_obj.translation = Eigen::Vector3d(0.0, 0.0, 1.0);
    Target(1, im_id, obj_id, 1);
    const int est = Estimate(1, im_id, obj_id, 1.0, im_id == 0 ? 0.3 : 0.1);
    Error(est, 0, Errors(error, error));
  }
  void WithSecondMethod() {
    // Names copied, not assigned from a literal (GCC 12 warns falsely on the latter, -Wrestrict).
    const std::string name("n");
    MethodResults second = data.methods[0];
    second.name = name;
    data.methods.push_back(second);
    const size_t count = data.errors.size();
    for (size_t i = 0; i < count; ++i) {
      ErrorRecord r = data.errors[i];
      r.method = name;
      data.errors.push_back(r);
    }
  }
};

const MetricValue& Find(const std::vector<MetricValue>& metrics, const std::string& method,
                        const std::string& object, SuiteMetric metric) {
  for (const MetricValue& v : metrics) {
    if (v.method == method && v.object == object && v.metric == metric) return v;
  }
  ADD_FAILURE() << "no " << ToString(metric) << " for " << method << " " << object;
  static const MetricValue none{};
  return none;
}
// The result refers into `metrics`: a temporary vector would leave it dangling.
const MetricValue& Find(std::vector<MetricValue>&& metrics, const std::string& method,
                        const std::string& object, SuiteMetric metric) = delete;

void ExpectSameRate(const MetricValue& v, int successes, int trials) {
  const Rate r = MakeRate(successes, trials);
  EXPECT_EQ(v.value, r.value);
  EXPECT_EQ(v.ci_low, r.ci.lo);
  EXPECT_EQ(v.ci_high, r.ci.hi);
  EXPECT_EQ(v.n, trials);
}

bool SameDouble(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

// ---- names --------------------------------------------------------------------------------------

TEST(GatesSuiteMetric, NamesRoundTripAndUnknownListsTheKnown) {
  ASSERT_EQ(AllSuiteMetrics().size(), 18u);
  for (const SuiteMetric m : AllSuiteMetrics()) EXPECT_EQ(ParseSuiteMetric(ToString(m)), m);
  EXPECT_EQ(ToString(SuiteMetric::kMeanAbsTranslationErrorFoundM),
            "mean_abs_translation_error_found_m");
  GB_EXPECT_ERROR(ParseSuiteMetric("succes_rate"), "succes_rate", "success_rate", "adds_auc",
                  "mean_image_time_s", "bop19_ar", "bop19_ar_mssd", "bop19_ar_mspd", "bop24_map",
                  "bop24_map_mssd", "bop24_map_mspd");
  EXPECT_TRUE(HigherIsBetter(SuiteMetric::kAddsAuc));
  EXPECT_FALSE(HigherIsBetter(SuiteMetric::kMeanAbsTranslationErrorM));
  EXPECT_FALSE(HigherIsBetter(SuiteMetric::kMeanImageTimeS));
  EXPECT_FALSE(IsUnitIntervalMetric(SuiteMetric::kMeanImageTimeS));
  EXPECT_TRUE(IsUnitIntervalMetric(SuiteMetric::kSuccessRate));
  // The existing metrics keep their places (older results.json files), the BOP ones follow.
  const std::vector<std::string> names = {"success_rate",
                                          "mean_abs_translation_error_m",
                                          "mean_abs_translation_error_found_m",
                                          "mean_rel_translation_error_m",
                                          "recognition_rate",
                                          "adds_accuracy",
                                          "adds_auc",
                                          "mean_image_time_s",
                                          "bop19_ar",
                                          "bop19_ar_mssd",
                                          "bop19_ar_mspd",
                                          "bop24_map",
                                          "bop24_map_mssd",
                                          "bop24_map_mspd",
                                          "adds_rotation_accuracy",
                                          "bop19_ar_vsd",
                                          "bop19_ar_mssd_mspd"};
  for (size_t i = 0; i < names.size(); ++i) EXPECT_EQ(ToString(AllSuiteMetrics()[i]), names[i]);
  for (size_t i = 8; i < names.size(); ++i) {
    EXPECT_TRUE(HigherIsBetter(AllSuiteMetrics()[i])) << names[i];
    EXPECT_TRUE(IsUnitIntervalMetric(AllSuiteMetrics()[i])) << names[i];
    EXPECT_FALSE(IsTimingMetric(AllSuiteMetrics()[i])) << names[i];
  }
  int timing = 0;
  for (const SuiteMetric m : AllSuiteMetrics()) timing += IsTimingMetric(m) ? 1 : 0;
  EXPECT_EQ(timing, 1);
  EXPECT_TRUE(IsTimingMetric(SuiteMetric::kMeanImageTimeS));
}

// ---- metrics ------------------------------------------------------------------------------------

TEST(GatesComputeSuiteMetrics, RatesAreTheScorersRatesWithWilsonIntervals) {
  GatesFixture f;
  const std::vector<MetricValue> m = ComputeSuiteMetrics(f.data);
  ExpectSameRate(Find(m, "m", "all", SuiteMetric::kSuccessRate), 13, 15);
  ExpectSameRate(Find(m, "m", "bank", SuiteMetric::kSuccessRate), 8, 10);
  ExpectSameRate(Find(m, "m", "glass", SuiteMetric::kSuccessRate), 5, 5);
  ExpectSameRate(Find(m, "m", "all", SuiteMetric::kRecognitionRate), 14, 15);
  ExpectSameRate(Find(m, "m", "bank", SuiteMetric::kRecognitionRate), 9, 10);
  ExpectSameRate(Find(m, "m", "glass", SuiteMetric::kRecognitionRate), 5, 5);
  ExpectSameRate(Find(m, "m", "all", SuiteMetric::kAddsAccuracy), 13, 15);
  ExpectSameRate(Find(m, "m", "bank", SuiteMetric::kAddsAccuracy), 8, 10);
}

TEST(GatesComputeSuiteMetrics, MeanIntervalIsNormalWithSampleDeviation) {
  GatesFixture f;
  const std::vector<MetricValue> m = ComputeSuiteMetrics(f.data);
  // Successes of bank: 1..8 mm, mean 4.5 mm, sample variance 6 mm^2.
  const MetricValue& bank = Find(m, "m", "bank", SuiteMetric::kMeanAbsTranslationErrorM);
  EXPECT_EQ(bank.n, 8);
  EXPECT_NEAR(bank.value, 0.0045, 1e-15);
  const double half = kZ * std::sqrt(6.0) * 1e-3 / std::sqrt(8.0);
  EXPECT_NEAR(bank.ci_low, 0.0045 - half, 1e-15);
  EXPECT_NEAR(bank.ci_high, 0.0045 + half, 1e-15);
  // Found: the 50 mm failure too.
  const std::vector<double> found_values = {0.001, 0.002, 0.003, 0.004, 0.005,
                                            0.006, 0.007, 0.008, 0.05};
  const MetricValue& found = Find(m, "m", "bank", SuiteMetric::kMeanAbsTranslationErrorFoundM);
  EXPECT_EQ(found.n, 9);
  const double found_mean = 0.086 / 9.0;
  EXPECT_NEAR(found.value, found_mean, 1e-15);
  double squares = 0.0;
  for (double v : found_values) squares += (v - found_mean) * (v - found_mean);
  EXPECT_NEAR(found.ci_high - found.value, kZ * std::sqrt(squares / 8.0) / 3.0, 1e-15);
  EXPECT_NEAR(found.value - found.ci_low, kZ * std::sqrt(squares / 8.0) / 3.0, 1e-15);
  // The value is the scorer's own.
  const LysenkovResult lysenkov = ScoreLysenkov(f.data, "m");
  EXPECT_EQ(Find(m, "m", "all", SuiteMetric::kMeanAbsTranslationErrorM).value,
            lysenkov.overall.mean_abs_te_successes);
  // No camera poses: the relative error is undefined, and so is its interval.
  const MetricValue& rel = Find(m, "m", "all", SuiteMetric::kMeanRelTranslationErrorM);
  EXPECT_TRUE(std::isnan(rel.value));
  EXPECT_TRUE(std::isnan(rel.ci_low) && std::isnan(rel.ci_high));
  EXPECT_EQ(rel.n, 0);
}

TEST(GatesComputeSuiteMetrics, OneValueHasNoMeanInterval) {
  GatesFixture f;
  f.data.objects[3] = ObjectInfo{"cup", 0.1, MaterialClass::kOpaque, false};
  f.Instance(20, 3, 0.004);
  const std::vector<MetricValue> m = ComputeSuiteMetrics(f.data);
  const MetricValue& cup = Find(m, "m", "cup", SuiteMetric::kMeanAbsTranslationErrorM);
  EXPECT_EQ(cup.n, 1);
  EXPECT_DOUBLE_EQ(cup.value, 0.004);
  EXPECT_TRUE(std::isnan(cup.ci_low) && std::isnan(cup.ci_high));
}

TEST(GatesComputeSuiteMetrics, AucIsTheCurvesWithADeterministicBootstrapInterval) {
  GatesFixture f;
  const std::vector<MetricValue> m = ComputeSuiteMetrics(f.data);
  const AddSResult adds = ScoreAddS(f.data, "m");
  const MetricValue& all = Find(m, "m", "all", SuiteMetric::kAddsAuc);
  EXPECT_EQ(all.value, adds.overall_curve.auc);
  EXPECT_EQ(all.n, 15);
  EXPECT_LT(all.ci_low, all.value);
  EXPECT_GT(all.ci_high, all.value);
  EXPECT_GE(all.ci_low, 0.0);
  EXPECT_LE(all.ci_high, 1.0);
  EXPECT_EQ(Find(m, "m", "glass", SuiteMetric::kAddsAuc).value, adds.per_object_curve.at(2).auc);
  const std::vector<MetricValue> m_again = ComputeSuiteMetrics(f.data);
  const MetricValue& again = Find(m_again, "m", "all", SuiteMetric::kAddsAuc);
  EXPECT_EQ(again.ci_low, all.ci_low);
  EXPECT_EQ(again.ci_high, all.ci_high);
}

// ---- BOP scores ---------------------------------------------------------------------------------

// One object "cup" (d = 0.1 m), images 0-3 with one instance each, every one a BOP19 target
// (inst_count 1) and a BOP24 target (visib_fract 1). Exact: each image's estimate is the ground
// truth. Perturbed: image 0 exact; image 1 MSSD 0.0125 m = 0.125 d (a true positive at 8 of the
// thresholds 0.05, ..., 0.50), MSPD 2.5 px (at all 10 of 5, ..., 50 px); image 2 MSSD 0.375 d (3
// of 10), MSPD 100 px (none); image 3 missing. AR_MSSD = (10 + 8 + 3 + 0) / 40 = 0.525, AR_MSPD =
// (10 + 10 + 0 + 0) / 40 = 0.5. VSD (with_vsd) the same at every tau: 0, 0.22 (a true positive at
// 6 of the thresholds 0.05, ..., 0.50), 0.48 (1 of 10): AR_VSD = (10 + 6 + 1 + 0) / 40 = 0.425 and
// BOP19 AR = (0.425 + 0.525 + 0.5) / 3; without VSD it is NaN.
class BopFixture : public testing::EvaluationBuilder {
 public:
  explicit BopFixture(bool exact, bool with_vsd = true) {
    data.objects[1] = ObjectInfo{"cup", 0.1, MaterialClass::kTransparent, true};
    const double mssd[] = {0.0, 0.0125, 0.0375};
    const double mspd_px[] = {0.0, 2.5, 100.0};
    const double vsd[] = {0.0, 0.22, 0.48};
    for (int im = 0; im < 4; ++im) {
      AddGt(1, im, 0, 1).cam_from_obj.translation = Eigen::Vector3d(0.0, 0.0, 1.0);
      Target(1, im, 1, 1);
      if (!exact && im == 3) continue;
      PoseErrors e;  // all 0: the ground truth
      if (with_vsd) e.vsd.fill(0.0);
      if (!exact) {
        e.add = e.adds = e.mssd = e.te = mssd[im];
        e.mspd_px = mspd_px[im];
        if (with_vsd) e.vsd.fill(vsd[im]);
      }
      EstimateWithError(1, im, 1, 1.0, 0, e);
    }
  }
};

constexpr SuiteMetric kBopMetrics[] = {SuiteMetric::kBop19Ar,         SuiteMetric::kBop19ArMssd,
                                       SuiteMetric::kBop19ArMspd,     SuiteMetric::kBop19ArVsd,
                                       SuiteMetric::kBop19ArMssdMspd, SuiteMetric::kBop24Map,
                                       SuiteMetric::kBop24MapMssd,    SuiteMetric::kBop24MapMspd};

bool IsBop24(SuiteMetric m) {
  return m == SuiteMetric::kBop24Map || m == SuiteMetric::kBop24MapMssd ||
         m == SuiteMetric::kBop24MapMspd;
}

TEST(GatesBopMetrics, GroundTruthAsEstimateScoresOne) {
  const BopFixture f(true);
  const std::vector<MetricValue> m = ComputeSuiteMetrics(f.data);
  for (const SuiteMetric metric : kBopMetrics) {
    for (const char* object : {"all", "cup"}) {
      const MetricValue& v = Find(m, "m", object, metric);
      EXPECT_EQ(v.value, 1.0) << ToString(metric) << " " << object;
      EXPECT_EQ(v.n, 4) << ToString(metric) << " " << object;
      if (IsBop24(metric)) {
        EXPECT_TRUE(std::isnan(v.ci_low) && std::isnan(v.ci_high)) << ToString(metric);
      } else {
        // Every instance a true positive at every threshold: every resample scores 1.
        EXPECT_EQ(v.ci_low, 1.0) << ToString(metric);
        EXPECT_EQ(v.ci_high, 1.0) << ToString(metric);
      }
    }
  }
}

TEST(GatesBopMetrics, WithoutVsdTheBop19ArIsUnknownNotTheTwoTermMean) {
  const BopFixture f(false, false);
  const std::vector<MetricValue> m = ComputeSuiteMetrics(f.data);
  for (const char* object : {"all", "cup"}) {
    for (SuiteMetric metric : {SuiteMetric::kBop19Ar, SuiteMetric::kBop19ArVsd}) {
      const MetricValue& v = Find(m, "m", object, metric);
      EXPECT_TRUE(std::isnan(v.value) && std::isnan(v.ci_low) && std::isnan(v.ci_high))
          << ToString(metric) << " " << object << " " << v.value;
      EXPECT_EQ(v.n, 4);
    }
    EXPECT_NEAR(Find(m, "m", object, SuiteMetric::kBop19ArMssdMspd).value, 0.5125, 1e-12);
  }
}

TEST(GatesBopMetrics, KnownPerturbationGivesTheHandComputedAr) {
  const BopFixture f(false);
  const std::vector<MetricValue> m = ComputeSuiteMetrics(f.data);
  for (const char* object : {"all", "cup"}) {
    const MetricValue& mssd = Find(m, "m", object, SuiteMetric::kBop19ArMssd);
    const MetricValue& mspd = Find(m, "m", object, SuiteMetric::kBop19ArMspd);
    const MetricValue& vsd = Find(m, "m", object, SuiteMetric::kBop19ArVsd);
    const MetricValue& two = Find(m, "m", object, SuiteMetric::kBop19ArMssdMspd);
    const MetricValue& ar = Find(m, "m", object, SuiteMetric::kBop19Ar);
    EXPECT_NEAR(mssd.value, 0.525, 1e-12) << object;
    EXPECT_NEAR(mspd.value, 0.5, 1e-12) << object;
    EXPECT_NEAR(vsd.value, 0.425, 1e-12) << object;
    EXPECT_NEAR(two.value, 0.5125, 1e-12) << object;
    EXPECT_EQ(two.value, 0.5 * (mssd.value + mspd.value)) << object;
    EXPECT_NEAR(ar.value, (0.425 + 0.525 + 0.5) / 3.0, 1e-12) << object;
    for (const MetricValue* v : {&mssd, &mspd, &vsd, &two, &ar}) {
      EXPECT_EQ(v->n, 4);
      EXPECT_LE(v->ci_low, v->value) << ToString(v->metric);
      EXPECT_GE(v->ci_high, v->value) << ToString(v->metric);
      EXPECT_LT(v->ci_low, v->ci_high) << ToString(v->metric);
      EXPECT_GE(v->ci_low, 0.0);
      EXPECT_LE(v->ci_high, 1.0);
    }
  }
  // The interval is a value: the same data gives it again, bit for bit.
  const std::vector<MetricValue> again = ComputeSuiteMetrics(f.data);
  for (const SuiteMetric metric : kBopMetrics) {
    const MetricValue& a = Find(m, "m", "all", metric);
    const MetricValue& b = Find(again, "m", "all", metric);
    EXPECT_TRUE(SameDouble(a.value, b.value) && SameDouble(a.ci_low, b.ci_low) &&
                SameDouble(a.ci_high, b.ci_high))
        << ToString(metric);
  }
  // BOP24: every estimate scores 1.0; below 1 for both errors, and the mean of the two.
  const MetricValue& map = Find(m, "m", "all", SuiteMetric::kBop24Map);
  const MetricValue& map_mssd = Find(m, "m", "all", SuiteMetric::kBop24MapMssd);
  const MetricValue& map_mspd = Find(m, "m", "all", SuiteMetric::kBop24MapMspd);
  EXPECT_GT(map_mssd.value, 0.0);
  EXPECT_LT(map_mssd.value, 1.0);
  EXPECT_LT(map_mspd.value, 1.0);
  EXPECT_EQ(map.value, 0.5 * (map_mssd.value + map_mspd.value));
  EXPECT_EQ(map.n, 4);
}

// The gate's numbers are the report's (Bop19Table, Bop24Table), from the same scorers.
TEST(GatesBopMetrics, EqualTheBopScorersBitForBit) {
  GatesFixture f;
  f.WithSecondMethod();
  const std::vector<MetricValue> m = ComputeSuiteMetrics(f.data);
  for (const std::string method : {"m", "n"}) {
    const Bop19Summary bop19 = ScoreBop19Summary(f.data, method);
    const Bop24Summary bop24 = ScoreBop24Summary(f.data, method);
    EXPECT_EQ(Find(m, method, "all", SuiteMetric::kBop19ArMssd).value,
              bop19.mssd.overall.average_recall);
    EXPECT_EQ(Find(m, method, "all", SuiteMetric::kBop19ArMspd).value,
              bop19.mspd.overall.average_recall);
    EXPECT_EQ(Find(m, method, "all", SuiteMetric::kBop19ArMssdMspd).value,
              0.5 * (bop19.mssd.overall.average_recall + bop19.mspd.overall.average_recall));
    // No VSD in this fixture: the BOP19 AR is unknown, its targets counted.
    EXPECT_TRUE(std::isnan(Find(m, method, "all", SuiteMetric::kBop19Ar).value));
    EXPECT_TRUE(std::isnan(bop19.Ar()));
    EXPECT_EQ(Find(m, method, "all", SuiteMetric::kBop19Ar).n, 15);
    EXPECT_EQ(Find(m, method, "all", SuiteMetric::kBop24MapMssd).value, bop24.mssd.map);
    EXPECT_EQ(Find(m, method, "all", SuiteMetric::kBop24MapMspd).value, bop24.mspd.map);
    EXPECT_EQ(Find(m, method, "all", SuiteMetric::kBop24Map).value,
              0.5 * (bop24.mssd.map + bop24.mspd.map));
    EXPECT_EQ(Find(m, method, "all", SuiteMetric::kBop24Map).n, 15);
    for (const auto& [obj_id, object] : {std::pair(1, "bank"), std::pair(2, "glass")}) {
      const RecallCurve& mssd = bop19.mssd.per_object.at(obj_id);
      const RecallCurve& mspd = bop19.mspd.per_object.at(obj_id);
      EXPECT_EQ(Find(m, method, object, SuiteMetric::kBop19ArMssd).value, mssd.average_recall);
      EXPECT_EQ(Find(m, method, object, SuiteMetric::kBop19ArMspd).value, mspd.average_recall);
      EXPECT_EQ(Find(m, method, object, SuiteMetric::kBop19ArMssdMspd).value,
                0.5 * (mssd.average_recall + mspd.average_recall));
      EXPECT_EQ(Find(m, method, object, SuiteMetric::kBop19Ar).n, mssd.target_count);
      const ObjectAp& ap_mssd = bop24.mssd.per_object.at(obj_id);
      const ObjectAp& ap_mspd = bop24.mspd.per_object.at(obj_id);
      EXPECT_EQ(Find(m, method, object, SuiteMetric::kBop24MapMssd).value, ap_mssd.mean_ap);
      EXPECT_EQ(Find(m, method, object, SuiteMetric::kBop24MapMspd).value, ap_mspd.mean_ap);
      EXPECT_EQ(Find(m, method, object, SuiteMetric::kBop24Map).value,
                0.5 * (ap_mssd.mean_ap + ap_mspd.mean_ap));
      EXPECT_EQ(Find(m, method, object, SuiteMetric::kBop24Map).n, ap_mssd.target_count);
    }
  }
  // Not a trivial value: bank's 50 mm error fails every MSSD threshold, its missing instance too.
  const double bank = Find(m, "m", "bank", SuiteMetric::kBop19ArMssd).value;
  EXPECT_GT(bank, 0.0);
  EXPECT_LE(bank, 0.8);
}

TEST(GatesBopMetrics, NothingScoredIsUndefined) {
  GatesFixture f;
  // "cup" has ground truth and an estimate but is no target: no BOP19 target (test_targets) and
  // no instance visible enough for BOP24 (visib_fract < 0.1). The BOP scores leave it out.
  f.data.objects[3] = ObjectInfo{"cup", 0.1, MaterialClass::kOpaque, false};
  f.Instance(20, 3, 0.004);
  f.data.targets.pop_back();
  f.data.gt.back().visib_fract = 0.05;
  const std::vector<MetricValue> m = ComputeSuiteMetrics(f.data);
  for (const SuiteMetric metric : kBopMetrics) {
    const MetricValue& cup = Find(m, "m", "cup", metric);
    EXPECT_TRUE(std::isnan(cup.value)) << ToString(metric);
    EXPECT_EQ(cup.n, 0);
    // The fixture has no VSD: the terms with AR_VSD are unknown for "all" too.
    const bool needs_vsd = metric == SuiteMetric::kBop19Ar || metric == SuiteMetric::kBop19ArVsd;
    EXPECT_EQ(std::isnan(Find(m, "m", "all", metric).value), needs_vsd) << ToString(metric);
  }
  // No target at all: undefined, not the toolkit's 0 (and an expectation on it fails).
  f.data.targets.clear();
  for (GtRecord& gt : f.data.gt) gt.visib_fract = 0.05;
  const std::vector<MetricValue> none = ComputeSuiteMetrics(f.data);
  for (const SuiteMetric metric : kBopMetrics) {
    const MetricValue& all = Find(none, "m", "all", metric);
    EXPECT_TRUE(std::isnan(all.value)) << ToString(metric);
    EXPECT_EQ(all.n, 0);
  }
  const ExpectationOutcome o = CheckExpectations(
      none, {Expectation{"m", SuiteMetric::kBop19Ar, false, 0.0, std::nullopt, ""}})[0];
  EXPECT_FALSE(o.passed);
  EXPECT_NE(o.summary.find("undefined"), std::string::npos) << o.summary;
}

TEST(GatesComputeSuiteMetrics, FixedOrderAndTimingOnlyWhenAsked) {
  GatesFixture f;
  f.WithSecondMethod();
  const std::vector<MetricValue> m = ComputeSuiteMetrics(f.data);
  std::vector<SuiteMetric> untimed;
  // The fixture's methods have no pose-free detections: no classification_rate.
  for (const SuiteMetric metric : AllSuiteMetrics()) {
    if (!IsTimingMetric(metric) && metric != SuiteMetric::kClassificationRate)
      untimed.push_back(metric);
  }
  const size_t metrics = untimed.size();
  ASSERT_EQ(m.size(), 2 * metrics * 3);
  for (size_t i = 0; i < m.size(); ++i) {
    EXPECT_EQ(m[i].method, i < metrics * 3 ? "m" : "n");
    const std::string expected_object[] = {"all", "bank", "glass"};
    EXPECT_EQ(m[i].object, expected_object[i % 3]);
    EXPECT_EQ(m[i].metric, untimed[(i / 3) % metrics]);
  }
  for (const MetricValue& v : m) EXPECT_FALSE(IsTimingMetric(v.metric));

  const std::vector<MetricValue> timed = ComputeSuiteMetrics(f.data, true);
  ASSERT_EQ(timed.size(), m.size() + 2);
  // In AllSuiteMetrics order: after m's 7 metrics before it, "all" only.
  const MetricValue& t = timed[7 * 3];
  EXPECT_EQ(t.method, "m");
  EXPECT_EQ(t.metric, SuiteMetric::kMeanImageTimeS);
  EXPECT_EQ(t.object, "all");
  // 14 timed images: 13 x 0.1 s and one 0.3 s (the missing image has no estimate, no time).
  EXPECT_EQ(t.n, 14);
  const double mean = 1.6 / 14.0;
  EXPECT_NEAR(t.value, mean, 1e-15);
  const double squares = 13.0 * (0.1 - mean) * (0.1 - mean) + (0.3 - mean) * (0.3 - mean);
  EXPECT_NEAR(t.ci_high - t.value, kZ * std::sqrt(squares / 13.0) / std::sqrt(14.0), 1e-15);
}

TEST(GatesComputeSuiteMetrics, SameDataGivesIdenticalJson) {
  GatesFixture f;
  f.WithSecondMethod();
  SuiteResults a{"s", "1.0", ComputeSuiteMetrics(f.data, true), {}, {}};
  SuiteResults b{"s", "1.0", ComputeSuiteMetrics(f.data, true), {}, {}};
  EXPECT_EQ(SuiteResultsJson(a), SuiteResultsJson(b));
}

// ---- expectations -------------------------------------------------------------------------------

Expectation Expect(const std::string& method, SuiteMetric metric, bool per_object,
                   std::optional<double> at_least, std::optional<double> at_most = std::nullopt) {
  return Expectation{method, metric, per_object, at_least, at_most, "suite.yaml:7"};
}

TEST(GatesExpectations, BoundIsInclusive) {
  GatesFixture f;
  const std::vector<MetricValue> m = ComputeSuiteMetrics(f.data);
  const double rate = 13.0 / 15.0;
  // glass: mean of 10..18 mm, the larger of the two objects' means.
  const double glass = Find(m, "m", "glass", SuiteMetric::kMeanAbsTranslationErrorM).value;
  EXPECT_NEAR(glass, 0.014, 1e-15);
  const std::vector<ExpectationOutcome> o = CheckExpectations(
      m, {Expect("m", SuiteMetric::kSuccessRate, false, rate),
          Expect("m", SuiteMetric::kSuccessRate, false, std::nextafter(rate, 1.0)),
          Expect("m", SuiteMetric::kMeanAbsTranslationErrorM, true, std::nullopt, glass),
          Expect("m", SuiteMetric::kMeanAbsTranslationErrorM, true, std::nullopt,
                 std::nextafter(glass, 0.0))});
  ASSERT_EQ(o.size(), 4u);
  EXPECT_TRUE(o[0].passed) << o[0].summary;
  EXPECT_EQ(o[0].summary.rfind("PASS m success_rate >= ", 0), 0u) << o[0].summary;
  EXPECT_FALSE(o[1].passed) << o[1].summary;
  EXPECT_EQ(o[1].summary.rfind("FAIL ", 0), 0u) << o[1].summary;
  EXPECT_TRUE(o[2].passed) << o[2].summary;
  EXPECT_NE(o[2].summary.find("(max 0.014 glass)"), std::string::npos) << o[2].summary;
  EXPECT_FALSE(o[3].passed) << o[3].summary;
  EXPECT_NE(o[3].summary.find(": glass "), std::string::npos) << o[3].summary;
  EXPECT_EQ(o[3].summary.find("bank"), std::string::npos) << o[3].summary;
  // Printed so that the failing value does not look equal to its bound.
  EXPECT_EQ(o[3].summary.find("0.014 > 0.014"), std::string::npos) << o[3].summary;
  for (const ExpectationOutcome& e : o) EXPECT_EQ(e.summary.find('\n'), std::string::npos);
}

TEST(GatesExpectations, PerObjectFailureNamesOnlyTheBadObject) {
  GatesFixture f;
  const std::vector<MetricValue> m = ComputeSuiteMetrics(f.data);
  const Expectation e = Expect("m", SuiteMetric::kSuccessRate, true, 0.95);
  EXPECT_EQ(Describe(e), "m success_rate >= 0.95 per object");
  const ExpectationOutcome o = CheckExpectations(m, {e})[0];
  EXPECT_FALSE(o.passed);
  ASSERT_EQ(o.checked.size(), 2u);
  EXPECT_EQ(o.checked[0].object, "bank");
  EXPECT_EQ(o.checked[1].object, "glass");
  const Rate bank = MakeRate(8, 10);
  char interval[64];
  std::snprintf(interval, sizeof(interval), "[%.6g, %.6g]", bank.ci.lo, bank.ci.hi);
  EXPECT_EQ(o.summary, "FAIL m success_rate >= 0.95 per object: bank 0.8 " + std::string(interval) +
                           " < 0.95");
  EXPECT_EQ(o.summary.find("glass"), std::string::npos);

  const ExpectationOutcome pass =
      CheckExpectations(m, {Expect("m", SuiteMetric::kSuccessRate, true, 0.8)})[0];
  EXPECT_TRUE(pass.passed);
  EXPECT_EQ(pass.summary, "PASS m success_rate >= 0.8 per object (min 0.8 bank)");
  // Overall only looks at "all".
  const ExpectationOutcome overall =
      CheckExpectations(m, {Expect("m", SuiteMetric::kSuccessRate, false, 0.8)})[0];
  ASSERT_EQ(overall.checked.size(), 1u);
  EXPECT_EQ(overall.checked[0].object, "all");
}

TEST(GatesExpectations, BopMetricsPassAndFail) {
  const BopFixture f(false);
  const std::vector<MetricValue> m = ComputeSuiteMetrics(f.data);
  const double ar = Find(m, "m", "all", SuiteMetric::kBop19Ar).value;
  const double map_mspd = Find(m, "m", "cup", SuiteMetric::kBop24MapMspd).value;
  const std::vector<ExpectationOutcome> o = CheckExpectations(
      m, {Expect("m", SuiteMetric::kBop19Ar, false, ar),
          Expect("m", SuiteMetric::kBop19Ar, false, std::nextafter(ar, 1.0)),
          Expect("m", SuiteMetric::kBop19ArMssd, true, 0.5),
          Expect("m", SuiteMetric::kBop19ArMspd, false, std::nullopt, 0.4),
          Expect("m", SuiteMetric::kBop24Map, false, 0.1, 1.0),
          Expect("m", SuiteMetric::kBop24MapMspd, true, std::nextafter(map_mspd, 1.0))});
  ASSERT_EQ(o.size(), 6u);
  EXPECT_TRUE(o[0].passed) << o[0].summary;
  EXPECT_EQ(o[0].summary.rfind("PASS m bop19_ar >= ", 0), 0u) << o[0].summary;
  EXPECT_FALSE(o[1].passed) << o[1].summary;
  EXPECT_NE(o[1].summary.find(": all 0.48333"), std::string::npos) << o[1].summary;
  EXPECT_TRUE(o[2].passed) << o[2].summary;
  EXPECT_EQ(o[2].summary, "PASS m bop19_ar_mssd >= 0.5 per object (min 0.525 cup)");
  EXPECT_FALSE(o[3].passed) << o[3].summary;
  EXPECT_NE(o[3].summary.find("0.5"), std::string::npos) << o[3].summary;
  EXPECT_NE(o[3].summary.find("> 0.4"), std::string::npos) << o[3].summary;
  EXPECT_TRUE(o[4].passed) << o[4].summary;
  EXPECT_FALSE(o[5].passed) << o[5].summary;
  EXPECT_NE(o[5].summary.find(": cup "), std::string::npos) << o[5].summary;

  const BopFixture exact(true);
  const ExpectationOutcome perfect = CheckExpectations(
      ComputeSuiteMetrics(exact.data), {Expect("m", SuiteMetric::kBop24Map, true, 1.0)})[0];
  EXPECT_TRUE(perfect.passed) << perfect.summary;
}

TEST(GatesExpectations, NanUnknownMethodMissingMetricAndNoBoundFail) {
  GatesFixture f;
  const std::vector<MetricValue> m = ComputeSuiteMetrics(f.data);  // no timing
  Expectation both = Expect("m", SuiteMetric::kAddsAuc, false, 0.0, 1.0);
  const std::vector<ExpectationOutcome> o = CheckExpectations(
      m, {Expect("m", SuiteMetric::kMeanRelTranslationErrorM, false, std::nullopt, 1.0),
          Expect("lysenkov2012", SuiteMetric::kSuccessRate, false, 0.5),
          Expect("m", SuiteMetric::kMeanImageTimeS, false, std::nullopt, 1.0),
          Expect("m", SuiteMetric::kSuccessRate, false, std::nullopt), both});
  ASSERT_EQ(o.size(), 5u);
  EXPECT_FALSE(o[0].passed);
  EXPECT_NE(o[0].summary.find("undefined"), std::string::npos) << o[0].summary;
  EXPECT_FALSE(o[1].passed);
  EXPECT_NE(o[1].summary.find("'lysenkov2012'"), std::string::npos) << o[1].summary;
  EXPECT_NE(o[1].summary.find("methods: m"), std::string::npos) << o[1].summary;
  EXPECT_TRUE(o[1].checked.empty());
  EXPECT_FALSE(o[2].passed);
  EXPECT_NE(o[2].summary.find("mean_image_time_s"), std::string::npos) << o[2].summary;
  EXPECT_FALSE(o[3].passed);
  EXPECT_EQ(Describe(o[3].expectation), "m success_rate (no bound)");
  EXPECT_TRUE(o[4].passed) << o[4].summary;
  EXPECT_EQ(Describe(both), "m adds_auc >= 0 and <= 1");
}

// ---- baseline -----------------------------------------------------------------------------------

MetricValue Value(const std::string& object, SuiteMetric metric, double value, double lo,
                  double hi) {
  return MetricValue{"m", object, metric, value, lo, hi, 10};
}

TEST(GatesCompareToBaseline, RegressionOnlyOutsideTheIntervalInTheWorseDirection) {
  const SuiteMetric rate = SuiteMetric::kSuccessRate;             // higher is better
  const SuiteMetric te = SuiteMetric::kMeanAbsTranslationErrorM;  // lower is better
  const std::vector<MetricValue> baseline = {
      Value("a", rate, 0.9, 0.8, 0.95),   Value("b", rate, 0.9, 0.8, 0.95),
      Value("c", rate, 0.9, 0.8, 0.95),   Value("a", te, 0.01, 0.008, 0.012),
      Value("b", te, 0.01, 0.008, 0.012), Value("c", te, 0.01, 0.008, 0.012)};
  const std::vector<MetricValue> current = {
      Value("a", rate, 0.81, 0, 1), Value("b", rate, 0.79, 0, 1), Value("c", rate, 0.99, 0, 1),
      Value("a", te, 0.0119, 0, 1), Value("b", te, 0.0121, 0, 1), Value("c", te, 0.001, 0, 1)};
  const std::vector<BaselineComparison> c = CompareToBaseline(baseline, current);
  ASSERT_EQ(c.size(), 6u);
  const bool expected[] = {false, true, false, false, true, false};
  for (size_t i = 0; i < c.size(); ++i) {
    EXPECT_EQ(c[i].regressed, expected[i]) << c[i].summary;
    EXPECT_EQ(c[i].current.object, current[i].object);
    EXPECT_EQ(c[i].summary.rfind(expected[i] ? "REGRESSED " : "OK ", 0), 0u) << c[i].summary;
  }
  EXPECT_NE(c[1].summary.find("m success_rate b"), std::string::npos) << c[1].summary;
}

TEST(GatesCompareToBaseline, WithoutIntervalAnyWorseningBeyondRelativeTolerance) {
  const SuiteMetric rate = SuiteMetric::kSuccessRate;
  const SuiteMetric te = SuiteMetric::kMeanAbsTranslationErrorM;
  const std::vector<MetricValue> baseline = {
      Value("a", rate, 0.5, kNaN, kNaN), Value("b", rate, 0.5, kNaN, kNaN),
      Value("a", te, 0.5, kNaN, kNaN),   Value("b", te, 0.5, kNaN, kNaN),
      Value("c", te, 0.5, 0.4, 0.6),     Value("d", te, kNaN, kNaN, kNaN)};
  const std::vector<MetricValue> current = {
      Value("a", rate, 0.5 - 1e-12, 0, 1), Value("b", rate, 0.4999, 0, 1),
      Value("a", te, 0.5 + 1e-12, 0, 1),   Value("b", te, 0.5001, 0, 1),
      Value("c", te, kNaN, kNaN, kNaN),    Value("d", te, 3.0, 0, 1)};
  const std::vector<BaselineComparison> c = CompareToBaseline(baseline, current);
  ASSERT_EQ(c.size(), 6u);
  EXPECT_FALSE(c[0].regressed) << c[0].summary;
  EXPECT_TRUE(c[1].regressed) << c[1].summary;
  EXPECT_FALSE(c[2].regressed) << c[2].summary;
  EXPECT_TRUE(c[3].regressed) << c[3].summary;
  EXPECT_TRUE(c[4].regressed) << c[4].summary;   // became undefined
  EXPECT_FALSE(c[5].regressed) << c[5].summary;  // nothing to regress from
}

TEST(GatesCompareToBaseline, MissingEntriesAndTimingAreLeftOut) {
  const std::vector<MetricValue> baseline = {
      Value("only_baseline", SuiteMetric::kSuccessRate, 0.9, 0.8, 0.95),
      Value("all", SuiteMetric::kMeanImageTimeS, 0.1, 0.09, 0.11),
      Value("all", SuiteMetric::kAddsAuc, 0.9, 0.8, 0.95)};
  const std::vector<MetricValue> current = {
      Value("all", SuiteMetric::kMeanImageTimeS, 9.0, 8.0, 10.0),
      Value("only_current", SuiteMetric::kSuccessRate, 0.0, 0.0, 0.1),
      Value("all", SuiteMetric::kAddsAuc, 0.0, 0.0, 0.1)};
  const std::vector<BaselineComparison> c = CompareToBaseline(baseline, current);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].current.metric, SuiteMetric::kAddsAuc);
  EXPECT_TRUE(c[0].regressed);
}

// A value on (or rounded just outside) its own interval's edge: 0 successes of 150 against the
// same.
TEST(GatesCompareToBaseline, AValueAtItsIntervalsEdgeDoesNotRegressAgainstItself) {
  MetricValue zero{"m", "all", SuiteMetric::kSuccessRate, 0.0, 1e-18, 0.025, 150};
  MetricValue full{"m", "all", SuiteMetric::kMeanAbsTranslationErrorM, 0.01, 0.0, 0.01 - 1e-18, 9};
  const std::vector<BaselineComparison> c = CompareToBaseline({zero, full}, {zero, full});
  ASSERT_EQ(c.size(), 2u);
  EXPECT_FALSE(c[0].regressed) << c[0].summary;
  EXPECT_FALSE(c[1].regressed) << c[1].summary;
  zero.value = -1e-12;  // worse than the baseline's value and its interval
  EXPECT_TRUE(CompareToBaseline({c[0].baseline}, {zero})[0].regressed);
}

TEST(GatesCompareToBaseline, BopMetricsRegressAndNot) {
  const BopFixture exact_fixture(true), perturbed_fixture(false);
  const std::vector<MetricValue> exact = ComputeSuiteMetrics(exact_fixture.data);
  const std::vector<MetricValue> perturbed = ComputeSuiteMetrics(perturbed_fixture.data);
  const auto bop_comparisons = [](const std::vector<BaselineComparison>& all) {
    std::vector<BaselineComparison> bop;
    for (const BaselineComparison& c : all) {
      for (const SuiteMetric metric : kBopMetrics) {
        if (c.current.metric == metric) bop.push_back(c);
      }
    }
    return bop;
  };
  // Worse than the baseline: below its interval (BOP19: [1, 1]) or, without one (BOP24), worse
  // at all.
  const std::vector<BaselineComparison> worse =
      bop_comparisons(CompareToBaseline(exact, perturbed));
  ASSERT_EQ(worse.size(), 16u);  // 8 metrics, "all" and "cup"
  for (const BaselineComparison& c : worse) {
    EXPECT_TRUE(c.regressed) << c.summary;
    EXPECT_NE(c.summary.find(" below baseline 1"), std::string::npos) << c.summary;
  }
  // Better, or the same: no regression.
  for (const BaselineComparison& c : bop_comparisons(CompareToBaseline(perturbed, exact))) {
    EXPECT_FALSE(c.regressed) << c.summary;
  }
  const std::vector<BaselineComparison> same =
      bop_comparisons(CompareToBaseline(perturbed, perturbed));
  ASSERT_EQ(same.size(), 16u);
  for (const BaselineComparison& c : same) EXPECT_FALSE(c.regressed) << c.summary;
  // Within the baseline's bootstrap interval: no regression.
  std::vector<MetricValue> slightly = perturbed;
  for (MetricValue& v : slightly) {
    if (v.metric == SuiteMetric::kBop19Ar) v.value = 0.5 * (v.value + v.ci_low);
  }
  for (const BaselineComparison& c : bop_comparisons(CompareToBaseline(perturbed, slightly))) {
    EXPECT_FALSE(c.regressed) << c.summary;
  }
}

TEST(GatesCompareToBaseline, ARunNeverRegressesAgainstItself) {
  GatesFixture f;
  const std::vector<MetricValue> m = ComputeSuiteMetrics(f.data, true);
  const std::vector<BaselineComparison> c = CompareToBaseline(m, m);
  EXPECT_EQ(c.size(), m.size() - 1);  // timing left out
  for (const BaselineComparison& comparison : c) EXPECT_FALSE(comparison.regressed);
  SuiteResults results{"s", "v", m, {}, c};
  EXPECT_TRUE(results.Passed());
  results.baseline[0].regressed = true;
  EXPECT_FALSE(results.Passed());
}

// ---- results.json -------------------------------------------------------------------------------

TEST(GatesResultsJson, MetricsRoundTripExactlyWithNanAsNull) {
  GatesFixture f;
  SuiteResults results;
  results.suite = "smoke";
  results.version = "0.1.0";
  results.metrics = ComputeSuiteMetrics(f.data, true);
  results.metrics.push_back(MetricValue{"m", "odd", SuiteMetric::kAddsAuc, 0.1 + 0.2, 1.0 / 3.0,
                                        std::nextafter(1.0, 0.0), 3});
  results.expectations =
      CheckExpectations(results.metrics, {Expect("m", SuiteMetric::kSuccessRate, true, 0.95)});
  results.baseline = CompareToBaseline(results.metrics, results.metrics);
  const std::string json = SuiteResultsJson(results);
  EXPECT_NE(json.find("\"value\": null"), std::string::npos);
  EXPECT_NE(json.find("\"passed\": false"), std::string::npos);
  EXPECT_NE(json.find("\"where\": \"suite.yaml:7\""), std::string::npos);
  EXPECT_NE(json.find("\"baseline\": ["), std::string::npos);

  const ScratchDir dir("gates");
  WriteText(dir / "results.json", json);
  const std::vector<MetricValue> back = ReadSuiteMetrics(dir / "results.json");
  ASSERT_EQ(back.size(), results.metrics.size());
  int nan_values = 0, bop_values = 0;
  for (size_t i = 0; i < back.size(); ++i) {
    const MetricValue& a = results.metrics[i];
    const MetricValue& b = back[i];
    EXPECT_EQ(a.method, b.method);
    EXPECT_EQ(a.object, b.object);
    EXPECT_EQ(a.metric, b.metric);
    EXPECT_TRUE(SameDouble(a.value, b.value)) << i << ": " << a.value << " vs " << b.value;
    EXPECT_TRUE(SameDouble(a.ci_low, b.ci_low)) << i;
    EXPECT_TRUE(SameDouble(a.ci_high, b.ci_high)) << i;
    EXPECT_EQ(a.n, b.n);
    nan_values += std::isnan(b.value) ? 1 : 0;
    bop_values += a.metric == SuiteMetric::kBop19Ar || a.metric == SuiteMetric::kBop24Map;
  }
  EXPECT_GT(nan_values, 0);
  EXPECT_EQ(bop_values, 6);  // bop19_ar and bop24_map for all, bank, glass
}

TEST(GatesResultsJson, BaselineSectionOnlyWhenCompared) {
  GatesFixture f;
  const SuiteResults results{"s", "v", ComputeSuiteMetrics(f.data), {}, {}};
  const std::string json = SuiteResultsJson(results);
  EXPECT_EQ(json.find("\"baseline\""), std::string::npos);
  EXPECT_NE(json.find("\"passed\": true"), std::string::npos);
}

// A results.json written before the BOP metrics existed: it reads, and only what it has is
// compared.
TEST(GatesReadSuiteMetrics, OlderFileWithoutBopMetricsStillServesAsBaseline) {
  const ScratchDir dir("gates-old");
  WriteText(dir / "results.json", R"({
  "suite": "s",
  "glassbench_version": "0.1.0",
  "metrics": [
    {"method": "m", "object": "all", "metric": "success_rate", "value": 0.8, "ci": [0.6, 0.9], "n": 15},
    {"method": "m", "object": "bank", "metric": "adds_auc", "value": 0.5, "ci": [0.4, 0.6], "n": 10}
  ],
  "expectations": [],
  "passed": true
}
)");
  const std::vector<MetricValue> old = ReadSuiteMetrics(dir / "results.json");
  ASSERT_EQ(old.size(), 2u);
  GatesFixture f;
  const std::vector<BaselineComparison> c = CompareToBaseline(old, ComputeSuiteMetrics(f.data));
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].current.metric, SuiteMetric::kSuccessRate);
  EXPECT_EQ(c[1].current.metric, SuiteMetric::kAddsAuc);
}

TEST(GatesReadSuiteMetrics, MalformedFilesNameTheFileAndEntry) {
  const ScratchDir dir("gates-bad");
  const auto write = [&](const std::string& name, const std::string& content) {
    WriteText(dir / name, content);
    return dir / name;
  };
  const std::string good_entry =
      R"({"method": "m", "object": "all", "metric": "success_rate", "value": 0.5, "ci": [0.1, 0.9], "n": 4})";
  EXPECT_EQ(ReadSuiteMetrics(write("good.json", "{\"metrics\": [" + good_entry + "]}")).size(), 1u);

  const auto path = write("not_json.json", "{\"metrics\": [");
  GB_EXPECT_ERROR(ReadSuiteMetrics(path), path.string(), "not valid JSON");
  const auto no_metrics = write("no_metrics.json", R"({"suite": "s"})");
  GB_EXPECT_ERROR(ReadSuiteMetrics(no_metrics), no_metrics.string(), "'metrics'");
  const auto not_array = write("not_array.json", R"({"metrics": {}})");
  GB_EXPECT_ERROR(ReadSuiteMetrics(not_array), not_array.string(), "'metrics'");
  std::string unknown_entry = good_entry;
  unknown_entry.replace(unknown_entry.find("success_rate"), 12, "sucess_rate");
  const auto unknown =
      write("unknown.json", "{\"metrics\": [" + good_entry + ", " + unknown_entry + "]}");
  GB_EXPECT_ERROR(ReadSuiteMetrics(unknown), unknown.string(), "metrics[1]", "sucess_rate",
                  "success_rate");
  const auto missing_n = write(
      "missing_n.json",
      R"({"metrics": [{"method": "m", "object": "all", "metric": "adds_auc", "value": 0.5, "ci": [0.1, 0.9]}]})");
  GB_EXPECT_ERROR(ReadSuiteMetrics(missing_n), missing_n.string(), "metrics[0]", "'n'");
  const auto string_value = write(
      "string_value.json",
      R"({"metrics": [{"method": "m", "object": "all", "metric": "adds_auc", "value": "0.5", "ci": [0.1, 0.9], "n": 2}]})");
  GB_EXPECT_ERROR(ReadSuiteMetrics(string_value), string_value.string(), "metrics[0]", "'value'");
  const auto short_ci = write(
      "short_ci.json",
      R"({"metrics": [{"method": "m", "object": "all", "metric": "adds_auc", "value": 0.5, "ci": [0.1], "n": 2}]})");
  GB_EXPECT_ERROR(ReadSuiteMetrics(short_ci), short_ci.string(), "metrics[0]", "'ci'");
  const auto entry_not_object = write("entry.json", R"({"metrics": [3]})");
  GB_EXPECT_ERROR(ReadSuiteMetrics(entry_not_object), entry_not_object.string(), "metrics[0]");
  const auto absent = dir / "absent.json";
  GB_EXPECT_ERROR(ReadSuiteMetrics(absent), absent.string());
}

// ---- JUnit --------------------------------------------------------------------------------------

size_t Count(const std::string& text, const std::string& part) {
  size_t count = 0;
  for (size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) ++count;
  return count;
}

TEST(GatesJUnitXml, CountsFailuresAndEscapesNames) {
  GatesFixture f;
  SuiteResults results;
  results.suite = "glass<&suite";
  results.version = "v";
  results.metrics = ComputeSuiteMetrics(f.data);
  for (MetricValue& v : results.metrics) v.method = "m<1>&\"q'";
  const std::string method = "m<1>&\"q'";
  results.expectations =
      CheckExpectations(results.metrics, {Expect(method, SuiteMetric::kSuccessRate, true, 0.95),
                                          Expect(method, SuiteMetric::kSuccessRate, false, 0.5),
                                          Expect("nobody", SuiteMetric::kAddsAuc, false, 0.5)});
  std::vector<MetricValue> worse = results.metrics;
  worse[0].value = 0.0;  // success_rate all regressed
  results.baseline = CompareToBaseline({results.metrics[0], results.metrics[1]}, worse);
  ASSERT_EQ(results.baseline.size(), 2u);
  const std::string xml = JUnitXml(results, 12.3456);

  EXPECT_EQ(xml.rfind("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n", 0), 0u);
  EXPECT_EQ(Count(xml, "<testsuite "), 1u);
  EXPECT_NE(xml.find("<testsuite name=\"glass&lt;&amp;suite\" tests=\"5\" failures=\"3\" "
                     "time=\"12.346\""),
            std::string::npos)
      << xml;
  EXPECT_EQ(Count(xml, "time=\"12.346\""), 2u);  // <testsuites> and <testsuite>
  EXPECT_EQ(Count(xml, "time=\"0\""), 5u);       // every testcase
  EXPECT_EQ(Count(xml, "<testcase "), 5u);
  EXPECT_EQ(Count(xml, "<failure "), 3u);
  EXPECT_EQ(Count(xml, "classname=\"glass&lt;&amp;suite.expectations\""), 3u);
  EXPECT_EQ(Count(xml, "classname=\"glass&lt;&amp;suite.baseline\""), 2u);
  EXPECT_NE(xml.find("name=\"m&lt;1&gt;&amp;&quot;q&apos; success_rate &gt;= 0.95 per object\""),
            std::string::npos)
      << xml;
  // No raw special character survives outside the markup itself.
  EXPECT_EQ(xml.find("glass<"), std::string::npos);
  EXPECT_EQ(xml.find("m<1"), std::string::npos);
  EXPECT_EQ(xml.find("&\""), std::string::npos);
  EXPECT_EQ(xml.find("&s"), std::string::npos);
  // The failure body says where the expectation was written.
  EXPECT_NE(xml.find("at suite.yaml:7</failure>"), std::string::npos) << xml;
}

}  // namespace
}  // namespace glassbench::reports

// ---- papers/003's classification per scene selection
// ---------------------------------------------

namespace glassbench::reports {
namespace {

// papers/003's grid in miniature, no camera poses (the axis distance is the camera frame's):
//  - scene 1, cube (opaque) at cell (0, 1): 10 images, detections on the axis, 9 labelled opaque
//    and 1 transparent: 9/10;
//  - scene 2, bottle (transparent) at (0, 1): 4 images, a transparent detection 0.15 m from the
//    axis (beyond 0.10 m: a failure) in 3, on the axis in 1: 1/4;
//  - scene 3, cube at (0, 0): 5 images, opaque on the axis: 5/5; with one pose estimate per image
//    (te 1 mm) of which the last carries a label.
// Method "m" has these detections; "p" the same estimates and none.
class CellsFixture : public testing::EvaluationBuilder {
 public:
  CellsFixture() {
    data.objects[1] = ObjectInfo{"cube", 0.05, MaterialClass::kOpaque, false};
    data.objects[2] = ObjectInfo{"bottle", 0.08, MaterialClass::kTransparent, true};
    for (int im = 0; im < 10; ++im) Image(1, im, 1, "0", "1", im < 9 ? "opaque" : "transparent");
    for (int im = 0; im < 4; ++im) Image(2, im, 2, "0", "1", "transparent", im == 0 ? 0.0 : 0.15);
    for (int im = 0; im < 5; ++im) {
      Image(3, im, 1, "0", "0", "opaque");
      Error(Estimate(3, im, 1, 1.0), 0, Errors(0.001, 0.001));
    }
    data.methods[0].labels[4] = MaterialClass::kOpaque;
    MethodResults p = data.methods[0];
    p.name = std::string("p");
    p.detections.clear();
    data.methods.push_back(p);
    const size_t count = data.errors.size();
    for (size_t i = 0; i < count; ++i) {
      ErrorRecord r = data.errors[i];
      r.method = std::string("p");
      data.errors.push_back(r);
    }
  }
  void Image(int scene, int im, int obj, const std::string& row, const std::string& col,
             const std::string& label, double off_axis_m = 0.0) {
    GtRecord& g = AddGt(scene, im, 0, obj);
    g.cam_from_obj.translation = Eigen::Vector3d(0.0, 0.0, 1.0);
    g.factors = {{"object", data.objects[obj].name}, {"grid_row", row}, {"grid_col", col}};
    Target(scene, im, obj, 1);
    datasets::Detection d;
    d.scene_id = scene;
    d.im_id = im;
    d.label = label;
    d.position_in_cam = Eigen::Vector3d(off_axis_m, 0.0, 1.0);
    data.methods[0].detections.push_back(d);
  }
};

Expectation Cell(const std::map<std::string, std::string>& factors, double at_least,
                 bool per_object = false) {
  Expectation e;
  e.method = "m";
  e.metric = SuiteMetric::kClassificationRate;
  e.per_object = per_object;
  e.at_least = at_least;
  e.factors = factors;
  return e;
}

TEST(GatesClassification, RateIsTheNearestDetectionsClassPerObjectOnlyWithDetections) {
  CellsFixture f;
  const std::vector<MetricValue> m = ComputeSuiteMetrics(f.data);
  ExpectSameRate(Find(m, "m", "all", SuiteMetric::kClassificationRate), 15, 19);
  ExpectSameRate(Find(m, "m", "cube", SuiteMetric::kClassificationRate), 14, 15);
  ExpectSameRate(Find(m, "m", "bottle", SuiteMetric::kClassificationRate), 1, 4);
  // "p" has no detections: no classification value (not a rate of 0).
  for (const MetricValue& v : m)
    EXPECT_FALSE(v.method == "p" && v.metric == SuiteMetric::kClassificationRate) << v.object;
  EXPECT_EQ(ParseSuiteMetric("classification_rate"), SuiteMetric::kClassificationRate);
  EXPECT_TRUE(HigherIsBetter(SuiteMetric::kClassificationRate));
  EXPECT_TRUE(IsUnitIntervalMetric(SuiteMetric::kClassificationRate));
}

TEST(GatesSelectScenes, KeepsTheMatchingScenesAndRenumbersTheirEstimatesAndDetections) {
  CellsFixture f;
  EXPECT_EQ(SelectScenes(f.data, {}).gt.size(), f.data.gt.size());
  const EvaluationData part = SelectScenes(f.data, {{"grid_col", "0"}});
  ASSERT_EQ(part.gt.size(), 5u);
  for (const GtRecord& g : part.gt) EXPECT_EQ(g.scene_id, 3);
  EXPECT_EQ(part.targets.size(), 5u);
  ASSERT_EQ(part.methods.size(), 2u);
  EXPECT_EQ(part.methods[0].estimates.size(), 5u);
  ASSERT_EQ(part.methods[0].detections.size(), 5u);
  for (const datasets::Detection& d : part.methods[0].detections) EXPECT_EQ(d.scene_id, 3);
  // Estimates 0-4 were 0-4 already (scene 3 holds every estimate); the label stays on its estimate.
  EXPECT_EQ(part.methods[0].labels.size(), 1u);
  EXPECT_TRUE(part.methods[0].labels.contains(4));
  ASSERT_EQ(part.errors.size(), 10u);
  for (const ErrorRecord& e : part.errors) EXPECT_LT(e.est_id, 5);
  // Scene 1 has no estimates: nothing of them is left, the detections are renumbered from 0.
  const EvaluationData cell = SelectScenes(f.data, {{"object", "cube"}, {"grid_col", "1"}});
  ASSERT_EQ(cell.gt.size(), 10u);
  EXPECT_TRUE(cell.methods[0].estimates.empty());
  EXPECT_TRUE(cell.errors.empty());
  EXPECT_EQ(cell.methods[0].detections.size(), 10u);
  // An unknown factor or value selects nothing.
  EXPECT_TRUE(SelectScenes(f.data, {{"grid_col", "7"}}).gt.empty());
  EXPECT_TRUE(SelectScenes(f.data, {{"colour", "1"}}).gt.empty());
}

TEST(GatesSelectScenes, AnExpectationGatesOneCellOfOneObject) {
  CellsFixture f;
  const std::vector<MetricValue> all = ComputeSuiteMetrics(f.data);
  const std::vector<ExpectationOutcome> o = CheckExpectations(
      f.data, all,
      {Cell({{"object", "cube"}, {"grid_row", "0"}, {"grid_col", "1"}}, 0.9),   // 9/10: holds
       Cell({{"object", "cube"}, {"grid_row", "0"}, {"grid_col", "1"}}, 0.91),  // 9/10 < 0.91
       Cell({{"grid_row", "0"}, {"grid_col", "1"}}, 0.5, true),  // the bottle's 1/4 fails
       Cell({{"grid_col", "0"}}, 1.0, true),                     // the cube's 5/5 only
       Cell({{"grid_col", "2"}}, 0.0),                           // no scene: fails
       Cell({}, 0.75)});                                         // unfiltered: 15/19 holds
  ASSERT_EQ(o.size(), 6u);
  EXPECT_TRUE(o[0].passed) << o[0].summary;
  EXPECT_EQ(o[0].summary,
            "PASS m classification_rate >= 0.9 where grid_col=1, grid_row=0, object=cube (0.9 "
            "[0.59585, 0.982124])");
  ASSERT_EQ(o[0].checked.size(), 1u);
  ExpectSameRate(o[0].checked[0], 9, 10);
  EXPECT_FALSE(o[1].passed);
  EXPECT_NE(o[1].summary.find("all 0.9"), std::string::npos) << o[1].summary;
  EXPECT_FALSE(o[2].passed);
  EXPECT_NE(o[2].summary.find("bottle 0.25"), std::string::npos) << o[2].summary;
  EXPECT_EQ(o[2].summary.find("cube"), std::string::npos) << o[2].summary;
  EXPECT_TRUE(o[3].passed) << o[3].summary;
  ASSERT_EQ(o[3].checked.size(), 1u);
  EXPECT_EQ(o[3].checked[0].object, "cube");
  ExpectSameRate(o[3].checked[0], 5, 5);
  EXPECT_FALSE(o[4].passed);
  EXPECT_NE(o[4].summary.find("no ground truth"), std::string::npos) << o[4].summary;
  EXPECT_TRUE(o[5].passed) << o[5].summary;
  // A method without detections: said, not a rate of 0.
  Expectation p = Cell({{"grid_col", "0"}}, 0.0);
  p.method = "p";
  const ExpectationOutcome q = CheckExpectations(f.data, all, {p})[0];
  EXPECT_FALSE(q.passed);
  EXPECT_NE(q.summary.find("pose-free detections"), std::string::npos) << q.summary;
}

}  // namespace
}  // namespace glassbench::reports
