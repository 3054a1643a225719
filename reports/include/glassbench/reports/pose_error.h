#pragma once
// Pose errors exactly as the BOP toolkit computes them (../shared/METRICS.md;
// bop_toolkit_lib/pose_error.py, misc.py, eval_calc_errors.py), so that a user can cross-check any
// number. Pure functions of the model points, the symmetry set, the intrinsics and the two poses.
// Frames: both poses are cam_from_obj; points are in the object frame, metres.

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "glassbench/datasets/camera.h"
#include "glassbench/datasets/object_model.h"
#include "glassbench/datasets/rigid.h"
#include "glassbench/reports/vsd.h"

namespace glassbench::reports {

using datasets::CameraIntrinsics;
using datasets::Rigid3d;

struct ErrorModelOptions {
  // Angular step of the continuous symmetries, radians (the toolkit's max_sym_disc_step = 0.01
  // gives 315 rotations per continuous symmetry).
  double symmetry_step = 0.01;
  // The k-d tree and the grid (its cell lists built when a query first lands in a cell) that ADD-S
  // (and NearestDistance) need. Without them only ADD, MSSD, MSPD and the angles can be computed
  // (ADD-S is then an internal error).
  bool nearest_neighbours = true;
};

// What the errors of one object need, prepared once per model: the point set M (the model's eval
// points), one exact k-d tree over M in the model frame (nanoflann, kept out of this header), the
// full symmetry set S (identity first) and the diameter. Safe to share between threads: the only
// part built after construction, the nearest-neighbour grid's cell lists, is built on first use
// under a lock and its values do not depend on which thread or query built it.
class ErrorModel {
 public:
  explicit ErrorModel(const datasets::ObjectModel& model, const ErrorModelOptions& options = {});
  ~ErrorModel();
  ErrorModel(ErrorModel&&) noexcept;
  ErrorModel& operator=(ErrorModel&&) noexcept;

  int obj_id() const { return obj_id_; }
  double diameter() const { return diameter_; }
  const std::vector<Eigen::Vector3d>& points() const { return points_; }
  const std::vector<Rigid3d>& symmetries() const { return symmetries_; }
  const Eigen::Vector3d& up_axis() const { return up_axis_; }
  // Distance from p (model frame) to the nearest point of M, exact.
  double NearestDistance(const Eigen::Vector3d& p_in_obj) const;

