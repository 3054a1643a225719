#include "glassbench/datasets/bop_dataset.h"

#include <algorithm>
#include <set>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "glassbench/datasets/atomic_file.h"
#include "glassbench/datasets/error.h"
#include "glassbench/datasets/exr.h"
#include "glassbench/datasets/mesh_ops.h"
#include "glassbench/datasets/ply.h"
#include "json_util.h"

namespace glassbench::datasets {
namespace fs = std::filesystem;
using json_util::Context;
using json_util::Json;

std::string ModelFileName(int obj_id) { return "obj_" + FormatId(obj_id) + ".ply"; }

namespace {

constexpr const char* kModelsMetaFile = "models_glassbench.json";

// rgb/000003.png or rgb/000003.jpg (BOP ships both), or an empty path.
fs::path FindImage(const fs::path& folder, int im_id,
                   std::initializer_list<const char*> extensions) {
  for (const char* ext : extensions) {
    fs::path p = folder / (FormatId(im_id) + ext);
    if (fs::exists(p)) return p;
  }
  return {};
}

fs::path MaskPath(const fs::path& scene_dir, const char* folder, int im_id, std::size_t gt_id) {
  return scene_dir / folder / (FormatId(im_id) + "_" + FormatId(static_cast<int>(gt_id)) + ".png");
}

Json Vec3Json(const Eigen::Vector3d& v) { return Json::array({v.x(), v.y(), v.z()}); }

Eigen::Vector3d Vec3(const Json& object, std::string_view key, const Context& ctx) {
  const std::vector<double> v = json_util::Numbers(object, key, 3, ctx);
  return {v[0], v[1], v[2]};
}

Json MaterialJson(const Material& m, const std::string& texture_file) {
  Json j{{"name", m.name},
         {"kind", std::string(ToString(m.kind))},
         {"albedo", Vec3Json(m.albedo)},
         {"ir_albedo", m.ir_albedo},
         {"specular", m.specular},
         {"shininess", m.shininess},
         {"ior_visible", m.ior_visible},
         {"ior_ir", m.ior_ir},
         {"absorption_per_m", Vec3Json(m.absorption_per_m)},
         {"ir_absorption_per_m", m.ir_absorption_per_m}};
  if (!texture_file.empty()) j["texture"] = texture_file;
  return j;
}

Material ParseMaterial(const Json& j, const fs::path& models_dir, const Context& ctx) {
  Material m;
  m.name = json_util::String(j, "name", ctx);
  try {
    m.kind = ParseSurfaceKind(json_util::String(j, "kind", ctx));
  } catch (const Error& e) {
    ctx.At("key 'kind'").Fail(e.what());
  }
  m.albedo = Vec3(j, "albedo", ctx);
  m.ir_albedo = json_util::Number(j, "ir_albedo", ctx);
  m.specular = json_util::Number(j, "specular", ctx);
  m.shininess = json_util::Number(j, "shininess", ctx);
  m.ior_visible = json_util::Number(j, "ior_visible", ctx);
  m.ior_ir = json_util::Number(j, "ior_ir", ctx);
  m.absorption_per_m = Vec3(j, "absorption_per_m", ctx);
  m.ir_absorption_per_m = json_util::Number(j, "ir_absorption_per_m", ctx);
  if (json_util::OptionalField(j, "texture", ctx) != nullptr) {
    m.texture = ReadColorImage(models_dir / json_util::String(j, "texture", ctx));
  }
  return m;
}

// The dataset's camera file. BOP datasets ship camera.json, or one camera_TYPE.json per sensor
// (T-LESS camera_primesense.json, camera_kinect.json, camera_canon.json; YCB-V camera_uw.json,
// camera_cmu.json) with splits named SPLIT_TYPE (test_primesense): camera.json when there is one,
// else the split's own type, else the only camera_TYPE.json.
fs::path CameraFileOf(const fs::path& root, const std::string& split) {
  if (fs::exists(root / "camera.json")) return root / "camera.json";
  std::vector<std::string> types;
  for (const fs::directory_entry& entry : fs::directory_iterator(root)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file() && name.starts_with("camera_") && name.ends_with(".json"))
      types.push_back(name.substr(7, name.size() - 12));
  }
  std::sort(types.begin(), types.end());
  if (const std::size_t cut = split.rfind('_'); cut != std::string::npos) {
    const std::string type = split.substr(cut + 1);
    if (std::find(types.begin(), types.end(), type) != types.end())
      return root / ("camera_" + type + ".json");
  }
  if (types.size() == 1) return root / ("camera_" + types[0] + ".json");
  if (types.empty())
    throw Error((root / "camera.json").string(),
                "cannot open file (no such file, and no camera_TYPE.json beside it)");
  std::string list;
  for (const std::string& t : types) list += (list.empty() ? "camera_" : ", camera_") + t + ".json";
  throw Error((root / "camera.json").string(),
              "no such file, and several camera files (" + list +
                  "): name the split after one (SPLIT_TYPE, e.g. " + split + "_" + types[0] + ")");
}

}  // namespace

