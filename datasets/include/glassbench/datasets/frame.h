#pragma once
// What one image of a dataset holds, split by who may see it (DESIGN.md): an Observation is what a
// sensor and a robot give an estimator; GroundTruth is the answer, read only by reports and tests;
// an Estimate is what an estimator returns.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "glassbench/datasets/camera.h"
#include "glassbench/datasets/rigid.h"

namespace glassbench::datasets {

struct Observation {
  int scene_id = 0;
  int im_id = 0;
  cv::Mat rgb;    // CV_8UC3, BGR (OpenCV order)
  cv::Mat depth;  // CV_32FC1, Z along the optical axis in metres; 0 = no measurement
  cv::Mat ir;     // optional CV_32FC1 near-infrared intensity (pattern-free), arbitrary units
  CameraIntrinsics intrinsics;            // of rgb and depth (registered)
  std::optional<Rigid3d> world_from_cam;  // known camera pose (multi-view sequences), if any
  std::string sensor;                     // "kinect_v1", "realsense_d435", or what the dataset says
  // Optional CV_8UC1, 255 where the depth is missing only because of RGB-depth registration (the
  // sensor's, not the scene's fault); estimators that read missing depth as a cue ignore those
  // pixels.
  cv::Mat depth_ignore_mask;
};

// An axis-aligned box in pixels, BOP's [x, y, w, h]; all -1 when nothing is visible.
struct PixelBox {
  int x = -1, y = -1, w = -1, h = -1;
  bool operator==(const PixelBox&) const = default;
};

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

// One pose hypothesis, the row of a BOP results file.
struct Estimate {
  int scene_id = 0;
  int im_id = 0;
  int obj_id = 0;
  double score = 1.0;
  Rigid3d cam_from_obj;
  double time_s = -1.0;  // wall seconds for the whole image, -1 = unknown
};

}  // namespace glassbench::datasets
