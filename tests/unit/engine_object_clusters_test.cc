// The objects above the table as depth clusters (engine/object_clusters.h) on analytic fixtures:
// ideal depth images of opaque library objects on a table rendered in code
// (synthetic_depth_scene.h).
#include "glassbench/engine/object_clusters.h"

#include <numbers>

#include <gtest/gtest.h>

#include "glassbench/datasets/error.h"
#include "glassbench/datasets/object_library.h"
#include "synthetic_depth_scene.h"
#include "test_support.h"

namespace glassbench::engine {
namespace {

using datasets::MakeLibraryObject;
using testing::DefaultCamera;
using testing::OnTable;
using testing::RenderDepthScene;

constexpr double kDeg = std::numbers::pi / 180.0;

bool HasStage(const std::vector<datasets::StageTime>& times, const std::string& stage) {
  for (const datasets::StageTime& t : times) {
    if (t.stage == stage) return true;
  }
  return false;
}

TEST(ObjectClusters, TwoBoxesOnTheTableGiveTwoClustersAboveIt) {
  const auto scene = RenderDepthScene(
      {MakeLibraryObject("milk_box_1"), MakeLibraryObject("wooden_cube")},
      {OnTable(-0.12, 0.0, 20.0 * kDeg), OnTable(0.15, -0.05, -30.0 * kDeg)}, DefaultCamera());
  const datasets::Observation& obs = scene.observation;
  const ObjectClusterOptions options;
  std::vector<datasets::StageTime> times;
  const ObjectClusters found =
      FindObjectClusters(obs.depth, obs.intrinsics, options, /*with_normals=*/true,
                         WithoutSupportPlane::kClusterEveryPoint, &times);
  EXPECT_EQ(found.status, EstimationStatus::kOk);
  ASSERT_TRUE(found.support.has_value());
  EXPECT_GT(found.support->plane.offset, 0.0);  // the camera above the table
  EXPECT_TRUE(found.cloud.HasNormals());
  EXPECT_TRUE(HasStage(times, "support_plane"));
  EXPECT_TRUE(HasStage(times, "clustering"));
  ASSERT_EQ(found.clusters.size(), 2u);
  // Each cluster lies on one box's visible pixels, above the table.
  for (const std::vector<int>& cluster : found.clusters) {
    ASSERT_GE(static_cast<int>(cluster.size()), options.min_cluster_points);
    int on_box[2] = {0, 0};
    for (int i : cluster) {
      const cv::Point& px = found.cloud.pixels[static_cast<std::size_t>(i)];
      for (int k = 0; k < 2; ++k) on_box[k] += scene.masks[k].at<std::uint8_t>(px) != 0;
      EXPECT_GE(
          found.support->plane.SignedDistance(found.cloud.points[static_cast<std::size_t>(i)]),
          options.min_height_m);
    }
    EXPECT_TRUE(on_box[0] == static_cast<int>(cluster.size()) ||
                on_box[1] == static_cast<int>(cluster.size()));
  }

  // Without the plane: every valid point as one scene, or clustered with the table.
  ObjectClusterOptions no_plane;
  no_plane.use_support_plane = false;
  const ObjectClusters whole = FindObjectClusters(obs.depth, obs.intrinsics, no_plane, false,
                                                  WithoutSupportPlane::kOneScene, nullptr);
  EXPECT_FALSE(whole.support.has_value());
  ASSERT_EQ(whole.clusters.size(), 1u);
  EXPECT_EQ(whole.clusters[0].size(), whole.cloud.size());
}

TEST(ObjectClusters, NoTableIsNoSupportPlaneAndBadOptionsAreErrors) {
  const auto scene = RenderDepthScene({MakeLibraryObject("milk_box_1")}, {OnTable(0.0, 0.0, 0.0)},
                                      DefaultCamera());
  cv::Mat nothing = cv::Mat::zeros(scene.observation.depth.size(), CV_32FC1);
  std::vector<datasets::StageTime> times;
  const ObjectClusters found =
      FindObjectClusters(nothing, scene.observation.intrinsics, ObjectClusterOptions{}, false,
                         WithoutSupportPlane::kClusterEveryPoint, &times);
  EXPECT_EQ(found.status, EstimationStatus::kNoSupportPlane);
  EXPECT_TRUE(found.clusters.empty());
  EXPECT_TRUE(HasStage(times, "support_plane"));
  EXPECT_FALSE(HasStage(times, "clustering"));

  ObjectClusterOptions bad;
  bad.min_height_m = 0.5;
  bad.max_height_m = 0.2;
  std::string why;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("max_height_m"), std::string::npos) << why;
  GB_EXPECT_ERROR(FindObjectClusters(scene.observation.depth, scene.observation.intrinsics, bad,
                                     false, WithoutSupportPlane::kOneScene, nullptr),
                  "FindObjectClusters", "max_height_m");
  bad = {};
  bad.support_plane.stride_px = 0;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_EQ(why.rfind("support_plane.stride_px", 0), 0u) << why;
}

}  // namespace
}  // namespace glassbench::engine