// ---- BopDataset
// -------------------------------------------------------------------------------------------
BopDataset BopDataset::Open(const fs::path& root, const std::string& split) {
  if (!fs::is_directory(root)) throw Error(root.string(), "not a folder (expected a BOP dataset)");
  BopDataset ds;
  ds.root_ = root;
  ds.split_ = split;
  ds.camera_ = ReadBopCamera(CameraFileOf(root, split));

  const fs::path split_dir = root / split;
  if (!fs::is_directory(split_dir)) throw Error(split_dir.string(), "split folder not found");
  for (const fs::directory_entry& entry : fs::directory_iterator(split_dir)) {
    if (!entry.is_directory()) continue;
    BopScene scene;
    scene.dir = entry.path();
    scene.scene_id =
        ParseId(entry.path().filename().string(), entry.path().string() + ": scene folder name");
    const CameraIntrinsics& k = ds.camera_.intrinsics;
    scene.camera = ReadSceneCamera(scene.dir / "scene_camera.json", k.width, k.height);
    if (fs::exists(scene.dir / "scene_meta.json"))
      scene.meta = ReadSceneMeta(scene.dir / "scene_meta.json");
    for (const auto& [im_id, unused] : scene.camera) scene.image_ids.push_back(im_id);
    ds.scenes_.emplace(scene.scene_id, std::move(scene));
  }
  if (fs::exists(root / "models" / "models_info.json")) {
    ds.models_info_ = ReadModelsInfo(root / "models" / "models_info.json");
  }
  if (fs::exists(root / "test_targets_bop19.json")) {
    ds.test_targets_ = ReadTestTargets(root / "test_targets_bop19.json");
  }
  return ds;
}

const BopScene& BopDataset::scene(int scene_id) const {
  auto it = scenes_.find(scene_id);
  if (it == scenes_.end())
    throw Error(root_.string(), "no scene " + std::to_string(scene_id) + " in split " + split_);
  return it->second;
}

fs::path BopDataset::RgbFile(int scene_id, int im_id) const {
  return FindImage(scene(scene_id).dir / "rgb", im_id, {".png", ".jpg"});
}

fs::path BopDataset::DepthFile(int scene_id, int im_id) const {
  return FindImage(scene(scene_id).dir / "depth", im_id, {".png"});
}

bool BopDataset::HasImageFiles(int scene_id, int im_id) const {
  return !RgbFile(scene_id, im_id).empty() || !DepthFile(scene_id, im_id).empty();
}

