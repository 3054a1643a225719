#pragma once
// A BOP dataset on disk (METRICS.md), read and written as a whole: BopDataset opens any BOP dataset
// (one glassbench made, or a real one); DatasetWriter creates one or adds frames to an existing
// one. Layout:
//
//   ROOT/camera.json, ROOT/models/{obj_XXXXXX.ply, models_info.json}, ROOT/models_eval/,
//   ROOT/SPLIT/SCENE/{scene_camera.json, scene_gt.json, scene_gt_info.json, rgb/, depth/, mask/,
//   mask_visib/} glassbench extras in the scene folder: depth_gt/ normals/ ir/ (EXR), fail_reason/
//   material/ (8-bit PNG), scene_meta.json; in models/: models_glassbench.json (names, materials,
//   upright axis) and textures.

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "glassbench/datasets/bop_format.h"
#include "glassbench/datasets/frame.h"
#include "glassbench/datasets/object_model.h"

namespace glassbench::datasets {

// The per-scene annotation files of one scene folder.
struct BopScene {
  int scene_id = 0;
  std::filesystem::path dir;
  SceneCamera camera;
  SceneGt gt;           // empty when scene_gt.json is absent (a test split without answers)
  SceneGtInfo gt_info;  // empty when absent
  std::optional<SceneMeta> meta;  // glassbench's scene_meta.json
  std::vector<int> image_ids;     // sorted: every im_id of scene_camera.json
};

struct GroundTruthLoadOptions {
  bool masks = true;   // mask/ and mask_visib/ when present
  bool extras = true;  // depth_gt/, normals/, material/, fail_reason/ when present
};

class BopDataset {
 public:
  // Opens ROOT (reading camera.json and every scene's JSON files of SPLIT). Throws Error for a
  // missing or malformed file, a scene folder whose name is not an id, or gt/gt_info lists of
  // different lengths.
  static BopDataset Open(const std::filesystem::path& root, const std::string& split = "test");

  const std::filesystem::path& root() const { return root_; }
  const std::string& split() const { return split_; }
  const BopCamera& camera() const { return camera_; }
  const std::map<int, BopScene>& scenes() const { return scenes_; }
  const BopScene& scene(int scene_id) const;  // throws Error for an unknown scene

  // The image's RGB file (rgb/IM.png or .jpg) and depth file (depth/IM.png), empty paths when
  // absent.
  std::filesystem::path RgbFile(int scene_id, int im_id) const;
  std::filesystem::path DepthFile(int scene_id, int im_id) const;
  // True when the image has an RGB or depth file (a BOP split may annotate images it does not
  // ship).
  bool HasImageFiles(int scene_id, int im_id) const;
  // RGB (png or jpg; empty when absent), depth in metres (empty when absent), intrinsics from
  // scene_camera.json, world_from_cam when given, the sensor from scene_meta.json. Throws Error for
  // an image id that the scene does not list, unreadable files or a size different from the
  // intrinsics.
  Observation LoadObservation(int scene_id, int im_id) const;
  // Poses, boxes, counts and (as the options say) masks and per-pixel extras of one image.
  GroundTruth LoadGroundTruth(int scene_id, int im_id,
                              const GroundTruthLoadOptions& options = {}) const;

  // models/models_info.json (empty when models/ is absent).
  const ModelsInfo& models_info() const { return models_info_; }
  // LoadBopModel of this dataset's models folder; Error for an obj_id that models_info.json lacks.
  ObjectModel LoadModel(int obj_id) const;
  std::vector<ObjectModel> LoadModels() const;  // every model of models_info, by obj_id

  // test_targets_bop19.json at ROOT when present.
  const std::optional<std::vector<TestTarget>>& test_targets() const { return test_targets_; }

 private:
  std::filesystem::path root_;
  std::string split_;
  BopCamera camera_;
  std::map<int, BopScene> scenes_;
  ModelsInfo models_info_;
  std::optional<std::vector<TestTarget>> test_targets_;
};

// The models folder of a dataset on its own (ROOT/models, ROOT/models_eval), as `glassbench models
// export` writes it: the model of obj_id from models/obj_XXXXXX.ply (mm -> m) with the diameter and
// symmetry of its models_info entry, the eval points from models_eval/ (or the vertices) and, when
// models_glassbench.json is there, its name, materials (and textures), upright axis and base point.
// Throws Error for malformed files.
ObjectModel LoadBopModel(const std::filesystem::path& root, int obj_id, const ModelInfo& info);
// Every model listed in ROOT/models/models_info.json, by obj_id.
std::vector<ObjectModel> LoadBopModels(const std::filesystem::path& root);

// Writes the models of a dataset: models/obj_XXXXXX.ply (binary, mm, with normals, uvs and face
// materials), models/models_info.json, models/models_glassbench.json with each model's name,
// material class, materials (textures as PNG beside them), upright axis and base point, and
// models_eval/obj_XXXXXX.ply holding the eval points. Atomic per file.
void WriteModels(const std::filesystem::path& root, const std::vector<ObjectModel>& models);

// Adds frames to a dataset, creating it when ROOT has no camera.json. Every file is written
// atomically and the scene's JSON files are rewritten after each frame, so a killed process loses
// at most the frame in progress and never leaves a half-written file; a frame written again
// replaces the old one.
class DatasetWriter {
 public:
  // Opens or creates ROOT. An existing camera.json must agree with `camera` (Error otherwise).
  DatasetWriter(const std::filesystem::path& root, const BopCamera& camera,
                const std::string& split = "test");

  // Writes rgb/ (PNG), depth/ (16-bit PNG at the camera's depth_scale), mask/ and mask_visib/ when
  // the instances have them, the extras present in `gt`, and ir/ when `observation` has it; then
  // updates scene_camera.json, scene_gt.json and scene_gt_info.json of the scene.
  void AddFrame(const Observation& observation, const GroundTruth& gt);
  // Writes scene_meta.json of a scene.
  void SetSceneMeta(int scene_id, const SceneMeta& meta);

  const std::filesystem::path& root() const { return root_; }
  std::filesystem::path SceneDir(int scene_id) const;

 private:
  struct SceneState {
    SceneCamera camera;
    SceneGt gt;
    SceneGtInfo gt_info;
  };
  SceneState& LoadScene(int scene_id);

  std::filesystem::path root_;
  std::string split_;
  BopCamera camera_;
  std::map<int, SceneState> scenes_;
};

// "000003" style names: six digits, zero padded.
std::string FormatId(int id);
// "obj_000003.ply": the file of a model in a BOP models folder.
std::string ModelFileName(int obj_id);

}  // namespace glassbench::datasets
