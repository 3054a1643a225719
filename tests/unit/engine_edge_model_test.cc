// Silhouettes of the edge model (papers/000 section IV) against the analytic silhouette of a
// sphere.
#include "methods/lysenkov2012/edge_model.h"

#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "glassbench/datasets/mesh_ops.h"

namespace glassbench::engine {
namespace {

datasets::CameraIntrinsics Kinect() { return {525.0, 525.0, 319.5, 239.5, 640, 480}; }

EdgeModel SphereModel(double radius, bool as_point_cloud) {
  const datasets::TriangleMesh mesh = datasets::MakeGeodesicSphere(radius, 4);
  EdgeModel model;
  model.points_in_obj = mesh.vertices;
  if (as_point_cloud) {
    model.splat_radius = 0.004;
  } else {
    model.faces = mesh.faces;
  }
  model.diameter = 2 * radius;
  return model;
}

// RenderSilhouette sets the pixel of a triangle whose three corners round to one pixel (at its
// 1/16 px drawing precision) instead of calling cv::fillConvexPoly: the shortcut is exact only if
// OpenCV fills such a triangle as exactly that pixel, which this checks on random triangles (and
// that triangles across pixels do fill more, so the check can fail).
TEST(RenderSilhouette, OpenCvFillsATriangleInsideOnePixelAsThatPixel) {
  cv::RNG rng(20261224);
  int wider = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const int px = rng.uniform(1, 7), py = rng.uniform(1, 7);
    const bool inside = trial % 2 == 0;
    cv::Point tri[3];
    for (cv::Point& p : tri) {
      // Shifted coordinates that round ((v + 8) >> 4) to (px, py); or anywhere within 1.5 px.
      p = inside ? cv::Point(16 * px - 8 + rng.uniform(0, 16), 16 * py - 8 + rng.uniform(0, 16))
                 : cv::Point(16 * px - 24 + rng.uniform(0, 48), 16 * py - 24 + rng.uniform(0, 48));
    }
    cv::Mat mask = cv::Mat::zeros(8, 8, CV_8UC1);
    cv::fillConvexPoly(mask, tri, 3, cv::Scalar(255), cv::LINE_8, 4);
    if (inside) {
      ASSERT_EQ(cv::countNonZero(mask), 1) << trial;
      ASSERT_EQ(mask.at<std::uint8_t>(py, px), 255) << trial;
    } else if (cv::countNonZero(mask) > 1) {
      ++wider;
    }
  }
  EXPECT_GT(wider, 5000);
}

// A sphere of radius r whose centre lies on the optical axis at distance z projects to a disc of
// radius f r / sqrt(z^2 - r^2) around the principal point.
TEST(RenderSilhouette, SphereMeshGivesTheAnalyticDisc) {
  const double r = 0.05, z = 0.8;
  const EdgeModel model = SphereModel(r, false);
  const datasets::Rigid3d cam_from_obj(Eigen::Matrix3d::Identity(), {0, 0, z});
  const Silhouette s = RenderSilhouette(model, cam_from_obj, Kinect());
  ASSERT_FALSE(s.empty());
  const double expected_radius = 525.0 * r / std::sqrt(z * z - r * r);
  const double area = cv::countNonZero(s.mask);
  EXPECT_NEAR(std::sqrt(area / M_PI), expected_radius, 0.7);
  for (const cv::Point& p : s.contour) {
    EXPECT_NEAR(std::hypot(p.x - 319.5, p.y - 239.5), expected_radius, 1.5);
  }
}

TEST(RenderSilhouette, PointCloudSplatsJoinIntoOneBlob) {
  const double r = 0.05, z = 0.8;
  const EdgeModel model = SphereModel(r, true);
  const datasets::Rigid3d cam_from_obj(Eigen::Matrix3d::Identity(), {0, 0, z});
  SilhouetteOptions splat_options;
  splat_options.point_closing_radius_px = 0;  // discs of splat_radius, then the 3x3 closing
  const Silhouette s = RenderSilhouette(model, cam_from_obj, Kinect(), splat_options);
  ASSERT_FALSE(s.empty());
  // The splats widen the disc by about their radius (525 * 0.004 / 0.8 = 2.6 px).
  const double expected_radius = 525.0 * r / std::sqrt(z * z - r * r) + 525.0 * 0.004 / z;
  EXPECT_NEAR(std::sqrt(cv::countNonZero(s.mask) / M_PI), expected_radius, 1.5);
  std::vector<std::vector<cv::Point>> blobs;
  cv::findContours(s.mask.clone(), blobs, cv::RETR_LIST, cv::CHAIN_APPROX_NONE);
  EXPECT_EQ(blobs.size(), 1u);  // one blob, no holes
}

// The authors' way (SilhouetteOptions::point_closing_radius_px, the default): one pixel per point
// and an elliptical closing, which fills the gaps between the points without growing the outline:
// the disc keeps the sphere's analytic radius, where the splats widen it by their radius.
TEST(RenderSilhouette, PointCloudPixelsClosedKeepTheAnalyticDisc) {
  const double r = 0.05, z = 0.8;
  const EdgeModel model = SphereModel(r, true);
  const datasets::Rigid3d cam_from_obj(Eigen::Matrix3d::Identity(), {0, 0, z});
  SilhouetteOptions options;
  options.point_closing_radius_px = 10;
  const Silhouette s = RenderSilhouette(model, cam_from_obj, Kinect(), options);
  ASSERT_FALSE(s.empty());
  const double analytic = 525.0 * r / std::sqrt(z * z - r * r);
  const double radius = std::sqrt(cv::countNonZero(s.mask) / M_PI);
  EXPECT_NEAR(radius, analytic, 1.0);
  options.point_closing_radius_px = 0;
  const Silhouette splats = RenderSilhouette(model, cam_from_obj, Kinect(), options);
  EXPECT_GT(std::sqrt(cv::countNonZero(splats.mask) / M_PI), radius + 1.5);
  std::vector<std::vector<cv::Point>> blobs;
  cv::findContours(s.mask.clone(), blobs, cv::RETR_LIST, cv::CHAIN_APPROX_NONE);
  EXPECT_EQ(blobs.size(), 1u);
}

TEST(RenderSilhouette, BehindTheCameraIsEmpty) {
  const EdgeModel model = SphereModel(0.05, false);
  const datasets::Rigid3d cam_from_obj(Eigen::Matrix3d::Identity(), {0, 0, -1.0});
  EXPECT_TRUE(RenderSilhouette(model, cam_from_obj, Kinect()).empty());
}

// The points that generate the silhouette of a sphere seen on axis lie on its rim: the circle of
// tangency, where the view ray is perpendicular to the normal.
TEST(SilhouettePointIndices, SpherePointsLieOnTheRimOfTangency) {
  const double r = 0.05, z = 0.8;
  const EdgeModel model = SphereModel(r, false);
  const datasets::Rigid3d cam_from_obj(Eigen::Matrix3d::Identity(), {0, 0, z});
  const Silhouette s = RenderSilhouette(model, cam_from_obj, Kinect());
  const std::vector<int> indices = SilhouettePointIndices(model, cam_from_obj, Kinect(), s, 1.0);
  ASSERT_GT(indices.size(), 20u);
  for (int i : indices) {
    const Eigen::Vector3d p_in_cam = cam_from_obj * model.points_in_obj[i];
    const Eigen::Vector3d normal = model.points_in_obj[i].normalized();
    // cos of the angle between the view ray and the normal: 0 on the rim. A point theta off the rim
    // projects f r cos(theta) / z from the centre, so within 1 px of the 33 px contour (plus half a
    // pixel of contour rounding) means sin(theta) <= 0.35.
    EXPECT_LT(std::abs(normal.dot(p_in_cam.normalized())), 0.35);
  }
}

// The same for a point cloud drawn either way: the rim's points are found whether the contour
// passes through them (one pixel per point, closed) or lies a splat radius outside them (discs).
// Were the single-pixel contour widened by the splat radius (2.6 px here), points up to
// sin(theta) = 0.46 off the rim would be taken.
TEST(SilhouettePointIndices, PointCloudSpherePointsLieOnTheRimWhicheverWayItIsDrawn) {
  const double r = 0.05, z = 0.8;
  const EdgeModel model = SphereModel(r, true);
  const datasets::Rigid3d cam_from_obj(Eigen::Matrix3d::Identity(), {0, 0, z});
  for (int closing_radius : {10, 0}) {
    SCOPED_TRACE("point_closing_radius_px " + std::to_string(closing_radius));
    SilhouetteOptions options;
    options.point_closing_radius_px = closing_radius;
    const Silhouette s = RenderSilhouette(model, cam_from_obj, Kinect(), options);
    EXPECT_EQ(s.splatted, closing_radius == 0);
    const std::vector<int> indices = SilhouettePointIndices(model, cam_from_obj, Kinect(), s, 1.0);
    ASSERT_GT(indices.size(), 20u);
    for (int i : indices) {
      const Eigen::Vector3d p_in_cam = cam_from_obj * model.points_in_obj[i];
      EXPECT_LT(std::abs(model.points_in_obj[i].normalized().dot(p_in_cam.normalized())), 0.35);
    }
  }
}

}  // namespace
}  // namespace glassbench::engine
