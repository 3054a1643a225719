#include "glassbench/datasets/bop_format.h"

#include <cmath>
#include <cstdio>
#include <limits>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "bop_json.h"
#include "glassbench/datasets/atomic_file.h"
#include "glassbench/datasets/error.h"
#include "glassbench/datasets/library_message.h"
#include "json_util.h"

namespace glassbench::datasets {
namespace fs = std::filesystem;
using json_util::Context;
using json_util::Json;

int ParseId(const std::string& text, const std::string& where) {
  if (text.empty() || text.size() > 9 ||
      text.find_first_not_of("0123456789") != std::string::npos) {
    throw Error(where, "id '" + text + "' does not parse as a non-negative integer");
  }
  return std::stoi(text);
}

std::string FormatId(int id) {
  char buffer[16];
  std::snprintf(buffer, sizeof(buffer), "%06d", id);
  return buffer;
}

double MetresToMillimetres(double metres) {
  // metres * 1000 is usually the value we want; when its division by 1000 does not give `metres`
  // back, a neighbouring double may (one multiplication errs by less than one ulp). Not every metre
  // value has such a preimage; then the candidate whose quotient is nearest wins.
  const double mm = metres * 1000.0;
  double best = mm;
  double best_error = std::abs(mm / 1000.0 - metres);
  double up = mm, down = mm;
  for (int step = 1; step <= 4 && best_error > 0.0; ++step) {
    up = std::nextafter(up, std::numeric_limits<double>::infinity());
    down = std::nextafter(down, -std::numeric_limits<double>::infinity());
    for (double candidate : {up, down}) {
      const double error = std::abs(candidate / 1000.0 - metres);
      if (error < best_error) {
        best = candidate;
        best_error = error;
      }
    }
  }
  return best;
}

namespace bop_json {

Json RowMajor(const Eigen::Matrix3d& r) {
  Json j = Json::array();
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 3; ++col) j.push_back(r(row, col));
  return j;
}

Json Millimetres(const Eigen::Vector3d& t) {
  Json j = Json::array();
  for (int a = 0; a < 3; ++a) j.push_back(MetresToMillimetres(t[a]));
  return j;
}

Eigen::Matrix3d ReadRotation(const Json& object, std::string_view key, const Context& ctx) {
  const std::vector<double> v = json_util::Numbers(object, key, 9, ctx);
  Eigen::Matrix3d r;
  for (int i = 0; i < 9; ++i) r(i / 3, i % 3) = v[i];
  return r;
}

Eigen::Vector3d ReadMillimetres(const Json& object, std::string_view key, const Context& ctx) {
  const std::vector<double> v = json_util::Numbers(object, key, 3, ctx);
  return {MillimetresToMetres(v[0]), MillimetresToMetres(v[1]), MillimetresToMetres(v[2])};
}

}  // namespace bop_json

namespace {
using bop_json::ForEachImage;
using bop_json::kFileRotationTolerance;
using bop_json::Millimetres;
using bop_json::ReadMillimetres;
using bop_json::ReadRotation;
using bop_json::RowMajor;

Json Vec(const std::vector<double>& v) {
  Json j = Json::array();
  for (double x : v) j.push_back(x);
  return j;
}

cv::Mat ReadImage(const fs::path& path, int flags, const CameraIntrinsics* expected) {
  if (!fs::exists(path)) throw Error(path.string(), "file not found");
  // imread prints warnings and returns an empty Mat for truncated files; decode from memory instead
  // so the failure is ours to report.
  const std::string bytes = ReadFileToString(path);
  // OpenCV decodes whatever format the bytes are in (EXR, JPEG 2000, TIFF, ...): only PNG and
  // JPEG go to it, by their signatures. A "PNG" holding an EXR header whose channel list overran
  // its size had OpenEXR allocate 1.7 GB through imdecode (found by tests/fuzz/image_fuzz.cc).
  const bool png = bytes.rfind("\x89PNG\r\n\x1a\n", 0) == 0;
  const bool jpeg = bytes.size() >= 3 && static_cast<unsigned char>(bytes[0]) == 0xff &&
                    static_cast<unsigned char>(bytes[1]) == 0xd8 &&
                    static_cast<unsigned char>(bytes[2]) == 0xff;
  if (!png && !jpeg) {
    throw Error(path.string(),
                "not a PNG or JPEG file (its first bytes are neither signature; glassbench reads "
                "dataset images in these two formats)");
  }
  cv::Mat image;
  try {
    image = cv::imdecode(
        cv::Mat(1, static_cast<int>(bytes.size()), CV_8UC1, const_cast<char*>(bytes.data())),
        flags);
  } catch (const cv::Exception& e) {
    throw Error(path.string(), std::string("cannot decode image: ") + e.err);
  }
  if (image.empty()) throw Error(path.string(), "cannot decode image (truncated or not an image)");
  if (expected != nullptr && (image.cols != expected->width || image.rows != expected->height)) {
    throw Error(path.string(), "image size " + std::to_string(image.cols) + "x" +
                                   std::to_string(image.rows) + " differs from the camera's " +
                                   std::to_string(expected->width) + "x" +
                                   std::to_string(expected->height));
  }
  return image;
}

Json ContinuousJson(const ContinuousSymmetry& c) {
  return Json{{"axis", Vec({c.axis.x(), c.axis.y(), c.axis.z()})},
              {"offset", Millimetres(c.offset)}};
}

}  // namespace

