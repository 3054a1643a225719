#pragma once
// The pose engine's one interface (DESIGN.md "Engine"): an estimator is trained once on object
// models and a camera, then estimates the poses in observations. It never sees ground truth; an
// oracle input for an ablation is passed explicitly in OracleInputs and only variants whose name
// says so
// (".../oracle-mask") read it.

#include <string>
#include <string_view>
#include <vector>

#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>

#include "glassbench/datasets/camera.h"
#include "glassbench/datasets/frame.h"
#include "glassbench/datasets/object_model.h"

namespace glassbench::engine {

// Wall time of one stage of one Estimate call ("segmentation", "support_plane", "initial_poses",
// "refinement", "plane_constraint", ...). Several entries of one stage add up.
struct StageTime {
  std::string stage;
  double seconds = 0.0;
};

// What an estimator found for one segment of the image and one model, with what overlays draw.
struct Detection {
  int segment_index = -1;
  int obj_id = 0;
  double cost = 0.0;        // the estimator's fit cost (lower is better); see the variant's header
  bool recognised = false;  // the segment's label: the model of minimum cost, below the threshold
  datasets::Rigid3d cam_from_obj;
  std::vector<cv::Point> segment_contour;        // the test silhouette, px
  std::vector<cv::Point> fitted_contour;         // the model's silhouette at the final pose, px
  std::vector<cv::Point2f> surface_edge_points;  // the projected surface-edge model, px
};

enum class EstimationStatus {
  kOk,              // at least one estimate
  kNothingFound,    // no segment, or no model explains any segment: a result, not an error
  kNoSupportPlane,  // a variant that needs the table found none
};
std::string_view ToString(EstimationStatus status);

struct EstimationResult {
  EstimationStatus status = EstimationStatus::kNothingFound;
  // BOP results rows (scene_id, im_id, obj_id, score, cam_from_obj); time_s is left -1 for the
  // caller, who measures the wall time of the whole image. Sorted by (score desc, obj_id).
  std::vector<datasets::Estimate> estimates;
  std::vector<Detection> detections;  // every (segment, model) fit, sorted by (segment, obj_id)
  std::vector<StageTime> stage_times;
};

// Inputs an honest estimator does not have, given to ablations that say so in their name.
struct OracleInputs {
  cv::Mat object_mask;  // CV_8UC1, 255 on the visible pixels of the objects to find (ground truth)
};

class PoseEstimator {
 public:
  virtual ~PoseEstimator() = default;

  virtual std::string_view Name() const = 0;
  // True when Estimate reads OracleInputs (and throws Error when they are missing).
  virtual bool UsesOracleMask() const { return false; }

  // Builds the models' templates for images of `camera`. Throws Error on unusable models (no
  // points, no up axis) naming the model. Must be called before Estimate; may be called again.
  virtual void Train(const std::vector<datasets::ObjectModel>& models,
                     const datasets::CameraIntrinsics& camera) = 0;

  // Thread-safe after Train: several threads may estimate different observations at once.
  virtual EstimationResult Estimate(const datasets::Observation& observation,
                                    const OracleInputs& oracle = {}) const = 0;
};

}  // namespace glassbench::engine
