#pragma once
// The geometric steps of teng_surface (papers/004, Teng & Xiao 2014, section III-B; spec 004
// S4, S5, S7), each a free function so that it can be tested alone:
//  - KnnLabels: the k-nearest-neighbour labelling of a surface segment's signature against the
//    database (section IV: "labeled by the most voted label among its most similar k surface
//    segments", Euclidean distance), exact (cv::BFMatcher), ties to the label of the nearest.
//  - EstimateRigidRansac: the object pose from 3D key-point matches, "SVD [8] and RANSAC":
//    3-pair samples, the closed-form least-squares rotation and translation (Arun et al.,
//    Eigen::umeyama without scale), refit on the inliers, and the paper's "singular problem"
//    (key points along a line) rejected by the second singular value of the inliers.
//  - SurfaceFitness: eq. 1, fitness(s) = (1/N) sum_i ||q_i - p(q_i)||, the mean distance from a
//    segment's points to their nearest points of the posed model.
//
// Frames: a pair is (a_i, b_i) with b = b_from_a * a; for teng_surface a is in the object frame
// and b in the camera frame. Metres.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "glassbench/datasets/rigid.h"

namespace glassbench::engine {

// The label of each k in `ks` (each >= 1) for the signature `query` (1 x D, CV_32F) against the
// database rows `database` (N x D, CV_32F) labelled `labels` (N values): a majority vote over the
// k nearest rows by Euclidean distance (ties between rows of equal distance broken by row index;
// ties between labels of equal votes by the label whose first vote is nearest). k larger than N
// votes over all N. Deterministic. Throws Error for mismatched sizes or types, no rows, or k < 1.
std::vector<int> KnnLabels(const cv::Mat& database, const std::vector<int>& labels,
                           const cv::Mat& query, const std::vector<int>& ks);

// The database rows nearest to `query`, nearest first (ties by row index), at most `count`.
std::vector<int> NearestRows(const cv::Mat& database, const cv::Mat& query, int count);

struct RigidRansacOptions {
  // Samples at most; adaptive stopping once a sample of 3 inliers is found with this confidence
  // (spec 004 S5 [D]: 2000, 0.99).
  int max_iterations = 2000;
  double confidence = 0.99;
  // A pair is an inlier when ||R a + t - b|| < inlier_distance_m (1 cm [D]: a Kinect v1's depth
  // error at 1 m is ~3 mm, the key point's depth a 3x3 median).
  double inlier_distance_m = 0.01;
  // Samples whose triangle (in either set) has an area below this are skipped (1 cm^2 [D]): near
  // collinear triples leave the rotation about their line free.
  double min_triangle_area_m2 = 1e-4;
  // Accept: at least min_inliers inliers whose centred spread has a second singular value (the
  // RMS extent across their main direction) of at least min_second_singular_m (6 and 5 mm [D]).
  int min_inliers = 6;
  double min_second_singular_m = 0.005;

  bool IsValid(std::string* error) const;
};

struct RigidRansacResult {
  bool found = false;              // accepted (enough inliers, not singular)
  datasets::Rigid3d b_from_a;      // refit on the inliers (identity when nothing was sampled)
  std::vector<int> inliers;        // ascending pair indices
  double second_singular_m = 0.0;  // of the centred inliers of b, RMS (sigma_2 / sqrt(n))
  int iterations = 0;              // samples drawn
};

// The least-squares rigid transform taking a[i] onto b[i] over `indices` (all when empty):
// Eigen::umeyama(A, B, false), which is Arun's SVD solution R = V diag(1, 1, det(V U^T)) U^T,
// t = b_mean - R a_mean. Needs >= 3 pairs (GB_CHECK).
datasets::Rigid3d FitRigid(const std::vector<Eigen::Vector3d>& a,
                           const std::vector<Eigen::Vector3d>& b,
                           const std::vector<int>& indices = {});

// RANSAC over the pairs (a[i], b[i]), samples drawn from datasets::RandomStream(seed): a pure
// function of (a, b, options, seed). Throws Error for sets of different sizes or invalid options;
// fewer than 3 pairs give found = false.
RigidRansacResult EstimateRigidRansac(const std::vector<Eigen::Vector3d>& a,
                                      const std::vector<Eigen::Vector3d>& b,
                                      const RigidRansacOptions& options, std::uint64_t seed);

// Eq. 1 against one model's surface samples (object frame), held in an exact k-d tree.
class SurfaceFitness {
 public:
  // Throws Error for no points.
  explicit SurfaceFitness(std::vector<Eigen::Vector3d> model_points_in_obj);
  ~SurfaceFitness();
  SurfaceFitness(SurfaceFitness&&) noexcept;
  SurfaceFitness& operator=(SurfaceFitness&&) noexcept;

  // (1/N) sum ||q_i - p(q_i)|| over `points_in_cam` (q_i) and the model at `cam_from_obj`,
  // metres; +inf for no points. Thread-safe.
  double Mean(const std::vector<Eigen::Vector3d>& points_in_cam,
              const datasets::Rigid3d& cam_from_obj) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace glassbench::engine
