#pragma once
// Point clouds from depth images and from object models: the front end every depth-based method
// shares (depth_icp, ppf, and later ones). A depth image is back-projected on a pixel grid (every
// stride-th pixel), its normals come from the neighbours on that grid, the points standing on the
// support plane are selected by their height above it and split into objects by connected
// components on the grid; a model's surface is sampled with its face normals.
//
// Frames and units: scene clouds are in the camera frame of the observation (OpenCV: x right, y
// down, z forward), model clouds in the object frame; metres. Normals are unit vectors.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "glassbench/datasets/camera.h"
#include "glassbench/datasets/mesh.h"
#include "glassbench/datasets/object_model.h"
#include "glassbench/engine/plane.h"

namespace glassbench::engine {

// Points with (optional) unit normals and (for clouds from images) the pixel each came from.
struct PointCloud {
  std::vector<Eigen::Vector3d> points;   // metres
  std::vector<Eigen::Vector3d> normals;  // unit; empty or points.size()
  std::vector<cv::Point> pixels;         // px; empty or points.size() (clouds from depth images)

  std::size_t size() const { return points.size(); }
  bool empty() const { return points.empty(); }
  bool HasNormals() const { return !normals.empty(); }
};

// The sub-cloud of `cloud` at `indices` (each field that `cloud` has).
PointCloud SelectPoints(const PointCloud& cloud, const std::vector<int>& indices);
// At most `max_points` points of `cloud`, evenly spread over its order (every k-th point, k =
// ceil(size / max_points)): deterministic, and for grid clouds spatially uniform.
PointCloud SubsampleEvenly(const PointCloud& cloud, int max_points);

// Back-projects every `stride_px`-th pixel (x and y multiples of stride_px) of `depth` (CV_32FC1,
// metres along the optical axis, 0 or NaN = invalid) that has a positive finite depth and, when
// `mask` is given (CV_8UC1 of the depth's size), a non-zero mask value. The points come in row
// order with their pixels; normals are estimated from the grid neighbours (EstimateGridNormals)
// when `with_normals`. Throws glassbench::Error for a wrong depth type or size, a stride < 1 or a
// mask of another size or type.
PointCloud DepthToPointCloud(const cv::Mat& depth, const datasets::CameraIntrinsics& camera,
                             int stride_px, const cv::Mat& mask = {}, bool with_normals = false);

// Normals of a grid cloud (DepthToPointCloud's): at each point the cross product of the central
// differences to its right/left and lower/upper grid neighbours (one-sided where a neighbour is
// missing or farther than `max_neighbour_distance_m`, a depth discontinuity), oriented towards
// the camera (n . p < 0). A point without two usable neighbours gets the viewing direction -p/|p|.
// `depth` and `stride_px` must be those the cloud was made with.
std::vector<Eigen::Vector3d> EstimateGridNormals(const PointCloud& cloud, const cv::Mat& depth,
                                                 const datasets::CameraIntrinsics& camera,
                                                 int stride_px,
                                                 double max_neighbour_distance_m = 0.02);

// `count` points uniformly distributed over the mesh surface (area-weighted triangles, uniform
// barycentric samples) with the normals of their faces (oriented by the faces' counter-clockwise
// winding, i.e. outward on the library's closed meshes): a pure function of (mesh, count, seed).
// A point cloud mesh (no faces) returns its vertices (a seeded subset when more than `count`) with
// the vertex normals, or none when it has none. Throws glassbench::Error for an empty mesh or
// count < 1.
PointCloud SampleModelSurface(const datasets::TriangleMesh& mesh, int count, std::uint64_t seed);
// The number of samples that gives one per spacing_m x spacing_m of the mesh's area (at least 1):
// a density rather than a count, so that large and small models are sampled alike. Metres.
int SampleCountForSpacing(const datasets::TriangleMesh& mesh, double spacing_m);
// The surface samples a matching method trains on: SampleModelSurface of the model's mesh seeded
// by its obj_id, `count` points, or (count 0) SampleCountForSpacing(spacing_m). Throws Error
// naming the model ("model 3 (glass)") for one without points, or without faces and normals.
PointCloud SampleModelForMatching(const datasets::ObjectModel& model, int count,
                                  double spacing_m = 0.0);

// Indices of the points whose signed height above `plane` lies in [min_height_m, max_height_m]
// and, when `hull_mask` is given (CV_8UC1; non-zero = on the table), whose pixel lies inside it:
// the objects standing on the support plane. The cloud must have pixels when a mask is given.
std::vector<int> PointsAbovePlane(const PointCloud& cloud, const Plane3d& plane,
                                  double min_height_m, double max_height_m,
                                  const cv::Mat& hull_mask = {});

// Connected components of a grid cloud (DepthToPointCloud's) restricted to `indices`: two points
// are connected when they are 8-neighbours on the stride grid and closer than `max_gap_m` in 3-D
// (a depth discontinuity separates objects). Returns the components with at least `min_points`
// points, each as ascending indices into the cloud, ordered by their smallest index (the topmost
// pixel row first): deterministic.
std::vector<std::vector<int>> ClusterGridPoints(const PointCloud& cloud,
                                                const std::vector<int>& indices, int stride_px,
                                                double max_gap_m, int min_points);

}  // namespace glassbench::engine
