#include "glassbench/datasets/ground_truth.h"

#include <opencv2/core.hpp>

#include "glassbench/datasets/error.h"
#include "glassbench/datasets/exr.h"

namespace glassbench::datasets {
namespace fs = std::filesystem;

std::string_view ToString(DepthFailReason r) {
  switch (r) {
    case DepthFailReason::kValid:
      return "valid";
    case DepthFailReason::kNoSurface:
      return "no_surface";
    case DepthFailReason::kProjectorShadow:
      return "projector_shadow";
    case DepthFailReason::kOcclusionBand:
      return "occlusion_band";
    case DepthFailReason::kOutOfRange:
      return "out_of_range";
    case DepthFailReason::kWeakSignal:
      return "weak_signal";
    case DepthFailReason::kGrazingAngle:
      return "grazing_angle";
    case DepthFailReason::kDecorrelation:
      return "decorrelation";
    case DepthFailReason::kSpecularGlint:
      return "specular_glint";
  }
  return "?";
}

DepthFailReason ParseDepthFailReason(std::string_view text) {
  std::string known;
  for (int i = 0; i < kNumDepthFailReasons; ++i) {
    const auto r = static_cast<DepthFailReason>(i);
    if (ToString(r) == text) return r;
    known += (known.empty() ? "" : ", ") + std::string(ToString(r));
  }
  throw Error("depth fail reason",
              "unknown value '" + std::string(text) + "' (expected one of " + known + ")");
}

SceneAnnotations LoadSceneAnnotations(const BopDataset& dataset, int scene_id) {
  const BopScene& scene = dataset.scene(scene_id);
  SceneAnnotations a;
  const fs::path gt_path = scene.dir / "scene_gt.json";
  const fs::path info_path = scene.dir / "scene_gt_info.json";
  if (fs::exists(gt_path)) a.gt = ReadSceneGt(gt_path);
  if (fs::exists(info_path)) {
    a.gt_info = ReadSceneGtInfo(info_path);
    for (const auto& [im_id, infos] : a.gt_info) {
      auto it = a.gt.find(im_id);
      const std::size_t n = it == a.gt.end() ? 0 : it->second.size();
      if (infos.size() != n) {
        throw Error(info_path.string(), "image " + std::to_string(im_id) + ": " +
                                            std::to_string(infos.size()) +
                                            " entries, but scene_gt.json has " + std::to_string(n));
      }
    }
  }
  for (const auto& [im_id, unused] : a.gt) {
    if (!scene.camera.contains(im_id)) {
      throw Error(gt_path.string(),
                  "image " + std::to_string(im_id) + " has no entry in scene_camera.json");
    }
  }
  return a;
}

AnnotatedDataset::AnnotatedDataset(BopDataset dataset) : dataset_(std::move(dataset)) {
  for (const auto& [scene_id, unused] : dataset_.scenes())
    annotations_.emplace(scene_id, LoadSceneAnnotations(dataset_, scene_id));
}

AnnotatedDataset AnnotatedDataset::Open(const fs::path& root, const std::string& split) {
  return AnnotatedDataset(BopDataset::Open(root, split));
}

const SceneAnnotations& AnnotatedDataset::annotations(int scene_id) const {
  const auto it = annotations_.find(scene_id);
  if (it == annotations_.end()) {
    throw Error(dataset_.root().string(),
                "no scene " + std::to_string(scene_id) + " in split " + dataset_.split());
  }
  return it->second;
}

GroundTruth LoadGroundTruth(const AnnotatedDataset& annotated, int scene_id, int im_id,
                            const GroundTruthLoadOptions& options) {
  const BopDataset& dataset = annotated.dataset();
  const BopScene& s = dataset.scene(scene_id);
  const SceneAnnotations& a = annotated.annotations(scene_id);
  auto cam = s.camera.find(im_id);
  if (cam == s.camera.end()) {
    throw Error((s.dir / "scene_camera.json").string(), "no image " + std::to_string(im_id));
  }
  const CameraIntrinsics& k = cam->second.intrinsics;
  GroundTruth gt;
  gt.scene_id = scene_id;
  gt.im_id = im_id;
  auto poses = a.gt.find(im_id);
  if (poses != a.gt.end()) {
    auto infos = a.gt_info.find(im_id);
    for (std::size_t i = 0; i < poses->second.size(); ++i) {
      GtInstance inst;
      inst.obj_id = poses->second[i].obj_id;
      inst.cam_from_obj = poses->second[i].cam_from_obj;
      if (infos != a.gt_info.end()) {
        const GtInfo& g = infos->second[i];
        inst.bbox_obj = g.bbox_obj;
        inst.bbox_visib = g.bbox_visib;
        inst.px_count_all = g.px_count_all;
        inst.px_count_valid = g.px_count_valid;
        inst.px_count_visib = g.px_count_visib;
        inst.visib_fract = g.visib_fract;
      }
      if (options.masks) {
        if (fs::path p = dataset.MaskFile(scene_id, "mask", im_id, static_cast<int>(i));
            fs::exists(p))
          inst.mask = ReadGrayImage(p, &k);
        if (fs::path p = dataset.MaskFile(scene_id, "mask_visib", im_id, static_cast<int>(i));
            fs::exists(p))
          inst.mask_visib = ReadGrayImage(p, &k);
      }
      gt.instances.push_back(std::move(inst));
    }
  }
  if (options.extras) {
    auto exr = [&](const char* folder, int type) {
      fs::path p = dataset.ImageFile(scene_id, folder, im_id, {".exr"});
      if (p.empty()) return cv::Mat();
      cv::Mat m = ReadExr(p);
      if (m.type() != type || m.cols != k.width || m.rows != k.height) {
        throw Error(p.string(), "unexpected channel count or size for " + std::string(folder));
      }
      return m;
    };
    gt.depth_ideal = exr("depth_gt", CV_32FC1);
    gt.normals = exr("normals", CV_32FC3);
    if (fs::path p = dataset.ImageFile(scene_id, "fail_reason", im_id, {".png"}); !p.empty())
      gt.fail_reason = ReadGrayImage(p, &k);
    if (fs::path p = dataset.ImageFile(scene_id, "material", im_id, {".png"}); !p.empty())
      gt.material_class = ReadGrayImage(p, &k);
  }
  return gt;
}

}  // namespace glassbench::datasets
