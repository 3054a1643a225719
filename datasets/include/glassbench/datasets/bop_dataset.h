#pragma once
// A BOP dataset on disk (METRICS.md), read and written as a whole: BopDataset opens any BOP dataset
// (one glassbench made, or a real one); DatasetWriter (glassbench/datasets/dataset_writer.h, in the
// ground-truth target) creates one or adds frames to an existing one. Layout:
//
//   ROOT/camera.json, ROOT/models/{obj_XXXXXX.ply, models_info.json}, ROOT/models_eval/,
//   ROOT/SPLIT/SCENE/{scene_camera.json, scene_gt.json, scene_gt_info.json, rgb/, depth/, mask/,
//   mask_visib/} glassbench extras in the scene folder: depth_gt/ normals/ ir/ (EXR), fail_reason/
//   material/ (8-bit PNG), depth_ignore/ (8-bit PNG, non-zero = no depth for reasons outside the
//   scene, such as a Kinect's registration border: Observation::depth_ignore_mask), ir_pattern/
//   (16-bit PNG, the IR camera's own image, with its ir_* keys in scene_camera.json),
//   scene_meta.json; in models/: models_glassbench.json (names, materials, upright axis) and
//   textures. rgb/ may be absent (a depth-only sensor).

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "glassbench/datasets/bop_format.h"
#include "glassbench/datasets/frame.h"
#include "glassbench/datasets/object_model.h"

namespace glassbench::datasets {

// What a method may know of one scene folder: its cameras, meta data and images. Its ground truth
// (scene_gt.json, scene_gt_info.json) is not read here: LoadSceneAnnotations and AnnotatedDataset
// (glassbench/datasets/ground_truth.h, in the ground-truth target, which the engine does not
// link) read it.
struct BopScene {
  int scene_id = 0;
  std::filesystem::path dir;
  SceneCamera camera;
  std::optional<SceneMeta> meta;  // glassbench's scene_meta.json
  std::vector<int> image_ids;     // sorted: every im_id of scene_camera.json
};

class BopDataset {
 public:
  // Opens ROOT (reading camera.json, models_info.json, test_targets_bop19.json and every scene's
  // scene_camera.json and scene_meta.json of SPLIT; not the ground truth). Without camera.json,
  // the camera file of shipped datasets is read: camera_TYPE.json for a split named SPLIT_TYPE
  // (test_primesense), else the only camera_TYPE.json. Throws Error for a missing or malformed
  // file or a scene folder whose name is not an id.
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
  // The image's file im_id.EXT in the scene folder's `folder`, the first of `extensions` that
  // exists, or an empty path.
  std::filesystem::path ImageFile(int scene_id, const std::string& folder, int im_id,
                                  std::initializer_list<const char*> extensions) const;
  // The mask file of instance gt_id ("mask" or "mask_visib"/IM_GT.png), whether it exists or not.
  std::filesystem::path MaskFile(int scene_id, const std::string& folder, int im_id,
                                 int gt_id) const;
  // True when the image has an RGB or depth file (a BOP split may annotate images it does not
  // ship).
  bool HasImageFiles(int scene_id, int im_id) const;
  // RGB (png or jpg; empty when absent), depth in metres (empty when absent), ir/ and ir_pattern/
  // with the IR camera (when present; an ir_pattern/ image without its IR camera is an Error),
  // intrinsics from
  // scene_camera.json, world_from_cam when given, the sensor from scene_meta.json. Throws Error for
  // an image id that the scene does not list, unreadable files or a size different from the
  // intrinsics.
  Observation LoadObservation(int scene_id, int im_id) const;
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
// symmetry of its models_info entry, the eval points and eval faces from models_eval/ (a mesh, or
// an older folder's point cloud; without models_eval/ the mesh's vertices and faces) and, when
// models_glassbench.json is there, its name, materials (and textures), upright axis and base point.
// Throws Error for malformed files.
ObjectModel LoadBopModel(const std::filesystem::path& root, int obj_id, const ModelInfo& info);
// Every model listed in ROOT/models/models_info.json, by obj_id.
std::vector<ObjectModel> LoadBopModels(const std::filesystem::path& root);

// Writes the models of a dataset: models/obj_XXXXXX.ply (binary, mm, with normals, uvs and face
// materials), models/models_info.json, models/models_glassbench.json with each model's name,
// material class, materials (textures as PNG beside them), upright axis and base point, and
// models_eval/obj_XXXXXX.ply, the eval model as BOP has it: a mesh (vertices, faces; no other
// property, mm) whose vertices are the eval points (faces from model.eval_faces, else
// MakeEvalFaces), and models_eval/models_info.json (the same entries as models/). Atomic per file.
void WriteModels(const std::filesystem::path& root, const std::vector<ObjectModel>& models);

// "000003" style names: six digits, zero padded.
std::string FormatId(int id);
// "obj_000003.ply": the file of a model in a BOP models folder.
std::string ModelFileName(int obj_id);

}  // namespace glassbench::datasets
