// teng_surface (engine/methods/teng_surface/, papers/004): the SVD + RANSAC pose from 3D key-point
// matches, the fitness of eq. 1, the kNN vote, the options and the registry rows. The
// segmentation block it uses has its own analytic tests (engine_surface_segmentation_test.cc).
#include "methods/teng_surface/surface_pose.h"

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>
#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include "glassbench/datasets/error.h"
#include "glassbench/datasets/object_library.h"
#include "glassbench/engine/point_cloud.h"
#include "glassbench/engine/registry.h"
#include "methods/teng_surface/teng_surface.h"

namespace glassbench::engine {
namespace {

using datasets::Rigid3d;

constexpr double kDeg = std::numbers::pi / 180.0;

Rigid3d KnownPose() {
  const Eigen::Matrix3d r =
      (Eigen::AngleAxisd(35 * kDeg, Eigen::Vector3d(0.3, -0.5, 0.8).normalized()))
          .toRotationMatrix();
  return Rigid3d(r, Eigen::Vector3d(0.12, -0.05, 0.93));
}

// Points spread over a 20 x 15 x 6 cm box volume (object frame), seeded.
std::vector<Eigen::Vector3d> ObjectPoints(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> x(-0.1, 0.1), y(-0.075, 0.075), z(-0.03, 0.03);
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < n; ++i) p.emplace_back(x(rng), y(rng), z(rng));
  return p;
}

double RotationErrorDeg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return std::acos(std::clamp(((a.transpose() * b).trace() - 1.0) / 2.0, -1.0, 1.0)) / kDeg;
}

TEST(TengRigidRansac, RecoversAKnownTransformExactlyFromNoiseFreeMatches) {
  const Rigid3d truth = KnownPose();
  const std::vector<Eigen::Vector3d> a = ObjectPoints(40, 1);
  std::vector<Eigen::Vector3d> b;
  for (const Eigen::Vector3d& p : a) b.push_back(truth * p);
  const RigidRansacResult r = EstimateRigidRansac(a, b, RigidRansacOptions{}, 7);
  ASSERT_TRUE(r.found);
  EXPECT_EQ(r.inliers.size(), a.size());
  EXPECT_LT((r.b_from_a.rotation - truth.rotation).norm(), 1e-12);
  EXPECT_LT((r.b_from_a.translation - truth.translation).norm(), 1e-12);
  // The closed form alone, over all pairs, is exact too.
  const Rigid3d fit = FitRigid(a, b);
  EXPECT_LT((fit.rotation - truth.rotation).norm(), 1e-12);
  EXPECT_LT((fit.translation - truth.translation).norm(), 1e-12);
  EXPECT_NEAR(fit.rotation.determinant(), 1.0, 1e-12);
}

TEST(TengRigidRansac, RecoversAKnownTransformFromNoisyMatchesWithOutliers) {
  // 60 inliers with 2 mm (sd per axis) noise, 40 outliers anywhere within 30 cm: 40 % outliers.
  const Rigid3d truth = KnownPose();
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.002);
  std::uniform_real_distribution<double> far(-0.3, 0.3);
  std::vector<Eigen::Vector3d> a = ObjectPoints(100, 2), b;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (i < 60) {
      b.push_back(truth * a[i] + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
    } else {
      b.push_back(truth.translation + Eigen::Vector3d(far(rng), far(rng), far(rng)));
    }
  }
  const RigidRansacResult r = EstimateRigidRansac(a, b, RigidRansacOptions{}, 11);
  ASSERT_TRUE(r.found);
  // Every true inlier within 1 cm is found (3.5 sigma of the 3D noise), few outliers pass.
  int true_inliers = 0;
  for (int i : r.inliers) true_inliers += i < 60;
  EXPECT_GE(true_inliers, 58);
  EXPECT_LE(static_cast<int>(r.inliers.size()) - true_inliers, 2);
  // Stated tolerance: 2 mm noise over a 20 cm spread of 60 points: < 1.5 deg, < 3 mm.
  EXPECT_LT(RotationErrorDeg(r.b_from_a.rotation, truth.rotation), 1.5);
  EXPECT_LT((r.b_from_a.translation - truth.translation).norm(), 0.003);
  // The seed fixes the result.
  const RigidRansacResult again = EstimateRigidRansac(a, b, RigidRansacOptions{}, 11);
  EXPECT_EQ(again.inliers, r.inliers);
  EXPECT_EQ(again.b_from_a.ToMatrix(), r.b_from_a.ToMatrix());
}

