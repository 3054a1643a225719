// The support plane (engine/support_plane.h): RANSAC plane fits on seeded synthetic point sets,
// the table in synthetic depth images with a box and a far wall, and the desk of the real Kinect
// frame of ../shared/data/real/wg_transparent_objects_kinect_sample.

#include "glassbench/engine/support_plane.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "glassbench/datasets/camera.h"
#include "glassbench/datasets/error.h"
#include "glassbench/datasets/random.h"
#include "glassbench/engine/segmentation.h"
#include "test_support.h"

namespace glassbench::engine {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

double AngleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) / kDeg;
}

// 700 points on the plane normal.p + offset = 0 (within +-2 mm of it, over a 1 m x 1 m patch) and
// 300 outliers spread over a 2 m box around it, in a shuffled order.
struct PlanePoints {
  std::vector<Eigen::Vector3d> points;
  std::vector<bool> on_plane;
};

PlanePoints MakePlanePoints(const Eigen::Vector3d& normal, double offset, std::uint64_t seed) {
  const datasets::RandomStream rng(seed, "plane_points");
  const Eigen::Vector3d n = normal.normalized();
  const Eigen::Vector3d e1 = n.unitOrthogonal();
  const Eigen::Vector3d e2 = n.cross(e1);
  const Eigen::Vector3d foot = -offset * n;
  PlanePoints out;
  std::uint64_t k = 0;
  for (int i = 0; i < 1000; ++i) {
    const bool inlier = rng.Uniform(k++) < 0.7;
    if (inlier) {
      out.points.push_back(foot + rng.Uniform(k, -0.5, 0.5) * e1 +
                           rng.Uniform(k + 1, -0.5, 0.5) * e2 +
                           rng.Uniform(k + 2, -0.002, 0.002) * n);
    } else {
      out.points.push_back(foot + Eigen::Vector3d(rng.Uniform(k, -1.0, 1.0),
                                                  rng.Uniform(k + 1, -1.0, 1.0),
                                                  rng.Uniform(k + 2, -1.0, 1.0)));
    }
    k += 3;
    out.on_plane.push_back(inlier);
  }
  return out;
}

// ---- FitPlaneRansac

TEST(FitPlaneRansac, FindsAPlaneAmongThirtyPercentOutliers) {
  // The camera-side normal of the plane; the points are handed over without it.
  const Eigen::Vector3d normal = Eigen::Vector3d(0.2, -0.7, -0.5).normalized();
  const double offset = 1.0;
  const PlanePoints data = MakePlanePoints(normal, offset, 3);
  std::vector<int> inliers;
  const std::optional<Plane3d> plane = FitPlaneRansac(data.points, PlaneRansacOptions(), &inliers);
  ASSERT_TRUE(plane.has_value());
  EXPECT_LT(AngleDeg(plane->normal, normal), 1.0);
  EXPECT_NEAR(plane->offset, offset, 0.002);
  EXPECT_GT(plane->offset, 0.0);  // oriented to the camera
  EXPECT_NEAR(plane->normal.norm(), 1.0, 1e-12);

  int true_inliers = 0, true_found = 0, false_found = 0;
  for (std::size_t i = 0; i < data.points.size(); ++i) true_inliers += data.on_plane[i];
  for (int i : inliers) (data.on_plane[i] ? true_found : false_found) += 1;
  EXPECT_EQ(true_found, true_inliers);  // every point within 2 mm is within 15 mm
  EXPECT_LT(false_found, 20);           // outliers that happen to lie near the plane
  EXPECT_TRUE(std::is_sorted(inliers.begin(), inliers.end()));

  // The same plane seen from the other side is still oriented to the camera.
  const PlanePoints flipped = MakePlanePoints(-normal, -offset, 3);
  const std::optional<Plane3d> again = FitPlaneRansac(flipped.points, PlaneRansacOptions());
  ASSERT_TRUE(again.has_value());
  EXPECT_LT(AngleDeg(again->normal, normal), 1.0);
  EXPECT_GT(again->offset, 0.0);
}

TEST(FitPlaneRansac, IsAPureFunctionOfItsSeed) {
  const PlanePoints data = MakePlanePoints(Eigen::Vector3d(0.0, -0.6, -0.8), 0.9, 11);
  PlaneRansacOptions options;
  options.seed = 42;
  std::vector<int> a_inliers, b_inliers;
  const std::optional<Plane3d> a = FitPlaneRansac(data.points, options, &a_inliers);
  const std::optional<Plane3d> b = FitPlaneRansac(data.points, options, &b_inliers);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->normal, b->normal);
  EXPECT_EQ(a->offset, b->offset);
  EXPECT_EQ(a_inliers, b_inliers);
  options.seed = 43;
  const std::optional<Plane3d> c = FitPlaneRansac(data.points, options);
  ASSERT_TRUE(c.has_value());
  EXPECT_LT(AngleDeg(a->normal, c->normal), 0.5);
}

