#pragma once
// teng_surface: Teng & Xiao, "Surface-based General 3D Object Detection and Pose Estimation"
// (ICRA 2014, papers/004; spec 004, where the family is called teng2014). Opaque textured objects
// in clutter, seen by an RGB-D camera. Per observation:
//  S1. Smooth-surface segmentation by depth and normal continuity (surface_segmentation.h,
//      SurfaceSegmentationOptions::Teng2014(): bilateral smoothing, FALS normals, region growing,
//      segments of >= 300 px).
//  S2. Per segment a signature x = [h_HSV, h_ASIFT] / sqrt(2): an HSV colour histogram (H16 x S4 x
//      V4 over the segment's pixels, L2-normalised) and an ASIFT key-point histogram read as a bag
//      of words (cv::AffineFeature over cv::SIFT on the segment's box crop, the pixels outside the
//      segment filled with its mean colour; OpenCV 4.6's AffineFeature ignores masks, opencv#22627,
//      so the key points outside the segment eroded by 3 px are dropped; words from k-means over
//      the training descriptors, L2-normalised; the half is 0 under 10 key points).
//  S3. The database (Train): every training view (TrainingData::views, a train split of each
//      object alone) segmented as in S1, each segment labelled with the view's object when >= 80 %
//      of it lies on the view's mask, else background; object segments keep their key points'
//      descriptors and 3D points in the object frame (the view's annotated pose: the paper builds
//      its own model instead). Cached by the content hash of the views and options when
//      database_cache_dir is set.
//  S4. Labelling by k-nearest neighbours (k = 10, Euclidean distance, exact brute force), majority
//      vote, ties to the label of the nearest; background segments are dropped.
//  S5. Pose per segment: its key points matched (ratio test) to those of the nearest training
//      segment of the same label, 3D-3D pairs (test points from the depth), RANSAC + SVD
//      (surface_pose.h); rejected with < 6 inliers or collinear inliers ("the singular problem").
//  S6. ICP of the segment's points (point-to-point, <= 3000) onto the model's surface (icp.h).
//  S7. Fitness (eq. 1): the mean distance from the segment's points to the posed model; a segment
//      whose fitness exceeds fitness_max_mm (10 mm) is ruled out.
//  S8. Instances: a label's segment poses in fitness order; a segment joins an instance when its
//      fitness at the instance's pose is <= join_fitness_mm or the poses agree (translation within
//      0.2 d, rotation within 20 deg), else it starts one; the instance's pose is the member pose
//      with the lowest mean fitness over the instance's segments. One estimate per instance, score
//      1 / (1 + fitness / mm) with that mean fitness (so the fitness is recoverable from the
//      score).
// Side output: one Detection per segment (mask, box, obj_id = its label at k, 0 for background;
// label "segment k1 L k3 L k5 L k10 L k15 L k20 L k30 L k50 L", the labels of every k of the
// paper's Fig. 8-9 sweep), for the segment-level precision and recall.
//
// Frames: poses are cam_from_obj (camera frame of the observation, metres).

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "glassbench/engine/pose_estimator.h"
#include "glassbench/engine/registry.h"
#include "glassbench/engine/surface_segmentation.h"

namespace glassbench::engine {

struct TengSurfaceOptions {
  // kNN labelling: k (the paper's k = 10, section IV).
  int k = 10;
  // Signature halves used: "both" (the paper), "hsv" (/hsv-only), "asift" (/asift-only); the
  // other half is zero, so distances are over the one feature space.
  std::string signature = "both";
  // Key-point detector: "asift" (cv::AffineFeature over cv::SIFT, tilts up to 5 in steps of
  // sqrt 2, rotation step 72 deg: the ASIFT paper's sampling) or "sift" (plain SIFT, /sift).
  std::string detector = "asift";
  // true: the detector runs on the segment's box crop (spec 004 S2); false: on the whole frame,
  // its key points then filtered to the segment (the naive way; the benchmark compares both).
  bool crop_segments = true;
  // Crops whose longer side exceeds this are scaled down to it before detection, px (320 [D]:
  // bounds the cost of the large table and wall segments, which only need to look like
  // background; an object face at 1 m is 100-250 px).
  int max_crop_px = 320;
  // Key points kept per segment, strongest first (1000 [D]: bounds the matching cost and the
  // database).
  int max_keypoints = 1000;
  // Bag-of-words vocabulary size (256 [D]) and the k-means seed (cv::theRNG, set before use).
  int vocabulary_size = 256;
  int seed = 2014;
  // A training segment is its object's when at least this fraction of it lies on the view's
  // mask, else background (0.8 [D]).
  double label_fraction = 0.8;
  // Lowe's ratio of the descriptor matching (0.8 [D]).
  double ratio = 0.8;
  // RANSAC (spec 004 S5 [D]): iterations, inlier distance m, minimum inliers, the smallest second
  // singular value of the inliers (m).
  int ransac_iterations = 2000;
  double ransac_inlier_m = 0.01;
  int min_inliers = 6;
  double min_spread_m = 0.005;
  // Training segments tried for a segment's pose: the nearest ones of its label by signature
  // distance (1: the paper's "most similar image of the surface segment"; /top3: 3, the pose of
  // the best fitness kept: an improvement, since a box's faces printed alike can make the nearest
  // one a face that does not match geometrically).
  int pose_candidates = 1;
  // ICP refinement (false: /no-icp): iterations, first and final correspondence distances (m).
  bool icp = true;
  int icp_iterations = 30;
  double icp_max_correspondence_m = 0.02;
  double icp_min_correspondence_m = 0.005;
  // Segment points used by ICP and the fitness at most (even subsample).
  int max_segment_points = 3000;
  // The fitness gate (eq. 1), mm: a segment whose fitness exceeds it is ruled out (10 [D];
  // /no-fitness-gate: 1e9).
  double fitness_max_mm = 10.0;
  // S8: a segment joins an instance when its fitness at the instance's pose is at most this, mm.
  double join_fitness_mm = 10.0;
  // S8: two poses agree when their translations differ by < agree_translation_d x the diameter and
  // their rotations by < agree_rotation_deg.
  double agree_translation_d = 0.2;
  double agree_rotation_deg = 20.0;
  // One instance per object at most, the best fitness (/single-instance).
  bool single_instance = false;
  // Model surface samples (ICP target and fitness), metres (1.5 mm [D]: the fitness floor is
  // about a third of it).
  double model_sample_spacing_m = 0.0015;
  // ORACLE (/oracle-segments): the segments are S1's inside each ground-truth visible mask
  // (OracleInputs::instances), not the whole image's; set from the variant's oracle needs.
  bool oracle_segments = false;
  // Folder of the database cache (files named by the content hash of the training views and the
  // options the database depends on); "" = no cache.
  std::string database_cache_dir;

