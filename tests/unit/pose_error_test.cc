#include "glassbench/reports/pose_error.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "glassbench/datasets/error.h"
#include "test_support.h"

namespace glassbench::reports {
namespace {

using datasets::AxisAngle;
using datasets::ObjectModel;

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

ObjectModel PointModel(std::vector<Eigen::Vector3d> points, double diameter) {
  ObjectModel model;
  model.id = 1;
  model.name = "points";
  model.eval_points_in_obj = std::move(points);
  model.diameter = diameter;
  return model;
}

// The two points (+-0.1, 0, 0): diameter 0.2 m.
ObjectModel Bar() { return PointModel({{0.1, 0.0, 0.0}, {-0.1, 0.0, 0.0}}, 0.2); }

CameraIntrinsics SimpleK() {
  CameraIntrinsics k;
  k.fx = k.fy = 100.0;
  k.cx = k.cy = 0.0;
  k.width = 640;
  k.height = 480;
  return k;
}

CameraIntrinsics RealisticK() {
  CameraIntrinsics k;
  k.fx = 572.4;
  k.fy = 573.6;
  k.cx = 325.3;
  k.cy = 242.0;
  k.width = 640;
  k.height = 480;
  return k;
}

Rigid3d InFront(const Eigen::Matrix3d& r = Eigen::Matrix3d::Identity()) {
  return Rigid3d(r, Eigen::Vector3d(0.0, 0.0, 1.0));
}

Eigen::Vector3d RandomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  return Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
}

Eigen::Matrix3d RandomRotation(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> angle(0.0, kPi);
  return AxisAngle(RandomUnit(rng), angle(rng));
}

// A random cloud of an irregular blob, about 0.1 m across.
std::vector<Eigen::Vector3d> RandomCloud(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < n; ++i) {
    points.emplace_back(0.04 * normal(rng), 0.02 * normal(rng) + 0.01,
                        0.03 * std::abs(normal(rng)));
  }
  return points;
}

double BruteForceDiameter(const std::vector<Eigen::Vector3d>& points) {
  double best = 0.0;
  for (const auto& a : points) {
    for (const auto& b : points) best = std::max(best, (a - b).norm());
  }
  return best;
}

// Rings of a closed cylinder (radius 0.04, height 0.1, axis z through the origin) with `per_ring`
// points each, starting at angle 0.
ObjectModel Cylinder(int per_ring, int rings) {
  std::vector<Eigen::Vector3d> points;
  for (int r = 0; r < rings; ++r) {
    const double z = -0.05 + 0.1 * r / (rings - 1);
    for (int i = 0; i < per_ring; ++i) {
      const double phi = 2.0 * kPi * i / per_ring;
      points.emplace_back(0.04 * std::cos(phi), 0.04 * std::sin(phi), z);
    }
  }
  ObjectModel model = PointModel(points, std::hypot(0.08, 0.1));
  model.symmetry.continuous.push_back(datasets::ContinuousSymmetry{});
  return model;
}

// ---- naive references: bop_toolkit_lib/pose_error.py, literally
// --------------------------------------
double NaiveAdd(const std::vector<Eigen::Vector3d>& m, const Rigid3d& est, const Rigid3d& gt) {
  double sum = 0.0;
  for (const auto& x : m) sum += ((est * x) - (gt * x)).norm();
  return sum / static_cast<double>(m.size());
}

double NaiveAddS(const std::vector<Eigen::Vector3d>& m, const Rigid3d& est, const Rigid3d& gt) {
  double sum = 0.0;
  for (const auto& x : m) {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& y : m) best = std::min(best, ((gt * x) - (est * y)).norm());
    sum += best;
  }
  return sum / static_cast<double>(m.size());
}

double NaiveMssd(const std::vector<Eigen::Vector3d>& m, const std::vector<Rigid3d>& syms,
                 const Rigid3d& est, const Rigid3d& gt) {
  double best = std::numeric_limits<double>::infinity();
  for (const Rigid3d& s : syms) {
    double worst = 0.0;
    for (const auto& x : m) worst = std::max(worst, ((est * x) - (gt * (s * x))).norm());
    best = std::min(best, worst);
  }
  return best;
}

