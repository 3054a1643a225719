#pragma once
// The answer of a dataset (DESIGN.md "The engine never sees ground truth"): the annotations of a
// scene (scene_gt.json, scene_gt_info.json), the annotated instances of an image with their poses
// and masks, the per-pixel extras of a glassbench dataset, and how to load them. This header
// belongs to the glassbench_ground_truth target, which the simulator (that makes the answer), the
// reports (that score against it), scenarios/ and the tests link, and the engine does not: an
// estimator cannot even include it.

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "glassbench/datasets/bop_dataset.h"
#include "glassbench/datasets/bop_gt_format.h"
#include "glassbench/datasets/frame.h"
#include "glassbench/datasets/rigid.h"

namespace glassbench::datasets {

// Why the simulated sensor reports no (or wrong) depth at a pixel: the fail_reason/ PNG stores
// these codes.
enum class DepthFailReason : std::uint8_t {
  kValid = 0,            // a measurement exists (it may still be background seen through glass)
  kNoSurface = 1,        // the ray leaves the scene
  kProjectorShadow = 2,  // the projector (or second imager) does not see the surface point
  kOcclusionBand = 3,    // the half-window band lost at a depth discontinuity
  kOutOfRange = 4,       // closer than the minimum or farther than the maximum range
  kWeakSignal = 5,       // too little IR returns (albedo, distance, incidence)
  kGrazingAngle = 6,     // the surface is seen too obliquely
  kDecorrelation = 7,    // the pattern is distorted beyond matching (curved glass)
  kSpecularGlint = 8,    // a specular reflection of the projector saturates the window
};
constexpr int kNumDepthFailReasons = 9;
std::string_view ToString(DepthFailReason r);
DepthFailReason ParseDepthFailReason(std::string_view text);  // throws Error on an unknown name

// One annotated object instance (BOP scene_gt.json + scene_gt_info.json + masks).
struct GtInstance {
  int obj_id = 0;
  Rigid3d cam_from_obj;
  cv::Mat mask;        // CV_8UC1, 255 on the whole silhouette (empty when not stored)
  cv::Mat mask_visib;  // CV_8UC1, 255 where the instance is visible (empty when not stored)
  PixelBox bbox_obj, bbox_visib;
  int px_count_all = 0;    // silhouette pixels, counting those cut off by the image border
  int px_count_valid = 0;  // visible-or-not silhouette pixels inside the image with valid depth
  int px_count_visib = 0;
  double visib_fract = 0.0;  // px_count_visib / px_count_all
};

struct GroundTruth {
  int scene_id = 0;
  int im_id = 0;
  std::vector<GtInstance> instances;  // in scene_gt order (gt_id = index)
  // Optional per-pixel extras (empty when absent; glassbench datasets have them, others do not).
  cv::Mat depth_ideal;  // CV_32FC1, exact Z in metres, 0 where no surface
  cv::Mat normals;      // CV_32FC3, unit normals in the camera frame (x, y, z), 0 where no surface
  cv::Mat material_class;  // CV_8UC1, 255 = background, else MaterialClass of the visible surface
  cv::Mat fail_reason;     // CV_8UC1, DepthFailReason codes
};

struct GroundTruthLoadOptions {
  bool masks = true;   // mask/ and mask_visib/ when present
  bool extras = true;  // depth_gt/, normals/, material/, fail_reason/ when present
};

// The annotation files of one scene folder, as a BopScene of the same scene lists its images.
struct SceneAnnotations {
  SceneGt gt;           // empty when scene_gt.json is absent (a test split without answers)
  SceneGtInfo gt_info;  // empty when scene_gt_info.json is absent
};

// scene_gt.json and scene_gt_info.json of a scene of `dataset` (each empty when absent). Throws
// Error for an unknown scene, a malformed file, an image of scene_gt.json without a
// scene_camera.json entry, or an image whose scene_gt_info.json list is not as long as its
// scene_gt.json list; the message names the file.
SceneAnnotations LoadSceneAnnotations(const BopDataset& dataset, int scene_id);

// A dataset with its answers: a BopDataset and the annotations of each of its scenes, read once
// when it is made (LoadSceneAnnotations, so a malformed annotation file fails here), for the code
// that scores, inspects or makes ground truth. Only the ground-truth target can make one.
class AnnotatedDataset {
 public:
  explicit AnnotatedDataset(BopDataset dataset);
  // BopDataset::Open(root, split) and the annotations of its scenes.
  static AnnotatedDataset Open(const std::filesystem::path& root,
                               const std::string& split = "test");

  const BopDataset& dataset() const { return dataset_; }
  // The annotations of a scene; throws Error for an unknown scene.
  const SceneAnnotations& annotations(int scene_id) const;

 private:
  BopDataset dataset_;
  std::map<int, SceneAnnotations> annotations_;  // by scene_id, every scene of dataset_
};

// Poses, boxes, counts and (as the options say) masks and per-pixel extras of one image of
// `dataset`. Throws Error for an image the scene does not list, or a malformed extra.
GroundTruth LoadGroundTruth(const AnnotatedDataset& dataset, int scene_id, int im_id,
                            const GroundTruthLoadOptions& options = {});

}  // namespace glassbench::datasets
