#pragma once
// linemod: the template baseline of Hinterstoisser et al., "Gradient Response Maps for Real-Time
// Detection of Texture-Less Objects" (PAMI 2012) and "Model Based Training, Detection and Pose
// Estimation of Texture-Less 3D Objects in Heavily Cluttered Scenes" (ACCV 2012), through OpenCV
// contrib's cv::linemod (getDefaultLINEMOD(): the ColorGradient and DepthNormal modalities,
// pyramid T = {5, 8}), refined by ICP. Per observation:
//  1. Train: one template per training view (TrainingData::views, a dataset's train split; class
//     "obj_N" per obj_id) from the view's BGR image, its sensor depth in millimetres (CV_16UC1, as
//     DepthNormal reads it) and its mask. Each template keeps the view's cam_from_obj, the offset
//     of the model centre's projection from the template's anchor (the top-left corner of its
//     feature box, where Detector::match places it) and sampled mask pixels with their depth.
//     A view whose template OpenCV refuses (too few features: a glass seen through, its depth
//     missing) is skipped and counted (templates_refused).
//  2. Estimate: Detector::match on the image's BGR and millimetre depth with `threshold`
//     (similarity, percent), greedy non-maximum suppression of each object's matches by the IoU
//     of their template boxes, the best num_candidates kept per object.
//  3. Initial pose of a match: the template's rotation turned by the rotation that takes the
//     viewing ray of the template's centre to the ray of the match's centre (so the object keeps
//     its appearance relative to the ray), the centre back-projected at the template's centre
//     depth plus the median difference between the scene depth and the template's depth at the
//     template's mask pixels (0 when fewer than 10 pixels have both: glass).
//  4. Refinement (off for "linemod/no-icp"): point-to-plane ICP of the scene depth under the
//     template's mask at the match (icp.h, the model's back faces never matched), verified by
//     fitness x depth support (depth_agreement.h, as depth_icp scores its fits): of an object's
//     candidates the best verified ones become its estimates (at most max_instances, the
//     verification breaking ties by similarity), and estimates of different objects whose boxes
//     overlap by more than nms_iou keep the better verified one. Without depth to refine on, the
//     initial pose stands and its verification is 0.
//  5. Score: the match's similarity / 100 (in (0, 1]).
//
// Frames: poses are cam_from_obj (camera frame of the observation, metres). Templates are learned
// at the training views' intrinsics: an observation of another focal length sees other scales.

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "glassbench/engine/icp.h"
#include "glassbench/engine/pose_estimator.h"
#include "glassbench/engine/registry.h"

namespace glassbench::engine {

struct LinemodOptions {
  // Similarity threshold of Detector::match, percent: OpenCV's linemod sample matches at 80 (its
  // `matching_threshold`). OpenCV scales it from half the maximal response (a random image) to
  // the maximal one, so 80 asks 90 % of the maximal response at the coarsest pyramid level (the
  // reported similarity is the finest level's, and may lie a little lower).
  double threshold = 80.0;
  // Two matches of one object whose template boxes overlap by more than this IoU are one
  // detection (greedy non-maximum suppression by similarity); also the overlap at which estimates
  // of different objects exclude each other. 0.3: neighbouring templates of one object overlap
  // by 0.6-0.95, two objects side by side by less.
  double nms_iou = 0.3;
  // Matches per object (after suppression) refined and verified; the best verified become the
  // object's estimates. 3: linemod's top match is often a neighbouring view whose ICP lands in a
  // wrong symmetric pose, the verification picks among a few (ACCV 2012's post-processing).
  int num_candidates = 3;
  // Estimates per object and image (instances at distinct places). 1: the suites hold one
  // instance of each object.
  int max_instances = 1;
  // ICP refinement of each candidate (false: "linemod/no-icp", the template pose as matched).
  bool refine = true;
  // Pixel spacing of the scene points under the template mask that ICP aligns, px: 2 (a Kinect's
  // depth is correlated over 2-3 px anyway).
  int depth_stride_px = 2;
  // Points ICP aligns at most (an even subsample).
  int max_icp_points = 2000;
  // ICP (icp.h): iterations, the first and final correspondence distances, metres. 30, 3 cm (the
  // template's depth and position are coarse: a 15 degree view step shifts the centre by 1-2 cm),
  // 5 mm (depth_icp's).
  int icp_iterations = 30;
  double max_correspondence_m = 0.03;
  double min_correspondence_m = 0.005;
  // Spacing of the model surface samples (ICP target, depth check), metres: depth_icp's 4 mm.
  double model_sample_spacing_m = 0.004;
  // Depth agreement tolerance of the verification, metres (depth_agreement.h): 1 cm.
  double agreement_tolerance_m = 0.01;

  bool IsValid(std::string* error) const;
  IcpOptions Icp() const;
};

// One refined match, as EstimateWithCandidates reports it.
struct LinemodCandidate {
  int obj_id = 0;
  int template_id = -1;
  float similarity = 0.0f;  // percent
  cv::Rect box;             // the template's feature box at the match, px
  datasets::Rigid3d initial_cam_from_obj;
  datasets::Rigid3d cam_from_obj;  // after ICP (the initial pose without refinement or depth)
  int icp_points = 0;              // scene points ICP aligned
  double verification = 0.0;       // ICP fitness x depth support, in [0, 1]
  bool kept = false;               // became an estimate
};

struct LinemodResult {
  EstimationResult result;
  int matches = 0;                           // Detector::match's matches above the threshold
  std::vector<LinemodCandidate> candidates;  // by (obj_id, similarity desc)
};

class LinemodEstimator final : public PoseEstimator {
 public:
  // Throws Error naming the field for invalid options.
  LinemodEstimator(std::string name, const LinemodOptions& options);
  ~LinemodEstimator() override;

  std::string_view Name() const override { return name_; }
  // Throws Error for no models, no training views of them, or a view without a mask.
  void Train(const TrainingData& data) override;
  EstimationResult Estimate(const datasets::Observation& observation,
                            const OracleInputs& oracle = {}) const override;
  LinemodResult EstimateWithCandidates(const datasets::Observation& observation) const;

  const LinemodOptions& options() const { return options_; }
  int templates() const;          // templates learned
  int templates_refused() const;  // training views OpenCV made no template of

 private:
  struct Impl;
  std::string name_;
  LinemodOptions options_;
  std::unique_ptr<Impl> impl_;
};

// The linemod inputs OpenCV's Detector reads from an observation: {BGR image, depth in
// millimetres as CV_16UC1 (0 = none, clamped to 65535)}, both padded with zeros on the right and
// bottom to multiples of `multiple` px (Detector::match needs each level's size divisible by its
// T: 80 for T = {5, 8}). The benchmark's reference feeds OpenCV the same.
std::vector<cv::Mat> LinemodSources(const datasets::Observation& observation, int multiple = 80);

// The registry entry of linemod and its rows (no-icp).
MethodEntry LinemodMethod();

}  // namespace glassbench::engine