double NaiveMspd(const std::vector<Eigen::Vector3d>& m, const std::vector<Rigid3d>& syms,
                 const CameraIntrinsics& k, const Rigid3d& est, const Rigid3d& gt) {
  double best = std::numeric_limits<double>::infinity();
  for (const Rigid3d& s : syms) {
    double worst = 0.0;
    for (const auto& x : m)
      worst = std::max(worst, (k.Project(est * x) - k.Project(gt * (s * x))).norm());
    best = std::min(best, worst);
  }
  return best;
}

void ExpectRelNear(double actual, double expected, double rel = 1e-12, double abs = 1e-15) {
  EXPECT_LE(std::abs(actual - expected), rel * std::abs(expected) + abs)
      << "actual " << actual << " expected " << expected;
}

// ---- ErrorModel
// -----------------------------------------------------------------------------------------

TEST(ErrorModel, TakesEvalPointsSymmetriesAndDiameter) {
  ObjectModel model = Cylinder(36, 3);
  model.id = 7;
  model.mesh.vertices = {{1.0, 2.0, 3.0}};  // not used: eval points exist
  const ErrorModel em(model);
  EXPECT_EQ(em.obj_id(), 7);
  EXPECT_DOUBLE_EQ(em.diameter(), model.diameter);
  EXPECT_EQ(em.points().size(), 108u);
  EXPECT_EQ(em.symmetries().size(), 315u);  // ceil(pi / 0.01), the identity first
  EXPECT_EQ(em.symmetries()[0].rotation, Eigen::Matrix3d::Identity());
  EXPECT_EQ(em.up_axis(), Eigen::Vector3d::UnitZ());
}

TEST(ErrorModel, FallsBackToMeshVertices) {
  ObjectModel model = PointModel({}, 1.0);
  model.mesh.vertices = {{0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}};
  const ErrorModel em(model);
  EXPECT_EQ(em.points(), model.mesh.vertices);
  EXPECT_EQ(em.symmetries().size(), 1u);
}

TEST(ErrorModel, RejectsEmptyModelsAndBadOptions) {
  GB_EXPECT_ERROR(ErrorModel(PointModel({}, 1.0)), "no eval points");
  GB_EXPECT_ERROR(ErrorModel(Bar(), ErrorModelOptions{.symmetry_step = 0.0}), "symmetry_step",
                  "positive");
}

TEST(ErrorModel, NearestDistanceIsExact) {
  const std::vector<Eigen::Vector3d> cloud = RandomCloud(400, 3);
  const ErrorModel em(PointModel(cloud, BruteForceDiameter(cloud)));
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal(0.0, 1.0);
  // Near the surface (grid cells), inside the margin, and far away (the k-d tree).
  for (const double spread : {0.002, 0.01, 0.05, 1.0}) {
    for (int i = 0; i < 200; ++i) {
      const Eigen::Vector3d q =
          cloud[i] + spread * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
      double best = std::numeric_limits<double>::infinity();
      for (const auto& p : cloud) best = std::min(best, (q - p).norm());
      EXPECT_DOUBLE_EQ(em.NearestDistance(q), best) << "spread " << spread << " query " << i;
    }
  }
}

TEST(ErrorModel, SurvivesMove) {
  ErrorModel a(Bar());
  ErrorModel b(std::move(a));
  ErrorModel c(PointModel({{0.0, 0.0, 0.0}}, 1.0));
  c = std::move(b);
  EXPECT_DOUBLE_EQ(c.NearestDistance({0.1, 0.0, 0.5}), 0.5);
  EXPECT_DOUBLE_EQ(AddS(c, InFront(), InFront()), 0.0);
}

// ---- hand-computed values
// -------------------------------------------------------------------------------

