#include "glassbench/engine/object_clusters.h"

#include <cmath>

#include "glassbench/datasets/error.h"

namespace glassbench::engine {

bool ObjectClusterOptions::IsValid(std::string* error) const {
  std::string sub;
  if (!support_plane.IsValid(&sub)) return FailValidation(error, "support_plane." + sub);
  if (stride_px < 1)
    return FailValidation(error, "stride_px must be >= 1 (got " + std::to_string(stride_px) + ")");
  if (!(min_height_m >= 0.0) || !(max_height_m > min_height_m) || !std::isfinite(max_height_m)) {
    return FailValidation(error, "max_height_m must be finite and > min_height_m >= 0 (got " +
                                     std::to_string(min_height_m) + ", " +
                                     std::to_string(max_height_m) + ")");
  }
  if (!(cluster_gap_m > 0.0)) {
    return FailValidation(error,
                          "cluster_gap_m must be > 0 (got " + std::to_string(cluster_gap_m) + ")");
  }
  if (min_cluster_points < 3) {
    return FailValidation(
        error, "min_cluster_points must be >= 3 (got " + std::to_string(min_cluster_points) + ")");
  }
  return true;
}

ObjectClusters FindObjectClusters(const cv::Mat& depth, const datasets::CameraIntrinsics& camera,
                                  const ObjectClusterOptions& options, bool with_normals,
                                  WithoutSupportPlane without_plane,
                                  std::vector<datasets::StageTime>* stage_times) {
  std::string why;
  if (!options.IsValid(&why))
    throw Error("FindObjectClusters", "invalid ObjectClusterOptions: " + why);
  std::vector<datasets::StageTime> unused;
  if (stage_times == nullptr) stage_times = &unused;
  ObjectClusters out;
  if (options.use_support_plane) {
    StageTimer timer(stage_times, "support_plane");
    out.support = FindSupportPlane(depth, camera, options.support_plane);
    if (!out.support) {
      out.status = EstimationStatus::kNoSupportPlane;
      return out;
    }
  }
  {
    StageTimer timer(stage_times, "clustering");
    out.cloud = DepthToPointCloud(depth, camera, options.stride_px, {}, with_normals);
    const std::size_t n = out.cloud.size();
    if (!out.support && without_plane == WithoutSupportPlane::kOneScene) {
      if (static_cast<int>(n) >= options.min_cluster_points) {
        out.clusters.emplace_back(n);
        for (std::size_t i = 0; i < n; ++i) out.clusters.back()[i] = static_cast<int>(i);
      }
    } else {
      std::vector<int> candidates;
      if (out.support) {
        candidates = PointsAbovePlane(out.cloud, out.support->plane, options.min_height_m,
                                      options.max_height_m, out.support->hull_mask);
      } else {
        candidates.resize(n);
        for (std::size_t i = 0; i < n; ++i) candidates[i] = static_cast<int>(i);
      }
      out.clusters = ClusterGridPoints(out.cloud, candidates, options.stride_px,
                                       options.cluster_gap_m, options.min_cluster_points);
    }
  }
  out.status = out.clusters.empty() ? EstimationStatus::kNothingFound : EstimationStatus::kOk;
  return out;
}

}  // namespace glassbench::engine
