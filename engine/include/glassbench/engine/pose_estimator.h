#pragma once
// The pose engine's one interface (DESIGN.md "Engine", issue 14): an estimator is trained once on
// object models, a camera and optionally training views, then estimates what it finds in
// observations, one at a time or a whole camera sequence at once. It never sees the answer: the
// annotation types live in the glassbench_ground_truth target, which the engine does not link and
// whose headers are not on its include path. Oracle inputs for ablations are passed explicitly in
// OracleInputs and read only by variants whose name says "oracle".

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>

#include "glassbench/datasets/bop_results.h"
#include "glassbench/datasets/camera.h"
#include "glassbench/datasets/frame.h"
#include "glassbench/datasets/object_model.h"

namespace glassbench::engine {

// The wall time of one stage of one Estimate call ("segmentation", "support_plane",
// "initial_poses", "refinement", "plane_constraint", ...) is a datasets::StageTime (the stages side
// file's row) with its ids left 0: the caller, who knows the image, sets them. Several entries of
// one stage add up.
// Adds `time`'s seconds to the entry of its stage in `times` (appending a new stage at the end).
void AddStageTime(std::vector<datasets::StageTime>* times, const datasets::StageTime& time);

// Adds the wall time of a scope, in seconds, to a stage of `times`.
class StageTimer {
 public:
  StageTimer(std::vector<datasets::StageTime>* times, std::string stage);
  ~StageTimer();
  StageTimer(const StageTimer&) = delete;
  StageTimer& operator=(const StageTimer&) = delete;

 private:
  std::vector<datasets::StageTime>* times_;
  std::string stage_;
  double start_s_;
};

// A view of one object a method may learn from (the `train` split of a dataset: its annotations,
// never those of the test images).
struct TrainingView {
  datasets::Observation observation;
  int obj_id = 0;
  datasets::Rigid3d cam_from_obj;
  cv::Mat mask;  // CV_8UC1, 255 on the object's visible pixels (may be empty)
};

// Everything Train receives.
struct TrainingData {
  std::vector<datasets::ObjectModel> models;
  datasets::CameraIntrinsics camera;  // of the observations to come
  std::vector<TrainingView> views;    // empty unless the method needs training views
};

// A finding without (or beside) a 6D pose: datasets::Detection (a label, a box or mask, a 3D
// position, a score), written to the results file's `.detections.csv` side file.
using Detection = datasets::Detection;

// What overlays draw: generic, so that any method can show its intermediate results.
struct DebugPrimitive {
  enum class Kind { kContour, kPoints, kText };
  Kind kind = Kind::kContour;
  std::vector<cv::Point2f> points;  // px: a closed contour, a point set, or the text's anchor
  std::string text;                 // kText
  cv::Scalar colour = cv::Scalar(0, 255, 0);  // BGR
  int thickness = 1;                          // px (points: radius)
};

enum class EstimationStatus {
  kOk,              // at least one estimate or detection
  kNothingFound,    // nothing found: a result, not an error
  kNoSupportPlane,  // a variant that needs the table found none
};
std::string_view ToString(EstimationStatus status);

// The result of one image.
struct EstimationResult {
  EstimationStatus status = EstimationStatus::kNothingFound;
  // BOP results rows (scene_id, im_id, obj_id, score, cam_from_obj; several instances of one
  // object allowed); time_s is left -1 for the caller, who measures the wall time of the whole
  // image. Sorted by (score desc, obj_id).
  std::vector<datasets::Estimate> estimates;
  std::vector<Detection> detections;  // pose-free findings (the .detections.csv side file)
  std::vector<DebugPrimitive> debug;  // what the overlay draws
  std::vector<datasets::StageTime> stage_times;  // ids 0 (see AddStageTime)
};

// The end of every Estimate: sorts result->estimates by (score desc, obj_id), stably (estimates of
// equal keys keep their order), and sets result->status to kOk when there is an estimate, else
// kNothingFound.
void FinishResult(EstimationResult* result);

// Inputs an honest estimator does not have, given only to variants that say "oracle" in their
// name (the registry checks that a variant reading them is named so). Each is filled only when the
// variant asks for it (VariantSpec::oracle).
struct OracleInstance {
  int obj_id = 0;
  cv::Mat mask_visib;  // CV_8UC1, 255 on the instance's visible pixels
};
struct OracleInputs {
  // True when the caller filled what the variant declared (an image may still hold no instance of
  // the models looked for: `instances` is then empty, and the method finds nothing).
  bool provided = false;
  std::vector<OracleInstance> instances;  // the instances of the models being looked for
  cv::Mat normals;                        // CV_32FC3, camera frame, 0 where no surface
  cv::Mat depth_ideal;                    // CV_32FC1, metres, 0 where no surface
  // The union of the instances' visible masks (CV_8UC1 of `size`; zeros when there are none).
  cv::Mat ObjectMask(cv::Size size) const;
};

class PoseEstimator {
 public:
  virtual ~PoseEstimator() = default;

  virtual std::string_view Name() const = 0;

  // Trains on the models (and the views, for methods that need them) for images of `camera`.
  // Throws Error on unusable inputs naming the model. Must be called before Estimate; may be
  // called again (another camera).
  virtual void Train(const TrainingData& data) = 0;

  // One observation. Thread-safe after Train: several threads may estimate different
  // observations at once.
  virtual EstimationResult Estimate(const datasets::Observation& observation,
                                    const OracleInputs& oracle = {}) const = 0;

  // A whole camera sequence (one scene's images in im_id order, each with world_from_cam) for the
  // methods whose MethodInfo says `sequence`; one result per view, in the views' order. The
  // default estimates each view alone.
  virtual std::vector<EstimationResult> EstimateSequence(
      const std::vector<datasets::Observation>& views,
      const std::vector<OracleInputs>& oracle) const;
};

}  // namespace glassbench::engine