TEST(PoseErrors, TranslationOffsetHandComputed) {
  const ErrorModel em(Bar());
  const Rigid3d gt = InFront();
  Rigid3d est = gt;
  est.translation.x() += 0.01;
  EXPECT_NEAR(Add(em, est, gt), 0.01, 1e-15);
  EXPECT_NEAR(AddS(em, est, gt), 0.01, 1e-15);
  EXPECT_NEAR(Mssd(em, est, gt), 0.01, 1e-15);
  // (0.1, 0, 1) -> (10, 0) px; (0.11, 0, 1) -> (11, 0) px.
  EXPECT_NEAR(Mspd(em, SimpleK(), est, gt), 1.0, 1e-12);
  EXPECT_NEAR(TranslationError(est, gt), 0.01, 1e-15);
  EXPECT_DOUBLE_EQ(RotationErrorDeg(est, gt), 0.0);
  EXPECT_DOUBLE_EQ(UpAxisAngleDeg(Eigen::Vector3d::UnitZ(), est, gt), 0.0);
}

// papers/002's rotation-only ADD-S (t^ := t-): blind to a translation error, equal to ADD-S of the
// estimate's rotation at the true translation, and not prefiltered by te >= d.
TEST(PoseErrors, RotationOnlyAddSIgnoresTheTranslation) {
  const ErrorModel em(Bar());
  const Rigid3d gt = InFront();
  Rigid3d est = InFront(AxisAngle(Eigen::Vector3d::UnitY(), 0.3));
  est.translation.x() += 5.0;  // far beyond the diameter: ADD-S is prefiltered to +inf
  const PoseErrors e = ComputePoseErrors(em, SimpleK(), est, gt);
  EXPECT_TRUE(std::isinf(e.adds));
  Rigid3d rotated = est;
  rotated.translation = gt.translation;
  EXPECT_DOUBLE_EQ(e.adds_rotation, AddS(em, rotated, gt));
  EXPECT_GT(e.adds_rotation, 0.0);
  Rigid3d shifted = gt;
  shifted.translation.z() += 0.05;
  EXPECT_DOUBLE_EQ(ComputePoseErrors(em, SimpleK(), shifted, gt).adds_rotation, 0.0);
}

