#include "glassbench/reports/criteria.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "evaluation_builder.h"
#include "glassbench/datasets/error.h"
#include "glassbench/datasets/rigid.h"
#include "glassbench/reports/evaluation.h"
#include "glassbench/reports/tables.h"

namespace glassbench::reports {
namespace {

using datasets::MaterialClass;

constexpr double kInf = std::numeric_limits<double>::infinity();

PoseErrors Te(double te, double adds = 0.0) {
  PoseErrors e;
  e.te = te;
  e.adds = adds;
  e.add = e.mssd = adds;
  return e;
}

// An EvaluationData built by hand: one method "m"; objects 1 "bank" (transparent, d = 0.1 m) and 2
// "glass" (opaque, d = 0.2 m).
class Fixture : public testing::EvaluationBuilder {
 public:
  Fixture() {
    data.objects[1] = ObjectInfo{"bank", 0.1, MaterialClass::kTransparent, true};
    data.objects[2] = ObjectInfo{"glass", 0.2, MaterialClass::kOpaque, true};
  }
  GtRecord& Gt(int scene_id, int im_id, int gt_id, int obj_id,
               const Eigen::Vector3d& t = Eigen::Vector3d(0.0, 0.0, 1.0)) {
    GtRecord& g = AddGt(scene_id, im_id, gt_id, obj_id);
    g.cam_from_obj.translation = t;
    return g;
  }
};

// ---- rates --------------------------------------------------------------------------------------

TEST(Wilson95, KnownValues) {
  const Interval a = Wilson95(8, 10);
  EXPECT_NEAR(a.lo, 0.4902, 1e-4);
  EXPECT_NEAR(a.hi, 0.9433, 1e-4);
  const Interval none = Wilson95(0, 10);
  EXPECT_NEAR(none.lo, 0.0, 1e-12);
  EXPECT_NEAR(none.hi, 0.2775, 1e-4);
  const Interval all = Wilson95(10, 10);
  EXPECT_NEAR(all.lo, 0.7225, 1e-4);
  EXPECT_NEAR(all.hi, 1.0, 1e-12);
  const Interval half = Wilson95(50, 100);
  EXPECT_NEAR(half.lo, 0.4038, 1e-4);
  EXPECT_NEAR(half.hi, 0.5962, 1e-4);
  const Interval empty = Wilson95(0, 0);
  EXPECT_EQ(empty.lo, 0.0);
  EXPECT_EQ(empty.hi, 1.0);
}

// The bounds at no and at every success are exactly 0 and 1 (analytically they are; the formula
// rounds to ~1e-18 for some n, e.g. 0 of 150, which made a run regress against itself).
TEST(Wilson95, EndsAreExact) {
  for (int n : {1, 7, 10, 150, 1000, 12345}) {
    SCOPED_TRACE(n);
    EXPECT_EQ(Wilson95(0, n).lo, 0.0);
    EXPECT_EQ(Wilson95(n, n).hi, 1.0);
    EXPECT_GT(Wilson95(1, n).lo, 0.0);
    if (n > 1) {
      EXPECT_LT(Wilson95(n - 1, n).hi, 1.0);
    }
  }
}

TEST(MakeRate, ValueAndInterval) {
  const Rate r = MakeRate(8, 10);
  EXPECT_DOUBLE_EQ(r.value, 0.8);
  EXPECT_NEAR(r.ci.lo, 0.4902, 1e-4);
  EXPECT_TRUE(std::isnan(MakeRate(0, 0).value));
}

// ---- association --------------------------------------------------------------------------------

TEST(AssociateInstances, SeveralInstancesAreMatchedOneToOneByTe) {
  Fixture f;
  f.Gt(1, 0, 0, 1);
  f.Gt(1, 0, 1, 1);
  const int e0 = f.Estimate(1, 0, 1, 0.9);
  f.Error(e0, 0, Te(0.3));
  f.Error(e0, 1, Te(0.01));
  const int e1 = f.Estimate(1, 0, 1, 0.8);
  f.Error(e1, 0, Te(0.02));
  f.Error(e1, 1, Te(0.4));
  const int e2 = f.Estimate(1, 0, 1, 0.1);  // third of two: never assigned
  f.Error(e2, 0, Te(0.0));
  f.Error(e2, 1, Te(0.0));
  const std::vector<InstanceOutcome> o = AssociateInstances(f.data, "m");
  ASSERT_EQ(o.size(), 2u);
  ASSERT_TRUE(o[0].estimate && o[1].estimate);
  EXPECT_EQ(o[0].estimate->est_id, e1);
  EXPECT_EQ(o[1].estimate->est_id, e0);
  EXPECT_DOUBLE_EQ(o[1].estimate->errors.te, 0.01);
  EXPECT_EQ(o[0].object_name, "bank");
  EXPECT_DOUBLE_EQ(o[0].diameter, 0.1);
}

TEST(AssociateInstances, FarEstimateIsAssignedNotMissing) {
  Fixture f;
  f.Gt(1, 0, 0, 1);
  f.EstimateWithError(1, 0, 1, 0.5, 0, Te(5.0, kInf));  // pre-filtered ADD-S
  AssociationOptions options;
  options.assign_by = ErrorKind::kAddS;
  const std::vector<InstanceOutcome> o = AssociateInstances(f.data, "m", options);
  ASSERT_EQ(o.size(), 1u);
  EXPECT_TRUE(o[0].estimate.has_value());
}

// ---- papers/000 Fig. 8 --------------------------------------------------------------------------

TEST(ScoreLysenkov, SuccessRateAndMeanAbsoluteError) {
  Fixture f;
  for (int im = 0; im < 4; ++im) f.Gt(1, im, 0, 1);
  f.EstimateWithError(1, 0, 1, 1.0, 0, Te(0.005));
  f.EstimateWithError(1, 1, 1, 1.0, 0, Te(0.015));
  f.EstimateWithError(1, 2, 1, 1.0, 0, Te(0.03));
  // image 3: missing, a failure
  const LysenkovResult r = ScoreLysenkov(f.data, "m");
  EXPECT_EQ(r.overall.success.successes, 2);
  EXPECT_EQ(r.overall.success.trials, 4);
  EXPECT_EQ(r.overall.found, 3);
  EXPECT_NEAR(r.overall.mean_abs_te_successes, 0.01, 1e-12);
  EXPECT_NEAR(r.overall.mean_abs_te_found, 0.05 / 3.0, 1e-12);
  // No camera poses: every image is its own placement, the relative error is undefined (not 0).
  EXPECT_TRUE(std::isnan(r.overall.mean_rel_te_found));
  EXPECT_EQ(r.overall.relative_defined, 0);
  for (double rel : r.relative_te) EXPECT_TRUE(std::isnan(rel));
  EXPECT_EQ(r.per_object.at(1).success.successes, 2);
  EXPECT_FALSE(r.instances[2].success);
  EXPECT_FALSE(r.instances[3].success);
}

TEST(ScoreLysenkov, RelativeErrorUsesTheMeanEstimateOfThePlacementInWorld) {
  Fixture f;
  const Eigen::Vector3d object_in_world(0.5, 0.0, 1.0);
  const Eigen::Vector3d bias(0.004, 0.0, 0.0);  // a systematic ground-truth error
  const std::vector<Eigen::Vector3d> noise = {
      {0.0, 0.0, 0.003}, {0.0, 0.0, -0.003}, {0.0, 0.0, 0.0}};
  for (int im = 0; im < 3; ++im) {
    const datasets::Rigid3d world_from_cam(
        datasets::AxisAngle(Eigen::Vector3d::UnitZ(), im * std::numbers::pi / 2.0),
        Eigen::Vector3d(0.1 * im, 0.2, 0.0));
    const datasets::Rigid3d cam_from_world = world_from_cam.Inverse();
    GtRecord& gt = f.Gt(1, im, 0, 1, cam_from_world * object_in_world);
    gt.world_from_cam = world_from_cam;
    const Eigen::Vector3d est_in_world = object_in_world + bias + noise[im];
    const int e = f.Estimate(1, im, 1, 1.0, -1.0, cam_from_world * est_in_world);
    f.Error(e, 0, Te((bias + noise[im]).norm()));
  }
  const LysenkovResult r = ScoreLysenkov(f.data, "m");
  ASSERT_EQ(r.relative_te.size(), 3u);
  EXPECT_NEAR(r.relative_te[0], 0.003, 1e-12);
  EXPECT_NEAR(r.relative_te[1], 0.003, 1e-12);
  EXPECT_NEAR(r.relative_te[2], 0.0, 1e-12);
  EXPECT_NEAR(r.overall.mean_rel_te_found, 0.002, 1e-12);
  EXPECT_NEAR(r.overall.mean_rel_te_successes, 0.002, 1e-12);
  EXPECT_NEAR(r.overall.mean_abs_te_found, (0.005 + 0.005 + 0.004) / 3.0, 1e-12);
  EXPECT_EQ(r.overall.relative_defined, 3);
}

// ---- papers/000 Fig. 9 --------------------------------------------------------------------------

TEST(ScoreObjectConfusion, HighestScoreOfTheImagePredicts) {
  Fixture f;
  f.Gt(1, 0, 0, 1);
  f.EstimateWithError(1, 0, 1, 0.9, 0, Te(0.0));
  f.EstimateWithError(1, 0, 2, 0.5, -1, Te(kInf));
  f.Gt(1, 1, 0, 1);
  f.EstimateWithError(1, 1, 2, 0.8, -1, Te(kInf));  // first in file order at the tied score
  f.EstimateWithError(1, 1, 1, 0.8, 0, Te(0.0));
  f.Gt(1, 2, 0, 2);
  f.EstimateWithError(1, 2, 2, 0.7, 0, Te(0.0));
  f.Gt(1, 3, 0, 2);  // no estimate: "none"
  const ObjectConfusion c = ScoreObjectConfusion(f.data, "m");
  EXPECT_EQ(c.obj_ids, (std::vector<int>{1, 2}));
  EXPECT_EQ(c.matrix.row_labels, (std::vector<std::string>{"bank", "glass"}));
  EXPECT_EQ(c.matrix.col_labels, (std::vector<std::string>{"bank", "glass", "none"}));
  EXPECT_EQ(c.matrix.counts, (std::vector<std::vector<int>>{{1, 1, 0}, {0, 1, 1}}));
  EXPECT_DOUBLE_EQ(c.matrix.normalized[0][0], 0.5);
  EXPECT_DOUBLE_EQ(c.matrix.normalized[1][2], 0.5);
  ASSERT_EQ(c.instances.size(), 4u);
  EXPECT_TRUE(c.instances[0].success);
  EXPECT_FALSE(c.instances[1].success);
}

TEST(ScoreMaterialConfusion, CountsAndPaper001AccuracyMiss) {
  Fixture f;
  MaterialLabels labels;
  // Transparent object 1: recognised, taken for opaque, missing.
  f.Gt(1, 0, 0, 1);
  labels[f.EstimateWithError(1, 0, 1, 1.0, 0, Te(0.0))] = MaterialClass::kTransparent;
  f.Gt(1, 1, 0, 1);
  labels[f.EstimateWithError(1, 1, 1, 1.0, 0, Te(0.0))] = MaterialClass::kOpaque;
  f.Gt(1, 2, 0, 1);
  // Opaque object 2: taken for transparent (a miss), recognised, estimate without label.
  f.Gt(1, 3, 0, 2);
  labels[f.EstimateWithError(1, 3, 2, 1.0, 0, Te(0.0))] = MaterialClass::kTransparent;
  f.Gt(1, 4, 0, 2);
  labels[f.EstimateWithError(1, 4, 2, 1.0, 0, Te(0.0))] = MaterialClass::kOpaque;
  f.Gt(1, 5, 0, 2);
  f.EstimateWithError(1, 5, 2, 1.0, 0, Te(0.0));
  const MaterialConfusion c = ScoreMaterialConfusion(f.data, "m", labels);
  EXPECT_EQ(c.matrix.row_labels,
            (std::vector<std::string>{"opaque", "transparent", "partly_transparent"}));
  EXPECT_EQ(c.matrix.col_labels.back(), "none");
  EXPECT_EQ(c.matrix.counts,
            (std::vector<std::vector<int>>{{1, 1, 0, 1}, {1, 1, 0, 1}, {0, 0, 0, 0}}));
  EXPECT_TRUE(std::isnan(c.matrix.normalized[2][0]));
  const TransparencyRecognition t = ScoreTransparencyRecognition(c);
  EXPECT_EQ(t.accuracy.successes, 1);
  EXPECT_EQ(t.accuracy.trials, 3);
  EXPECT_EQ(t.miss.successes, 1);
  EXPECT_EQ(t.miss.trials, 3);
}

// ---- papers/002 ---------------------------------------------------------------------------------

TEST(MakeAccuracyCurve, StepCurveArea) {
  // Every error 0.05 m: accuracy 0 up to 0.050 (strict), 1 from 0.051. Trapezoids: half a step at
  // [0.050, 0.051], then 49 full steps: (0.0005 + 0.049) / 0.1 = 0.495.
  const AccuracyCurve c = MakeAccuracyCurve({0.05, 0.05, 0.05});
  ASSERT_EQ(c.thresholds.size(), 101u);
  EXPECT_DOUBLE_EQ(c.thresholds.back(), 0.1);
  EXPECT_EQ(c.accuracy[50], 0.0);
  EXPECT_EQ(c.accuracy[51], 1.0);
  EXPECT_NEAR(c.auc, 0.495, 1e-12);
  // A missing estimate halves every accuracy.
  EXPECT_NEAR(MakeAccuracyCurve({0.05, kInf}).auc, 0.2475, 1e-12);
  EXPECT_NEAR(MakeAccuracyCurve({0.0}).auc, 0.995, 1e-12);
  EXPECT_TRUE(std::isnan(MakeAccuracyCurve({}).auc));
}

TEST(ScoreAddS, AccuracyAtTenPercentOfTheDiameter) {
  Fixture f;  // object 2: d = 0.2 m, correct below 0.02 m
  for (int im = 0; im < 5; ++im) f.Gt(1, im, 0, 2);
  f.EstimateWithError(1, 0, 2, 1.0, 0, Te(0.0, 0.0105));
  f.EstimateWithError(1, 1, 2, 1.0, 0, Te(0.0, 0.0195));
  f.EstimateWithError(1, 2, 2, 1.0, 0, Te(0.0, 0.0205));  // above 0.1 d
  f.EstimateWithError(1, 3, 2, 1.0, 0, Te(0.5, kInf));    // te >= d pre-filter
  // image 4: missing
  const AddSResult r = ScoreAddS(f.data, "m");
  EXPECT_EQ(r.overall.successes, 2);
  EXPECT_EQ(r.overall.trials, 5);
  EXPECT_EQ(r.per_object.at(2).successes, 2);
  const AccuracyCurve& c = r.overall_curve;
  EXPECT_EQ(c.instances, 5);
  EXPECT_DOUBLE_EQ(c.accuracy[100], 0.6);  // three of five below 0.1 m
  // Steps of 1/5 between the thresholds 0.010 and 0.011, 0.019 and 0.020, 0.020 and 0.021: each
  // adds 0.2 x (half a step + the full steps after it).
  const double area = 0.2 * (0.0895 + 0.0805 + 0.0795);
  EXPECT_NEAR(c.auc, area / 0.1, 1e-9);
}

// ---- papers/004 Table I -------------------------------------------------------------------------

TEST(ScoreDetection, CorrectWrongMissingAndFitness) {
  Fixture f;  // object 1: d = 0.1 m, correct below 0.01 m
  for (int im = 0; im < 4; ++im) f.Gt(1, im, 0, 1);
  const int a = f.EstimateWithError(1, 0, 1, 1.0, 0, Te(0.0, 0.005));
  const int b = f.EstimateWithError(1, 1, 1, 1.0, 0, Te(0.0, 0.002));
  const int c = f.EstimateWithError(1, 2, 1, 1.0, 0, Te(0.0, 0.05));
  const std::map<int, double> fitness = {{a, 4.0}, {b, 2.0}, {c, 9.0}};
  const DetectionResult r = ScoreDetection(f.data, "m", fitness);
  EXPECT_EQ(r.overall.instances, 4);
  EXPECT_EQ(r.overall.correct, 2);
  EXPECT_EQ(r.overall.wrong, 1);
  EXPECT_EQ(r.overall.missing, 1);
  EXPECT_DOUBLE_EQ(r.overall.mean_fitness_mm, 3.0);
  EXPECT_EQ(r.per_object.at(1).correct, 2);
  EXPECT_TRUE(std::isnan(ScoreDetection(f.data, "m").overall.mean_fitness_mm));
  DetectionOptions options;
  options.absolute_threshold = 0.001;
  const DetectionResult strict = ScoreDetection(f.data, "m", {}, options);
  EXPECT_EQ(strict.overall.correct, 0);
  EXPECT_EQ(strict.overall.wrong, 3);
}

// ---- timing -------------------------------------------------------------------------------------

TEST(ScoreTiming, PerImagePerInstanceAndStages) {
  Fixture f;
  for (int k = 0; k < 3; ++k) f.Estimate(1, 0, 1, 1.0, 0.6);  // 3 estimates, 0.2 s each
  f.Estimate(1, 1, 1, 1.0, 0.1);
  f.Estimate(1, 2, 1, 1.0, 0.2);
  f.Estimate(1, 2, 2, 1.0, 0.2);   // 0.1 s each
  f.Estimate(1, 3, 1, 1.0, -1.0);  // unknown
  const TimingSummary t = ScoreTiming(f.data, "m", {{"segmentation", {0.1, 0.3, -1.0, 0.2, 0.6}}});
  EXPECT_EQ(t.per_image.count, 3);
  EXPECT_NEAR(t.per_image.mean_s, 0.3, 1e-12);
  EXPECT_NEAR(t.per_image.median_s, 0.2, 1e-12);
  EXPECT_EQ(t.per_instance.count, 6);
  // Per estimate {0.2, 0.2, 0.2, 0.1, 0.1, 0.1}: mean = total time / estimates (the mean of the
  // per-image ratios would be 0.133).
  EXPECT_NEAR(t.per_instance.mean_s, 0.9 / 6.0, 1e-12);
  EXPECT_NEAR(t.per_instance.median_s, 0.15, 1e-12);
  const TimeStats& s = t.per_stage.at("segmentation");
  EXPECT_EQ(s.count, 4);
  EXPECT_NEAR(s.median_s, 0.25, 1e-12);
  EXPECT_NEAR(s.max_s, 0.6, 1e-12);
}

// ---- aggregation --------------------------------------------------------------------------------

TEST(NaturalLess, NumbersByValueThenWords) {
  EXPECT_TRUE(NaturalLess("2", "10"));
  EXPECT_FALSE(NaturalLess("10", "2"));
  EXPECT_TRUE(NaturalLess("0.50-0.75 m", "0.75-1.00 m"));
  EXPECT_TRUE(NaturalLess("9", "clutter"));
  EXPECT_TRUE(NaturalLess("clutter", "uniform"));
}

TEST(FactorValue, BuiltInsAndSceneFactors) {
  InstanceOutcome o;
  o.method = "m";
  o.object_name = "bank";
  o.gt.scene_id = 3;
  o.gt.cam_from_obj.translation = Eigen::Vector3d(0.0, 0.6, 0.8);  // |t| = 1.0 m
  o.gt.factors["background"] = "clutter";
  EXPECT_EQ(FactorValue(o, "object"), "bank");
  EXPECT_EQ(FactorValue(o, "method"), "m");
  EXPECT_EQ(FactorValue(o, "scene"), "3");
  EXPECT_EQ(FactorValue(o, "distance"), "1.00-1.25 m");
  FactorOptions options;
  options.distance_edges_m = {0.5, 0.9};
  EXPECT_EQ(FactorValue(o, "distance", options), "0.90-inf m");
  o.gt.cam_from_obj.translation = Eigen::Vector3d(0.0, 0.0, 0.3);
  EXPECT_EQ(FactorValue(o, "distance", options), "0.00-0.50 m");
  EXPECT_EQ(FactorValue(o, "background"), "clutter");
  EXPECT_EQ(FactorValue(o, "lighting"), "(unset)");
}

TEST(SuccessRateBy, GroupsInNaturalOrder) {
  std::vector<JudgedInstance> instances;
  const auto add = [&](const std::string& grid_row, bool success) {
    JudgedInstance j;
    j.outcome.method = "m";
    j.outcome.gt.factors["grid_row"] = grid_row;
    j.success = success;
    instances.push_back(j);
  };
  add("10", true);
  add("2", true);
  add("2", false);
  add("10", true);
  const std::vector<FactorRate> rates = SuccessRateBy(instances, "grid_row");
  ASSERT_EQ(rates.size(), 2u);
  EXPECT_EQ(rates[0].value, "2");
  EXPECT_DOUBLE_EQ(rates[0].rate.value, 0.5);
  EXPECT_EQ(rates[1].value, "10");
  EXPECT_EQ(rates[1].rate.successes, 2);
  const auto groups = GroupBy(instances, [](const JudgedInstance& j) { return j.outcome.method; });
  ASSERT_EQ(groups.size(), 1u);
  EXPECT_EQ(groups[0].items.size(), 4u);
}

// ---- tables (built from the criteria above) -----------------------------------------------------

TEST(PoseAccuracyTable, RowsPerObjectWithUnitsAndPublishedColumn) {
  Fixture f;
  for (int im = 0; im < 2; ++im) f.Gt(1, im, 0, 1);
  f.Gt(1, 2, 0, 2);
  f.EstimateWithError(1, 0, 1, 1.0, 0, Te(0.004));
  f.EstimateWithError(1, 1, 1, 1.0, 0, Te(0.03));
  f.EstimateWithError(1, 2, 2, 1.0, 0, Te(0.01));
  Table t = PoseAccuracyTable({ScoreLysenkov(f.data, "m")}, f.data.objects);
  ASSERT_EQ(t.columns.size(), 9u);
  EXPECT_EQ(t.columns[4], "success rate (te < 2 cm)");
  EXPECT_EQ(t.columns[5], "mean abs te, successes (cm)");
  ASSERT_EQ(t.rows.size(), 4u);  // bank, glass, all, mean
  EXPECT_EQ(t.rows[0][1].text, "bank");
  EXPECT_DOUBLE_EQ(*t.rows[0][4].value, 0.5);
  ASSERT_TRUE(t.rows[0][4].interval.has_value());
  EXPECT_DOUBLE_EQ(*t.rows[0][5].value, 0.4);    // 0.004 m in cm
  EXPECT_FALSE(t.rows[0][7].value.has_value());  // relative error undefined: a missing cell
  EXPECT_EQ(t.rows[2][1].text, "all");
  EXPECT_NEAR(*t.rows[2][4].value, 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(*t.rows[3][4].value, 0.75, 1e-12);  // mean of 0.5 and 1.0
  AppendPublishedColumn(t, "success rate, Lysenkov 2012", {{"bank", 0.99}});
  ASSERT_EQ(t.columns.size(), 10u);
  EXPECT_TRUE(t.rows[0][9].published);
  EXPECT_DOUBLE_EQ(*t.rows[0][9].value, 0.99);
  EXPECT_FALSE(t.rows[1][9].value.has_value());
  EXPECT_THROW(AppendPublishedColumn(t, "x", {}, "no such column"), Error);
}

TEST(GridSuccessHeatmap, ThreeByThreeGrid) {
  std::vector<JudgedInstance> instances;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      for (int k = 0; k < 4; ++k) {
        if (r == 2 && c == 2) continue;  // no data
        JudgedInstance j;
        j.outcome.method = "m";
        j.outcome.gt.factors["grid_row"] = std::to_string(r);
        j.outcome.gt.factors["grid_col"] = std::to_string(c);
        j.success = k < r + c;  // success rate (r + c) / 4
        instances.push_back(j);
      }
    }
  }
  const Heatmap h = GridSuccessHeatmap(instances, "grid", "Success per cell");
  EXPECT_EQ(h.row_labels, (std::vector<std::string>{"0", "1", "2"}));
  EXPECT_EQ(h.col_labels, (std::vector<std::string>{"0", "1", "2"}));
  ASSERT_EQ(h.values.size(), 9u);
  EXPECT_DOUBLE_EQ(h.values[0], 0.0);
  EXPECT_DOUBLE_EQ(h.values[5], 0.75);  // row 1, col 2
  EXPECT_TRUE(std::isnan(h.values[8]));
}

TEST(ObjectFactorTable, OneRowPerMethodAndObjectOneColumnPerValue) {
  // papers/000 Fig. 12's layout: objects x background. Object 1: 3/4 on uniform, 1/4 on
  // painting; object 2 only on uniform, 2/2.
  std::vector<JudgedInstance> instances;
  const auto add = [&](int obj_id, const std::string& name, const std::string& background,
                       bool success) {
    JudgedInstance j;
    j.outcome.method = "m";
    j.outcome.gt.obj_id = obj_id;
    j.outcome.object_name = name;
    j.outcome.gt.factors["background"] = background;
    j.success = success;
    instances.push_back(j);
  };
  for (int k = 0; k < 4; ++k) add(1, "bank", "uniform", k < 3);
  for (int k = 0; k < 4; ++k) add(1, "bank", "painting", k < 1);
  for (int k = 0; k < 2; ++k) add(2, "glass", "uniform", true);
  const Table t = ObjectFactorTable(instances, "background", {}, "id", "title");
  EXPECT_EQ(t.columns, (std::vector<std::string>{"method", "object", "background = painting",
                                                 "background = uniform", "all"}));
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[0][1].text, "bank");
  EXPECT_DOUBLE_EQ(*t.rows[0][2].value, 0.25);
  EXPECT_DOUBLE_EQ(*t.rows[0][3].value, 0.75);
  EXPECT_DOUBLE_EQ(*t.rows[0][4].value, 0.5);
  EXPECT_EQ(t.rows[0][3].interval->lo, MakeRate(3, 4).ci.lo);
  EXPECT_EQ(t.rows[1][1].text, "glass");
  EXPECT_FALSE(t.rows[1][2].value.has_value());  // no glass on the painting: an empty cell
  EXPECT_DOUBLE_EQ(*t.rows[1][3].value, 1.0);
}

