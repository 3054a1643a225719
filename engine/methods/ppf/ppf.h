#pragma once
// ppf: the point-pair-feature baseline of Drost, Ulrich, Navab, Ilic, "Model Globally, Match
// Locally: Efficient and Robust 3D Object Recognition", CVPR 2010, as OpenCV contrib implements it
// (cv::ppf_match_3d::PPF3DDetector, refined by cv::ppf_match_3d::ICP, Picky ICP with a
// multi-resolution schedule). Per model, Train samples the mesh surface with normals and trains a
// detector (the hash table of the model's sampled point pairs). Per observation:
//  1. the support plane (support_plane.h), and the valid-depth points in a height band above it
//     inside its hull with their grid normals (point_cloud.h), split into clusters as depth_icp
//     does; without the plane ("ppf/whole-scene") every valid point is one scene, as OpenCV's
//     sample matches whole scenes;
//  2. per cluster and model, the detector's best num_candidates poses (Hough voting over the
//     cluster's reference points, pose clustering), each refined by OpenCV's ICP;
//  3. a pose's score is depth_icp's: fitness x support, the fraction of the cluster's points within
//     fitness_distance_m of the model's visible surface times the fraction of the model's visible
//     surface that the depth confirms (depth_agreement.h). A cluster is recognised as the model of
//     the best score when it reaches min_score, and gives that one estimate.
//
// Units: OpenCV is given metres (the scene and model clouds are in metres), so its relative steps
// are fractions of the model's diameter in metres and the poses come back in metres.
// Frames: poses are cam_from_obj (camera frame of the observation).
// Known limitation: on the library's boxes and cups OpenCV's voting at these steps often ranks
// wrong poses first (a box's faces give few distinct features): on ideal depth it finds
// milk_box_1 within 1 mm, but not cereal_box or cup_noodle, and small view changes can lose it.
// depth_icp is the stronger depth baseline here; ppf is the published-method reference.
// Threads: a trained detector's match() writes detector state, so each model's detector is used
// under its own lock: concurrent Estimate calls are safe, and models run one after another.

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "glassbench/engine/object_clusters.h"
#include "glassbench/engine/pose_estimator.h"
#include "glassbench/engine/registry.h"

namespace glassbench::engine {

struct PpfOptions {
  // The scene points and their clusters as depth_icp's (object_clusters.h), with grid normals:
  // every stride_px-th pixel (2: a quarter of the pixels; OpenCV resamples the scene with
  // scene_distance_relative anyway) in the height band above the table, inside its hull. Without
  // the plane ("/whole-scene") every valid point is one scene. min_cluster_points must be >= 20.
  ObjectClusterOptions clusters;
  // Surface samples with face normals per model given to trainModel (which resamples them on a
  // grid of sampling_step_relative x diameter). 5000: denser than any grid step used.
  int model_points = 5000;
  // PPF3DDetector(relativeSamplingStep, relativeDistanceStep, numAngles): the model's sampling
  // step and the point-pair distance step as fractions of the model's diameter, and the angle
  // bins. OpenCV's training cost has a cliff: on a 7 x 7 x 22.5 cm box (5000 samples, 1 thread)
  // step 0.12 trains in 0.19 s, 0.1 in 0.23-0.36 s, 0.08 in 8.9 s, 0.07 in 12 s and 0.05 in 91 s
  // (a box's few distinct normals crowd the hash table's buckets); OpenCV's sample uses 0.025.
  // 0.1 is the finest step that trains in well under a second. 0.05 and 30 as OpenCV's defaults.
  double sampling_step_relative = 0.1;
  double distance_step_relative = 0.05;
  int num_angles = 30;
  // match(scene, results, relativeSceneSampleStep, relativeSceneDistance): the fraction of the
  // resampled scene points used as reference points (0.2: every 5th; OpenCV's sample takes every
  // 40th of a whole scene, ours holds one object), and the scene's resampling step as a
  // fraction of the model's diameter (0.05, OpenCV's sample).
  double reference_point_fraction = 0.2;
  double scene_distance_relative = 0.05;
  // Best poses of the detector refined by ICP and verified per cluster and model. 3: the true
  // pose is among the top few votes far more often than first.
  int num_candidates = 3;
  // ICP(iterations, tolerance, rejectionScale, numLevels): OpenCV's sample's 100, 0.005, 2.5, 8
  // except for the levels: 4 (about 70 ms per model, ../shared/LIBRARIES.md).
  int icp_iterations = 100;
  int icp_levels = 4;
  // Model points (an even subsample of the training samples) that OpenCV's ICP aligns: its cost
  // grows with them, and 1000 on a 20 cm object (one per 6-7 mm) fit as well as 5000 at a fifth of
  // the time (0.72 s -> about 0.1 s for 5 candidates on the benchmark frame).
  int icp_model_points = 1000;
  // A cluster point within this distance of the posed model's visible surface is explained
  // (the score's fitness), metres: 5 mm, depth_icp's min_correspondence_m.
  double fitness_distance_m = 0.005;
  // Spacing of the model surface samples the score uses, metres (depth_icp's).
  double model_sample_spacing_m = 0.004;
  // Depth agreement tolerance, metres (depth_agreement.h).
  double agreement_tolerance_m = 0.01;
  // Recognition threshold on the score fitness x support in (0, 1]; 0.5 as depth_icp.
  double min_score = 0.5;

  bool IsValid(std::string* error) const;
};

class PpfEstimator final : public PoseEstimator {
 public:
  // Throws Error naming the field for invalid options.
  PpfEstimator(std::string name, const PpfOptions& options);
  ~PpfEstimator() override;

  std::string_view Name() const override { return name_; }
  void Train(const TrainingData& data) override;
  EstimationResult Estimate(const datasets::Observation& observation,
                            const OracleInputs& oracle = {}) const override;

  const PpfOptions& options() const { return options_; }

 private:
  struct Model;
  std::string name_;
  PpfOptions options_;
  std::vector<std::unique_ptr<Model>> models_;
};

// The registry entry of ppf and its rows (whole-scene).
MethodEntry PpfMethod();

}  // namespace glassbench::engine
