#pragma once
// ppf: the point-pair-feature baseline of Drost, Ulrich, Navab, Ilic, "Model Globally, Match
// Locally: Efficient and Robust 3D Object Recognition", CVPR 2010, as OpenCV contrib implements it
// (cv::ppf_match_3d::PPF3DDetector, refined by cv::ppf_match_3d::ICP, Picky ICP with a
// multi-resolution schedule). Per model, Train samples the mesh surface with normals and trains a
// detector (the hash table of the model's sampled point pairs). Per observation:
//  1. the support plane (support_plane.h), and the valid-depth points in a height band above it
//     inside its hull with their grid normals (point_cloud.h): the scene of the objects; without
//     the plane ("ppf/whole-scene") every valid point, as OpenCV's sample matches whole scenes;
//  2. per model, the detector's best num_candidates poses (Hough voting over the scene's reference
//     points, pose clustering), each refined by OpenCV's ICP;
//  3. the candidate of the best score is the model's pose, reported when the score reaches
//     min_score. The score is the fraction of the model's camera-facing surface samples that the
//     depth confirms (depth_agreement.h: inliers / (inliers + violations + occluded)).
//
// Units: OpenCV is given metres (the scene and model clouds are in metres), so its relative steps
// are fractions of the model's diameter in metres and the poses come back in metres.
// Frames: poses are cam_from_obj (camera frame of the observation).
// Threads: a trained detector's match() writes detector state, so each model's detector is used
// under its own lock: concurrent Estimate calls are safe, and models run one after another.

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "glassbench/engine/pose_estimator.h"
#include "glassbench/engine/registry.h"
#include "glassbench/engine/support_plane.h"

namespace glassbench::engine {

struct PpfOptions {
  SupportPlaneOptions support_plane;
  // Keep only the points above the table, inside its hull. False for "/whole-scene".
  bool use_support_plane = true;
  // Scene points: every stride_px-th pixel (2: a quarter of the pixels; OpenCV resamples the scene
  // with scene_distance_relative anyway) in the height band above the plane, metres (as depth_icp).
  int stride_px = 2;
  double min_height_m = 0.005;
  double max_height_m = 0.4;
  // Surface samples with face normals per model given to trainModel (which resamples them on a
  // grid of sampling_step_relative x diameter). 5000: denser than any grid step used.
  int model_points = 5000;
  // PPF3DDetector(relativeSamplingStep, relativeDistanceStep, numAngles): the model's sampling
  // step and the point-pair distance step as fractions of the model's diameter, and the angle
  // bins. Training time grows with the square of the sampled points: 0.04 trains a 20 cm model in
  // well under a second here (OpenCV's sample uses 0.025, about 60 s at its model sizes is reported
  // for 0.05 at finer inputs; see tests/bench/baselines_benchmark.cc), 0.05 and 30 as OpenCV's
  // defaults.
  double sampling_step_relative = 0.04;
  double distance_step_relative = 0.05;
  int num_angles = 30;
  // match(scene, results, relativeSceneSampleStep, relativeSceneDistance): the fraction of the
  // resampled scene points used as reference points (0.2: every 5th; OpenCV's sample takes every
  // 40th of a whole scene, ours holds only the objects), and the scene's resampling step as a
  // fraction of the model's diameter (0.05, OpenCV's sample).
  double reference_point_fraction = 0.2;
  double scene_distance_relative = 0.05;
  // Best poses of the detector refined by ICP and verified per model. 5: the true pose is among
  // the top few votes far more often than first.
  int num_candidates = 5;
  // ICP(iterations, tolerance, rejectionScale, numLevels): OpenCV's sample's 100, 0.005, 2.5, 8
  // except for the levels: 4 (about 70 ms per model, ../shared/LIBRARIES.md).
  int icp_iterations = 100;
  int icp_levels = 4;
  // Depth agreement tolerance, metres (depth_agreement.h).
  double agreement_tolerance_m = 0.01;
  // Recognition threshold on the confirmed fraction of the model's visible surface, in (0, 1].
  // 0.4: a correct pose of a convex object scores 0.7-0.95, a pose in the wrong place under 0.2.
  double min_score = 0.4;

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
