#pragma once
// Reconstruction by revolution, papers/001 section 4.2 (specs/001.md S8-S9): the axis of a
// surface of revolution standing on the table, triangulated from the image lines of its
// silhouette's axis in side views of known pose; the radius profile r(h) from each side view's
// half-widths; the revolved point cloud (Fig. 8); the radius profile of a trained model; and the
// profile distance that picks the obj_id of a BOP row (a glassbench addition: BOP rows need one).
//
// Frames: world (the sequence's world_from_cam), metres; `up_in_world` is the table normal
// (unit), the axis direction of an upright object.

#include <optional>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "glassbench/datasets/camera.h"
#include "glassbench/datasets/mesh.h"
#include "glassbench/datasets/object_model.h"
#include "glassbench/datasets/rigid.h"

namespace glassbench::engine {

// One side view's observation of the axis: its camera and the image line of the axis
// (homogeneous, l . (u, v, 1) = 0).
struct AxisObservation {
  datasets::CameraIntrinsics intrinsics;
  datasets::Rigid3d cam_from_world;
  cv::Vec3d line;
};

// The world line {point + s up} parallel to `up_in_world` whose projections best fit every view's
// axis line: each line back-projects to the world plane pi_i = P_i^T l_i (P_i = K [R | t]
// cam_from_world); a point p + s up lies in every plane for all s when n_i . p = -d_i; p is solved
// in least squares over the views within the plane through `origin_in_world` perpendicular to
// up. Exact for noise-free lines of >= 2 views whose planes are not parallel. Returns the point
// of the line in that plane, or nullopt with fewer than 2 views or parallel planes.
std::optional<Eigen::Vector3d> TriangulateVerticalAxis(const std::vector<AxisObservation>& views,
                                                       const Eigen::Vector3d& up_in_world,
                                                       const Eigen::Vector3d& origin_in_world);

// The image distance (px) of the vertical line through `point_in_world` from each view's axis line,
// measured at the projection of that point.
std::vector<double> AxisResidualsPx(const std::vector<AxisObservation>& views,
                                    const Eigen::Vector3d& point_in_world);

// TriangulateVerticalAxis, then, while more than two views remain and the largest residual exceeds
// max_residual_px, one view dropped and the axis solved again (one side view's silhouette merged
// with a neighbour's region moves its line by tens of px). Least squares spreads one view's error
// over all residuals, and one redundant view can tell that a view is wrong but not which: the view
// dropped is the one whose removal puts the axis nearest (across `up`) to `prior_in_world`, an
// independent guess (the reference view's base point). `used` (optional) gets the indices of the
// views kept.
std::optional<Eigen::Vector3d> TriangulateVerticalAxisRobust(
    const std::vector<AxisObservation>& views, const Eigen::Vector3d& up_in_world,
    const Eigen::Vector3d& origin_in_world, double max_residual_px,
    const Eigen::Vector3d& prior_in_world, std::vector<std::size_t>* used = nullptr);

// A radius profile r(h) on bins of `bin_m` from the base (h = (i + 0.5) bin_m); r < 0 marks a bin
// without data.
struct RadiusProfile {
  double bin_m = 0.002;
  std::vector<double> radius_m;
  double Height() const { return bin_m * static_cast<double>(radius_m.size()); }
};

// The largest distance from the up axis (through base_point_in_obj along up_axis_in_obj) of the
// model's surface in each bin of height above the base point (the spec's r_m): its vertices and
// points along its edges every half bin (the spec says vertices, but a straight glass's outer wall
// has vertices at its two ends only, and the bins between would see only the inner wall).
RadiusProfile ModelRadiusProfile(const datasets::ObjectModel& model, double bin_m);

// The radii a side view gives (S8): per silhouette row at `along` px from the axis's base row
// `v_base` (positive upwards: h = (v_base - v) d / f_y) with half-width w px, r = d sin(atan(w /
// f_x)), where d is the horizontal distance of the camera centre from the axis. The rows are
// accumulated (summed) into `sum` / `count` per bin of `bin_m` (both resized as needed).
void AccumulateSideViewRadii(const std::vector<double>& row_v_px,
                             const std::vector<double>& half_width_px, double v_base_px,
                             double distance_m, const datasets::CameraIntrinsics& intrinsics,
                             double bin_m, std::vector<double>* sum, std::vector<int>* count);
// The mean per bin of accumulated radii (bins without a sample: -1).
RadiusProfile MeanProfile(const std::vector<double>& sum, const std::vector<int>& count,
                          double bin_m);

// D(m) = mean over the bins up to the taller profile's top of |r_est(h) - r_m(h)|, with r = 0
// above a profile's top; bins where `estimate` has no data are skipped. Metres; +inf when no bin
// can be compared. Both must have the same bin.
double ProfileDistance(const RadiusProfile& estimate, const RadiusProfile& model);

// The surface of revolution of a profile (Fig. 8): every bin's circle at `step_deg` steps, in the
// object frame (origin on the base, z up), as a point cloud (bins without data skipped).
datasets::TriangleMesh RevolveProfile(const RadiusProfile& profile, double step_deg);

}  // namespace glassbench::engine
