#pragma once
// The ground-truth files of a BOP scene folder, scene_gt.json and scene_gt_info.json: one reader
// and one writer each, with the conventions of glassbench/datasets/bop_format.h (metres in memory,
// millimetres in the files, row-major rotations, atomic writers, errors naming the file, image,
// instance and key). This header belongs to the glassbench_ground_truth target: the engine, which
// links only glassbench_datasets, cannot include it.

#include <filesystem>
#include <map>
#include <vector>

#include "glassbench/datasets/bop_format.h"
#include "glassbench/datasets/rigid.h"

namespace glassbench::datasets {

// ---- scene_gt.json
// -------------------------------------------------------------------------------------
struct GtPose {
  int obj_id = 0;
  Rigid3d cam_from_obj;
};
using SceneGt = std::map<int, std::vector<GtPose>>;  // by im_id, in file order (gt_id = index)
SceneGt ReadSceneGt(const std::filesystem::path& path);
void WriteSceneGt(const std::filesystem::path& path, const SceneGt& scene_gt);

// ---- scene_gt_info.json
// --------------------------------------------------------------------------------
struct GtInfo {
  PixelBox bbox_obj, bbox_visib;
  int px_count_all = 0, px_count_valid = 0, px_count_visib = 0;
  double visib_fract = 0.0;
};
using SceneGtInfo = std::map<int, std::vector<GtInfo>>;  // by im_id, same order as scene_gt
SceneGtInfo ReadSceneGtInfo(const std::filesystem::path& path);
void WriteSceneGtInfo(const std::filesystem::path& path, const SceneGtInfo& scene_gt_info);

}  // namespace glassbench::datasets