// ---- camera.json
// ---------------------------------------------------------------------------------------
BopCamera ReadBopCamera(const fs::path& path) {
  const Json root = json_util::ParseFile(path);
  const Context ctx(path.string());
  BopCamera camera;
  camera.intrinsics.fx = json_util::Number(root, "fx", ctx);
  camera.intrinsics.fy = json_util::Number(root, "fy", ctx);
  camera.intrinsics.cx = json_util::Number(root, "cx", ctx);
  camera.intrinsics.cy = json_util::Number(root, "cy", ctx);
  camera.intrinsics.width = json_util::Integer(root, "width", ctx);
  camera.intrinsics.height = json_util::Integer(root, "height", ctx);
  if (json_util::OptionalField(root, "depth_scale", ctx) != nullptr) {
    camera.depth_scale = json_util::Number(root, "depth_scale", ctx);
  }
  std::string why;
  if (!camera.intrinsics.IsValid(&why)) ctx.Fail(why);
  if (!(camera.depth_scale > 0.0))
    ctx.Fail("depth_scale must be positive (got " + std::to_string(camera.depth_scale) + ")");
  return camera;
}

void WriteBopCamera(const fs::path& path, const BopCamera& camera) {
  const CameraIntrinsics& k = camera.intrinsics;
  json_util::WriteFile(path, Json{{"cx", k.cx},
                                  {"cy", k.cy},
                                  {"depth_scale", camera.depth_scale},
                                  {"fx", k.fx},
                                  {"fy", k.fy},
                                  {"height", k.height},
                                  {"width", k.width}});
}

