// ppf (engine/methods/ppf/: OpenCV contrib's PPF3DDetector + ICP) on analytic fixtures: ideal depth
// images of opaque library objects on a table rendered in code (synthetic_depth_scene.h).
#include "methods/ppf/ppf.h"

#include <numbers>

#include <gtest/gtest.h>

#include "glassbench/datasets/error.h"
#include "glassbench/datasets/object_library.h"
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

std::unique_ptr<PoseEstimator> Trained(const std::vector<ObjectModel>& models,
                                       const std::string& variant = "ppf") {
  return testing::TrainedEstimator(variant, models);
}

TEST(Ppf, FindsThePoseOfAnOpaqueObjectOnTheTable) {
  for (const char* name : {"milk_box_1"}) {
    const std::vector<ObjectModel> one = {MakeLibraryObject(name)};
    const auto scene = RenderDepthScene(one, {OnTable(0.05, 0.0, 25.0 * kDeg)}, DefaultCamera());
    const auto r = Trained(one)->Estimate(scene.observation);
    EXPECT_EQ(r.status, EstimationStatus::kOk) << name;
    ASSERT_EQ(r.estimates.size(), 1u) << name;
    const datasets::Estimate& e = r.estimates[0];
    EXPECT_EQ(e.obj_id, one[0].id);
    EXPECT_GT(e.score, 0.5) << name;
    EXPECT_LE(e.score, 1.0) << name;
    const double te = (e.cam_from_obj.translation - scene.cam_from_obj[0].translation).norm();
    const double adds = AddS(one[0], e.cam_from_obj, scene.cam_from_obj[0]);
    EXPECT_LT(te, 0.005) << name;
    EXPECT_LT(adds, 0.1 * one[0].diameter) << name;
  }
}

TEST(Ppf, MovingTheCameraMovesTheEstimateTheSameWay) {
  const std::vector<ObjectModel> one = {MakeLibraryObject("milk_box_1")};
  const std::vector<Rigid3d> where = {OnTable(0.05, 0.0, 25.0 * kDeg)};
  const auto estimator = Trained(one);
  const Rigid3d cam_a = DefaultCamera();
  // A small move (4 cm, a few degrees): PPF's voting is not stable under large view changes on the
  // library's boxes (see the known limitations in ppf.h).
  const Rigid3d cam_b = LookAt({0.13, -0.72, 0.67}, {0.02, 0.01, 0.07});
  const auto a = estimator->Estimate(RenderDepthScene(one, where, cam_a).observation);
  const auto b = estimator->Estimate(RenderDepthScene(one, where, cam_b).observation);
  ASSERT_EQ(a.estimates.size(), 1u);
  ASSERT_EQ(b.estimates.size(), 1u);
  const Rigid3d world_a = cam_a * a.estimates[0].cam_from_obj;
  const Rigid3d world_b = cam_b * b.estimates[0].cam_from_obj;
  EXPECT_LT((world_a.translation - world_b.translation).norm(), 0.006);
  EXPECT_LT(AddS(one[0], world_a, world_b), 0.1 * one[0].diameter);
}

TEST(Ppf, GlassWithoutValidDepthGivesNoEstimate) {
  const std::vector<ObjectModel> one = {MakeLibraryObject("milk_box_1")};
  auto scene = RenderDepthScene(one, {OnTable(0.05, 0.0, 0.3)}, DefaultCamera());
  scene.observation.depth.setTo(0.0f, scene.masks[0]);
  const auto r = Trained(one)->Estimate(scene.observation);
  EXPECT_EQ(r.status, EstimationStatus::kNothingFound);
  EXPECT_TRUE(r.estimates.empty());
}

TEST(Ppf, BadOptionsAndInputsAreErrorsNamingThem) {
  const Registry& registry = Registry::Default();
  MethodOptions o = registry.DefaultOptions("ppf");
  GB_EXPECT_ERROR(o.Set("num_candidates", std::int64_t{0}), "ppf.num_candidates");
  GB_EXPECT_ERROR(o.SetFromText("sampling_step_relative", "0.001"), "ppf.sampling_step_relative");
  o.Set("min_height_m", 0.3);
  o.Set("max_height_m", 0.1);
  GB_EXPECT_ERROR(registry.Create("ppf", o), "ppf options", "max_height_m");
  // The table's range refuses a zero threshold before IsValid would.
  o = registry.DefaultOptions("ppf");
  GB_EXPECT_ERROR(o.Set("min_score", 0.0), "ppf.min_score", "got 0");
  PpfOptions zero_score;
  zero_score.min_score = 0.0;
  std::string why;
  EXPECT_FALSE(zero_score.IsValid(&why));
  EXPECT_NE(why.find("min_score"), std::string::npos) << why;
  const auto e = registry.Create("ppf");
  datasets::Observation obs;
  obs.intrinsics = testing::KinectLikeCamera();
  obs.depth = cv::Mat(480, 640, CV_32FC1, cv::Scalar(1.0f));
  GB_EXPECT_ERROR(e->Estimate(obs), "ppf", "before Train");
  ObjectModel empty;
  empty.id = 3;
  empty.name = "nothing";
  GB_EXPECT_ERROR(e->Train({{empty}, testing::KinectLikeCamera(), {}}), "model 3 (nothing)");
}

}  // namespace
}  // namespace glassbench::engine
