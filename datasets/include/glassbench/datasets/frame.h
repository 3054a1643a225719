#pragma once
// What one image of a dataset holds for those who may see it all (DESIGN.md): an Observation is
// what a sensor and a robot give an estimator, an Estimate what an estimator returns. The answer,
// GroundTruth, is not here: it lives in the glassbench_ground_truth target
// (glassbench/datasets/ground_truth.h), which the engine does not link and cannot include.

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
  cv::Mat ir;     // optional CV_32FC1 near-infrared intensity (pattern-free, registered to rgb and
                  // depth), arbitrary units
  // Optional CV_16UC1: the IR camera's own image as a real IR stream shows it (the projector's dot
  // pattern, ambient IR, shot and read noise; digital numbers 0 .. 2^bits - 1), seen from the IR
  // camera's pose rgb_from_ir with ir_intrinsics. Both are set when the image is.
  cv::Mat ir_pattern;
  std::optional<CameraIntrinsics> ir_intrinsics;
  std::optional<Rigid3d> rgb_from_ir;     // the IR camera's pose in the RGB camera's frame
  CameraIntrinsics intrinsics;            // of rgb and depth (registered)
  std::optional<Rigid3d> world_from_cam;  // known camera pose (multi-view sequences), if any
  std::string sensor;                     // "kinect_v1", "realsense_d435", or what the dataset says
  // The image's role in a planned camera path (scene_meta.json's image_roles: detect, locate,
  // reference, ...); "" when the path names none.
  std::string role;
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

// One pose hypothesis, the row of a BOP results file.
struct Estimate {
  int scene_id = 0;
  int im_id = 0;
  int obj_id = 0;
  double score = 1.0;
  Rigid3d cam_from_obj;
  double time_s = -1.0;  // wall seconds for the whole image, -1 = unknown
};

// A finding without (or beside) a 6D pose (issue 14), for methods that label, segment or locate
// objects (papers/001, papers/003): the row of a results file's .detections.csv side file
// (detections.h). Estimators leave scene_id and im_id to the caller.
struct Detection {
  int scene_id = 0;
  int im_id = 0;
  int obj_id = 0;  // 0: no object identity
  // A material class ("transparent", "partly_transparent", "opaque") or the method's own text:
  // letters, digits, '_', '-', '.', ' ' (no ',').
  std::string label;
  double score = 1.0;  // higher is more confident
  PixelBox box;        // all -1 when unknown
  cv::Mat mask;        // CV_8UC1 of the image size, 255 on the region; empty when unknown
  std::optional<Eigen::Vector3d> position_in_cam;  // metres, camera frame; unset when unknown
};

}  // namespace glassbench::datasets
