#pragma once
// The inputs of papers/002's pose network, built without the networks (specs/002.md section 1): the
// plane depth of the support plane at a pixel (S3), the per-pixel normals (S2: ground truth as an
// oracle, the same with a smooth angular noise field, or none) and the extended point cloud, 500
// sampled mask pixels each with its pixel position, normal and plane depth (E1-E2), and the
// model's side: area-weighted surface samples with outward normals, the contact set and the 60
// rotation anchors of the icosahedral group (E4).
//
// Frames: camera frame of the observation (OpenCV: x right, y down, z forward), metres; pixels
// with integer coordinates at pixel centres (as CameraIntrinsics::Project).

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "glassbench/datasets/camera.h"
#include "glassbench/datasets/object_model.h"
#include "glassbench/engine/plane.h"
#include "glassbench/engine/point_cloud.h"

namespace glassbench::engine::xu2020 {

// Z_pl(u, v) = -o / (n^T K^-1 [u v 1]^T): the depth (along the optical axis) at which the ray of
// pixel (u, v) meets `plane`. NaN when the ray does not meet the plane's camera side in front of
// the camera (n^T K^-1 [u v 1] >= 0).
double PlaneDepth(const Plane3d& plane, const datasets::CameraIntrinsics& camera, double u,
                  double v);

// One element e_i of the extended point cloud.
struct ExtendedPoint {
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();   // (u, v), px
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // unit, camera frame; zero without normals
  double plane_depth = 0.0;                          // Z_pl(u, v), metres; NaN without a plane
};

// `count` pixels of `mask` (CV_8UC1, non-zero = set), each with its normal from `normals` (CV_32FC3
// camera frame, or empty: none) and its plane depth (`plane`, or none): without replacement when
// the mask has at least `count` pixels (a seeded partial Fisher-Yates shuffle), else every pixel
// and then seeded draws with replacement. Pixels whose normal is zero (no surface) are skipped
// when normals are given. A pure function of its arguments (seed included). Empty when the mask
// has no usable pixel.
std::vector<ExtendedPoint> BuildExtendedCloud(const cv::Mat& mask, const cv::Mat& normals,
                                              const std::optional<Plane3d>& plane,
                                              const datasets::CameraIntrinsics& camera, int count,
                                              std::uint64_t seed);

// `normals` (CV_32FC3, unit or zero) each turned by a smooth random tangent vector: two seeded
// white Gaussian fields, blurred with a Gaussian of `correlation_px` and rescaled to unit standard
// deviation, give the tangent components (a t1 + b t2) sigma / sqrt(2) (so the RMS angle is
// sigma_deg); n' = cos|d| n + sin|d| d / |d|. Zero normals stay zero. sigma_deg 0 returns a copy.
cv::Mat PerturbNormals(const cv::Mat& normals, double sigma_deg, double correlation_px,
                       std::uint64_t seed);

// The 60 rotations of the icosahedral group, turned so that one of its 5-fold axes is the z axis
// (a rotationally symmetric model about z then merges them into 12): papers/002's 60 anchors.
std::vector<Eigen::Matrix3d> IcosahedralRotations();

// What the fit knows of one model.
struct FitModel {
  int obj_id = 0;
  PointCloud samples;                 // obj frame, area-weighted, outward face normals
  std::vector<Eigen::Vector3d> base;  // contact set B: support points of the hull, obj frame
  Eigen::Vector3d box_centre = Eigen::Vector3d::Zero();  // centre of the bounding box, obj frame
  double sample_spacing_m = 0.0;         // sqrt(area / samples): the mean distance between samples
  std::vector<Eigen::Matrix3d> anchors;  // the icosahedral rotations, merged under the symmetry
  std::vector<double> anchor_area_1m;    // ProjectedAreaAt1m of each anchor
  double diameter_m = 0.0;
};

// The model's samples (SampleModelSurface, `num_samples`, seeded by obj_id), the contact set (for
// 100 Fibonacci directions the vertex farthest along it, de-duplicated) and the anchors (one of
// each set of anchors equal up to a symmetry of the model within 3 degrees): the 60 icosahedral
// rotations (anchor_grids 1, the paper's count) or those and the same turned by 22 degrees about
// a generic axis (2: 120, own; LM converges from about 30 degrees, the 60 lie up to ~40 degrees
// from a pose). Throws Error for a model without faces.
// The area of the convex hull of the samples' projections in normalised image units (fx = fy = 1,
// no principal point), with `rotation` applied about the box centre placed 1 m along the optical
// axis: times fx fy, a camera's projected area at 1 m.
double ProjectedAreaAt1m(const FitModel& model, const Eigen::Matrix3d& rotation);

FitModel MakeFitModel(const datasets::ObjectModel& model, int num_samples, int anchor_grids = 1);

}  // namespace glassbench::engine::xu2020