TEST(TengRigidRansac, RejectsCollinearKeyPoints) {
  // The paper's "singular problem": matches along one line leave the rotation about it free.
  const Rigid3d truth = KnownPose();
  std::vector<Eigen::Vector3d> a, b;
  for (int i = 0; i < 30; ++i) {
    a.emplace_back(-0.1 + 0.2 * i / 29.0, 0.0, 0.0);
    b.push_back(truth * a.back());
  }
  const RigidRansacResult r = EstimateRigidRansac(a, b, RigidRansacOptions{}, 5);
  EXPECT_FALSE(r.found);
}

TEST(TengRigidRansac, TooFewPairsFindNothingAndMismatchedSetsAreErrors) {
  const std::vector<Eigen::Vector3d> two = ObjectPoints(2, 4);
  EXPECT_FALSE(EstimateRigidRansac(two, two, RigidRansacOptions{}, 1).found);
  EXPECT_THROW(EstimateRigidRansac(ObjectPoints(5, 1), two, RigidRansacOptions{}, 1), Error);
  RigidRansacOptions bad;
  bad.min_inliers = 2;
  EXPECT_THROW(EstimateRigidRansac(two, two, bad, 1), Error);
}

TEST(TengSurfaceFitness, OwnSampledSurfaceIsBelowTheSamplingFloor) {
  // The model at 1.5 mm spacing; its surface sampled again with another seed (a perfect sensor)
  // at a known pose: eq. 1 is then the mean distance to the nearest model sample, the sampling
  // floor (about half the spacing for uniform random samples: 0.75 mm here, a third of it for a
  // lattice), so below the spacing. A 1 cm shift along the box's diagonal moves every face off
  // itself by ~5.8 mm.
  const datasets::ObjectModel box = datasets::MakeLibraryObject("cereal_box");
  const double spacing = 0.0015;
  const PointCloud model = SampleModelForMatching(box, 0, spacing);
  const SurfaceFitness fitness(model.points);
  const PointCloud other = SampleModelSurface(box.mesh, 3000, 99);
  const Rigid3d pose = KnownPose();
  std::vector<Eigen::Vector3d> seen;
  for (const Eigen::Vector3d& p : other.points) seen.push_back(pose * p);
  const double f = fitness.Mean(seen, pose);
  EXPECT_LT(f, spacing);
  EXPECT_GT(f, 0.25 * spacing);
  Rigid3d shifted = pose;
  shifted.translation += pose.rotation * Eigen::Vector3d(0.01, 0.01, 0.01) / std::sqrt(3.0);
  EXPECT_GT(fitness.Mean(seen, shifted), 3.0 * spacing);
  EXPECT_TRUE(std::isinf(fitness.Mean({}, pose)));
}

cv::Mat Rows(const std::vector<std::vector<float>>& rows) {
  cv::Mat m(static_cast<int>(rows.size()), static_cast<int>(rows.front().size()), CV_32F);
  for (int r = 0; r < m.rows; ++r)
    for (int c = 0; c < m.cols; ++c) m.at<float>(r, c) = rows[r][c];
  return m;
}

TEST(TengKnnVote, MajorityOfTheKNearestWithTiesToTheNearest) {
  // Rows on a line at x = 0, 1, 2, ...; query at x = 0.1.
  const cv::Mat db = Rows({{0.0f}, {1.0f}, {2.0f}, {3.0f}, {4.0f}, {5.0f}});
  const std::vector<int> labels = {7, 3, 3, 0, 0, 0};
  const cv::Mat q = Rows({{0.1f}});
  // k=1: 7; k=2: a tie 7 / 3 -> the nearest's label, 7; k=3: 3 (two votes); k=6: 0 (three votes).
  EXPECT_EQ(KnnLabels(db, labels, q, {1, 2, 3, 6, 100}), (std::vector<int>{7, 7, 3, 0, 0}));
  EXPECT_EQ(NearestRows(db, q, 3), (std::vector<int>{0, 1, 2}));
}