TEST(PoseErrors, HalfTurnSwapsThePoints) {
  const ErrorModel em(Bar());
  const Rigid3d gt = InFront();
  const Rigid3d est = InFront(AxisAngle(Eigen::Vector3d::UnitZ(), kPi));
  EXPECT_NEAR(Add(em, est, gt), 0.2, 1e-15);  // each point moves to the other
  EXPECT_NEAR(AddS(em, est, gt), 0.0, 1e-15);
  EXPECT_NEAR(Mssd(em, est, gt), 0.2, 1e-15);
  EXPECT_NEAR(Mspd(em, SimpleK(), est, gt), 20.0, 1e-12);
  EXPECT_NEAR(RotationErrorDeg(est, gt), 180.0, 1e-12);
  EXPECT_NEAR(UpAxisAngleDeg(Eigen::Vector3d::UnitZ(), est, gt), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(TranslationError(est, gt), 0.0);
}

TEST(PoseErrors, QuarterTurnHandComputed) {
  const ErrorModel em(Bar());
  const Rigid3d gt = InFront();
  const Rigid3d est = InFront(AxisAngle(Eigen::Vector3d::UnitZ(), kPi / 2));
  const double expected = 0.1 * std::sqrt(2.0);  // (0.1, 0) to (0, +-0.1)
  EXPECT_NEAR(Add(em, est, gt), expected, 1e-15);
  EXPECT_NEAR(AddS(em, est, gt), expected, 1e-15);
  EXPECT_NEAR(Mssd(em, est, gt), expected, 1e-15);
  EXPECT_NEAR(Mspd(em, SimpleK(), est, gt), 100.0 * expected, 1e-12);
  EXPECT_NEAR(RotationErrorDeg(est, gt), 90.0, 1e-12);
}

TEST(PoseErrors, TiltMovesTheUpAxis) {
  const ErrorModel em(PointModel({{0.0, 0.0, 0.1}, {0.0, 0.0, -0.1}, {0.05, 0.0, 0.0}}, 0.2));
  const Rigid3d gt = InFront();
  const Rigid3d est = InFront(AxisAngle(Eigen::Vector3d::UnitX(), 30.0 * kDeg));
  EXPECT_NEAR(RotationErrorDeg(est, gt), 30.0, 1e-10);
  EXPECT_NEAR(UpAxisAngleDeg(Eigen::Vector3d::UnitZ(), est, gt), 30.0, 1e-12);
  // A spin about the up axis leaves it where it is.
  const Rigid3d spun = InFront(AxisAngle(Eigen::Vector3d::UnitZ(), 70.0 * kDeg));
  EXPECT_NEAR(UpAxisAngleDeg(Eigen::Vector3d::UnitZ(), spun, gt), 0.0, 1e-12);
  EXPECT_NEAR(RotationErrorDeg(spun, gt), 70.0, 1e-10);
  // ADD: (0, 0, 0.1) moves to (0, -0.1 sin 30, 0.1 cos 30), (0, 0, -0.1) as far, (0.05, 0, 0) on
  // the axis stays.
  const double s = std::sin(30.0 * kDeg), c = std::cos(30.0 * kDeg);
  const double moved = (Eigen::Vector3d(0, -0.1 * s, 0.1 * c) - Eigen::Vector3d(0, 0, 0.1)).norm();
  EXPECT_NEAR(Add(em, est, gt), 2.0 * moved / 3.0, 1e-15);
}

TEST(PoseErrors, MspdHandComputedWithDepth) {
  // One point at depth 2 m: moving it 0.02 m sideways moves its image by 100 * 0.02 / 2 = 1 px.
  const ErrorModel em(PointModel({{0.0, 0.0, 0.0}}, 0.1));
  const Rigid3d gt(Eigen::Matrix3d::Identity(), {0.0, 0.0, 2.0});
  const Rigid3d est(Eigen::Matrix3d::Identity(), {0.02, 0.0, 2.0});
  EXPECT_NEAR(Mspd(em, SimpleK(), est, gt), 1.0, 1e-12);
  EXPECT_NEAR(Mssd(em, est, gt), 0.02, 1e-15);
}

TEST(ComputePoseErrors, PrefilterAtTheDiameter) {
  const ErrorModel em(Bar());
  const Rigid3d gt = InFront();
  Rigid3d est = gt;
  est.translation.x() += 0.2;  // te = d
  const PoseErrors e = ComputePoseErrors(em, SimpleK(), est, gt);
  EXPECT_EQ(e.add, kInfiniteError);
  EXPECT_EQ(e.adds, kInfiniteError);
  EXPECT_EQ(e.mssd, kInfiniteError);
  EXPECT_NEAR(e.mspd_px, 20.0, 1e-12);  // MSPD has no pre-filter in eval_calc_errors.py
  EXPECT_NEAR(e.te, 0.2, 1e-15);
  EXPECT_DOUBLE_EQ(e.re_deg, 0.0);
  EXPECT_DOUBLE_EQ(e.up_angle_deg, 0.0);

  const PoseErrors unfiltered = ComputePoseErrors(em, SimpleK(), est, gt, /*prefilter=*/false);
  EXPECT_NEAR(unfiltered.add, 0.2, 1e-15);
  EXPECT_NEAR(unfiltered.adds, 0.1, 1e-15);  // (-0.1, 0) lands on (0.1, 0): 0 and 0.2 away
  EXPECT_NEAR(unfiltered.mssd, 0.2, 1e-15);

  est.translation.x() = std::nextafter(0.2, 0.0);  // te just below d
  const PoseErrors below = ComputePoseErrors(em, SimpleK(), est, gt);
  EXPECT_TRUE(std::isfinite(below.add));
  EXPECT_TRUE(std::isfinite(below.adds));
  EXPECT_TRUE(std::isfinite(below.mssd));
}

TEST(ComputePoseErrors, MatchesTheSingleMetrics) {
  const std::vector<Eigen::Vector3d> cloud = RandomCloud(200, 5);
  ObjectModel model = PointModel(cloud, BruteForceDiameter(cloud));
  model.up_axis_in_obj = Eigen::Vector3d(0.0, 1.0, 1.0).normalized();
  const ErrorModel em(model);
  const Rigid3d gt = InFront(AxisAngle(Eigen::Vector3d::UnitY(), 0.3));
  const Rigid3d est(AxisAngle(Eigen::Vector3d(1, 2, 3).normalized(), 0.05) * gt.rotation,
                    gt.translation + Eigen::Vector3d(0.004, -0.002, 0.01));
  const PoseErrors e = ComputePoseErrors(em, RealisticK(), est, gt);
  EXPECT_EQ(e.add, Add(em, est, gt));
  EXPECT_EQ(e.adds, AddS(em, est, gt));
  EXPECT_EQ(e.mssd, Mssd(em, est, gt));
  EXPECT_EQ(e.mspd_px, Mspd(em, RealisticK(), est, gt));
  EXPECT_EQ(e.re_deg, RotationErrorDeg(est, gt));
  EXPECT_EQ(e.te, TranslationError(est, gt));
  EXPECT_EQ(e.up_angle_deg, UpAxisAngleDeg(em.up_axis(), est, gt));
}

// ---- laws
// -------------------------------------------------------------------------------------------------

TEST(PoseErrorLaws, GroundTruthAsEstimateScoresZero) {
  ObjectModel model = Cylinder(60, 4);
  const ErrorModel em(model);
  std::mt19937_64 rng(2);
  for (int i = 0; i < 10; ++i) {
    const Rigid3d gt(RandomRotation(rng), Eigen::Vector3d(0.05, -0.02, 0.8));
    const PoseErrors e = ComputePoseErrors(em, RealisticK(), gt, gt);
    EXPECT_EQ(e.add, 0.0);
    EXPECT_NEAR(e.adds, 0.0, 1e-15);  // the query R^T R x is x up to rounding
    EXPECT_EQ(e.mssd, 0.0);
    EXPECT_EQ(e.mspd_px, 0.0);
    EXPECT_NEAR(e.re_deg, 0.0,
                1e-5);  // acos near 1 turns 1 ulp into ~1e-6 degrees (as the toolkit)
    EXPECT_EQ(e.te, 0.0);
    EXPECT_EQ(e.up_angle_deg, 0.0);
  }
}

TEST(PoseErrorLaws, WorldTransformLeavesThreeDErrorsUnchanged) {
  const std::vector<Eigen::Vector3d> cloud = RandomCloud(300, 8);
  ObjectModel model = PointModel(cloud, BruteForceDiameter(cloud));
  model.symmetry.discrete.push_back(
      Rigid3d(AxisAngle(Eigen::Vector3d::UnitZ(), kPi), {0.0, 0.0, 0.0}));
  const ErrorModel em(model);
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (int i = 0; i < 20; ++i) {
    const Rigid3d gt(RandomRotation(rng),
                     Eigen::Vector3d(0.1 * uniform(rng), 0.1 * uniform(rng), 0.7));
    const Rigid3d est(
        AxisAngle(RandomUnit(rng), 0.2 * uniform(rng)) * gt.rotation,
        gt.translation + 0.02 * Eigen::Vector3d(uniform(rng), uniform(rng), uniform(rng)));
    const Rigid3d w(RandomRotation(rng), Eigen::Vector3d(uniform(rng), uniform(rng), uniform(rng)));
    const Rigid3d est_w = w * est, gt_w = w * gt;
    ExpectRelNear(Add(em, est_w, gt_w), Add(em, est, gt), 1e-9);
    ExpectRelNear(AddS(em, est_w, gt_w), AddS(em, est, gt), 1e-9);
    ExpectRelNear(Mssd(em, est_w, gt_w), Mssd(em, est, gt), 1e-9);
    EXPECT_NEAR(RotationErrorDeg(est_w, gt_w), RotationErrorDeg(est, gt), 1e-6);
    ExpectRelNear(TranslationError(est_w, gt_w), TranslationError(est, gt), 1e-9);
    EXPECT_NEAR(UpAxisAngleDeg(model.up_axis_in_obj, est_w, gt_w),
                UpAxisAngleDeg(model.up_axis_in_obj, est, gt), 1e-9);
  }
}

TEST(PoseErrorLaws, AddSAtMostAddAtMostMssdWithoutSymmetry) {
  const std::vector<Eigen::Vector3d> cloud = RandomCloud(250, 9);
  const ErrorModel em(PointModel(cloud, BruteForceDiameter(cloud)));
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (int i = 0; i < 30; ++i) {
    const Rigid3d gt(RandomRotation(rng), Eigen::Vector3d(0.0, 0.0, 0.6));
    const Rigid3d est(
        AxisAngle(RandomUnit(rng), 0.5 * uniform(rng)) * gt.rotation,
        gt.translation + 0.03 * Eigen::Vector3d(uniform(rng), uniform(rng), uniform(rng)));
    const double adds = AddS(em, est, gt), add = Add(em, est, gt), mssd = Mssd(em, est, gt);
    EXPECT_LE(adds, add);
    EXPECT_LE(add, mssd);  // S = {I}: the maximum bounds the mean
  }
}

TEST(PoseErrorLaws, ExactDiscreteSymmetryKeepsMssdAboveAddS) {
  // A point set closed under the half-turn about z (with the identity, S maps M onto M).
  std::vector<Eigen::Vector3d> cloud = RandomCloud(100, 10);
  const std::size_t n = cloud.size();
  for (std::size_t i = 0; i < n; ++i)
    cloud.emplace_back(-cloud[i].x(), -cloud[i].y(), cloud[i].z());
  ObjectModel model = PointModel(cloud, BruteForceDiameter(cloud));
  model.symmetry.discrete.push_back(
      Rigid3d(AxisAngle(Eigen::Vector3d::UnitZ(), kPi), {0.0, 0.0, 0.0}));
  const ErrorModel em(model);
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (int i = 0; i < 20; ++i) {
    const Rigid3d gt(RandomRotation(rng), Eigen::Vector3d(0.0, 0.0, 0.6));
    const Rigid3d est(
        AxisAngle(RandomUnit(rng), 0.5 * uniform(rng)) * gt.rotation,
        gt.translation + 0.03 * Eigen::Vector3d(uniform(rng), uniform(rng), uniform(rng)));
    EXPECT_LE(AddS(em, est, gt), Mssd(em, est, gt) * (1.0 + 1e-12));
  }
}

TEST(PoseErrorLaws, ContinuousSymmetryScoresSpunPosesAsEqual) {
  // 315 points per ring: a spin by a multiple of 2 pi / 315 maps M onto itself; any other spin is
  // within half a step (0.01 rad at most) of one.
  const ErrorModel em(Cylinder(315, 5));
  const Rigid3d gt = InFront(AxisAngle(Eigen::Vector3d(1, 0, 1).normalized(), 0.7));
  const double step = 2.0 * kPi / 315.0;
  for (const double angle : {40 * step, 1.234, 3.0}) {
    const Rigid3d est(gt.rotation * AxisAngle(Eigen::Vector3d::UnitZ(), angle), gt.translation);
    const double arc = 0.04 * step / 2.0 * 1.0001;  // the largest miss of the discretisation
    EXPECT_LE(Mssd(em, est, gt), arc) << angle;
    EXPECT_LE(AddS(em, est, gt), arc) << angle;
    EXPECT_LE(Mspd(em, RealisticK(), est, gt), 600.0 * arc / 0.9) << angle;  // fx ~ 573, z >= 0.9
    EXPECT_GT(Add(em, est, gt), 0.01) << angle;
    EXPECT_NEAR(UpAxisAngleDeg(Eigen::Vector3d::UnitZ(), est, gt), 0.0, 1e-10);
  }
  const Rigid3d on_grid(gt.rotation * AxisAngle(Eigen::Vector3d::UnitZ(), 40 * step),
                        gt.translation);
  EXPECT_NEAR(Mssd(em, on_grid, gt), 0.0, 1e-15);
  EXPECT_NEAR(AddS(em, on_grid, gt), 0.0, 1e-15);
  EXPECT_NEAR(Mspd(em, RealisticK(), on_grid, gt), 0.0, 1e-11);
}

TEST(PoseErrorLaws, DiscreteSymmetryScoresTheSymmetricPoseAsEqual) {
  // A box-like set with a half-turn symmetry about z.
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 3; ++j) {
      for (int k = 0; k < 4; ++k)
        points.emplace_back(-0.05 + 0.025 * i, -0.02 + 0.02 * j, 0.03 * k);
    }
  }
  ObjectModel model = PointModel(points, BruteForceDiameter(points));
  model.symmetry.discrete.push_back(
      Rigid3d(AxisAngle(Eigen::Vector3d::UnitZ(), kPi), {0.0, 0.0, 0.0}));
  const ErrorModel em(model);
  const Rigid3d gt = InFront(AxisAngle(Eigen::Vector3d(0, 1, 1).normalized(), 0.4));
  const Rigid3d est(gt.rotation * AxisAngle(Eigen::Vector3d::UnitZ(), kPi), gt.translation);
  EXPECT_NEAR(Mssd(em, est, gt), 0.0, 1e-15);
  EXPECT_NEAR(AddS(em, est, gt), 0.0, 1e-15);
  EXPECT_NEAR(Mspd(em, RealisticK(), est, gt), 0.0, 1e-11);
  EXPECT_GT(Add(em, est, gt), 0.03);
  EXPECT_NEAR(RotationErrorDeg(est, gt), 180.0, 1e-5);  // acos is ill-conditioned at -1
}

