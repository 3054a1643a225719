#pragma once
// The support plane (table) of papers/000 (Lysenkov, Eruhimov, Bradski 2012): found by RANSAC in
// the valid depth, it bounds where objects can be (segments off the table are dropped, as the
// authors' refineGlassMaskByTableHull) and later constrains their poses (section V-D). The
// authors' implementation (github.com/wg-perception/transparent_objects, src/tableSegmentation.cpp)
// fits the plane with PCL's RANSAC, keeps the largest Euclidean cluster of its inliers and projects
// their convex hull into the image; this is the same without PCL.
//
// Frames: points and planes are in the camera frame (OpenCV: x right, y down, z forward), metres;
// hulls and masks are in image pixels.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "glassbench/datasets/camera.h"
#include "glassbench/engine/plane.h"
#include "glassbench/engine/segmentation.h"

namespace glassbench::engine {

struct PlaneRansacOptions {
  // A point is an inlier when its distance to the plane is below this, metres. 0.015 m takes in a
  // Kinect v1's depth noise on a table up to about 2 m away (its disparity quantisation gives
  // about 1 cm steps at 2 m) but not the bottom 1.5 cm of objects standing on it.
  double inlier_threshold_m = 0.015;
  // Most 3-point samples drawn. 1000 finds a plane holding 20 % of the points with probability
  // 1 - (1 - 0.2^3)^1000 > 0.9997; fewer are drawn when `confidence` is reached earlier.
  int max_iterations = 1000;
  // Stop early once the best plane so far would have been found with this probability (the
  // adaptive RANSAC stopping rule, Hartley & Zisserman 2004, 4.7.1), in (0, 1].
  double confidence = 0.999;
  // Root seed of the sample stream (datasets::RandomStream, purpose "plane_ransac"): the samples
  // are a pure function of (seed, iteration), so a fit never depends on earlier calls or threads.
  std::uint64_t seed = 0;
  // A plane with fewer inliers (after the least-squares refit) is no plane: FitPlaneRansac returns
  // nullopt. At least 3. 50 is about 800 image pixels at the default SupportPlaneOptions stride.
  int min_inliers = 50;

  // Ceres-style validator: false with "field must ... (got value)" in *error when unusable.
  bool IsValid(std::string* error) const;
};

// RANSAC plane fit: 3-point samples from a seeded deterministic stream scored by their inlier
// count, then a least-squares refit (the smallest principal axis of the inliers' covariance) that
// is iterated twice with the inliers of the refitted plane. The normal points to the camera side:
// the result has offset >= 0, so the origin (the camera centre) has a positive signed distance.
// Returns nullopt when there are fewer than 3 points, every sample is degenerate (collinear), or
// the final plane has fewer than options.min_inliers inliers. `inliers`, when given, receives the
// indices into `points` (ascending) of the final plane's inliers (cleared when nullopt). Throws
// glassbench::Error on invalid options.
std::optional<Plane3d> FitPlaneRansac(const std::vector<Eigen::Vector3d>& points,
                                      const PlaneRansacOptions& options,
                                      std::vector<int>* inliers = nullptr);

struct SupportPlaneOptions {
  // RANSAC of the plane fit. Its min_inliers counts sampled pixels (see stride_px).
  PlaneRansacOptions ransac;
  // Only every stride_px-th pixel in x and y is back-projected: 4 gives at most 19,200 samples of
  // a 640x480 frame, plenty for a table, at a sixteenth of the cost of every pixel. At least 1.
  int stride_px = 4;
  // A plane whose normal makes a larger angle with the line of sight (from its inliers' centroid to
  // the camera) is not a support plane: it is seen edge-on (a wall beside the camera, the side of
  // a box). Degrees in (0, 90]; 80 allows a table seen at a grazing 10 degrees.
  double max_view_angle_deg = 80.0;
  // How many planes may be tried: when the largest plane is seen edge-on, its inliers are removed
  // and the largest of the rest is tried, up to this many planes in all. At least 1.
  int max_attempts = 3;
  // Keep only the largest 8-connected cluster (on the stride grid) of the plane's inlier pixels for
  // the hull, as the authors keep the largest Euclidean cluster: a far wall or another surface
  // that is coplanar with the table by chance would otherwise stretch the hull over the image.
  bool largest_cluster_only = true;

  // Ceres-style validator: false with "field must ... (got value)" in *error when unusable.
  bool IsValid(std::string* error) const;
};

// The support plane in one frame and where it lies in the image.
struct SupportPlane {
  Plane3d plane;  // camera frame, normal towards the camera (offset > 0)
  // Convex hull (cv::convexHull) of the table's sampled inlier pixels, px: it lies inside the
  // table's image by up to stride_px - 1 px.
  std::vector<cv::Point> hull_px;
  cv::Mat hull_mask;     // CV_8UC1, full frame, 255 inside the filled hull
  int inlier_count = 0;  // RANSAC inliers among the sampled pixels (whole plane)
};

// Finds the table in `depth` (CV_32FC1 metres, 0 or NaN = invalid, of camera.width x
// camera.height): back-projects every options.stride_px-th valid pixel, fits the largest plane
// (FitPlaneRansac), skips planes seen more edge-on than options.max_view_angle_deg (up to
// options.max_attempts planes), and returns the plane with the convex hull of its inlier pixels
// (of their largest cluster when options.largest_cluster_only). Returns nullopt when no plane
// qualifies. Throws glassbench::Error on a wrong depth type or size, invalid intrinsics or
// options.
std::optional<SupportPlane> FindSupportPlane(const cv::Mat& depth,
                                             const datasets::CameraIntrinsics& camera,
                                             const SupportPlaneOptions& options);

// True when the segment's centroid (Segment::centroid_px) lies inside or on the table's hull
// (SupportPlane::hull_px). The pipeline drops segments off the table, as the authors'
// refineGlassMaskByTableHull (which tests the contour's centroid the same way).
bool SegmentOnTable(const Segment& segment, const SupportPlane& support);
// The same test for any image point (px): inside or on the hull; false when the hull has fewer than
// 3 points.
bool PointOnTable(const cv::Point2d& point_px, const SupportPlane& support);

}  // namespace glassbench::engine