// ---- scene_camera.json
// ---------------------------------------------------------------------------------
SceneCamera ReadSceneCamera(const fs::path& path, int width, int height) {
  const Json root = json_util::ParseFile(path);
  SceneCamera out;
  ForEachImage(root, Context(path.string()), [&](int im_id, const Json& entry, const Context& ctx) {
    SceneCameraEntry e;
    const std::vector<double> k = json_util::Numbers(entry, "cam_K", 9, ctx);
    if (k[1] != 0.0 || k[3] != 0.0 || k[6] != 0.0 || k[7] != 0.0 || k[8] != 1.0) {
      ctx.At("key 'cam_K'").Fail("expected a pinhole matrix [fx 0 cx 0 fy cy 0 0 1]");
    }
    e.intrinsics = {k[0], k[4], k[2], k[5], width, height};
    std::string why;
    if (!e.intrinsics.IsValid(&why)) ctx.At("key 'cam_K'").Fail(why);
    if (json_util::OptionalField(entry, "depth_scale", ctx) != nullptr) {
      e.depth_scale = json_util::Number(entry, "depth_scale", ctx);
      if (!(e.depth_scale > 0.0)) ctx.At("key 'depth_scale'").Fail("must be positive");
    }
    const bool has_r = json_util::OptionalField(entry, "cam_R_w2c", ctx) != nullptr;
    const bool has_t = json_util::OptionalField(entry, "cam_t_w2c", ctx) != nullptr;
    if (has_r != has_t) ctx.Fail("cam_R_w2c and cam_t_w2c must be given together");
    if (has_r) {
      e.cam_from_world =
          Rigid3d(ReadRotation(entry, "cam_R_w2c", ctx), ReadMillimetres(entry, "cam_t_w2c", ctx));
      if (!IsRotation(e.cam_from_world->rotation, kFileRotationTolerance))
        ctx.At("key 'cam_R_w2c'").Fail("not a rotation matrix");
    }
    const char* const ir_keys[] = {"ir_cam_K", "ir_resolution", "ir_R_rgb2ir", "ir_t_rgb2ir"};
    int ir_count = 0;
    for (const char* key : ir_keys)
      ir_count += json_util::OptionalField(entry, key, ctx) != nullptr;
    if (ir_count != 0 && ir_count != 4)
      ctx.Fail("ir_cam_K, ir_resolution, ir_R_rgb2ir and ir_t_rgb2ir must be given together");
    if (ir_count == 4) {
      IrCameraEntry ir;
      const std::vector<double> q = json_util::Numbers(entry, "ir_cam_K", 9, ctx);
      if (q[1] != 0.0 || q[3] != 0.0 || q[6] != 0.0 || q[7] != 0.0 || q[8] != 1.0)
        ctx.At("key 'ir_cam_K'").Fail("expected a pinhole matrix [fx 0 cx 0 fy cy 0 0 1]");
      const std::vector<double> size = json_util::Numbers(entry, "ir_resolution", 2, ctx);
      if (size[0] != std::floor(size[0]) || size[1] != std::floor(size[1]) || size[0] < 1 ||
          size[1] < 1 || size[0] > 1e5 || size[1] > 1e5)
        ctx.At("key 'ir_resolution'").Fail("expected two positive whole numbers of pixels");
      ir.intrinsics = {
          q[0], q[4], q[2], q[5], static_cast<int>(size[0]), static_cast<int>(size[1])};
      if (!ir.intrinsics.IsValid(&why)) ctx.At("key 'ir_cam_K'").Fail(why);
      ir.rgb_from_ir = Rigid3d(ReadRotation(entry, "ir_R_rgb2ir", ctx),
                               ReadMillimetres(entry, "ir_t_rgb2ir", ctx));
      if (!IsRotation(ir.rgb_from_ir.rotation, kFileRotationTolerance))
        ctx.At("key 'ir_R_rgb2ir'").Fail("not a rotation matrix");
      e.ir = ir;
    }
    out[im_id] = e;
  });
  return out;
}

void WriteSceneCamera(const fs::path& path, const SceneCamera& scene_camera) {
  Json root = Json::object();
  for (const auto& [im_id, e] : scene_camera) {
    const CameraIntrinsics& k = e.intrinsics;
    Json entry{{"cam_K", Vec({k.fx, 0.0, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0})},
               {"depth_scale", e.depth_scale}};
    if (e.cam_from_world) {
      entry["cam_R_w2c"] = RowMajor(e.cam_from_world->rotation);
      entry["cam_t_w2c"] = Millimetres(e.cam_from_world->translation);
    }
    if (e.ir) {
      const CameraIntrinsics& q = e.ir->intrinsics;
      entry["ir_cam_K"] = Vec({q.fx, 0.0, q.cx, 0.0, q.fy, q.cy, 0.0, 0.0, 1.0});
      entry["ir_resolution"] = Json::array({q.width, q.height});
      entry["ir_R_rgb2ir"] = RowMajor(e.ir->rgb_from_ir.rotation);
      entry["ir_t_rgb2ir"] = Millimetres(e.ir->rgb_from_ir.translation);
    }
    root[std::to_string(im_id)] = entry;
  }
  json_util::WriteFile(path, root);
}

