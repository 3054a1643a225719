#pragma once
// Writes BOP datasets frame by frame, ground truth included (the simulator's output); part of the
// glassbench_ground_truth target.

#include <filesystem>
#include <map>
#include <string>

#include "glassbench/datasets/bop_format.h"
#include "glassbench/datasets/bop_gt_format.h"
#include "glassbench/datasets/ground_truth.h"

namespace glassbench::datasets {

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
  // the instances have them, the extras present in `gt`, ir/ and depth_ignore/ (8-bit PNG) when
  // `observation` has them and
  // ir_pattern/ (16-bit PNG) with the IR camera's ir_* keys in scene_camera.json when it has an IR
  // camera image; then updates scene_camera.json, scene_gt.json and scene_gt_info.json of the
  // scene.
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

// The role of the images a method is scored on when a scene's camera path names roles
// (scene_meta.json image_roles): the rest of the path is the method's input.
inline constexpr const char* kTargetRole = "reference";

// ROOT/test_targets_bop19.json and ROOT/test_targets_bop24.json for the test split as it is on
// disk. BOP19's lists per image the BOP19 rule
// (AppendBop19Targets) over scene_gt.json and scene_gt_info.json, for the images of
// scene_gt_info.json (those whose files are complete); in a scene with images of role
// kTargetRole only those. BOP24's (the toolkit's detection targets, eval_bop24_pose.py) lists
// {scene_id, im_id} for each of the same images, whether an object in it is visible or not.
// Removes both files when the split has no scene. Writers of a test split remove the files
// (RemoveTestTargets) before they add frames and call this after (a stale file never survives an
// interrupted render: without one, evaluation applies the same rule itself).
void WriteTestTargetsOfSplit(const std::filesystem::path& root);
void RemoveTestTargets(const std::filesystem::path& root);

}  // namespace glassbench::datasets