TEST(ConfusionHeatmap, CountsAndNormalised) {
  ConfusionMatrix m;
  m.row_labels = {"a", "b"};
  m.col_labels = {"a", "b", "none"};
  m.counts = {{3, 1, 0}, {0, 0, 0}};
  m.normalized = {{0.75, 0.25, 0.0}, {std::nan(""), std::nan(""), std::nan("")}};
  const Heatmap counts = ConfusionHeatmap(m, ConfusionValues::kCounts, "c", "counts");
  EXPECT_EQ(counts.values, (std::vector<double>{3, 1, 0, 0, 0, 0}));
  EXPECT_EQ(counts.decimals, 0);
  const Heatmap norm = ConfusionHeatmap(m, ConfusionValues::kRowNormalized, "n", "normalised");
  EXPECT_DOUBLE_EQ(norm.values[0], 0.75);
  EXPECT_TRUE(std::isnan(norm.values[3]));
  EXPECT_EQ(norm.v_max, 1.0);
}

TEST(AccuracyThresholdPlot, OneSeriesPerMethodNamedWithAuc) {
  Fixture f;
  f.Gt(1, 0, 0, 1);
  f.Gt(1, 1, 0, 1);  // missing
  f.EstimateWithError(1, 0, 1, 1.0, 0, Te(0.0, 0.0255));
  const LinePlot p = AccuracyThresholdPlot({ScoreAddS(f.data, "m")});
  ASSERT_EQ(p.series.size(), 1u);
  EXPECT_EQ(p.series[0].name, "m (AUC 0.37)");  // 0.5 x (0.0005 + 0.074) / 0.1 = 0.3725
  EXPECT_EQ(p.series[0].x.size(), 101u);
}

TEST(DetectionTable, CountsPerObject) {
  Fixture f;
  f.Gt(1, 0, 0, 1);
  f.Gt(1, 1, 0, 1);
  f.EstimateWithError(1, 0, 1, 1.0, 0, Te(0.0, 0.001));
  const Table t = DetectionTable({ScoreDetection(f.data, "m")}, f.data.objects);
  ASSERT_EQ(t.rows.size(), 2u);  // bank, all
  EXPECT_EQ(t.columns[3], "correct pose");
  EXPECT_DOUBLE_EQ(*t.rows[0][3].value, 1.0);
  EXPECT_DOUBLE_EQ(*t.rows[0][5].value, 1.0);    // missing
  EXPECT_FALSE(t.rows[0][7].value.has_value());  // no fitness given
}

}  // namespace
}  // namespace glassbench::reports