TEST(FitPlaneRansac, TooFewPointsOrInliersGiveNothing) {
  const PlaneRansacOptions options;
  std::vector<int> inliers{1, 2, 3};
  EXPECT_FALSE(FitPlaneRansac({}, options, &inliers).has_value());
  EXPECT_TRUE(inliers.empty());
  EXPECT_FALSE(FitPlaneRansac({{0, 0, 1}, {1, 0, 1}}, options).has_value());
  // Collinear points span no plane.
  std::vector<Eigen::Vector3d> line;
  for (int i = 0; i < 100; ++i) line.emplace_back(0.01 * i, 0.02 * i, 1.0 + 0.03 * i);
  EXPECT_FALSE(FitPlaneRansac(line, options).has_value());
  // 20 coplanar points: fewer than the default 50 inliers, enough for 10.
  std::vector<Eigen::Vector3d> few;
  for (int i = 0; i < 20; ++i) few.emplace_back(0.05 * (i % 5), 0.05 * (i / 5), 1.0);
  EXPECT_FALSE(FitPlaneRansac(few, options).has_value());
  PlaneRansacOptions lenient;
  lenient.min_inliers = 10;
  const std::optional<Plane3d> plane = FitPlaneRansac(few, lenient);
  ASSERT_TRUE(plane.has_value());
  EXPECT_LT(AngleDeg(plane->normal, Eigen::Vector3d(0, 0, -1)), 1e-6);
  EXPECT_NEAR(plane->offset, 1.0, 1e-9);
}

TEST(PlaneRansacOptions, IsValidNamesFieldValueAndRule) {
  std::string why;
  EXPECT_TRUE(PlaneRansacOptions().IsValid(&why)) << why;
  EXPECT_DOUBLE_EQ(PlaneRansacOptions().inlier_threshold_m, 0.015);

  PlaneRansacOptions o;
  o.inlier_threshold_m = 0.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("inlier_threshold_m must be a positive number (got 0)"), std::string::npos)
      << why;
  o = PlaneRansacOptions();
  o.max_iterations = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("max_iterations must be >= 1 (got 0)"), std::string::npos) << why;
  o = PlaneRansacOptions();
  o.confidence = 1.5;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("confidence must be in (0, 1] (got 1.5)"), std::string::npos) << why;
  o = PlaneRansacOptions();
  o.min_inliers = 2;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("min_inliers must be >= 3 (got 2)"), std::string::npos) << why;
  GB_EXPECT_ERROR(FitPlaneRansac({}, o), "FitPlaneRansac", "min_inliers", "got 2");

  SupportPlaneOptions s;
  EXPECT_TRUE(s.IsValid(&why)) << why;
  s.ransac.min_inliers = 1;
  EXPECT_FALSE(s.IsValid(&why));
  EXPECT_NE(why.find("ransac.min_inliers must be >= 3 (got 1)"), std::string::npos) << why;
  s = SupportPlaneOptions();
  s.stride_px = 0;
  EXPECT_FALSE(s.IsValid(&why));
  EXPECT_NE(why.find("stride_px must be >= 1 (got 0)"), std::string::npos) << why;
  s = SupportPlaneOptions();
  s.max_view_angle_deg = 95.0;
  EXPECT_FALSE(s.IsValid(&why));
  EXPECT_NE(why.find("max_view_angle_deg must be in (0, 90] (got 95)"), std::string::npos) << why;
  s = SupportPlaneOptions();
  s.max_attempts = 0;
  EXPECT_FALSE(s.IsValid(&why));
  EXPECT_NE(why.find("max_attempts must be >= 1 (got 0)"), std::string::npos) << why;
}

// ---- FindSupportPlane on synthetic depth

const datasets::CameraIntrinsics kCamera{525.0, 525.0, 319.5, 239.5, 640, 480};

// A table seen from above at about 50 degrees (plane normal.p + offset = 0, the camera 0.9 m from
// it) that ends 2 m away, a 12 cm tall box standing on it (its top face), a wall 3 m away behind
// it, depth noise of +-2 mm and 5 % of the pixels without depth (NaN).
struct TableScene {
  cv::Mat depth;
  cv::Mat table, box, wall;  // CV_8UC1 masks of the pixels with depth on each
  Eigen::Vector3d normal = Eigen::Vector3d(0.1, -0.8, -0.6).normalized();
  double offset = 0.9;
};

