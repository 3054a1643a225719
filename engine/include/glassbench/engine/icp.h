#pragma once
// Rigid ICP of a source point set (an observed cloud) onto a target surface (a model's surface
// samples with normals): Besl & McKay 1992 (point-to-point, closed-form Kabsch/Umeyama steps) and
// Chen & Medioni 1992 (point-to-plane, one Gauss-Newton step of the linearised residuals
// n_q . (R p + t - q) per iteration, a 6x6 normal-equation solve). Correspondences are exact
// nearest neighbours (a nanoflann k-d tree over the target, kept out of this header), limited by
// a maximum distance that shrinks from max_correspondence_m to min_correspondence_m over the
// first half of the iterations (coarse-to-fine, so that a start 2 cm off still converges while
// the final fit ignores clutter beyond 5 mm).
//
// Frames: `target_from_source` maps source points into the target frame (for an observed cloud
// in the camera frame and a model in the object frame, obj_from_cam; cam_from_obj is its
// inverse). Metres.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "glassbench/datasets/rigid.h"

namespace glassbench::engine {

enum class IcpMetric { kPointToPoint, kPointToPlane };
std::string_view ToString(IcpMetric metric);  // "point_to_point", "point_to_plane"

struct IcpOptions {
  IcpMetric metric = IcpMetric::kPointToPlane;
  // Iterations at most. 30: from a 2 cm / 10 degree start point-to-plane converges in 5-15.
  int max_iterations = 30;
  // Correspondence distance of the first iteration, metres: the largest start error ICP is meant
  // to recover. 0.02 covers the offset of a visible-surface centroid from an object's axis.
  double max_correspondence_m = 0.02;
  // Correspondence distance from the middle iteration on, and the inlier distance of the result's
  // fitness and RMS, metres. 0.005 is about twice a Kinect v1's depth noise at 1 m.
  double min_correspondence_m = 0.005;
  // Stop when an iteration moves the source by less than this (rotation in radians plus
  // translation in metres) once the distance has reached min_correspondence_m.
  double convergence_step = 1e-6;
  // Nearest target points examined per source point when `viewpoint_in_source` is given (the
  // first one facing the viewpoint is the correspondence): a thin wall's far side is that close.
  int neighbours = 4;

  // Ceres-style validator: false with "field must ... (got value)" in *error when unusable.
  bool IsValid(std::string* error) const;
};

// The ICP refinement settings of the methods that end with ICP against the model (depth_icp,
// linemod), checked under the names their option tables give them: icp_iterations >= 1,
// 0 < min_correspondence_m <= max_correspondence_m (finite), model_sample_spacing_m >= 0.5 mm.
// False with "NAME must ... (got VALUE)" in *error.
bool ValidIcpRefinement(int icp_iterations, double min_correspondence_m,
                        double max_correspondence_m, double model_sample_spacing_m,
                        std::string* error);

struct IcpResult {
  datasets::Rigid3d target_from_source;
  int iterations = 0;
  bool converged = false;  // the step fell below convergence_step before max_iterations
  // Evaluated at the final pose with min_correspondence_m: the fraction of source points with a
  // correspondence (in [0, 1]), their count and the RMS of their distances (point-to-plane: the
  // distances along the target normals), metres.
  double fitness = 0.0;
  int inliers = 0;
  double rms_m = 0.0;
};

// A target surface: points with unit normals (normals are required by kPointToPlane and by the
// visibility test) and the k-d tree over them. Build once per model; Align is const and
// thread-safe.
class IcpTarget {
 public:
  // Throws glassbench::Error when `points` is empty or `normals` is neither empty nor of its
  // size.
  IcpTarget(std::vector<Eigen::Vector3d> points, std::vector<Eigen::Vector3d> normals);
  ~IcpTarget();
  IcpTarget(IcpTarget&&) noexcept;
  IcpTarget& operator=(IcpTarget&&) noexcept;
  IcpTarget(const IcpTarget&) = delete;
  IcpTarget& operator=(const IcpTarget&) = delete;

  const std::vector<Eigen::Vector3d>& points() const;
  const std::vector<Eigen::Vector3d>& normals() const;

  // Aligns `source` onto the target from `initial_target_from_source`. With
  // `viewpoint_in_source` (the camera centre: the origin for a cloud in the camera frame), target
  // points whose normal faces away from the viewpoint at the current pose are never matched (the
  // back and the inner walls of a model, which the camera cannot have seen). Throws
  // glassbench::Error for invalid options, and for kPointToPlane or a viewpoint without normals.
  // An empty source, or one without correspondences, returns the initial pose with fitness 0.
  IcpResult Align(const std::vector<Eigen::Vector3d>& source,
                  const datasets::Rigid3d& initial_target_from_source, const IcpOptions& options,
                  const std::optional<Eigen::Vector3d>& viewpoint_in_source = std::nullopt) const;

  // The fitness, inlier count and RMS of `source` at `target_from_source` with correspondences
  // within `max_distance_m` (as IcpResult's, without moving it; iterations = 0). The visibility
  // test as in Align.
  IcpResult Evaluate(const std::vector<Eigen::Vector3d>& source,
                     const datasets::Rigid3d& target_from_source, double max_distance_m,
                     IcpMetric metric = IcpMetric::kPointToPlane,
                     const std::optional<Eigen::Vector3d>& viewpoint_in_source = std::nullopt,
                     int neighbours = 4) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace glassbench::engine