Observation BopDataset::LoadObservation(int scene_id, int im_id) const {
  const BopScene& s = scene(scene_id);
  auto cam = s.camera.find(im_id);
  if (cam == s.camera.end()) {
    throw Error((s.dir / "scene_camera.json").string(), "no image " + std::to_string(im_id));
  }
  Observation obs;
  obs.scene_id = scene_id;
  obs.im_id = im_id;
  obs.intrinsics = cam->second.intrinsics;
  if (cam->second.cam_from_world) obs.world_from_cam = cam->second.cam_from_world->Inverse();
  if (s.meta) {
    obs.sensor = s.meta->sensor;
    const auto role = s.meta->image_roles.find(im_id);
    if (role != s.meta->image_roles.end()) obs.role = role->second;
  }
  if (fs::path p = RgbFile(scene_id, im_id); !p.empty()) {
    obs.rgb = ReadColorImage(p, &obs.intrinsics);
  }
  if (fs::path p = DepthFile(scene_id, im_id); !p.empty()) {
    obs.depth = ReadDepthPng(p, cam->second.depth_scale, &obs.intrinsics);
  }
  // glassbench's extra: the pixels the sensor leaves without depth for reasons outside the scene
  // (a Kinect's RGB-depth registration border), written by importers of real frames.
  if (fs::path p = FindImage(s.dir / "depth_ignore", im_id, {".png"}); !p.empty()) {
    obs.depth_ignore_mask = ReadGrayImage(p, &obs.intrinsics);
  }
  if (fs::path p = FindImage(s.dir / "ir", im_id, {".exr"}); !p.empty()) obs.ir = ReadExr(p);
  if (fs::path p = FindImage(s.dir / "ir_pattern", im_id, {".png"}); !p.empty()) {
    if (!cam->second.ir) {
      throw Error((s.dir / "scene_camera.json").string(),
                  "image " + std::to_string(im_id) +
                      " has an ir_pattern/ image but no IR camera (ir_cam_K, ir_resolution, "
                      "ir_R_rgb2ir, ir_t_rgb2ir)");
    }
    obs.ir_pattern = ReadGray16Image(p, &cam->second.ir->intrinsics);
    obs.ir_intrinsics = cam->second.ir->intrinsics;
    obs.rgb_from_ir = cam->second.ir->rgb_from_ir;
  }
  return obs;
}

fs::path BopDataset::ImageFile(int scene_id, const std::string& folder, int im_id,
                               std::initializer_list<const char*> extensions) const {
  return FindImage(scene(scene_id).dir / folder, im_id, extensions);
}

fs::path BopDataset::MaskFile(int scene_id, const std::string& folder, int im_id, int gt_id) const {
  return MaskPath(scene(scene_id).dir, folder.c_str(), im_id, static_cast<std::size_t>(gt_id));
}

ObjectModel LoadBopModel(const fs::path& root, int obj_id, const ModelInfo& info) {
  const fs::path models_dir = root / "models";
  ObjectModel model;
  model.id = obj_id;
  model.name = "obj_" + FormatId(obj_id);
  model.mesh = ReadPly(models_dir / ModelFileName(obj_id), PlyReadOptions{.scale = 1e-3});
  CheckVertexRange(model.mesh, (models_dir / ModelFileName(obj_id)).string());
  model.diameter = info.diameter;
  model.symmetry = info.symmetry;
  // BOP models stand on +z with the origin at the box centre: the base is the bottom of the box.
  model.base_point_in_obj = Eigen::Vector3d(0.0, 0.0, info.min.z());

  if (fs::exists(models_dir / kModelsMetaFile)) {
    const fs::path meta_path = models_dir / kModelsMetaFile;
    const Json meta = json_util::ParseFile(meta_path);
    const Context ctx(meta_path.string());
    const Json& models = json_util::Field(meta, "models", ctx);
    if (const Json* m =
            json_util::OptionalField(models, std::to_string(obj_id), ctx.At("key 'models'"))) {
      const Context mctx = ctx.At("object " + std::to_string(obj_id));
      model.name = json_util::String(*m, "name", mctx);
      model.up_axis_in_obj = Vec3(*m, "up_axis", mctx).normalized();
      const Eigen::Vector3d base_mm = Vec3(*m, "base_point_mm", mctx);
      model.base_point_in_obj =
          base_mm.unaryExpr([](double mm) { return MillimetresToMetres(mm); });
      const Json& materials = json_util::Field(*m, "materials", mctx);
      json_util::ExpectArray(materials, mctx.At("key 'materials'"));
      model.materials.clear();
      for (std::size_t i = 0; i < materials.size(); ++i) {
        model.materials.push_back(
            ParseMaterial(materials[i], models_dir, mctx.At("material " + std::to_string(i))));
      }
      if (model.materials.empty())
        mctx.At("key 'materials'").Fail("expected at least one material");
    }
  }
  for (std::int32_t f : model.mesh.face_materials) {
    if (f < 0 || f >= static_cast<std::int32_t>(model.materials.size())) {
      throw Error((models_dir / ModelFileName(obj_id)).string(),
                  "face material " + std::to_string(f) + " has no entry in " + kModelsMetaFile);
    }
  }
  model.material_class = ClassifyMaterials(model);

  const fs::path eval_path = root / "models_eval" / ModelFileName(obj_id);
  if (fs::exists(eval_path)) {
    // Older glassbench folders hold a point cloud here; BOP's (and today's) a mesh with faces.
    TriangleMesh eval = ReadPly(eval_path, PlyReadOptions{.scale = 1e-3});
    model.eval_points_in_obj = std::move(eval.vertices);
    model.eval_faces = std::move(eval.faces);
  } else {
    model.eval_points_in_obj = model.mesh.vertices;
    model.eval_faces = model.mesh.faces;
  }
  return model;
}