// Depth z of the ray through (u, v) on the plane n.p + d = 0 (NaN when behind the camera).
double DepthOnPlane(const Eigen::Vector3d& n, double d, double u, double v) {
  const Eigen::Vector3d ray = kCamera.Unproject(u, v, 1.0);
  const double z = -d / n.dot(ray);
  return z > 0.0 ? z : std::numeric_limits<double>::quiet_NaN();
}

TableScene MakeTableScene(const cv::Rect& coplanar_patch = cv::Rect()) {
  TableScene s;
  s.depth.create(kCamera.height, kCamera.width, CV_32FC1);
  s.table = cv::Mat::zeros(s.depth.size(), CV_8UC1);
  s.box = s.table.clone();
  s.wall = s.table.clone();
  const cv::Rect box_px(280, 300, 90, 70);
  const datasets::RandomStream rng(9, "table_scene");
  for (int v = 0; v < s.depth.rows; ++v) {
    for (int u = 0; u < s.depth.cols; ++u) {
      const std::uint64_t i = static_cast<std::uint64_t>(v) * s.depth.cols + u;
      const double table_z = DepthOnPlane(s.normal, s.offset, u, v);
      double z = 3.0;
      cv::Mat* label = &s.wall;
      if (box_px.contains({u, v})) {
        z = DepthOnPlane(s.normal, s.offset - 0.12, u, v);
        label = &s.box;
      } else if (table_z < 2.0 || coplanar_patch.contains({u, v})) {
        z = table_z;
        label = &s.table;
      }
      if (rng.Uniform(2 * i) < 0.05) {
        s.depth.at<float>(v, u) = std::numeric_limits<float>::quiet_NaN();
        continue;
      }
      s.depth.at<float>(v, u) = static_cast<float>(z + rng.Uniform(2 * i + 1, -0.002, 0.002));
      label->at<std::uint8_t>(v, u) = 255;
    }
  }
  return s;
}

double Covered(const cv::Mat& region, const cv::Mat& hull_mask) {
  return static_cast<double>(cv::countNonZero(region & hull_mask)) / cv::countNonZero(region);
}

TEST(FindSupportPlane, FindsATiltedTableWithABoxAndAFarWall) {
  const TableScene s = MakeTableScene();
  ASSERT_GT(cv::countNonZero(s.table), 2 * cv::countNonZero(s.wall));
  const std::optional<SupportPlane> support = FindSupportPlane(s.depth, kCamera, {});
  ASSERT_TRUE(support.has_value());
  EXPECT_LT(AngleDeg(support->plane.normal, s.normal), 1.0);
  EXPECT_NEAR(support->plane.offset, s.offset, 0.005);
  EXPECT_GT(support->inlier_count, 0.9 * cv::countNonZero(s.table) / 16);

  std::printf("table hull covers %.4f of the table, %.4f of the wall\n",
              Covered(s.table, support->hull_mask), Covered(s.wall, support->hull_mask));
  ASSERT_EQ(support->hull_mask.type(), CV_8UC1);
  ASSERT_EQ(support->hull_mask.size(), s.depth.size());
  EXPECT_GT(Covered(s.table, support->hull_mask), 0.97);  // the stride trims the hull's rim
  EXPECT_EQ(Covered(s.box, support->hull_mask), 1.0);     // the box stands on the table
  EXPECT_LT(Covered(s.wall, support->hull_mask), 0.01);
  // The hull is the polygon of the mask.
  for (const cv::Point& p : support->hull_px)
    EXPECT_EQ(support->hull_mask.at<std::uint8_t>(p), 255);
}

TEST(FindSupportPlane, SkipsPlanesSeenEdgeOn) {
  const TableScene s = MakeTableScene();
  // The table is seen about 48 degrees off its normal and the wall head-on: allowing 30 degrees
  // only, the table is rejected and the wall, the largest plane left, is taken.
  SupportPlaneOptions options;
  options.max_view_angle_deg = 30.0;
  const std::optional<SupportPlane> wall = FindSupportPlane(s.depth, kCamera, options);
  ASSERT_TRUE(wall.has_value());
  EXPECT_LT(AngleDeg(wall->plane.normal, Eigen::Vector3d(0, 0, -1)), 1.0);
  EXPECT_NEAR(wall->plane.offset, 3.0, 0.005);
  options.max_attempts = 1;
  EXPECT_FALSE(FindSupportPlane(s.depth, kCamera, options).has_value());
}

