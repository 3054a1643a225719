#include "glassbench/datasets/dataset_writer.h"

#include "glassbench/datasets/atomic_file.h"
#include "glassbench/datasets/bop_dataset.h"
#include "glassbench/datasets/error.h"
#include "glassbench/datasets/exr.h"

namespace glassbench::datasets {
namespace fs = std::filesystem;

// ---- DatasetWriter
// ----------------------------------------------------------------------------------------
DatasetWriter::DatasetWriter(const fs::path& root, const BopCamera& camera,
                             const std::string& split)
    : root_(root), split_(split), camera_(camera) {
  std::string why;
  if (!camera.intrinsics.IsValid(&why)) throw Error("camera", why);
  const fs::path camera_path = root / "camera.json";
  if (fs::exists(camera_path)) {
    const BopCamera existing = ReadBopCamera(camera_path);
    if (!(existing.intrinsics == camera.intrinsics) || existing.depth_scale != camera.depth_scale) {
      throw Error(camera_path.string(),
                  "the dataset's camera differs from the one given; write to a new folder");
    }
  } else {
    WriteBopCamera(camera_path, camera);
  }
}

fs::path DatasetWriter::SceneDir(int scene_id) const { return root_ / split_ / FormatId(scene_id); }

DatasetWriter::SceneState& DatasetWriter::LoadScene(int scene_id) {
  auto it = scenes_.find(scene_id);
  if (it != scenes_.end()) return it->second;
  SceneState state;
  const fs::path dir = SceneDir(scene_id);
  const CameraIntrinsics& k = camera_.intrinsics;
  if (fs::exists(dir / "scene_camera.json"))
    state.camera = ReadSceneCamera(dir / "scene_camera.json", k.width, k.height);
  if (fs::exists(dir / "scene_gt.json")) state.gt = ReadSceneGt(dir / "scene_gt.json");
  if (fs::exists(dir / "scene_gt_info.json"))
    state.gt_info = ReadSceneGtInfo(dir / "scene_gt_info.json");
  return scenes_.emplace(scene_id, std::move(state)).first->second;
}

void DatasetWriter::AddFrame(const Observation& obs, const GroundTruth& gt) {
  GB_CHECK_MSG(obs.scene_id == gt.scene_id && obs.im_id == gt.im_id,
               "observation and ground truth of different frames");
  if (!(obs.intrinsics.width == camera_.intrinsics.width &&
        obs.intrinsics.height == camera_.intrinsics.height)) {
    throw Error(root_.string(), "frame size differs from camera.json");
  }
  SceneState& scene = LoadScene(obs.scene_id);
  const fs::path dir = SceneDir(obs.scene_id);
  const std::string name = FormatId(obs.im_id);

  // Image files first: a frame is listed in the JSON files only once all of its images exist.
  if (!obs.rgb.empty()) WriteImageAtomically(dir / "rgb" / (name + ".png"), obs.rgb);
  if (!obs.depth.empty())
    WriteDepthPng(dir / "depth" / (name + ".png"), obs.depth, camera_.depth_scale);
  if (!obs.ir.empty()) WriteExr(dir / "ir" / (name + ".exr"), obs.ir);
  if (!obs.depth_ignore_mask.empty()) {
    GB_CHECK(obs.depth_ignore_mask.type() == CV_8UC1);
    WriteImageAtomically(dir / "depth_ignore" / (name + ".png"), obs.depth_ignore_mask);
  }
  if (!obs.ir_pattern.empty()) {
    GB_CHECK_MSG(obs.ir_pattern.type() == CV_16UC1 && obs.ir_intrinsics && obs.rgb_from_ir,
                 "an IR camera image needs CV_16UC1, its intrinsics and rgb_from_ir");
    WriteImageAtomically(dir / "ir_pattern" / (name + ".png"), obs.ir_pattern);
  }
  for (std::size_t i = 0; i < gt.instances.size(); ++i) {
    const GtInstance& inst = gt.instances[i];
    if (!inst.mask.empty())
      WriteImageAtomically(dir / "mask" / (name + "_" + FormatId(static_cast<int>(i)) + ".png"),
                           inst.mask);
    if (!inst.mask_visib.empty())
      WriteImageAtomically(
          dir / "mask_visib" / (name + "_" + FormatId(static_cast<int>(i)) + ".png"),
          inst.mask_visib);
  }
  if (!gt.depth_ideal.empty()) WriteExr(dir / "depth_gt" / (name + ".exr"), gt.depth_ideal);
  if (!gt.normals.empty()) WriteExr(dir / "normals" / (name + ".exr"), gt.normals);
  if (!gt.fail_reason.empty())
    WriteImageAtomically(dir / "fail_reason" / (name + ".png"), gt.fail_reason);
  if (!gt.material_class.empty())
    WriteImageAtomically(dir / "material" / (name + ".png"), gt.material_class);

  SceneCameraEntry cam{obs.intrinsics, camera_.depth_scale, std::nullopt};
  if (obs.world_from_cam) cam.cam_from_world = obs.world_from_cam->Inverse();
  if (!obs.ir_pattern.empty()) cam.ir = IrCameraEntry{*obs.ir_intrinsics, *obs.rgb_from_ir};
  scene.camera[obs.im_id] = cam;
  std::vector<GtPose>& poses = scene.gt[obs.im_id];
  std::vector<GtInfo>& infos = scene.gt_info[obs.im_id];
  poses.clear();
  infos.clear();
  for (const GtInstance& inst : gt.instances) {
    poses.push_back({inst.obj_id, inst.cam_from_obj});
    infos.push_back({inst.bbox_obj, inst.bbox_visib, inst.px_count_all, inst.px_count_valid,
                     inst.px_count_visib, inst.visib_fract});
  }
  WriteSceneCamera(dir / "scene_camera.json", scene.camera);
  WriteSceneGt(dir / "scene_gt.json", scene.gt);
  WriteSceneGtInfo(dir / "scene_gt_info.json", scene.gt_info);
}

void DatasetWriter::SetSceneMeta(int scene_id, const SceneMeta& meta) {
  WriteSceneMeta(SceneDir(scene_id) / "scene_meta.json", meta);
}

void RemoveTestTargets(const std::filesystem::path& root) {
  std::filesystem::remove(root / kTestTargetsBop19File);
  std::filesystem::remove(root / kTestTargetsBop24File);
}

void WriteTestTargetsOfSplit(const std::filesystem::path& root) {
  const std::filesystem::path path = root / kTestTargetsBop19File;
  RemoveTestTargets(root);  // BopDataset::Open would read a stale one
  if (!std::filesystem::is_directory(root / "test")) return;
  const AnnotatedDataset annotated = AnnotatedDataset::Open(root, "test");
  const BopDataset& dataset = annotated.dataset();
  std::vector<TestTarget> targets;
  std::vector<std::pair<int, int>> images;  // BOP24: (scene_id, im_id) of every image scored
  for (const auto& [scene_id, scene] : dataset.scenes()) {
    const SceneAnnotations& annotations = annotated.annotations(scene_id);
    bool has_target_role = false;
    if (scene.meta) {
      for (const auto& [im_id, role] : scene.meta->image_roles)
        has_target_role |= role == kTargetRole;
    }
    for (const auto& [im_id, infos] : annotations.gt_info) {
      if (has_target_role) {
        const auto role = scene.meta->image_roles.find(im_id);
        if (role == scene.meta->image_roles.end() || role->second != kTargetRole) continue;
      }
      const auto gt = annotations.gt.find(im_id);
      if (gt == annotations.gt.end()) continue;
      images.emplace_back(scene_id, im_id);
      std::vector<std::pair<int, double>> instances;
      for (std::size_t g = 0; g < gt->second.size() && g < infos.size(); ++g)
        instances.emplace_back(gt->second[g].obj_id, infos[g].visib_fract);
      AppendBop19Targets(scene_id, im_id, instances, &targets);
    }
  }
  if (dataset.scenes().empty()) return;
  WriteTestTargets(path, targets);
  WriteTestTargetsBop24(root / kTestTargetsBop24File, images);
}

}  // namespace glassbench::datasets
