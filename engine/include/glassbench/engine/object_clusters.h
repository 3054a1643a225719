#pragma once
// The objects above the table as depth clusters: the front end the depth-based baselines share
// (depth_icp, ppf). Per observation:
//  1. the support plane (table) by RANSAC (support_plane.h);
//  2. the valid-depth points (every stride_px-th pixel, point_cloud.h) in a height band above the
//     plane and inside the table's hull, split into objects by connected components on the pixel
//     grid (ClusterGridPoints).
// Without the plane (use_support_plane false) every valid point is kept: either clustered as
// above (the table joins the objects touching it) or taken whole as one scene.
//
// Frames: clouds and planes in the camera frame of the observation (OpenCV: x right, y down, z
// forward), metres.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "glassbench/datasets/camera.h"
#include "glassbench/engine/method_options.h"
#include "glassbench/engine/point_cloud.h"
#include "glassbench/engine/pose_estimator.h"
#include "glassbench/engine/support_plane.h"

namespace glassbench::engine {

struct ObjectClusterOptions {
  // The table fit (support_plane.h); its defaults suit Kinect-like sensors from 0.5 to 2 m.
  SupportPlaneOptions support_plane;
  // Find the table and keep only points above it, inside its hull. False for the rows without the
  // plane ("depth_icp/no-plane", "ppf/whole-scene").
  bool use_support_plane = true;
  // Back-project every stride_px-th pixel in x and y. 2: a 10 cm object at 1 m (fx 580 px) still
  // gives about 800 points, a quarter of the cost of every pixel.
  int stride_px = 2;
  // The height band above the plane of the points that belong to objects, metres. 5 mm is above
  // the table's depth noise at 1 m (the points of the table itself stay out); 0.4 m is taller than
  // every library object.
  double min_height_m = 0.005;
  double max_height_m = 0.4;
  // Grid neighbours farther apart than this in 3-D are not connected (a depth discontinuity
  // separates objects), metres. 0.01: about 3x the point spacing at 1.5 m with stride 2.
  double cluster_gap_m = 0.01;
  // Clusters with fewer points are noise (speckle, the table's edge), not objects. 100 points at
  // stride 2 are about 400 px, a 5 cm cube at 1.3 m. At least 3.
  int min_cluster_points = 100;

  // Ceres-style validator: false with "field must ... (got value)" in *error when unusable (the
  // table's fields prefixed "support_plane.").
  bool IsValid(std::string* error) const;
};

// What FindObjectClusters does with the points when use_support_plane is false.
enum class WithoutSupportPlane {
  kClusterEveryPoint,  // every valid point is clustered (depth_icp/no-plane)
  kOneScene,           // every valid point is one cluster, when there are min_cluster_points (ppf)
};

struct ObjectClusters {
  // kNoSupportPlane when the plane was asked for and none was found (cloud and clusters are then
  // empty), kNothingFound when no cluster is left, kOk otherwise.
  EstimationStatus status = EstimationStatus::kNothingFound;
  std::optional<SupportPlane> support;     // the table, when use_support_plane
  PointCloud cloud;                        // the observation's grid cloud (camera frame)
  std::vector<std::vector<int>> clusters;  // ascending indices into `cloud`, by smallest index
};

// Steps 1-2 above on `depth` (CV_32FC1 metres, 0 or NaN = invalid) seen by `camera`; the cloud has
// grid normals when `with_normals`. Adds the wall times of the stages "support_plane" (when
// use_support_plane) and "clustering" (unless no plane was found) to `stage_times` (may be null).
// Throws glassbench::Error for a wrong depth image or invalid options.
ObjectClusters FindObjectClusters(const cv::Mat& depth, const datasets::CameraIntrinsics& camera,
                                  const ObjectClusterOptions& options, bool with_normals,
                                  WithoutSupportPlane without_plane,
                                  std::vector<datasets::StageTime>* stage_times);

// Binds the options of ObjectClusterOptions that a method exposes (use_support_plane, stride_px,
// min_height_m, max_height_m, cluster_gap_m, min_cluster_points, in this order) into a method's
// table, `clusters` giving the method's ObjectClusterOptions member. `use_support_plane_help` says
// what the plane does in that method; `min_cluster_points_lo` is the lower end of
// min_cluster_points' range (the method's IsValid must refuse what lies below it).
template <typename T>
OptionBinder<T>& BindObjectClusterOptions(OptionBinder<T>& b,
                                          std::function<ObjectClusterOptions&(T&)> clusters,
                                          std::string use_support_plane_help,
                                          std::int64_t min_cluster_points_lo = 3) {
  return b
      .Bool("use_support_plane", std::move(use_support_plane_help),
            [clusters](T& o) -> bool& { return clusters(o).use_support_plane; })
      .Int("stride_px", 1, 16, "back-project every stride_px-th pixel in x and y",
           [clusters](T& o) -> int& { return clusters(o).stride_px; })
      .Double("min_height_m", 0.0, 1.0, "lowest object point above the table, m",
              [clusters](T& o) -> double& { return clusters(o).min_height_m; })
      .Double("max_height_m", 0.0, 5.0, "highest object point above the table, m",
              [clusters](T& o) -> double& { return clusters(o).max_height_m; })
      .Double("cluster_gap_m", 0.0001, 1.0, "3-D gap that separates grid neighbours' clusters, m",
              [clusters](T& o) -> double& { return clusters(o).cluster_gap_m; })
      .Int("min_cluster_points", min_cluster_points_lo, 10000000,
           "clusters with fewer points are dropped",
           [clusters](T& o) -> int& { return clusters(o).min_cluster_points; });
}

}  // namespace glassbench::engine