 private:
  struct Index;
  // ADD-S's model-frame path (R^ orthonormal), and the reference path's nearest camera-frame
  // distance of one point by the k-d tree (R^ not orthonormal).
  double AddSOrthonormal(const Rigid3d& est, const Rigid3d& gt) const;
  void RequireNearest() const;
  double SkewNearestSquaredByTree(const Rigid3d& est, const Eigen::Vector3d& p,
                                  const Eigen::Matrix3d& r_inverse, double s_min,
                                  std::vector<std::pair<std::uint32_t, double>>* found) const;
  // The metrics that loop over M use the index's cache-friendly copies of it.
  friend double AddS(const ErrorModel& model, const Rigid3d& est, const Rigid3d& gt);
  friend double AddSReference(const ErrorModel& model, const Rigid3d& est, const Rigid3d& gt);
  friend double Mssd(const ErrorModel& model, const Rigid3d& est, const Rigid3d& gt);
  friend double Mspd(const ErrorModel& model, const CameraIntrinsics& k, const Rigid3d& est,
                     const Rigid3d& gt);
  int obj_id_ = 0;
  double diameter_ = 0.0;
  std::vector<Eigen::Vector3d> points_;
  std::vector<Rigid3d> symmetries_;
  Eigen::Vector3d up_axis_ = Eigen::Vector3d::UnitZ();
  std::unique_ptr<Index> index_;
};

// ADD: mean over x in M of |(R^ x + t^) - (R- x + t-)|, metres.
double Add(const ErrorModel& model, const Rigid3d& est, const Rigid3d& gt);
// ADD-S: mean over x in M of min over y in M of |(R- x + t-) - (R^ y + t^)|, metres (ground truth
// to estimate; the k-d tree is queried with R^T ((R- x + t-) - t^)).
// A rotation R^ that is not orthonormal (any rotation read from a file) is used as given, as the
// toolkit does: the distances are camera-frame ones, |R^ y + t^ - (R- x + t-)|.
double AddS(const ErrorModel& model, const Rigid3d& est, const Rigid3d& gt);
// The same value, bit for bit, by the path ADD-S took before its skew lists (a k-d tree 1-NN and
// radius search per point when R^ is not orthonormal): the reference that tests and
// pose_error_benchmark compare AddS with.
double AddSReference(const ErrorModel& model, const Rigid3d& est, const Rigid3d& gt);
// MSSD: min over S of max over M of |(R^ x + t^) - (R- (Rs x + ts) + t-)|, metres.
double Mssd(const ErrorModel& model, const Rigid3d& est, const Rigid3d& gt);
// MSPD: the same with image distances |pi(K, .) - pi(K, .)|, pixels (not scaled by image width).
double Mspd(const ErrorModel& model, const CameraIntrinsics& k, const Rigid3d& est,
            const Rigid3d& gt);
// re = acos(clip((trace(R^ R-^T) - 1) / 2, -1, 1)), degrees.
double RotationErrorDeg(const Rigid3d& est, const Rigid3d& gt);
// te = |t- - t^|, metres.
double TranslationError(const Rigid3d& est, const Rigid3d& gt);
// The angle between the up axes R^ u and R- u, degrees (what papers/000 scores for rotationally
// symmetric objects instead of re).
double UpAxisAngleDeg(const Eigen::Vector3d& up_axis_in_obj, const Rigid3d& est, const Rigid3d& gt);

struct PoseErrors {
  double add = 0.0, adds = 0.0, mssd = 0.0;  // metres
  double mspd_px = 0.0;
  double re_deg = 0.0, te = 0.0, up_angle_deg = 0.0;
  // ADD-S of the estimate with its translation replaced by the ground truth's (t^ := t-): the
  // rotation-only ("3DoF") error of papers/002 section 4.5, metres; never prefiltered. NaN in
  // evaluation folders written before it existed.
  double adds_rotation = 0.0;
  // VSD (vsd.h), one error per tau of VsdTaus(); NaN where it was not computed (no depth image, no
  // renderer, or an evaluation folder written before it existed).
  VsdErrors vsd = NotComputedVsd();
};

// Which errors to compute. te, re and the up-axis angle always are (they cost nothing); a metric
// left out is NaN ("not computed", as VSD is without a depth image).
struct ErrorMetrics {
  bool add = true, adds = true, adds_rotation = true, mssd = true, mspd = true;
  bool vsd = true;  // Evaluate's (ComputePoseErrors has no renderer)
  bool operator==(const ErrorMetrics&) const = default;
};

// "all" (every metric), "bop19" (mssd, mspd, vsd) or a comma-separated list of add, adds,
// adds_rotation, mssd, mspd, vsd (and those two words); Error for anything else or an empty list.
ErrorMetrics ErrorMetricsFromList(std::string_view list);
// The names of the metrics `m` computes, in the order above ("add,adds,...").
std::string ErrorMetricsList(const ErrorMetrics& m);

struct PoseErrorOptions {
  bool prefilter = true;  // the toolkit's te >= diameter pre-filter
  ErrorMetrics metrics;
  // ADD-S by AddSReference (the path before the skew lists; the same values, slower).
  bool reference_adds = false;
};

// Every error of one estimate / ground-truth pair. With `prefilter` (the toolkit's
// eval_calc_errors.py) ADD, ADD-S and MSSD are +inf when te >= diameter.
PoseErrors ComputePoseErrors(const ErrorModel& model, const CameraIntrinsics& k, const Rigid3d& est,
                             const Rigid3d& gt, bool prefilter = true);
PoseErrors ComputePoseErrors(const ErrorModel& model, const CameraIntrinsics& k, const Rigid3d& est,
                             const Rigid3d& gt, const PoseErrorOptions& options);

constexpr double kInfiniteError = std::numeric_limits<double>::infinity();

}  // namespace glassbench::reports