// ---- equality with the naive loops
// ------------------------------------------------------------------------

TEST(PoseErrorLaws, EqualsNaiveLoopsOnRandomModelsAndPoses) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (int trial = 0; trial < 6; ++trial) {
    const std::vector<Eigen::Vector3d> cloud = RandomCloud(150 + 50 * trial, 100 + trial);
    ObjectModel model = PointModel(cloud, BruteForceDiameter(cloud));
    if (trial % 2 == 1) {
      datasets::ContinuousSymmetry c;
      c.axis = RandomUnit(rng);
      c.offset = Eigen::Vector3d(0.01, -0.005, 0.02);
      model.symmetry.continuous.push_back(c);
    }
    if (trial % 3 == 2) {
      model.symmetry.discrete.push_back(Rigid3d(RandomRotation(rng), {0.001, 0.002, -0.003}));
    }
    const ErrorModel em(model, ErrorModelOptions{.symmetry_step = trial == 5 ? 0.05 : 0.01});
    const CameraIntrinsics k = RealisticK();
    // Close estimates (grid), a few centimetres off (margin and far cells) and far off (the k-d
    // tree).
    for (const double scale : {0.003, 0.03, 0.3}) {
      for (int i = 0; i < 4; ++i) {
        const Rigid3d gt(RandomRotation(rng),
                         Eigen::Vector3d(0.1 * uniform(rng), 0.1 * uniform(rng), 0.8));
        const Rigid3d est(
            AxisAngle(RandomUnit(rng), 10.0 * scale * uniform(rng)) * gt.rotation,
            gt.translation + scale * Eigen::Vector3d(uniform(rng), uniform(rng), uniform(rng)));
        SCOPED_TRACE(::testing::Message()
                     << "trial " << trial << " scale " << scale << " pose " << i);
        ExpectRelNear(Add(em, est, gt), NaiveAdd(cloud, est, gt));
        ExpectRelNear(AddS(em, est, gt), NaiveAddS(cloud, est, gt));
        ExpectRelNear(Mssd(em, est, gt), NaiveMssd(cloud, em.symmetries(), est, gt));
        ExpectRelNear(Mspd(em, k, est, gt), NaiveMspd(cloud, em.symmetries(), k, est, gt), 1e-12,
                      1e-12);
      }
    }
  }
}

TEST(PoseErrorLaws, AddSEqualsBruteForceOnADenseSurface) {
  // A dense cylinder surface (the benchmark's kind of model) with estimates a few millimetres off.
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 3000; ++i) {
    const double phi = 2.0 * kPi * uniform(rng);
    points.emplace_back(0.04 * std::cos(phi), 0.04 * std::sin(phi), 0.12 * (uniform(rng) - 0.5));
  }
  const ErrorModel em(PointModel(points, std::hypot(0.08, 0.12)));
  for (int i = 0; i < 5; ++i) {
    const Rigid3d gt(RandomRotation(rng), Eigen::Vector3d(0.0, 0.0, 0.8));
    const Rigid3d est(AxisAngle(RandomUnit(rng), 5.0 * kDeg * uniform(rng)) * gt.rotation,
                      gt.translation + 0.005 * uniform(rng) * RandomUnit(rng));
    ExpectRelNear(AddS(em, est, gt), NaiveAddS(points, est, gt));
  }
}

}  // namespace
}  // namespace glassbench::reports