  bool IsValid(std::string* error) const;
};

// Key points and descriptors of one segment (S2): key points in full-image pixels, descriptors
// CV_8UC1 (SIFT's 128 bytes), one row per key point, strongest first.
struct SegmentFeatures {
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
};

// S2's detection for the segment `mask` (CV_8UC1 of the image's size) of `bgr`, with the options'
// detector, crop, scale and key-point limit. Deterministic.
SegmentFeatures ComputeSegmentFeatures(const cv::Mat& bgr, const cv::Mat& mask,
                                       const TengSurfaceOptions& options);

// S2's colour half: the H16 x S4 x V4 histogram of `bgr` under `mask`, L2-normalised, 1 x 256
// CV_32F (zeros for an empty mask).
cv::Mat HsvHistogram(const cv::Mat& bgr, const cv::Mat& mask);

// What the estimator did with one segment of one image.
struct TengSegmentRecord {
  cv::Rect box;
  int area_px = 0;
  std::vector<int> labels;  // at kTengSweepKs
  int label = 0;            // at options.k (0: background)
  int keypoints = 0;
  int matches = 0;           // ratio-test matches with 3D on both sides
  int inliers = 0;           // RANSAC
  double spread_mm = 0.0;    // the inliers' second singular value (RMS), mm
  bool posed = false;        // RANSAC accepted
  double fitness_mm = -1.0;  // eq. 1 after ICP (-1: not posed)
  bool gated = false;        // ruled out by the fitness gate
  int instance = -1;         // index into the image's estimates of its label, -1 none
  int nearest_row = -1;      // the training segment matched (database row), -1 none
  // The 3D key-point pairs RANSAC saw: object frame (training) and camera frame (this image).
  std::vector<Eigen::Vector3d> pairs_in_obj, pairs_in_cam;
};

// The k values of the Fig. 8-9 sweep recorded per segment.
const std::vector<int>& TengSweepKs();

class TengSurfaceEstimator final : public PoseEstimator {
 public:
  // Throws Error naming the field for invalid options.
  TengSurfaceEstimator(std::string name, const TengSurfaceOptions& options);
  ~TengSurfaceEstimator() override;

  std::string_view Name() const override { return name_; }
  // Throws Error for no models, no training views of them, a view without a mask of the image's
  // size, or an unreadable cache file.
  void Train(const TrainingData& data) override;
  EstimationResult Estimate(const datasets::Observation& observation,
                            const OracleInputs& oracle = {}) const override;
  // Estimate with what happened to every segment.
  EstimationResult EstimateWithSegments(const datasets::Observation& observation,
                                        const OracleInputs& oracle,
                                        std::vector<TengSegmentRecord>* segments) const;

  const TengSurfaceOptions& options() const { return options_; }
  int database_segments() const;         // training segments (object and background)
  int database_object_segments() const;  // of them, labelled with an object
  bool database_from_cache() const;      // the last Train read the cache
  std::uint64_t database_hash() const;   // content hash of the last Train's inputs

 private:
  struct Impl;
  std::string name_;
  TengSurfaceOptions options_;
  std::unique_ptr<Impl> impl_;
};

// The registry entry of teng_surface and its rows.
MethodEntry TengSurfaceMethod();

}  // namespace glassbench::engine
