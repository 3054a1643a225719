#include "glassbench/datasets/bop_gt_format.h"

#include <cmath>
#include <string>

#include "bop_json.h"
#include "glassbench/datasets/error.h"
#include "json_util.h"

namespace glassbench::datasets {
namespace fs = std::filesystem;
using bop_json::ForEachImage;
using bop_json::kFileRotationTolerance;
using bop_json::Millimetres;
using bop_json::ReadMillimetres;
using bop_json::ReadRotation;
using bop_json::RowMajor;
using json_util::Context;
using json_util::Json;

namespace {

PixelBox ReadBox(const Json& object, std::string_view key, const Context& ctx) {
  const std::vector<double> v = json_util::Numbers(object, key, 4, ctx);
  for (double x : v) {
    if (x != std::floor(x))
      ctx.At("key '" + std::string(key) + "'").Fail("expected integer pixel values");
  }
  return {static_cast<int>(v[0]), static_cast<int>(v[1]), static_cast<int>(v[2]),
          static_cast<int>(v[3])};
}

Json BoxJson(const PixelBox& b) { return Json::array({b.x, b.y, b.w, b.h}); }

}  // namespace

// ---- scene_gt.json
// -------------------------------------------------------------------------------------
SceneGt ReadSceneGt(const fs::path& path) {
  const Json root = json_util::ParseFile(path);
  SceneGt out;
  ForEachImage(root, Context(path.string()), [&](int im_id, const Json& list, const Context& ctx) {
    json_util::ExpectArray(list, ctx);
    std::vector<GtPose>& poses = out[im_id];
    for (std::size_t i = 0; i < list.size(); ++i) {
      const Context ictx = ctx.At("instance " + std::to_string(i));
      GtPose p;
      p.obj_id = json_util::Integer(list[i], "obj_id", ictx);
      if (p.obj_id <= 0)
        ictx.At("key 'obj_id'").Fail("must be positive (got " + std::to_string(p.obj_id) + ")");
      p.cam_from_obj = Rigid3d(ReadRotation(list[i], "cam_R_m2c", ictx),
                               ReadMillimetres(list[i], "cam_t_m2c", ictx));
      if (!IsRotation(p.cam_from_obj.rotation, kFileRotationTolerance))
        ictx.At("key 'cam_R_m2c'").Fail("not a rotation matrix");
      poses.push_back(p);
    }
  });
  return out;
}

void WriteSceneGt(const fs::path& path, const SceneGt& scene_gt) {
  Json root = Json::object();
  for (const auto& [im_id, poses] : scene_gt) {
    Json list = Json::array();
    for (const GtPose& p : poses) {
      list.push_back(Json{{"cam_R_m2c", RowMajor(p.cam_from_obj.rotation)},
                          {"cam_t_m2c", Millimetres(p.cam_from_obj.translation)},
                          {"obj_id", p.obj_id}});
    }
    root[std::to_string(im_id)] = list;
  }
  json_util::WriteFile(path, root);
}

// ---- scene_gt_info.json
// --------------------------------------------------------------------------------
SceneGtInfo ReadSceneGtInfo(const fs::path& path) {
  const Json root = json_util::ParseFile(path);
  SceneGtInfo out;
  ForEachImage(root, Context(path.string()), [&](int im_id, const Json& list, const Context& ctx) {
    json_util::ExpectArray(list, ctx);
    std::vector<GtInfo>& infos = out[im_id];
    for (std::size_t i = 0; i < list.size(); ++i) {
      const Context ictx = ctx.At("instance " + std::to_string(i));
      GtInfo g;
      g.bbox_obj = ReadBox(list[i], "bbox_obj", ictx);
      g.bbox_visib = ReadBox(list[i], "bbox_visib", ictx);
      g.px_count_all = json_util::Integer(list[i], "px_count_all", ictx);
      g.px_count_valid = json_util::Integer(list[i], "px_count_valid", ictx);
      g.px_count_visib = json_util::Integer(list[i], "px_count_visib", ictx);
      g.visib_fract = json_util::Number(list[i], "visib_fract", ictx);
      if (g.visib_fract < 0.0 || g.visib_fract > 1.0) {
        ictx.At("key 'visib_fract'")
            .Fail("must lie in [0, 1] (got " + std::to_string(g.visib_fract) + ")");
      }
      infos.push_back(g);
    }
  });
  return out;
}

void WriteSceneGtInfo(const fs::path& path, const SceneGtInfo& scene_gt_info) {
  Json root = Json::object();
  for (const auto& [im_id, infos] : scene_gt_info) {
    Json list = Json::array();
    for (const GtInfo& g : infos) {
      list.push_back(Json{{"bbox_obj", BoxJson(g.bbox_obj)},
                          {"bbox_visib", BoxJson(g.bbox_visib)},
                          {"px_count_all", g.px_count_all},
                          {"px_count_valid", g.px_count_valid},
                          {"px_count_visib", g.px_count_visib},
                          {"visib_fract", g.visib_fract}});
    }
    root[std::to_string(im_id)] = list;
  }
  json_util::WriteFile(path, root);
}

}  // namespace glassbench::datasets
