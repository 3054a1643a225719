// depth_icp (engine/methods/depth_icp/) and its building blocks (point_cloud.h, icp.h,
// depth_agreement.h) on analytic fixtures: ideal depth images of opaque library objects on a
// table rendered in code (synthetic_depth_scene.h) with known poses.
#include "methods/depth_icp/depth_icp.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "glassbench/datasets/error.h"
#include "glassbench/datasets/object_library.h"
#include "glassbench/engine/depth_agreement.h"
#include "glassbench/engine/icp.h"
#include "glassbench/engine/point_cloud.h"
#include "glassbench/engine/registry.h"
#include "synthetic_depth_scene.h"
#include "test_support.h"

namespace glassbench::engine {
namespace {

using datasets::MakeLibraryObject;
using datasets::ObjectModel;
using datasets::Rigid3d;
using testing::AddS;
using testing::LookAt;
using testing::OnTable;
using testing::RenderDepthScene;

constexpr double kDeg = std::numbers::pi / 180.0;

using testing::DefaultCamera;

// The depth_icp variant trained on `models`.
std::unique_ptr<PoseEstimator> Trained(const std::string& variant,
                                       const std::vector<ObjectModel>& models,
                                       const MethodOptions* options = nullptr) {
  return testing::TrainedEstimator(variant, models, options);
}

TEST(PointCloud, BackProjectsAPlaneToItsDepthWithItsNormal) {
  const datasets::CameraIntrinsics camera = testing::KinectLikeCamera();
  // A plane 1 m in front, tilted 30 degrees about the camera's x axis: z = 1 + y tan(30).
  const double slope = std::tan(30.0 * kDeg);
  cv::Mat depth(camera.height, camera.width, CV_32FC1);
  for (int v = 0; v < depth.rows; ++v) {
    for (int u = 0; u < depth.cols; ++u) {
      const double yn = (v - camera.cy) / camera.fy;  // y = yn z
      depth.at<float>(v, u) = static_cast<float>(1.0 / (1.0 - yn * slope));
    }
  }
  depth(cv::Rect(0, 0, 640, 10)).setTo(0.0f);  // invalid rows give no points
  const PointCloud cloud = DepthToPointCloud(depth, camera, 4, {}, true);
  ASSERT_EQ(cloud.size(), static_cast<std::size_t>(160 * (120 - 3)));
  const Eigen::Vector3d normal = Eigen::Vector3d(0.0, slope, -1.0).normalized();
  for (std::size_t i = 0; i < cloud.size(); i += 97) {
    const Eigen::Vector3d& p = cloud.points[i];
    EXPECT_NEAR(p.z(), 1.0 + p.y() * slope, 1e-5);
    EXPECT_NEAR(cloud.normals[i].dot(normal), 1.0, 1e-4) << i;
  }
  GB_EXPECT_ERROR(DepthToPointCloud(depth, camera, 0), "stride_px", "got 0");
  GB_EXPECT_ERROR(DepthToPointCloud(cv::Mat(4, 4, CV_32FC1), camera, 1), "640x480", "got 4x4");
}

TEST(PointCloud, ClustersAreSeparatedByDepthGapsAndSmallOnesDropped) {
  PointCloud cloud;
  // Two 10x10 patches side by side on the grid, the right one 5 cm farther; a 2x2 speck.
  for (int y = 0; y < 10; ++y) {
    for (int x = 0; x < 25; ++x) {
      if (x >= 20 && (x >= 22 || y >= 2)) continue;
      const double z = x < 10 ? 1.0 : (x < 20 ? 1.05 : 2.0);
      cloud.points.emplace_back(x * 0.003, y * 0.003, z);
      cloud.pixels.emplace_back(x * 2, y * 2);
    }
  }
  std::vector<int> all(cloud.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  const auto clusters = ClusterGridPoints(cloud, all, 2, 0.01, 10);
  ASSERT_EQ(clusters.size(), 2u);
  EXPECT_EQ(clusters[0].size(), 100u);
  EXPECT_EQ(clusters[1].size(), 100u);
  EXPECT_EQ(clusters[0].front(), 0);  // ordered by first point
}

TEST(Icp, PointToPlaneRecoversAKnownOffsetFrom10DegreesAnd2Centimetres) {
  const ObjectModel model = MakeLibraryObject("milk_box_1");
  const PointCloud surface = SampleModelSurface(model.mesh, 4000, 1);
  const IcpTarget target(surface.points, surface.normals);
  // The source: another sample of the same surface, moved by a known rigid transform.
  const PointCloud other = SampleModelSurface(model.mesh, 1500, 2);
  const Rigid3d source_from_target(
      datasets::AxisAngle(Eigen::Vector3d(1.0, 2.0, 0.5).normalized(), 10.0 * kDeg),
      Eigen::Vector3d(0.012, -0.010, 0.012));  // 1.97 cm
  std::vector<Eigen::Vector3d> source;
  for (const Eigen::Vector3d& p : other.points) source.push_back(source_from_target * p);
  IcpOptions options;
  options.max_correspondence_m = 0.06;
  options.min_correspondence_m = 0.004;
  options.max_iterations = 40;
  for (const IcpMetric metric : {IcpMetric::kPointToPlane, IcpMetric::kPointToPoint}) {
    options.metric = metric;
    const IcpResult r = target.Align(source, Rigid3d(), options);
    const Rigid3d error = r.target_from_source * source_from_target;  // identity when recovered
    EXPECT_LT(Eigen::AngleAxisd(error.rotation).angle(), 0.3 * kDeg) << ToString(metric);
    EXPECT_LT(error.translation.norm(), 0.001) << ToString(metric);
    EXPECT_GT(r.fitness, 0.95) << ToString(metric);
  }
  // The exact copy of the target points is recovered exactly.
  std::vector<Eigen::Vector3d> copy;
  for (const Eigen::Vector3d& p : surface.points) copy.push_back(source_from_target * p);
  options.metric = IcpMetric::kPointToPlane;
  const IcpResult exact = target.Align(copy, Rigid3d(), options);
  EXPECT_LT((exact.target_from_source * source_from_target).translation.norm(), 1e-6);
  EXPECT_NEAR(exact.fitness, 1.0, 1e-12);
  EXPECT_LT(exact.rms_m, 1e-6);
  options.min_correspondence_m = 0.1;
  GB_EXPECT_ERROR(target.Align(copy, Rigid3d(), options), "max_correspondence_m");
}

TEST(DepthAgreement, CountsConfirmedSeenThroughAndOccludedSamples) {
  const ObjectModel cube = MakeLibraryObject("wooden_cube");
  const auto scene = RenderDepthScene({cube}, {OnTable(0.0, 0.0, 0.3)}, DefaultCamera());
  const PointCloud samples = SampleModelSurface(cube.mesh, 2000, 3);
  const auto& obs = scene.observation;
  const DepthAgreement at_truth =
      MeasureDepthAgreement(samples, scene.cam_from_obj[0], obs.depth, obs.intrinsics, 0.005);
  // Samples on the silhouette's edge round to table pixels: a few percent are seen through.
  EXPECT_GT(at_truth.Support(), 0.9);
  EXPECT_GT(at_truth.inliers, 500);
  // 10 cm to the side the camera sees the table through the cube.
  Rigid3d moved = scene.cam_from_obj[0];
  moved.translation += DefaultCamera().Inverse().rotation * Eigen::Vector3d(0.1, 0.0, 0.0);
  EXPECT_LT(MeasureDepthAgreement(samples, moved, obs.depth, obs.intrinsics, 0.005).Support(), 0.1);
}

// The table scene of the accuracy tests: three opaque objects, none touching.
struct ThreeObjects {
  std::vector<ObjectModel> models = {MakeLibraryObject("cereal_box"),
                                     MakeLibraryObject("milk_box_1"),
                                     MakeLibraryObject("wooden_cube")};
  std::vector<Rigid3d> world_from_obj = {OnTable(-0.2, 0.05, 20.0 * kDeg),
                                         OnTable(0.08, 0.0, -35.0 * kDeg),
                                         OnTable(0.22, -0.12, 10.0 * kDeg)};
};

TEST(DepthIcp, FindsThePoseOfEachOpaqueObjectOnTheTable) {
  const ThreeObjects s;
  const auto scene = RenderDepthScene(s.models, s.world_from_obj, DefaultCamera());
  const auto estimator = Trained("depth_icp", s.models);
  const auto* depth_icp = dynamic_cast<const DepthIcpEstimator*>(estimator.get());
  ASSERT_NE(depth_icp, nullptr);
  const DepthIcpResult r = depth_icp->EstimateWithFits(scene.observation);
  EXPECT_EQ(r.result.status, EstimationStatus::kOk);
  EXPECT_EQ(r.clusters.size(), 3u);
  ASSERT_EQ(r.result.estimates.size(), 3u);  // one per recognised cluster
  for (std::size_t k = 0; k < s.models.size(); ++k) {
    const ObjectModel& model = s.models[k];
    const auto it = std::find_if(r.result.estimates.begin(), r.result.estimates.end(),
                                 [&](const datasets::Estimate& e) { return e.obj_id == model.id; });
    ASSERT_NE(it, r.result.estimates.end()) << model.name;
    const Rigid3d& truth = scene.cam_from_obj[k];
    EXPECT_LT((it->cam_from_obj.translation - truth.translation).norm(), 0.005) << model.name;
    EXPECT_LT(AddS(model, it->cam_from_obj, truth), 0.1 * model.diameter) << model.name;
    // Ideal depth: well inside the usual 0.1 d (ADD-S of a symmetric pose is the samples' spacing).
    EXPECT_LT(AddS(model, it->cam_from_obj, truth), 0.02 * model.diameter) << model.name;
    EXPECT_GT(it->score, 0.8) << model.name;
    EXPECT_LE(it->score, 1.0) << model.name;
  }
}

TEST(DepthIcp, ReportEveryModelKeepsTheRecognisedModelFirst) {
  const ThreeObjects s;
  const auto scene = RenderDepthScene(s.models, s.world_from_obj, DefaultCamera());
  MethodOptions options = Registry::Default().DefaultOptions("depth_icp");
  options.Set("report_every_model", true);
  const auto estimator = Trained("depth_icp", s.models, &options);
  const auto* depth_icp = dynamic_cast<const DepthIcpEstimator*>(estimator.get());
  const DepthIcpResult r = depth_icp->EstimateWithFits(scene.observation);
  EXPECT_EQ(r.result.estimates.size(), 9u);
  ASSERT_EQ(r.fits.size(), 9u);
  for (std::size_t c = 0; c < 3; ++c) {
    EXPECT_TRUE(r.fits[3 * c].recognised);
    EXPECT_GT(r.fits[3 * c].score, r.fits[3 * c + 1].score);
    EXPECT_GE(r.fits[3 * c + 1].score, r.fits[3 * c + 2].score);
  }
  for (const datasets::Estimate& e : r.result.estimates) {
    EXPECT_GT(e.score, 0.0);
    EXPECT_LE(e.score, 1.0);
  }
}

TEST(DepthIcp, MovingTheCameraMovesTheEstimateTheSameWay) {
  const ThreeObjects s;
  const std::vector<ObjectModel> one = {s.models[1]};
  const std::vector<Rigid3d> where = {s.world_from_obj[1]};
  const auto estimator = Trained("depth_icp", one);
  const Rigid3d cam_a = DefaultCamera();
  const Rigid3d cam_b = LookAt({-0.45, -0.5, 0.8}, {0.05, 0.02, 0.1});
  const auto scene_a = RenderDepthScene(one, where, cam_a);
  const auto scene_b = RenderDepthScene(one, where, cam_b);
  const auto a = estimator->Estimate(scene_a.observation);
  const auto b = estimator->Estimate(scene_b.observation);
  ASSERT_EQ(a.estimates.size(), 1u);
  ASSERT_EQ(b.estimates.size(), 1u);
  // world_from_obj seen from either camera is the same object pose.
  const Rigid3d world_a = cam_a * a.estimates[0].cam_from_obj;
  const Rigid3d world_b = cam_b * b.estimates[0].cam_from_obj;
  EXPECT_LT((world_a.translation - world_b.translation).norm(), 0.004);
  EXPECT_LT(AddS(one[0], world_a, world_b), 0.003);
}

TEST(DepthIcp, GlassWithoutValidDepthGivesNoEstimate) {
  // The baseline's expected failure: a transparent object leaves no depth, so no cluster.
  const ThreeObjects s;
  const std::vector<ObjectModel> one = {s.models[1]};
  auto scene = RenderDepthScene(one, {s.world_from_obj[1]}, DefaultCamera());
  scene.observation.depth.setTo(0.0f, scene.masks[0]);
  for (const char* variant : {"depth_icp", "depth_icp/point-to-point"}) {
    const auto r = Trained(variant, one)->Estimate(scene.observation);
    EXPECT_EQ(r.status, EstimationStatus::kNothingFound) << variant;
    EXPECT_TRUE(r.estimates.empty()) << variant;
  }
  // Nothing valid at all: no table either.
  scene.observation.depth.setTo(0.0f);
  EXPECT_EQ(Trained("depth_icp", one)->Estimate(scene.observation).status,
            EstimationStatus::kNoSupportPlane);
}

TEST(DepthIcp, PointToPointRowFindsTheObjectToo) {
  const ThreeObjects s;
  const std::vector<ObjectModel> one = {s.models[0]};
  const auto scene = RenderDepthScene(one, {s.world_from_obj[0]}, DefaultCamera());
  const auto r = Trained("depth_icp/point-to-point", one)->Estimate(scene.observation);
  ASSERT_EQ(r.estimates.size(), 1u);
  EXPECT_LT(AddS(one[0], r.estimates[0].cam_from_obj, scene.cam_from_obj[0]),
            0.1 * one[0].diameter);
}

TEST(DepthIcp, BadOptionsAndInputsAreErrorsNamingThem) {
  const Registry& registry = Registry::Default();
  MethodOptions o = registry.DefaultOptions("depth_icp");
  GB_EXPECT_ERROR(o.Set("num_yaw_starts", std::int64_t{0}), "depth_icp.num_yaw_starts");
  GB_EXPECT_ERROR(o.SetFromText("min_score", "1.5"), "depth_icp.min_score");
  GB_EXPECT_ERROR(o.SetFromText("no_such_option", "1"), "depth_icp.no_such_option");
  o.Set("min_height_m", 0.5);
  o.Set("max_height_m", 0.2);
  GB_EXPECT_ERROR(registry.Create("depth_icp", o), "depth_icp options", "max_height_m", "0.5");
  o = registry.DefaultOptions("depth_icp");
  o.Set("min_correspondence_m", 0.05);
  GB_EXPECT_ERROR(registry.Create("depth_icp", o), "max_correspondence_m");
  // The table's range refuses a zero threshold before IsValid would.
  o = registry.DefaultOptions("depth_icp");
  GB_EXPECT_ERROR(o.Set("min_score", 0.0), "depth_icp.min_score", "got 0");
  DepthIcpOptions zero_score;
  zero_score.min_score = 0.0;
  std::string why;
  EXPECT_FALSE(zero_score.IsValid(&why));
  EXPECT_NE(why.find("min_score must lie in (0, 1]"), std::string::npos) << why;
  const auto e = registry.Create("depth_icp");
  datasets::Observation obs;
  obs.intrinsics = testing::KinectLikeCamera();
  obs.depth = cv::Mat(480, 640, CV_32FC1, cv::Scalar(1.0f));
  GB_EXPECT_ERROR(e->Estimate(obs), "depth_icp", "before Train");
  GB_EXPECT_ERROR(e->Train({{}, testing::KinectLikeCamera(), {}}), "depth_icp", "no models");
}

}  // namespace
}  // namespace glassbench::engine