// ---- models_info.json
// ----------------------------------------------------------------------------------
ModelsInfo ReadModelsInfo(const fs::path& path) {
  const Json root = json_util::ParseFile(path);
  const Context file_ctx(path.string());
  json_util::ExpectObject(root, file_ctx);
  ModelsInfo out;
  for (auto it = root.begin(); it != root.end(); ++it) {
    const int obj_id = ParseId(it.key(), path.string() + ": object key");
    const Context ctx = file_ctx.At("object " + it.key());
    const Json& e = it.value();
    ModelInfo info;
    info.diameter = MillimetresToMetres(json_util::Number(e, "diameter", ctx));
    if (!(info.diameter > 0.0)) ctx.At("key 'diameter'").Fail("must be positive");
    info.min = {MillimetresToMetres(json_util::Number(e, "min_x", ctx)),
                MillimetresToMetres(json_util::Number(e, "min_y", ctx)),
                MillimetresToMetres(json_util::Number(e, "min_z", ctx))};
    info.size = {MillimetresToMetres(json_util::Number(e, "size_x", ctx)),
                 MillimetresToMetres(json_util::Number(e, "size_y", ctx)),
                 MillimetresToMetres(json_util::Number(e, "size_z", ctx))};
    if (const Json* d = json_util::OptionalField(e, "symmetries_discrete", ctx)) {
      const Context dctx = ctx.At("key 'symmetries_discrete'");
      json_util::ExpectArray(*d, dctx);
      for (std::size_t i = 0; i < d->size(); ++i) {
        const Context ectx = dctx.At("element " + std::to_string(i));
        const Json wrapper{{"m", (*d)[i]}};
        const std::vector<double> m = json_util::Numbers(wrapper, "m", 16, ectx);
        Eigen::Matrix4d mat;
        for (int k = 0; k < 16; ++k) mat(k / 4, k % 4) = m[k];
        Rigid3d s = Rigid3d::FromMatrix(mat);
        s.translation /= 1000.0;
        if (!IsRotation(s.rotation, kFileRotationTolerance))
          ectx.Fail("the upper-left 3x3 is not a rotation matrix");
        info.symmetry.discrete.push_back(s);
      }
    }
    if (const Json* c = json_util::OptionalField(e, "symmetries_continuous", ctx)) {
      const Context cctx = ctx.At("key 'symmetries_continuous'");
      json_util::ExpectArray(*c, cctx);
      for (std::size_t i = 0; i < c->size(); ++i) {
        const Context ectx = cctx.At("element " + std::to_string(i));
        const std::vector<double> axis = json_util::Numbers((*c)[i], "axis", 3, ectx);
        ContinuousSymmetry s;
        s.axis = Eigen::Vector3d(axis[0], axis[1], axis[2]);
        if (s.axis.norm() < 1e-9) ectx.At("key 'axis'").Fail("must be non-zero");
        s.axis.normalize();
        s.offset = ReadMillimetres((*c)[i], "offset", ectx);
        info.symmetry.continuous.push_back(s);
      }
    }
    out[obj_id] = info;
  }
  return out;
}

void WriteModelsInfo(const fs::path& path, const ModelsInfo& models_info) {
  Json root = Json::object();
  for (const auto& [obj_id, info] : models_info) {
    Json e{{"diameter", MetresToMillimetres(info.diameter)},
           {"min_x", MetresToMillimetres(info.min.x())},
           {"min_y", MetresToMillimetres(info.min.y())},
           {"min_z", MetresToMillimetres(info.min.z())},
           {"size_x", MetresToMillimetres(info.size.x())},
           {"size_y", MetresToMillimetres(info.size.y())},
           {"size_z", MetresToMillimetres(info.size.z())}};
    if (!info.symmetry.discrete.empty()) {
      Json list = Json::array();
      for (const Rigid3d& s : info.symmetry.discrete) {
        Eigen::Matrix4d m = s.ToMatrix();
        Json flat = Json::array();
        for (int k = 0; k < 16; ++k) {
          const int row = k / 4, col = k % 4;
          flat.push_back(col == 3 && row < 3 ? MetresToMillimetres(m(row, col)) : m(row, col));
        }
        list.push_back(flat);
      }
      e["symmetries_discrete"] = list;
    }
    if (!info.symmetry.continuous.empty()) {
      Json list = Json::array();
      for (const ContinuousSymmetry& c : info.symmetry.continuous)
        list.push_back(ContinuousJson(c));
      e["symmetries_continuous"] = list;
    }
    root[std::to_string(obj_id)] = e;
  }
  json_util::WriteFile(path, root);
}

