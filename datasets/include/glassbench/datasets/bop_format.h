#pragma once
// The files of a BOP dataset, one reader and one writer each (../shared/METRICS.md is the
// specification). Millimetres exist only here: every reader returns metres, every writer takes
// metres. Rotations are row-major 3x3 in the files. Writers are atomic (temporary file + rename).
//
// Every reader throws glassbench::Error whose where names the file and whose message names the
// image id, the instance index and the key, e.g. ".../scene_gt.json: image 3, instance 2: key
// 'cam_t_m2c': expected 3 numbers (got 2)".

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "glassbench/datasets/camera.h"
#include "glassbench/datasets/frame.h"
#include "glassbench/datasets/object_model.h"
#include "glassbench/datasets/rigid.h"

namespace glassbench::datasets {

// ---- camera.json
// ---------------------------------------------------------------------------------------
struct BopCamera {
  CameraIntrinsics intrinsics;
  double depth_scale = 1.0;  // depth_mm = PNG value * depth_scale
};
BopCamera ReadBopCamera(const std::filesystem::path& path);
void WriteBopCamera(const std::filesystem::path& path, const BopCamera& camera);

// ---- scene_camera.json
// ---------------------------------------------------------------------------------
// The IR camera of an image with an ir_pattern/ image (glassbench extras of scene_camera.json:
// ir_cam_K, ir_resolution [width, height], ir_R_rgb2ir and ir_t_rgb2ir: the rotation and
// translation (mm) of rgb_from_ir, the IR camera's pose in the RGB camera's frame, in the layout
// of BOP's cam_R_m2c / cam_t_m2c: p_in_rgb = R p_in_ir + t).
struct IrCameraEntry {
  CameraIntrinsics intrinsics;
  Rigid3d rgb_from_ir;
};
struct SceneCameraEntry {
  CameraIntrinsics intrinsics;  // cam_K, with width and height from camera.json
  double depth_scale = 1.0;
  std::optional<Rigid3d> cam_from_world;  // cam_R_w2c, cam_t_w2c when present
  std::optional<IrCameraEntry> ir;        // the ir_* extras when present (all or none)
};
using SceneCamera = std::map<int, SceneCameraEntry>;  // by im_id
// `width` and `height` come from camera.json (scene_camera.json does not repeat them).
SceneCamera ReadSceneCamera(const std::filesystem::path& path, int width, int height);
void WriteSceneCamera(const std::filesystem::path& path, const SceneCamera& scene_camera);

// scene_gt.json and scene_gt_info.json, the ground truth of a scene, are read and written in the
// glassbench_ground_truth target (glassbench/datasets/bop_gt_format.h), which the engine does not
// link.

// ---- models_info.json
// ----------------------------------------------------------------------------------
struct ModelInfo {
  double diameter = 0.0;                           // metres
  Eigen::Vector3d min = Eigen::Vector3d::Zero();   // metres (min_x, min_y, min_z)
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // metres (size_x, size_y, size_z)
  Symmetry symmetry;                               // symmetries_discrete / symmetries_continuous
};
using ModelsInfo = std::map<int, ModelInfo>;  // by obj_id
ModelsInfo ReadModelsInfo(const std::filesystem::path& path);
void WriteModelsInfo(const std::filesystem::path& path, const ModelsInfo& models_info);
// The models_info entry of a model: its diameter, the bounds of its vertices and its symmetry.
ModelInfo MakeModelInfo(const ObjectModel& model);

// ---- test_targets_bop19.json
// ---------------------------------------------------------------------------
struct TestTarget {
  int scene_id = 0, im_id = 0, obj_id = 0, inst_count = 0;
};
inline constexpr const char* kTestTargetsBop19File = "test_targets_bop19.json";
inline constexpr const char* kTestTargetsBop24File = "test_targets_bop24.json";
std::vector<TestTarget> ReadTestTargets(const std::filesystem::path& path);
// test_targets_bop24.json: a list of {im_id, scene_id}, one per image, in the order given.
void WriteTestTargetsBop24(const std::filesystem::path& path,
                           const std::vector<std::pair<int, int>>& scene_im_ids);
void WriteTestTargets(const std::filesystem::path& path, const std::vector<TestTarget>& targets);
// BOP19's rule for the targets of one image: per object (ascending obj_id) the number of its
// instances with visib_fract >= kBop19MinVisibFract; an object without such an instance is no
// target. `instances`: (obj_id, visib_fract) of the image's ground truth.
constexpr double kBop19MinVisibFract = 0.1;
void AppendBop19Targets(int scene_id, int im_id,
                        const std::vector<std::pair<int, double>>& instances,
                        std::vector<TestTarget>* targets);

// ---- scene_meta.json (glassbench extra)
// ----------------------------------------------------------------
struct SceneMeta {
  std::string sensor;                             // e.g. "kinect_v1"
  std::map<int, MaterialClass> material_classes;  // by obj_id
  std::string scene_description_json = "{}";      // the resolved scene description, a JSON object
  // Scenario factors of the scene (e.g. background=cluttered, grid_row=1): reports group results by
  // them.
  std::map<std::string, std::string> factors;
  // How the frames were made (a JSON object, "{}" when not recorded): glassbench render writes its
  // render settings and program version here, and resumes a scene only when they are the same.
  std::string render_json = "{}";
  // The role of each image whose camera path names one (sim::CameraSegment::role: detect, locate,
  // reference, ...), by im_id; empty when the path names none. Not ground truth: the plan of the
  // robot's moves, given to methods as Observation::role.
  std::map<int, std::string> image_roles;
};
SceneMeta ReadSceneMeta(const std::filesystem::path& path);
void WriteSceneMeta(const std::filesystem::path& path, const SceneMeta& meta);

// ---- images
// --------------------------------------------------------------------------------------------- A
// 16-bit depth PNG (Z, depth_mm = value * depth_scale, 0 = none) as CV_32FC1 metres. When
// `expected` is given, the size must match it.
cv::Mat ReadDepthPng(const std::filesystem::path& path, double depth_scale,
                     const CameraIntrinsics* expected = nullptr);
// The same file as the BOP toolkit loads it for VSD (inout.load_depth, then `*= depth_scale`):
// CV_32FC1 millimetres, float(value) * float(depth_scale) in float32.
cv::Mat ReadDepthPngMillimetres(const std::filesystem::path& path, double depth_scale,
                                const CameraIntrinsics* expected = nullptr);
// Writes CV_32FC1 metres as 16-bit PNG: value = round(depth_mm / depth_scale), 0 for 0 / NaN /
// negative; depths beyond the 16-bit range are an Error (choose a larger depth_scale).
void WriteDepthPng(const std::filesystem::path& path, const cv::Mat& depth_m, double depth_scale);
// An 8-bit colour image (PNG or JPEG) as CV_8UC3 BGR; size checked against `expected` when given.
cv::Mat ReadColorImage(const std::filesystem::path& path,
                       const CameraIntrinsics* expected = nullptr);
// An 8-bit single-channel image (masks, fail reasons, material classes); size checked when given.
cv::Mat ReadGrayImage(const std::filesystem::path& path,
                      const CameraIntrinsics* expected = nullptr);
// A 16-bit single-channel PNG (the IR camera's ir_pattern/ images) as CV_16UC1; size checked when
// given.
cv::Mat ReadGray16Image(const std::filesystem::path& path,
                        const CameraIntrinsics* expected = nullptr);

// ---- helpers for callers that write their own JSON
// ------------------------------------------------------ "3" -> 3; throws Error(where, ...) for
// anything that is not a non-negative decimal integer.
int ParseId(const std::string& text, const std::string& where);
// Unit conversion at the file boundary. Reading divides by 1000; writing picks the millimetre value
// whose division by 1000 gives back `metres` (exactly when one exists: always for a value that was
// read from a file, so file -> memory -> file round-trips byte for byte; else the nearest, within
// one ulp).
inline double MillimetresToMetres(double mm) { return mm / 1000.0; }
double MetresToMillimetres(double metres);

}  // namespace glassbench::datasets