TEST(TengKnnVote, IsDeterministicAndIndependentOfEqualDistanceOrder) {
  // Equal distances are ordered by row index; repeated calls and a random database agree.
  const cv::Mat db = Rows({{1.0f, 0.0f}, {0.0f, 1.0f}, {-1.0f, 0.0f}, {0.0f, -1.0f}});
  const cv::Mat q = Rows({{0.0f, 0.0f}});
  EXPECT_EQ(NearestRows(db, q, 4), (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(KnnLabels(db, {5, 6, 6, 5}, q, {1, 2, 3}), (std::vector<int>{5, 5, 6}));
  cv::Mat big(500, 64, CV_32F);
  cv::RNG rng(12);
  rng.fill(big, cv::RNG::UNIFORM, 0.0, 1.0);
  std::vector<int> labels(500);
  for (int i = 0; i < 500; ++i) labels[i] = i % 5;
  const cv::Mat query = big.row(17).clone() + 0.01f;
  const std::vector<int> first = KnnLabels(big, labels, query, {1, 5, 10, 50});
  for (int rep = 0; rep < 3; ++rep) EXPECT_EQ(KnnLabels(big, labels, query, {1, 5, 10, 50}), first);
  EXPECT_EQ(first.front(), 2);  // row 17 is its own nearest
}

TEST(TengKnnVote, MalformedInputsAreErrors) {
  const cv::Mat db = Rows({{0.0f}, {1.0f}});
  EXPECT_THROW(KnnLabels(db, {1}, Rows({{0.0f}}), {1}), Error);
  EXPECT_THROW(KnnLabels(db, {1, 2}, Rows({{0.0f, 1.0f}}), {1}), Error);
  EXPECT_THROW(KnnLabels(db, {1, 2}, Rows({{0.0f}}), {0}), Error);
  EXPECT_THROW(KnnLabels(cv::Mat(), {}, Rows({{0.0f}}), {1}), Error);
}

TEST(TengSurfaceOptions, InvalidValuesNameTheField) {
  TengSurfaceOptions o;
  std::string error;
  EXPECT_TRUE(o.IsValid(&error)) << error;
  o.detector = "surf";
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("detector"), std::string::npos);
  o = {};
  o.k = 0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("k must"), std::string::npos);
  EXPECT_THROW(TengSurfaceEstimator("teng_surface", o), Error);
}

TEST(TengSurfaceRegistry, RowsAreRegisteredAndOnlyTheOracleRowReadsOracleInputs) {
  const Registry& registry = Registry::Default();
  for (const char* row :
       {"teng_surface", "teng_surface/hsv-only", "teng_surface/asift-only", "teng_surface/sift",
        "teng_surface/no-icp", "teng_surface/no-fitness-gate", "teng_surface/single-instance",
        "teng_surface/oracle-segments"}) {
    const VariantInfo v = registry.Variant(row);
    EXPECT_TRUE(v.needs.training_views) << row;
    EXPECT_EQ(v.uses_oracle(), std::string(row).find("oracle") != std::string::npos) << row;
    EXPECT_NE(registry.Create(row), nullptr) << row;
  }
  EXPECT_EQ(registry.DefaultOptions("teng_surface").GetInt("k"), 10);
  EXPECT_EQ(registry.DefaultOptions("teng_surface/sift").GetString("detector"), "sift");
}

TEST(TengSurfaceEstimator, TrainWithoutViewsAndEstimateBeforeTrainAreErrors) {
  TengSurfaceEstimator e("teng_surface", TengSurfaceOptions{});
  TrainingData data;
  EXPECT_THROW(e.Train(data), Error);
  data.models = {datasets::MakeLibraryObject("cereal_box")};
  EXPECT_THROW(e.Train(data), Error);  // no training views
  datasets::Observation obs;
  EXPECT_THROW(e.Estimate(obs), Error);
}

TEST(TengSegmentFeatures, KeyPointsStayInsideTheSegment) {
  // A textured image (seeded noise, blurred), a 120 x 100 segment: every key point ASIFT keeps
  // lies on the segment eroded by 3 px, although AffineFeature ignores masks (opencv#22627).
  cv::Mat image(240, 320, CV_8UC3);
  cv::RNG rng(5);
  rng.fill(image, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(image, image, cv::Size(5, 5), 1.5);
  cv::Mat mask = cv::Mat::zeros(image.size(), CV_8UC1);
  mask(cv::Rect(100, 60, 120, 100)).setTo(255);
  for (const char* detector : {"asift", "sift"}) {
    TengSurfaceOptions o;
    o.detector = detector;
    const SegmentFeatures f = ComputeSegmentFeatures(image, mask, o);
    EXPECT_GT(f.keypoints.size(), 10u) << detector;
    EXPECT_EQ(f.descriptors.rows, static_cast<int>(f.keypoints.size()));
    EXPECT_EQ(f.descriptors.type(), CV_8U);
    for (const cv::KeyPoint& k : f.keypoints) {
      EXPECT_GE(k.pt.x, 102.5f);
      EXPECT_LE(k.pt.x, 217.5f);
      EXPECT_GE(k.pt.y, 62.5f);
      EXPECT_LE(k.pt.y, 157.5f);
    }
    const SegmentFeatures again = ComputeSegmentFeatures(image, mask, o);
    EXPECT_EQ(cv::norm(again.descriptors, f.descriptors, cv::NORM_INF), 0.0);
  }
}

}  // namespace
}  // namespace glassbench::engine
