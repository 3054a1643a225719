#pragma once
// papers/003 section IV-C and VI, eq. 2: the multi-view log-odds occupancy grid that narrows down
// where a transparent object is (specs/003.md section 4). Cells are independent,
// P(y | z_1:i, a_1:i) = prod_k P(y_k | z_1:i, a_1:i); per cell log-odds l_k += l(z_i, a_i), l_0 =
// 0, P = 1 / (1 + e^-l). Per view (a_i = world_from_cam) and voxel centre X projected to pixel (u,
// v) at camera depth z_X with measured depth d:
//  - d > 0 and z_X < d - surface_tolerance_m: free (l_free);
//  - |z_X - d| <= surface_tolerance_m: an opaque surface (a second grid, l_opaque);
//  - d = 0 and (u, v) in a transparent candidate: l_transparent, for z_X in front of the table
//    (the grid holds z >= 0 only: the table is world z = 0);
//  - otherwise (an explained shadow or band, out of view): no update.
// The transparent region: P > 0.5 and a candidate in at least min_candidate_views views (own).
//
// Frames: world (z up, the table z = 0), metres.

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "glassbench/datasets/camera.h"
#include "glassbench/datasets/rigid.h"

namespace glassbench::engine {

struct OccupancyGridOptions {
  // Own (spec 4): 0.40 x 0.40 x 0.30 m at 5 mm over the track centre, z >= 0.
  double size_x_m = 0.40, size_y_m = 0.40, size_z_m = 0.30;
  double voxel_m = 0.005;
  double surface_tolerance_m = 0.02;
  // Free evidence log(0.1 / 0.9). A measured departure from the spec's log(0.35 / 0.65): with it
  // the voxels within about 1 cm of a transparent solid, candidates in some 60 % of an orbit's
  // views, outweigh their free views and stay (IoU 0.63 against 0.88 on the noise-free cylinder
  // orbit of tests/unit/engine_unmeasurable_area_test.cc): the paper's volume intersection [13]
  // carves a voxel that any view sees through.
  double l_free = -2.1972245773362196;
  double l_transparent = 0.4054651081081644;  // log(0.6 / 0.4)
  double l_opaque = 0.85;
  int min_candidate_views = 3;

  bool IsValid(std::string* error) const;
};

class OccupancyGrid {
 public:
  // The grid centred at (centre_xy, 0) in x and y, from z = 0 up.
  OccupancyGrid(const Eigen::Vector2d& centre_xy, const OccupancyGridOptions& options);

  // One view: `depth` CV_32FC1 metres (0 = none), `candidates` CV_8UC1 (255 = an unexplained
  // invalid pixel of a transparent candidate), both of camera's size.
  void Integrate(const cv::Mat& depth, const cv::Mat& candidates,
                 const datasets::CameraIntrinsics& camera, const datasets::Rigid3d& world_from_cam);

  int nx() const { return nx_; }
  int ny() const { return ny_; }
  int nz() const { return nz_; }
  int size() const { return nx_ * ny_ * nz_; }
  int views() const { return views_; }
  Eigen::Vector3d Centre(int index) const;  // voxel centre, world
  double TransparentProbability(int index) const;
  double OpaqueProbability(int index) const;
  int CandidateViews(int index) const { return candidate_views_[static_cast<std::size_t>(index)]; }
  // P > 0.5 and a candidate in >= min_candidate_views views.
  bool Transparent(int index) const;
  std::vector<int> TransparentVoxels() const;
  // The index of the voxel holding `p_in_world`, or -1 outside.
  int IndexOf(const Eigen::Vector3d& p_in_world) const;
  const OccupancyGridOptions& options() const { return options_; }
  Eigen::Vector3d origin() const { return origin_; }

  // PLY (ASCII) of the transparent voxels' centres with property p; written atomically.
  void WritePly(const std::filesystem::path& path) const;

 private:
  OccupancyGridOptions options_;
  Eigen::Vector3d origin_;  // the min corner
  int nx_, ny_, nz_;
  int views_ = 0;
  std::vector<float> transparent_, opaque_;
  std::vector<int> candidate_views_;
};

// The point nearest every camera's optical axis in the least-squares sense (the orbit's centre,
// which the method does not otherwise know), from the views' world_from_cam.
Eigen::Vector3d AxesCentre(const std::vector<datasets::Rigid3d>& world_from_cam);

}  // namespace glassbench::engine