TEST(FindSupportPlane, KeepsTheLargestClusterForTheHull) {
  // A patch of the wall that is coplanar with the table by chance (far beyond its end).
  const cv::Rect patch(500, 10, 100, 40);
  const TableScene s = MakeTableScene(patch);
  const std::optional<SupportPlane> clustered = FindSupportPlane(s.depth, kCamera, {});
  ASSERT_TRUE(clustered.has_value());
  EXPECT_EQ(cv::countNonZero(clustered->hull_mask(patch)), 0);
  SupportPlaneOptions all_inliers;
  all_inliers.largest_cluster_only = false;
  const std::optional<SupportPlane> stretched = FindSupportPlane(s.depth, kCamera, all_inliers);
  ASSERT_TRUE(stretched.has_value());
  EXPECT_GT(cv::countNonZero(stretched->hull_mask(patch)), 0.8 * patch.area());
  EXPECT_EQ(clustered->inlier_count, stretched->inlier_count);
}

TEST(FindSupportPlane, NoValidDepthGivesNothingAndBadInputsThrow) {
  const cv::Mat nothing(kCamera.height, kCamera.width, CV_32FC1, cv::Scalar(0.0f));
  EXPECT_FALSE(FindSupportPlane(nothing, kCamera, {}).has_value());
  GB_EXPECT_ERROR(FindSupportPlane(cv::Mat(480, 640, CV_16UC1), kCamera, {}), "FindSupportPlane",
                  "depth must be CV_32FC1", "got CV_16UC1");
  GB_EXPECT_ERROR(FindSupportPlane(cv::Mat(240, 320, CV_32FC1), kCamera, {}), "FindSupportPlane",
                  "640x480", "got 320x240");
  datasets::CameraIntrinsics bad = kCamera;
  bad.fx = 0.0;
  GB_EXPECT_ERROR(FindSupportPlane(nothing, bad, {}), "FindSupportPlane", "fx");
  SupportPlaneOptions options;
  options.stride_px = 0;
  GB_EXPECT_ERROR(FindSupportPlane(nothing, kCamera, options), "FindSupportPlane", "stride_px");
}

// ---- SegmentOnTable

TEST(SegmentOnTable, TestsTheCentroidAgainstTheHull) {
  SupportPlane support;
  support.hull_px = {{100, 100}, {300, 100}, {300, 200}, {100, 200}};
  Segment s;
  s.centroid_px = {200.0, 150.0};
  EXPECT_TRUE(SegmentOnTable(s, support));
  s.centroid_px = {300.0, 150.0};  // on the edge
  EXPECT_TRUE(SegmentOnTable(s, support));
  s.centroid_px = {350.0, 150.0};
  EXPECT_FALSE(SegmentOnTable(s, support));
  s.centroid_px = {200.0, 99.0};
  EXPECT_FALSE(SegmentOnTable(s, support));
  EXPECT_FALSE(SegmentOnTable(s, SupportPlane()));  // no hull, no table
}

// ---- The real Kinect frame

TEST(FindSupportPlane, RealKinectFrameFindsTheDesk) {
  const auto dir = testing::RealDataDir() / "wg_transparent_objects_kinect_sample";
  cv::FileStorage storage((dir / "depth.xml.gz").string(), cv::FileStorage::READ);
  ASSERT_TRUE(storage.isOpened());
  cv::Mat depth;
  storage["depth_image"] >> depth;
  const datasets::CameraIntrinsics camera{525.0, 525.0, 320.5, 240.5, 640, 480};
  const std::optional<SupportPlane> desk = FindSupportPlane(depth, camera, {});
  ASSERT_TRUE(desk.has_value());
  std::printf("desk: normal (%.3f, %.3f, %.3f), offset %.3f m, %d inliers, %zu hull vertices\n",
              desk->plane.normal.x(), desk->plane.normal.y(), desk->plane.normal.z(),
              desk->plane.offset, desk->inlier_count, desk->hull_px.size());
  // The desk takes most of the sampled pixels, and the glasses' bottoms (sample README, the
  // authors' estimates) stand on it.
  EXPECT_GT(desk->inlier_count, 8000);
  EXPECT_GT(desk->plane.offset, 0.5);
  EXPECT_LT(std::abs(desk->plane.SignedDistance({0.007, -0.064, 0.869})), 0.01);
  EXPECT_LT(std::abs(desk->plane.SignedDistance({-0.030, 0.007, 0.829})), 0.01);
  // Desk pixels (left, right, near the keyboard, beside the mouse) are inside the hull; the wall
  // at the top left and the legs under the desk are not.
  for (const cv::Point p : {cv::Point(100, 300), cv::Point(80, 120), cv::Point(450, 360),
                            cv::Point(560, 120), cv::Point(300, 120)}) {
    EXPECT_EQ(desk->hull_mask.at<std::uint8_t>(p), 255) << p;
  }
  for (const cv::Point p : {cv::Point(15, 20), cv::Point(400, 465), cv::Point(630, 470)}) {
    EXPECT_EQ(desk->hull_mask.at<std::uint8_t>(p), 0) << p;
  }
}

}  // namespace
}  // namespace glassbench::engine