std::vector<ObjectModel> LoadBopModels(const fs::path& root) {
  const ModelsInfo infos = ReadModelsInfo(root / "models" / "models_info.json");
  std::vector<ObjectModel> models;
  for (const auto& [obj_id, info] : infos) models.push_back(LoadBopModel(root, obj_id, info));
  return models;
}

ObjectModel BopDataset::LoadModel(int obj_id) const {
  auto info = models_info_.find(obj_id);
  if (info == models_info_.end()) {
    throw Error((root_ / "models" / "models_info.json").string(),
                "no object " + std::to_string(obj_id));
  }
  return LoadBopModel(root_, obj_id, info->second);
}

std::vector<ObjectModel> BopDataset::LoadModels() const {
  std::vector<ObjectModel> models;
  for (const auto& [obj_id, unused] : models_info_) models.push_back(LoadModel(obj_id));
  return models;
}

// ---- WriteModels
// ------------------------------------------------------------------------------------------
void WriteModels(const fs::path& root, const std::vector<ObjectModel>& models) {
  const fs::path models_dir = root / "models";
  ModelsInfo infos;
  Json meta_models = Json::object();
  std::set<int> ids;
  for (const ObjectModel& model : models) {
    if (model.id <= 0)
      throw Error(model.name, "obj_id must be positive (got " + std::to_string(model.id) + ")");
    if (!ids.insert(model.id).second)
      throw Error(model.name, "duplicate obj_id " + std::to_string(model.id));
    PlyWriteOptions ply;
    ply.scale = 1e-3;
    ply.write_materials = !model.mesh.face_materials.empty();
    WritePly(models_dir / ModelFileName(model.id), model.mesh, ply);
    {
      // BOP's eval model: a mesh (the toolkit renders it for VSD) whose vertices are the points M.
      TriangleMesh eval;
      if (model.eval_points_in_obj.empty()) {
        eval.vertices = model.mesh.vertices;
        eval.faces = model.mesh.faces;
      } else {
        eval.vertices = model.eval_points_in_obj;
        eval.faces = model.eval_faces.empty() ? MakeEvalFaces(model.mesh, model.eval_points_in_obj)
                                              : model.eval_faces;
      }
      WritePly(root / "models_eval" / ModelFileName(model.id), eval,
               PlyWriteOptions{.scale = 1e-3});
    }
    infos[model.id] = MakeModelInfo(model);

    Json materials = Json::array();
    for (std::size_t i = 0; i < model.materials.size(); ++i) {
      std::string texture_file;
      if (!model.materials[i].texture.empty()) {
        texture_file = "obj_" + FormatId(model.id) + "_material" + std::to_string(i) + ".png";
        WriteImageAtomically(models_dir / texture_file, model.materials[i].texture);
      }
      materials.push_back(MaterialJson(model.materials[i], texture_file));
    }
    Eigen::Vector3d base_mm;
    for (int a = 0; a < 3; ++a) base_mm[a] = MetresToMillimetres(model.base_point_in_obj[a]);
    meta_models[std::to_string(model.id)] =
        Json{{"name", model.name},
             {"material_class", std::string(ToString(model.material_class))},
             {"up_axis", Vec3Json(model.up_axis_in_obj)},
             {"base_point_mm", Vec3Json(base_mm)},
             {"materials", materials}};
  }
  WriteModelsInfo(models_dir / "models_info.json", infos);
  // The toolkit reads the eval models' own models_info.json (dataset_params model_type "eval"): the
  // same diameters, boxes and symmetries, so that its thresholds are glassbench's.
  WriteModelsInfo(root / "models_eval" / "models_info.json", infos);
  json_util::WriteFile(
      models_dir / kModelsMetaFile,
      Json{{"format", "glassbench-models"}, {"version", 1}, {"models", meta_models}});
}

}  // namespace glassbench::datasets