ModelInfo MakeModelInfo(const ObjectModel& model) {
  GB_CHECK_MSG(!model.mesh.vertices.empty(), model.name << ": model without vertices");
  ModelInfo info;
  Eigen::Vector3d lo = model.mesh.vertices.front(), hi = lo;
  for (const Eigen::Vector3d& v : model.mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  info.diameter = model.diameter;
  info.min = lo;
  info.size = hi - lo;
  info.symmetry = model.symmetry;
  return info;
}

// ---- test_targets_bop19.json
// ---------------------------------------------------------------------------
std::vector<TestTarget> ReadTestTargets(const fs::path& path) {
  const Json root = json_util::ParseFile(path);
  const Context ctx(path.string());
  json_util::ExpectArray(root, ctx);
  std::vector<TestTarget> out;
  out.reserve(root.size());
  for (std::size_t i = 0; i < root.size(); ++i) {
    const Context ectx = ctx.At("element " + std::to_string(i));
    out.push_back({json_util::Integer(root[i], "scene_id", ectx),
                   json_util::Integer(root[i], "im_id", ectx),
                   json_util::Integer(root[i], "obj_id", ectx),
                   json_util::Integer(root[i], "inst_count", ectx)});
  }
  return out;
}

void WriteTestTargets(const fs::path& path, const std::vector<TestTarget>& targets) {
  Json root = Json::array();
  for (const TestTarget& t : targets) {
    root.push_back(Json{{"im_id", t.im_id},
                        {"inst_count", t.inst_count},
                        {"obj_id", t.obj_id},
                        {"scene_id", t.scene_id}});
  }
  json_util::WriteFile(path, root);
}

void WriteTestTargetsBop24(const fs::path& path,
                           const std::vector<std::pair<int, int>>& scene_im_ids) {
  Json root = Json::array();
  for (const auto& [scene_id, im_id] : scene_im_ids)
    root.push_back(Json{{"im_id", im_id}, {"scene_id", scene_id}});
  json_util::WriteFile(path, root);
}

void AppendBop19Targets(int scene_id, int im_id,
                        const std::vector<std::pair<int, double>>& instances,
                        std::vector<TestTarget>* targets) {
  std::map<int, int> counts;
  for (const auto& [obj_id, visib_fract] : instances) {
    if (visib_fract >= kBop19MinVisibFract) ++counts[obj_id];
  }
  for (const auto& [obj_id, count] : counts) targets->push_back({scene_id, im_id, obj_id, count});
}

// ---- scene_meta.json
// -----------------------------------------------------------------------------------
SceneMeta ReadSceneMeta(const fs::path& path) {
  const Json root = json_util::ParseFile(path);
  const Context ctx(path.string());
  SceneMeta meta;
  meta.sensor = json_util::String(root, "sensor", ctx);
  const Json& classes = json_util::Field(root, "material_classes", ctx);
  const Context cctx = ctx.At("key 'material_classes'");
  json_util::ExpectObject(classes, cctx);
  for (auto it = classes.begin(); it != classes.end(); ++it) {
    const int obj_id = ParseId(it.key(), path.string() + ": material_classes key");
    if (!it.value().is_string()) cctx.At("object " + it.key()).Fail("expected a string");
    try {
      meta.material_classes[obj_id] = ParseMaterialClass(it.value().get<std::string>());
    } catch (const Error& e) {
      cctx.At("object " + it.key()).Fail(e.what());
    }
  }
  if (const Json* d = json_util::OptionalField(root, "scene", ctx))
    meta.scene_description_json = d->dump();
  if (const Json* r = json_util::OptionalField(root, "render", ctx)) {
    json_util::ExpectObject(*r, ctx.At("key 'render'"));
    meta.render_json = r->dump();
  }
  if (const Json* f = json_util::OptionalField(root, "factors", ctx)) {
    const Context fctx = ctx.At("key 'factors'");
    json_util::ExpectObject(*f, fctx);
    for (auto it = f->begin(); it != f->end(); ++it) {
      if (!it.value().is_string()) fctx.At("factor '" + it.key() + "'").Fail("expected a string");
      meta.factors[it.key()] = it.value().get<std::string>();
    }
  }
  if (const Json* r = json_util::OptionalField(root, "image_roles", ctx)) {
    const Context rctx = ctx.At("key 'image_roles'");
    json_util::ExpectObject(*r, rctx);
    for (auto it = r->begin(); it != r->end(); ++it) {
      const int im_id = ParseId(it.key(), path.string() + ": image_roles key");
      if (!it.value().is_string()) rctx.At("image " + it.key()).Fail("expected a string");
      meta.image_roles[im_id] = it.value().get<std::string>();
    }
  }
  return meta;
}

void WriteSceneMeta(const fs::path& path, const SceneMeta& meta) {
  Json classes = Json::object();
  for (const auto& [obj_id, c] : meta.material_classes)
    classes[std::to_string(obj_id)] = std::string(ToString(c));
  auto object = [&](const std::string& text, const char* what) {
    try {
      return Json::parse(text.empty() ? "{}" : text);
    } catch (const nlohmann::json::exception& e) {
      throw Error(path.string(),
                  std::string(what) + " is not valid JSON: " + WithoutLibraryTag(e.what()));
    }
  };
  const Json scene = object(meta.scene_description_json, "scene description");
  const Json render = object(meta.render_json, "render settings");
  Json root{{"format", "glassbench-scene-meta"},
            {"version", 1},
            {"sensor", meta.sensor},
            {"material_classes", classes},
            {"factors", meta.factors},
            {"render", render},
            {"scene", scene}};
  if (!meta.image_roles.empty()) {
    Json roles = Json::object();
    for (const auto& [im_id, role] : meta.image_roles) roles[std::to_string(im_id)] = role;
    root["image_roles"] = roles;
  }
  json_util::WriteFile(path, root);
}

// ---- images
// ---------------------------------------------------------------------------------------------
cv::Mat ReadDepthPng(const fs::path& path, double depth_scale, const CameraIntrinsics* expected) {
  const cv::Mat raw = ReadImage(path, cv::IMREAD_UNCHANGED, expected);
  if (raw.type() != CV_16UC1) {
    throw Error(path.string(), "expected a 16-bit single-channel depth PNG (got OpenCV type " +
                                   std::to_string(raw.type()) + ")");
  }
  // float(value * depth_scale / 1000) computed in double: the one rounding is the final one.
  cv::Mat depth_m(raw.size(), CV_32FC1);
  for (int y = 0; y < raw.rows; ++y) {
    const auto* in = raw.ptr<std::uint16_t>(y);
    float* out = depth_m.ptr<float>(y);
    for (int x = 0; x < raw.cols; ++x)
      out[x] = static_cast<float>(MillimetresToMetres(in[x] * depth_scale));
  }
  return depth_m;
}

cv::Mat ReadDepthPngMillimetres(const fs::path& path, double depth_scale,
                                const CameraIntrinsics* expected) {
  const cv::Mat raw = ReadImage(path, cv::IMREAD_UNCHANGED, expected);
  if (raw.type() != CV_16UC1) {
    throw Error(path.string(), "expected a 16-bit single-channel depth PNG (got OpenCV type " +
                                   std::to_string(raw.type()) + ")");
  }
  const auto scale = static_cast<float>(depth_scale);
  cv::Mat depth_mm(raw.size(), CV_32FC1);
  for (int y = 0; y < raw.rows; ++y) {
    const auto* in = raw.ptr<std::uint16_t>(y);
    float* out = depth_mm.ptr<float>(y);
    for (int x = 0; x < raw.cols; ++x) out[x] = static_cast<float>(in[x]) * scale;
  }
  return depth_mm;
}

void WriteDepthPng(const fs::path& path, const cv::Mat& depth_m, double depth_scale) {
  GB_CHECK_MSG(depth_m.type() == CV_32FC1, "depth must be CV_32FC1");
  GB_CHECK(depth_scale > 0.0);
  cv::Mat raw(depth_m.size(), CV_16UC1);
  for (int y = 0; y < depth_m.rows; ++y) {
    const float* in = depth_m.ptr<float>(y);
    auto* out = raw.ptr<std::uint16_t>(y);
    for (int x = 0; x < depth_m.cols; ++x) {
      const double v = in[x];
      if (!(v > 0.0)) {  // also NaN
        out[x] = 0;
        continue;
      }
      const double q = std::round(v * 1000.0 / depth_scale);
      if (q > 65535.0) {
        throw Error(path.string(), "depth " + std::to_string(v) +
                                       " m exceeds the 16-bit range at depth_scale " +
                                       std::to_string(depth_scale));
      }
      out[x] = static_cast<std::uint16_t>(q);
    }
  }
  WriteImageAtomically(path, raw);
}

cv::Mat ReadColorImage(const fs::path& path, const CameraIntrinsics* expected) {
  return ReadImage(path, cv::IMREAD_COLOR, expected);
}

cv::Mat ReadGrayImage(const fs::path& path, const CameraIntrinsics* expected) {
  const cv::Mat image = ReadImage(path, cv::IMREAD_UNCHANGED, expected);
  if (image.type() != CV_8UC1) {
    throw Error(path.string(), "expected an 8-bit single-channel image (got OpenCV type " +
                                   std::to_string(image.type()) + ")");
  }
  return image;
}

cv::Mat ReadGray16Image(const fs::path& path, const CameraIntrinsics* expected) {
  const cv::Mat image = ReadImage(path, cv::IMREAD_UNCHANGED, expected);
  if (image.type() != CV_16UC1) {
    throw Error(path.string(), "expected a 16-bit single-channel image (got OpenCV type " +
                                   std::to_string(image.type()) + ")");
  }
  return image;
}

}  // namespace glassbench::datasets
