#include "glassbench/scenarios/scene_yaml.h"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "glassbench/datasets/atomic_file.h"
#include "glassbench/datasets/error.h"
#include "glassbench/datasets/model_file.h"
#include "glassbench/datasets/object_library.h"
#include "glassbench/datasets/utf8.h"
#include "yaml_map.h"

namespace glassbench::scenarios {
namespace {

using yaml::Context;
using yaml::Map;
using yaml::Show;

void ParseTexture(Map& m, sim::SurfaceTexture* t) {
  if (m.Has("texture")) {
    const std::string name = m.String("texture", "uniform");
    try {
      t->kind = sim::ParseTextureKind(name);
    } catch (const Error& e) {
      throw Error(m.Where("texture"), e.what());
    }
  }
  if (m.Has("color")) {
    const std::vector<double> c = m.Numbers("color", 3, 0.0, 1.0);
    t->color = Eigen::Vector3d(c[0], c[1], c[2]);
  }
  t->ir_albedo = m.Number("ir_albedo", 0.0, 1.0, t->ir_albedo);
  t->feature_size = m.Number("feature_size", 1e-4, 10.0, t->feature_size);
  if (m.Has("texture_seed"))
    t->seed = m.Scalar<std::uint64_t>("texture_seed", "a non-negative integer");
}

// `k` scaled to the map's `resolution` [w, h] when it has one (a scaled sensor, e.g. quick
// previews: focal lengths and principal point scale with the image).
sim::CameraIntrinsics ScaledToResolution(Map& m, const sim::CameraIntrinsics& k) {
  if (!m.Has("resolution")) return k;
  const std::vector<double> r = m.Numbers("resolution", 2, 8.0, 8192.0);
  if (r[0] != std::floor(r[0]) || r[1] != std::floor(r[1]))
    throw Error(m.Where("resolution"), "expected whole numbers of pixels");
  const double sx = r[0] / k.width, sy = r[1] / k.height;
  return sim::CameraIntrinsics{k.fx * sx,
                               k.fy * sy,
                               (k.cx + 0.5) * sx - 0.5,
                               (k.cy + 0.5) * sy - 0.5,
                               static_cast<int>(r[0]),
                               static_cast<int>(r[1])};
}

// sensor.ir_camera (IrCameraOptions, scene.h), after the sensor's camera is final: the IR
// camera's intrinsics follow it (a `resolution` of its own scales them as the sensor's does), and
// the projector follows the baseline (structured light: at it; active stereo: midway) unless
// given.
void ParseIrCamera(const Context& ctx, Map& sensor, sim::SensorRig* rig,
                   const sim::CameraIntrinsics& preset_camera) {
  sim::IrCameraOptions& ir = rig->ir;
  if (rig->registration.enabled) {
    // An IR camera of its own (the `_real` presets): scaled as the sensor's camera was.
    const double sx = static_cast<double>(rig->camera.width) / preset_camera.width;
    const double sy = static_cast<double>(rig->camera.height) / preset_camera.height;
    sim::CameraIntrinsics& k = ir.intrinsics;
    k = sim::CameraIntrinsics{k.fx * sx,
                              k.fy * sy,
                              (k.cx + 0.5) * sx - 0.5,
                              (k.cy + 0.5) * sy - 0.5,
                              static_cast<int>(std::lround(k.width * sx)),
                              static_cast<int>(std::lround(k.height * sy))};
  } else {
    ir.intrinsics = rig->camera;
  }
  ir.projector_x = rig->depth.kind == sim::DepthSensorKind::kStructuredLight
                       ? rig->depth.baseline
                       : 0.5 * rig->depth.baseline;
  if (!sensor.Has("ir_camera")) return;
  Map m(ctx, sensor.Node("ir_camera"), sensor.Key("ir_camera"));
  ir.render = m.Bool("image", ir.render);
  sim::CameraIntrinsics& k = ir.intrinsics;
  k = ScaledToResolution(m, k);
  k.fx = m.Number("fx", 1.0, 1e5, k.fx);
  k.fy = m.Number("fy", 1.0, 1e5, k.fy);
  k.cx = m.Number("cx", -0.5, k.width - 0.5, k.cx);
  k.cy = m.Number("cy", -0.5, k.height - 0.5, k.cy);
  if (m.Has("translation")) {
    const std::vector<double> t = m.Numbers("translation", 3, -1.0, 1.0);
    ir.rgb_from_ir.translation = Eigen::Vector3d(t[0], t[1], t[2]);
  }
  if (m.Has("rotation_deg")) {
    // A rotation vector (axis times angle), degrees: small calibration rotations read directly.
    const std::vector<double> r = m.Numbers("rotation_deg", 3, -180.0, 180.0);
    const Eigen::Vector3d v = Eigen::Vector3d(r[0], r[1], r[2]) * (std::numbers::pi / 180.0);
    ir.rgb_from_ir.rotation = v.norm() > 0.0 ? datasets::AxisAngle(v.normalized(), v.norm())
                                             : Eigen::Matrix3d::Identity();
  }
  ir.projector_x = m.Number("projector_x", -1.0, 1.0, ir.projector_x);
  if (ir.projector_x == 0.0) throw Error(m.Where("projector_x"), "must not be 0");
  ir.pattern.dot_count = m.Integer("dot_count", 0, 10000000, ir.pattern.dot_count);
  ir.pattern.contrast = m.Number("dot_contrast", 0.0, 1.0, ir.pattern.contrast);
  ir.pattern.dot_radius_px = m.Number("dot_radius_px", 0.05, 20.0, ir.pattern.dot_radius_px);
  ir.pattern.dot_edge_px = m.Number("dot_edge_px", 0.0, 20.0, ir.pattern.dot_edge_px);
  ir.pattern.jitter = m.Number("dot_jitter", 0.0, 1.0, ir.pattern.jitter);
  if (m.Has("pattern_seed"))
    ir.pattern.seed = m.Scalar<std::uint64_t>("pattern_seed", "a non-negative integer");
  ir.ambient = m.Number("ambient", 0.0, 1e4, ir.ambient);
  ir.noise = m.Bool("noise", ir.noise);
  ir.electrons_per_unit = m.Number("electrons_per_unit", 1e-3, 1e9, ir.electrons_per_unit);
  ir.full_well_electrons = m.Number("full_well_electrons", 1.0, 1e9, ir.full_well_electrons);
  ir.read_noise_electrons = m.Number("read_noise_electrons", 0.0, 1e6, ir.read_noise_electrons);
  ir.bits = m.Integer("bits", 8, 16, ir.bits);
  m.Finish();
}

// sensor.rgb_realism, sensor.depth_realism, sensor.registration (sensor_realism.h): the sensor
// realism knobs, each off unless given (the `_real` presets set them).
void ParseSensorRealism(const Context& ctx, Map& sensor, sim::SensorRig* rig) {
  if (sensor.Has("rgb_realism")) {
    Map m(ctx, sensor.Node("rgb_realism"), sensor.Key("rgb_realism"));
    sim::RgbRealismOptions& o = rig->rgb_realism;
    o.shot_gain_e_per_dn = m.Number("shot_gain_e_per_dn", 0.0, 1e6, o.shot_gain_e_per_dn);
    o.read_noise_dn = m.Number("read_noise_dn", 0.0, 100.0, o.read_noise_dn);
    o.blur_sigma_px = m.Number("blur_sigma_px", 0.0, 50.0, o.blur_sigma_px);
    o.blur_halo_sigma_px = m.Number("blur_halo_sigma_px", 0.0, 50.0, o.blur_halo_sigma_px);
    o.blur_halo_weight = m.Number("blur_halo_weight", 0.0, 0.999, o.blur_halo_weight);
    o.bayer = m.Bool("bayer", o.bayer);
    o.exposure = m.Number("exposure", 1e-3, 100.0, o.exposure);
    o.exposure_jitter = m.Number("exposure_jitter", 0.0, 2.0, o.exposure_jitter);
    o.white_balance_jitter = m.Number("white_balance_jitter", 0.0, 2.0, o.white_balance_jitter);
    o.jpeg_quality = m.Integer("jpeg_quality", 0, 100, o.jpeg_quality);
    if (m.Has("distortion")) {
      // k1, k2, p1, p2, k3 (OpenCV's order): residual lens distortion (sensor_realism.h).
      const std::vector<double> d = m.Numbers("distortion", 5, -1.0, 1.0);
      std::copy(d.begin(), d.end(), o.distortion.begin());
    }
    m.Finish();
  }
  if (sensor.Has("depth_realism")) {
    Map m(ctx, sensor.Node("depth_realism"), sensor.Key("depth_realism"));
    sim::DepthRealismOptions& o = rig->depth_realism;
    o.lateral_noise_scale = m.Number("lateral_noise_scale", 0.0, 20.0, o.lateral_noise_scale);
    o.lateral_noise_correlation_px =
        m.Number("lateral_noise_correlation_px", 0.0, 50.0, o.lateral_noise_correlation_px);
    o.correlated_noise_px = m.Number("correlated_noise_px", 0.0, 20.0, o.correlated_noise_px);
    o.edge_hole_px = m.Number("edge_hole_px", 0.0, 100.0, o.edge_hole_px);
    o.edge_jump_px = m.Number("edge_jump_px", 1e-3, 1e3, o.edge_jump_px);
    o.edge_hole_scale_px = m.Number("edge_hole_scale_px", 1.0, 1000.0, o.edge_hole_scale_px);
    o.speckle_density = m.Number("speckle_density", 0.0, 1.0, o.speckle_density);
    o.speckle_exponent = m.Number("speckle_exponent", 1.0001, 10.0, o.speckle_exponent);
    o.speckle_max_px = m.Integer("speckle_max_px", 1, 100000, o.speckle_max_px);
    o.dropout_ir_signal = m.Number("dropout_ir_signal", 0.0, 100.0, o.dropout_ir_signal);
    m.Finish();
  }
  if (sensor.Has("registration")) {
    Map m(ctx, sensor.Node("registration"), sensor.Key("registration"));
    sim::RegistrationOptions& o = rig->registration;
    o.enabled = m.Bool("enabled", o.enabled);
    if (m.Has("rotation_error_deg")) {
      const std::vector<double> r = m.Numbers("rotation_error_deg", 3, -10.0, 10.0);
      o.rotation_error = Eigen::Vector3d(r[0], r[1], r[2]) * (std::numbers::pi / 180.0);
    }
    if (m.Has("translation_error")) {
      const std::vector<double> t = m.Numbers("translation_error", 3, -0.05, 0.05);
      o.translation_error = Eigen::Vector3d(t[0], t[1], t[2]);
    }
    m.Finish();
  }
}

template <typename Enum, typename Parse>
Enum ParseEnum(Map& m, const std::string& key, Enum fallback, Parse parse) {
  if (!m.Has(key)) return fallback;
  const std::string text = m.String(key, "");
  try {
    return parse(text);
  } catch (const Error& e) {
    throw Error(m.Where(key), e.what());
  }
}

}  // namespace

namespace yaml {

std::string ObjectName(const Context& ctx, const YAML::Node& node, const std::string& key,
                       const std::set<std::string>& extra) {
  if (!node.IsScalar())
    throw Error(ctx.Where(node, key), "expected an object name (got " + Show(node) + ")");
  const std::string name = node.Scalar();
  std::set<std::string> known = extra;
  for (const datasets::ObjectLibraryEntry& e : datasets::ListLibraryObjects()) known.insert(e.name);
  if (!known.count(name)) {
    std::string names;
    for (const std::string& k : known) names += (names.empty() ? "" : ", ") + k;
    throw Error(ctx.Where(node, key), "unknown object \"" + name + "\" (library: " + names + ")");
  }
  return name;
}

namespace {

// `key`: a whole number N (min = max = N) or [min, max], each in [0, hi].
sim::CountRange ParseCount(Map& m, const std::string& key, int hi,
                           const sim::CountRange& fallback) {
  if (!m.Has(key)) return fallback;
  const YAML::Node n = m.Node(key);
  if (n.IsScalar()) {
    const int v = m.Integer(key, 0, hi, 0);
    return {v, v};
  }
  const std::vector<double> v = m.Numbers(key, 2, 0.0, hi);
  if (v[0] != std::floor(v[0]) || v[1] != std::floor(v[1]))
    throw Error(m.Where(key), "expected whole numbers (got " + Show(n) + ")");
  if (v[0] > v[1]) throw Error(m.Where(key), "min must not exceed max");
  return {static_cast<int>(v[0]), static_cast<int>(v[1])};
}

// An entry of `objects`: NAME, {name: NAME, copies: C} or {choose: [NAME, ...], count: C,
// copies: C} (docs/simulator.md).
sim::ObjectEntry ParseObjectEntry(const Context& ctx, const YAML::Node& node,
                                  const std::string& key, const std::set<std::string>& extra) {
  if (!node.IsMap()) return sim::ObjectEntry(ObjectName(ctx, node, key, extra));
  Map m(ctx, node, key);
  sim::ObjectEntry e;
  if (m.Has("name") == m.Has("choose")) {
    throw Error(ctx.Where(node, key),
                "give either name (one object) or choose (a random subset of a list)");
  }
  if (m.Has("name")) {
    e.names = {ObjectName(ctx, m.Node("name"), m.Key("name"), extra)};
  } else {
    const YAML::Node list = m.Node("choose");
    if (!list.IsSequence() || list.size() == 0) {
      throw Error(m.Where("choose"),
                  "expected a non-empty list of object names (got " + Show(list) + ")");
    }
    for (std::size_t j = 0; j < list.size(); ++j) {
      const std::string where = m.Key("choose") + "[" + std::to_string(j) + "]";
      const std::string name = ObjectName(ctx, list[j], where, extra);
      if (std::find(e.names.begin(), e.names.end(), name) != e.names.end())
        throw Error(ctx.Where(list[j], where),
                    "\"" + name + "\" is listed twice (picks are distinct)");
      e.names.push_back(name);
    }
    e.count = ParseCount(m, "count", static_cast<int>(e.names.size()), e.count);
  }
  e.copies = ParseCount(m, "copies", 1000, e.copies);
  m.Finish();
  return e;
}

}  // namespace

// `models`: models from files, relative to `base_dir`, obj_ids first_id, first_id + 1, ...
void ParseModelFiles(const Context& ctx, const YAML::Node& list, const std::string& path,
                     const std::filesystem::path& base_dir, int first_id,
                     std::vector<datasets::ObjectModel>* models,
                     std::vector<std::filesystem::path>* files) {
  if (!list.IsSequence())
    throw Error(ctx.Where(list, path), "expected a list of model entries (got " + Show(list) + ")");
  const auto& library = datasets::ListLibraryObjects();
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string key = path + "[" + std::to_string(i) + "]";
    Map m(ctx, list[i], key);
    datasets::ModelFileOptions options;
    options.id = first_id + static_cast<int>(i);
    if (!m.Has("name")) throw Error(ctx.Where(list[i], key + ".name"), "missing");
    options.name = m.String("name", "");
    if (!IsSimpleName(options.name, false)) {
      throw Error(m.Where("name"),
                  "use letters, digits and '-' only (got \"" + options.name + "\")");
    }
    const bool clash = std::any_of(library.begin(), library.end(),
                                   [&](const auto& e) { return e.name == options.name; }) ||
                       std::any_of(models->begin(), models->end(),
                                   [&](const auto& u) { return u.name == options.name; });
    if (clash) throw Error(m.Where("name"), "\"" + options.name + "\" is already a model's name");
    // The reports' pooled rows are named so: an object of that name could not be told from them.
    if (options.name == "all" || options.name == "mean")
      throw Error(m.Where("name"), "\"" + options.name + "\" names the reports' pooled rows");
    if (!m.Has("file")) throw Error(ctx.Where(list[i], key + ".file"), "missing");
    std::filesystem::path file = m.String("file", "");
    if (file.is_relative()) file = base_dir / file;
    if (!std::filesystem::exists(file))
      throw Error(m.Where("file"), "no such file: " + file.string());
    options.scale = m.Number("scale", 1e-6, 1e6, 1.0);
    const std::string material = m.String("material", "");
    if (material == "glass") {
      options.material = FileGlassMaterial();
    } else if (material == "opaque") {
      options.material = datasets::Material{};
    } else if (!material.empty()) {
      throw Error(m.Where("material"),
                  "expected glass or opaque (the material of a file without its own, e.g. "
                  "PLY; got \"" +
                      material + "\")");
    }
    const std::string symmetry = m.String("symmetry", "none");
    if (symmetry == "continuous_z") {
      options.symmetry.continuous.push_back({Eigen::Vector3d::UnitZ(), Eigen::Vector3d::Zero()});
    } else if (symmetry != "none") {
      throw Error(m.Where("symmetry"), "expected none or continuous_z (got \"" + symmetry + "\")");
    }
    m.Finish();
    try {
      models->push_back(datasets::LoadModelFile(file, options));
    } catch (const Error& e) {
      throw Error(m.Where("file"), e.what());
    }
    files->push_back(file);
  }
}

namespace {

Eigen::Vector3d Point(Map& m, const std::string& key, const Eigen::Vector3d& fallback) {
  if (!m.Has(key)) return fallback;
  const std::vector<double> v = m.Numbers(key, 3, -1e3, 1e3);
  return {v[0], v[1], v[2]};
}

// eye (required), target, up of a camera.
sim::CameraView ParseView(Map& m, const sim::CameraView& fallback, bool need_eye) {
  sim::CameraView v = fallback;
  if (need_eye && !m.Has("eye")) m.ThrowMissing("eye", "the camera position [x, y, z], metres");
  v.eye = Point(m, "eye", v.eye);
  if (m.Has("target")) v.target = Point(m, "target", Eigen::Vector3d::Zero());
  v.up = Point(m, "up", v.up);
  return v;
}

// One camera segment: the keys of its `path` kind (and, in a list, `frames`); `in_list` also reads
// `frames` for the kinds that repeat.
sim::CameraSegment ParseCameraSegment(const Context& ctx, Map& m, sim::CameraSegment s,
                                      bool in_list) {
  const sim::CameraPathKind kind = ParseEnum(m, "path", s.kind, sim::ParseCameraPathKind);
  const bool fresh = kind != s.kind;  // else the keys change a base's segment (a sweep)
  if (fresh) s = sim::CameraSegment{.kind = kind};
  s.role = m.String("role", s.role);
  if (s.kind != sim::CameraPathKind::kHemisphere) {
    s.target_object = m.String("target_object", s.target_object);
  }
  if (in_list && s.kind != sim::CameraPathKind::kViews) {
    s.frames = m.Integer("frames", 1, 1000000, s.frames > 0 ? s.frames : 1);
  }
  switch (s.kind) {
    case sim::CameraPathKind::kHemisphere:
      break;  // the camera map's distance, elevation_deg, ... (CameraSamplingOptions)
    case sim::CameraPathKind::kFixed:
      s.view = ParseView(m, s.view, fresh);
      break;
    case sim::CameraPathKind::kBurst:
      s.view = ParseView(m, s.view, fresh);
      s.step = m.Number("step", -10.0, 10.0, s.step);
      if (m.Has("axis")) s.axis_in_cam = Point(m, "axis", s.axis_in_cam);
      break;
    case sim::CameraPathKind::kOrbit:
      if (m.Has("target")) s.view.target = Point(m, "target", Eigen::Vector3d::Zero());
      s.start_azimuth_deg = m.Number("start_azimuth_deg", -3600.0, 3600.0, s.start_azimuth_deg);
      s.azimuth_step_deg = m.Number("azimuth_step_deg", -360.0, 360.0, s.azimuth_step_deg);
      s.elevation_deg = m.Number("elevation_deg", -89.0, 89.0, s.elevation_deg);
      s.distance = m.Number("distance", 0.05, 50.0, s.distance);
      break;
    case sim::CameraPathKind::kViews: {
      if (!m.Has("views")) {
        if (s.views.empty()) m.ThrowMissing("views", "a list of {eye, target, up}");
        break;
      }
      const YAML::Node list = m.List("views", "{eye, target, up}");
      s.views.clear();
      for (std::size_t i = 0; i < list.size(); ++i) {
        Map v(ctx, list[i], m.Key("views") + "[" + std::to_string(i) + "]");
        s.views.push_back(ParseView(v, sim::CameraView{}, true));
        v.Finish();
      }
      break;
    }
  }
  return s;
}

}  // namespace

sim::TrainingViewGrid ParseTrainingViews(const Context& ctx, const YAML::Node& node,
                                         const std::string& key, sim::TrainingViewGrid g) {
  Map m(ctx, node, key);
  if (m.Has("elevation_deg")) {
    const YAML::Node list = m.List("elevation_deg", "elevations in degrees, one ring each");
    g.elevations_deg = m.Numbers("elevation_deg", list.size(), -89.0, 89.0);
  }
  g.azimuths = m.Integer("azimuths", 1, 3600, g.azimuths);
  g.start_azimuth_deg = m.Number("start_azimuth_deg", -360.0, 360.0, g.start_azimuth_deg);
  g.distance = m.Number("distance", 0.05, 50.0, g.distance);
  g.clutter = m.Bool("clutter", g.clutter);
  m.Finish();
  return g;
}

sim::SceneDescription ParseSceneMap(const Context& ctx, const YAML::Node& root,
                                    const std::string& path, const sim::SceneDescription* base,
                                    const std::set<std::string>* extra_objects,
                                    std::vector<datasets::ObjectModel>* file_models) {
  sim::SceneDescription d = base ? *base : sim::SceneDescription{};
  Map top(ctx, root, path);
  std::set<std::string> extra;
  if (extra_objects != nullptr) extra = *extra_objects;
  if (file_models != nullptr && top.Has("models")) {
    std::vector<std::filesystem::path> files;
    ParseModelFiles(ctx, top.Node("models"), top.Key("models"),
                    std::filesystem::path(ctx.file()).parent_path(), kFirstFileModelId, file_models,
                    &files);
    for (const datasets::ObjectModel& m : *file_models) extra.insert(m.name);
  }
  d.name = top.String("name", d.name);
  if (base && !top.Has("objects")) {
    // objects come from the base
  } else if (!top.Has("objects")) {
    top.ThrowMissing("objects", "a list of library object names");
  } else {
    d.objects.clear();
    const YAML::Node list = top.Node("objects");
    if (!list.IsSequence()) {
      throw Error(
          top.Where("objects"),
          "expected a list of object names or entries, [] for none (got " + Show(list) + ")");
    }
    for (std::size_t i = 0; i < list.size(); ++i) {
      d.objects.push_back(ParseObjectEntry(
          ctx, list[i], top.Key("objects") + "[" + std::to_string(i) + "]", extra));
    }
  }
  d.frames = top.Integer("frames", 1, 1000000, d.frames);
  if (top.Has("seed")) d.seed = top.Scalar<std::uint64_t>("seed", "a non-negative integer");

  if (top.Has("table")) {
    Map m(ctx, top.Node("table"), top.Key("table"));
    if (m.Has("size")) {
      const std::vector<double> s = m.Numbers("size", 2, 0.01, 100.0);
      d.table.size = Eigen::Vector2d(s[0], s[1]);
    }
    ParseTexture(m, &d.table.texture);
    m.Finish();
  }
  if (top.Has("background")) {
    Map m(ctx, top.Node("background"), top.Key("background"));
    d.wall.enabled = m.Bool("wall", base ? d.wall.enabled : true);
    d.wall.distance = m.Number("distance", 0.01, 100.0, d.wall.distance);
    d.wall.height = m.Number("height", 0.01, 100.0, d.wall.height);
    d.wall.width = m.Number("width", 0.01, 100.0, d.wall.width);
    ParseTexture(m, &d.wall.texture);
    m.Finish();
  }
  if (top.Has("lighting")) {
    Map m(ctx, top.Node("lighting"), top.Key("lighting"));
    d.lighting.preset = ParseEnum(m, "preset", d.lighting.preset, sim::ParseLightingPreset);
    d.lighting.intensity_scale =
        m.Number("intensity_scale", 0.0, 1000.0, d.lighting.intensity_scale);
    d.lighting.ambient_scale = m.Number("ambient_scale", 0.0, 1000.0, d.lighting.ambient_scale);
    m.Finish();
  }
  if (top.Has("placement")) {
    Map m(ctx, top.Node("placement"), top.Key("placement"));
    sim::PlacementOptions& p = d.placement;
    p.pose = ParseEnum(m, "pose", p.pose, sim::ParsePlacementPose);
    p.lying_probability = m.Number("lying_probability", 0.0, 1.0, p.lying_probability);
    if (m.Has("region")) {
      const YAML::Node r = m.Node("region");
      if (!r.IsSequence() || r.size() != 2 || !r[0].IsSequence() || !r[1].IsSequence() ||
          r[0].size() != 2 || r[1].size() != 2) {
        throw Error(m.Where("region"),
                    "expected [[x_min, y_min], [x_max, y_max]] (got " + Show(r) + ")");
      }
      try {
        p.region_min = Eigen::Vector2d(r[0][0].as<double>(), r[0][1].as<double>());
        p.region_max = Eigen::Vector2d(r[1][0].as<double>(), r[1][1].as<double>());
      } catch (const YAML::Exception&) {
        throw Error(m.Where("region"), "expected numbers in [[x_min, y_min], [x_max, y_max]]");
      }
      if (!(p.region_min.array() <= p.region_max.array()).all()) {
        throw Error(m.Where("region"), "min must not exceed max in x and y");
      }
      const Eigen::Vector2d half = 0.5 * d.table.size;
      if ((p.region_min.array() < -half.array()).any() ||
          (p.region_max.array() > half.array()).any()) {
        throw Error(m.Where("region"),
                    "must lie on the table (table.size is given before placement)");
      }
    }
    if (m.Has("at")) {
      const YAML::Node list = m.List("at", "[x, y] places, one per object");
      p.at.clear();
      const Eigen::Vector2d half = 0.5 * d.table.size;
      for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string where = ctx.Where(list[i], m.Key("at") + "[" + std::to_string(i) + "]");
        if (!list[i].IsSequence() || list[i].size() != 2)
          throw Error(where, "expected [x, y] in metres (got " + Show(list[i]) + ")");
        Eigen::Vector2d at;
        try {
          at = Eigen::Vector2d(list[i][0].as<double>(), list[i][1].as<double>());
        } catch (const YAML::Exception&) {
          throw Error(where, "expected numbers [x, y] (got " + Show(list[i]) + ")");
        }
        if (!std::isfinite(at.x()) || !std::isfinite(at.y()) ||
            (at.array().abs() > half.array()).any()) {
          throw Error(where, "must lie on the table (table.size is given before placement)");
        }
        p.at.push_back(at);
      }
    }
    if (m.Has("yaw")) {
      const YAML::Node y = m.Node("yaw");
      if (y.IsScalar() && y.Scalar() == "random") {
        p.random_yaw = true;
      } else {
        p.random_yaw = false;
        p.yaw_deg = m.Number("yaw", -360.0, 360.0, 0.0);
      }
    }
    p.footprint = ParseEnum(m, "footprint", p.footprint, sim::ParseFootprintShape);
    p.min_gap = m.Number("min_gap", 0.0, 1.0, p.min_gap);
    p.contact = m.Bool("contact", p.contact);
    if (p.contact && p.footprint != sim::FootprintShape::kHull) {
      throw Error(m.Where("contact"),
                  "needs footprint: hull (touching circles are not touching "
                  "objects)");
    }
    p.max_attempts = m.Integer("max_attempts", 1, 1000000, p.max_attempts);
    p.per_frame = m.Bool("per_frame", p.per_frame);
    m.Finish();
  }
  if (top.Has("camera")) {
    Map m(ctx, top.Node("camera"), top.Key("camera"));
    sim::CameraSamplingOptions& c = d.camera;
    sim::CameraPath& camera_path = d.camera_path;
    if (m.Has("segments")) {
      if (m.Has("path")) {
        throw Error(m.Where("path"),
                    "give either path (one segment over every frame) or segments, not both");
      }
      const YAML::Node list = m.List("segments", "segments");
      camera_path.segments.clear();
      for (std::size_t i = 0; i < list.size(); ++i) {
        Map segment(ctx, list[i], m.Key("segments") + "[" + std::to_string(i) + "]");
        if (!segment.Has("path"))
          segment.ThrowMissing("path", "hemisphere, fixed, orbit, burst or views");
        camera_path.segments.push_back(
            ParseCameraSegment(ctx, segment, sim::CameraSegment{}, true));
        segment.Finish();
      }
    } else if (camera_path.segments.size() == 1) {
      camera_path.segments[0] = ParseCameraSegment(ctx, m, camera_path.segments[0], false);
    } else if (m.Has("path")) {
      camera_path.segments = {ParseCameraSegment(ctx, m, sim::CameraSegment{}, false)};
    }
    // The hemisphere's ranges, read only when a segment draws from them (on a one-segment orbit
    // `distance` and `elevation_deg` are its scalars; elsewhere they would be ignored: unknown).
    const bool hemisphere = std::any_of(
        camera_path.segments.begin(), camera_path.segments.end(),
        [](const sim::CameraSegment& s) { return s.kind == sim::CameraPathKind::kHemisphere; });
    if (hemisphere) {
      c.distance = m.Range("distance", 0.05, 50.0, c.distance);
      c.elevation_deg = m.Range("elevation_deg", 0.0, 89.0, c.elevation_deg);
      c.azimuth_deg = m.Range("azimuth_deg", -360.0, 360.0, c.azimuth_deg);
      c.look_at_jitter = m.Number("look_at_jitter", 0.0, 1.0, c.look_at_jitter);
      c.roll_deg = m.Number("roll_deg", 0.0, 180.0, c.roll_deg);
      c.height = m.Range("height_m", 0.0, 10.0, c.height);  // a robot-head prior
    }
    m.Finish();
    std::string error;
    if (!camera_path.IsValid(&error)) {
      // The message names the segment's key path; the line is the camera map's path or list.
      const std::string at = m.Where(m.Has("segments") ? "segments" : "path");
      throw Error(at.substr(0, at.rfind(": ")), error);
    }
  }
  if (top.Has("train")) {
    d.train = ParseTrainingViews(ctx, top.Node("train"), top.Key("train"),
                                 d.train.value_or(sim::TrainingViewGrid{}));
  }
  {
    // A path of a known length sets the frame count; `frames` may stop it early.
    const int length = d.camera_path.Length();
    if (length > 0 && !top.Has("frames")) d.frames = length;
    if (length > 0 && d.frames > length) {
      throw Error(top.Where("frames"), "the camera path has " + std::to_string(length) +
                                           " images (got " + std::to_string(d.frames) + ")");
    }
  }
  if (top.Has("sensor")) {
    Map m(ctx, top.Node("sensor"), top.Key("sensor"));
    if (m.Has("preset")) {
      const std::string preset = m.String("preset", "kinect_v1");
      try {
        d.sensor = sim::MakeSensorPreset(preset);
      } catch (const Error& e) {
        throw Error(m.Where("preset"), e.what());
      }
    }
    if (m.Has("depth_model")) {
      // a (analytic, model A: depth_model.h) or b (matched, model B: depth_model_b.h).
      const std::string model = m.String("depth_model", "a");
      try {
        d.sensor.depth.model = sim::ParseDepthModelKind(model);
      } catch (const Error& e) {
        throw Error(m.Where("depth_model"), e.message());
      }
      // The `_real` presets' depth stages stand for the matcher failures model A's rules lack,
      // calibrated on model A; model B's matcher makes its own, already more holes on opaque
      // surfaces than the real frames, and the stages only add to them (docs/realism.md, "Depth
      // model B on opaque surfaces"): model B's calibration of them is none. A `depth_realism`
      // map in this sensor map still sets them.
      if (d.sensor.depth.model == sim::DepthModelKind::kMatched) d.sensor.depth_realism = {};
    }
    const sim::CameraIntrinsics preset_camera = d.sensor.camera;
    sim::DepthSensorOptions& s = d.sensor.depth;
    s.baseline = m.Number("baseline", 1e-3, 1.0, s.baseline);
    s.subpixel = m.Number("subpixel", 1e-3, 1.0, s.subpixel);
    s.z_min = m.Number("z_min", 0.0, 100.0, s.z_min);
    // 65 m: the farthest 16-bit depth PNGs hold at 1 mm steps (DatasetCameraOf).
    s.z_max = m.Number("z_max", 0.0, 65.0, s.z_max);
    if (s.z_min >= s.z_max) throw Error(m.Where("z_max"), "must exceed z_min");
    s.window_px = m.Integer("window_px", 1, 63, s.window_px);
    s.occlusion_band_px = m.Integer("occlusion_band_px", 0, 63, s.occlusion_band_px);
    s.noise = m.Bool("noise", s.noise);
    s.noise_subpixel_rms = m.Number("noise_subpixel_rms", 0.0, 10.0, s.noise_subpixel_rms);
    s.min_ir_signal = m.Number("min_ir_signal", 0.0, 10.0, s.min_ir_signal);
    s.max_incidence_deg = m.Number("max_incidence_deg", 0.01, 90.0, s.max_incidence_deg);
    // The failure rules on glass (DepthSensorOptions; docs/simulator.md): switch one off or move
    // its threshold to see what it does to an estimator.
    s.glint_cos = m.Number("glint_cos", 0.0, 1.0, s.glint_cos);
    s.surface_return_cos = m.Number("surface_return_cos", 0.0, 1.0, s.surface_return_cos);
    s.max_window_warp_px = m.Number("max_window_warp_px", 1e-3, 1e3, s.max_window_warp_px);
    s.max_layer_gap_px = m.Number("max_layer_gap_px", 1e-3, 1e3, s.max_layer_gap_px);
    s.max_glass_interfaces = m.Integer("max_glass_interfaces", 0, 64, s.max_glass_interfaces);
    s.scatter_coverage = m.Number("scatter_coverage", 0.0, 1.0, s.scatter_coverage);
    s.scatter_albedo = m.Number("scatter_albedo", 0.0, 1.0, s.scatter_albedo);
    s.scatter_spot_size = m.Number("scatter_spot_size", 1e-4, 1.0, s.scatter_spot_size);
    s.ideal_depth = m.Bool("ideal_depth", s.ideal_depth);  // an explicit oracle
    d.sensor.rgb = m.Bool("rgb", d.sensor.rgb);            // false: depth-only
    sim::CameraIntrinsics& k = d.sensor.camera;
    k.fx = m.Number("fx", 1.0, 1e5, k.fx);
    k.fy = m.Number("fy", 1.0, 1e5, k.fy);
    k = ScaledToResolution(m, k);
    ParseSensorRealism(ctx, m, &d.sensor);
    ParseIrCamera(ctx, m, &d.sensor, preset_camera);
    m.Finish();
  }
  if (top.Has("room")) {
    Map m(ctx, top.Node("room"), top.Key("room"));
    sim::RoomOptions& r = d.room;
    r.enabled = m.Bool("enabled", true);
    r.table_height = m.Number("table_height_m", 0.05, 5.0, r.table_height);
    if (m.Has("walls_m")) {
      const std::vector<double> w = m.Numbers("walls_m", 4, 0.5, 50.0);
      r.wall_distance = Eigen::Vector4d(w[0], w[1], w[2], w[3]);
    }
    r.height = m.Number("height_m", 0.5, 20.0, r.height);
    r.furniture = m.Integer("furniture", 0, 30, r.furniture);
    r.floor_albedo = m.Number("floor_albedo", 0.0, 1.0, r.floor_albedo);
    r.wall_albedo = m.Number("wall_albedo", 0.0, 1.0, r.wall_albedo);
    m.Finish();
  }
  if (top.Has("clutter")) {
    Map m(ctx, top.Node("clutter"), top.Key("clutter"));
    sim::ClutterOptions& c = d.clutter;
    if (m.Has("count")) {
      const std::vector<double> n = m.Numbers("count", 2, 0.0, 50.0);
      if (n[0] != std::floor(n[0]) || n[1] != std::floor(n[1]) || n[0] > n[1])
        throw Error(m.Where("count"), "expected whole numbers [min, max], min <= max");
      c.count_min = static_cast<int>(n[0]);
      c.count_max = static_cast<int>(n[1]);
    }
    if (m.Has("kinds")) {
      const YAML::Node kinds = m.Node("kinds");
      if (!kinds.IsSequence() || kinds.size() == 0)
        throw Error(m.Where("kinds"),
                    "expected a non-empty list of kinds (got " + Show(kinds) + ")");
      c.kinds.clear();
      for (std::size_t i = 0; i < kinds.size(); ++i) {
        if (!kinds[i].IsScalar())
          throw Error(ctx.Where(kinds[i], m.Key("kinds")), "expected a name");
        c.kinds.push_back(kinds[i].Scalar());
      }
    }
    c.radius = m.Range("radius_m", 0.0, 5.0, c.radius);
    c.min_gap = m.Number("min_gap", 0.0, 1.0, c.min_gap);
    if (m.Has("fixed")) {
      const YAML::Node list = m.Node("fixed");
      if (!list.IsSequence())
        throw Error(
            m.Where("fixed"),
            "expected a list of {kind, at: [x, y], yaw_deg, height_m} (got " + Show(list) + ")");
      c.fixed.clear();
      for (std::size_t i = 0; i < list.size(); ++i) {
        Map f(ctx, list[i], m.Key("fixed") + "[" + std::to_string(i) + "]");
        sim::FixedProp prop;
        if (!f.Has("kind")) f.ThrowMissing("kind", "a clutter kind");
        prop.kind = f.String("kind", "");
        if (!f.Has("at")) f.ThrowMissing("at", "[x, y] on the table, metres");
        const std::vector<double> at = f.Numbers("at", 2, -50.0, 50.0);
        prop.at = Eigen::Vector2d(at[0], at[1]);
        prop.yaw_deg = f.Number("yaw_deg", -360.0, 360.0, 0.0);
        prop.height_m = f.Number("height_m", 0.0, 2.0, 0.0);
        f.Finish();
        c.fixed.push_back(prop);
      }
    }
    m.Finish();
    try {
      (void)sim::MakePropModels(sim::RoomOptions{}, c, 0);  // the kinds exist and are opaque
    } catch (const Error& e) {
      throw Error(m.Where("kinds"), e.message());
    }
  }
  if (top.Has("ground_truth_bias")) {
    Map m(ctx, top.Node("ground_truth_bias"), top.Key("ground_truth_bias"));
    sim::GroundTruthBias& b = d.ground_truth_bias;
    b.translation_sigma =
        1e-3 * m.Number("translation_sigma_mm", 0.0, 100.0, 1e3 * b.translation_sigma);
    b.rotation_sigma_deg = m.Number("rotation_sigma_deg", 0.0, 45.0, b.rotation_sigma_deg);
    m.Finish();
  }
  top.Finish();
  return d;
}

}  // namespace yaml

namespace {

nlohmann::ordered_json Vec(const Eigen::VectorXd& v) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

nlohmann::ordered_json TextureJson(const sim::SurfaceTexture& t) {
  return {{"texture", std::string(sim::ToString(t.kind))},
          {"color", Vec(t.color)},
          {"ir_albedo", t.ir_albedo},
          {"feature_size", t.feature_size},
          {"texture_seed", t.seed}};
}

}  // namespace

datasets::Material FileGlassMaterial() {
  datasets::Material glass;
  glass.name = "glass";
  glass.kind = datasets::SurfaceKind::kDielectric;  // soda-lime glass, n = 1.517 / 1.510
  return glass;
}

namespace yaml {

YAML::Node LoadYaml(const std::string& text, const std::string& file_name) {
  // Strings of a scene or suite file reach JSON (stage hashes, results): UTF-8 only.
  datasets::RequireUtf8(text, file_name, "YAML");
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::DeepRecursion& e) {
    // yaml-cpp says only "bad file" when it stops a document nested past its recursion limit.
    throw Error(file_name + ":" + std::to_string(e.mark.line + 1),
                "YAML nested too deeply (lists and maps more than " + std::to_string(e.depth()) +
                    " levels deep: yaml-cpp's limit)");
  } catch (const YAML::ParserException& e) {
    throw Error(file_name + ":" + std::to_string(e.mark.line + 1), "YAML syntax error: " + e.msg);
  }
  if (root.IsNull()) throw Error(file_name, "empty (expected a map of keys)");
  return root;
}

}  // namespace yaml

SceneFile ParseSceneFileYaml(const std::string& text, const std::string& file_name) {
  SceneFile scene;
  scene.description = yaml::ParseSceneMap(Context(file_name), yaml::LoadYaml(text, file_name), "",
                                          nullptr, nullptr, &scene.models);
  return scene;
}

sim::SceneDescription ParseSceneYaml(const std::string& text, const std::string& file_name) {
  SceneFile scene = ParseSceneFileYaml(text, file_name);
  if (!scene.models.empty()) {
    throw Error(
        file_name + ": models",
        "this scene has models from files; load it with LoadScene (glassbench render does)");
  }
  return std::move(scene.description);
}

namespace {

std::string ReadSceneFile(const std::filesystem::path& path) {
  return datasets::ReadFileToString(path);
}

}  // namespace

sim::SceneDescription LoadSceneFile(const std::filesystem::path& path) {
  return ParseSceneYaml(ReadSceneFile(path), path.string());
}

SceneFile LoadScene(const std::filesystem::path& path) {
  return ParseSceneFileYaml(ReadSceneFile(path), path.string());
}

std::string SceneDescriptionToJson(const sim::SceneDescription& d, const sim::Scene& first) {
  using J = nlohmann::ordered_json;
  J j;
  j["name"] = d.name;
  J objects = J::array();
  for (const sim::ObjectEntry& e : d.objects) {
    if (e.IsSingle()) {
      objects.push_back(e.names.front());
      continue;
    }
    J entry = J::object();
    if (e.names.size() == 1 && e.count == sim::CountRange{}) {
      entry["name"] = e.names.front();
    } else {
      entry["choose"] = e.names;
      entry["count"] = {e.count.min, e.count.max};
    }
    entry["copies"] = {e.copies.min, e.copies.max};
    objects.push_back(entry);
  }
  j["objects"] = objects;
  j["frames"] = d.frames;
  j["seed"] = d.seed;
  j["table"] = {{"size", Vec(first.table.size)}};
  j["table"].update(TextureJson(first.table.texture));
  j["background"] = {{"wall", first.wall.enabled},
                     {"distance", first.wall.distance},
                     {"height", first.wall.height},
                     {"width", first.wall.width}};
  j["background"].update(TextureJson(first.wall.texture));
  J lights = J::array();
  for (const sim::PointLight& p : first.point_lights) {
    lights.push_back(
        {{"type", "point"}, {"position", Vec(p.position)}, {"intensity", Vec(p.intensity)}});
  }
  for (const sim::AreaLight& a : first.area_lights) {
    lights.push_back({{"type", "area"},
                      {"corner", Vec(a.corner)},
                      {"edge_u", Vec(a.edge_u)},
                      {"edge_v", Vec(a.edge_v)},
                      {"radiance", Vec(a.radiance)},
                      {"samples", a.samples}});
  }
  j["lighting"] = {{"preset", std::string(sim::ToString(d.lighting.preset))},
                   {"intensity_scale", d.lighting.intensity_scale},
                   {"ambient_scale", d.lighting.ambient_scale},
                   {"lights", lights},
                   {"sky_color", Vec(first.environment.sky_color)},
                   {"ambient", Vec(first.environment.ambient)}};
  const sim::PlacementOptions& p = d.placement;
  j["placement"] = {{"pose", std::string(sim::ToString(p.pose))},
                    {"lying_probability", p.lying_probability},
                    {"region", {Vec(p.region_min), Vec(p.region_max)}},
                    {"yaw", p.random_yaw ? J("random") : J(p.yaw_deg)},
                    {"footprint", std::string(sim::ToString(p.footprint))},
                    {"min_gap", p.min_gap},
                    {"contact", p.contact},
                    {"max_attempts", p.max_attempts},
                    {"per_frame", p.per_frame}};
  if (!p.at.empty()) {  // only when given: older scene descriptions keep their JSON
    J at = J::array();
    for (const Eigen::Vector2d& a : p.at) at.push_back(Vec(a));
    j["placement"]["at"] = at;
  }
  const sim::CameraSamplingOptions& c = d.camera;
  j["camera"] = {{"distance", Vec(c.distance)},
                 {"elevation_deg", Vec(c.elevation_deg)},
                 {"azimuth_deg", Vec(c.azimuth_deg)},
                 {"look_at_jitter", c.look_at_jitter},
                 {"roll_deg", c.roll_deg}};
  if (c.height[1] > 0.0) j["camera"]["height_m"] = Vec(c.height);
  if (d.room.enabled) {
    const sim::RoomOptions& r = d.room;
    j["room"] = {{"table_height_m", r.table_height},
                 {"walls_m",
                  {r.wall_distance[0], r.wall_distance[1], r.wall_distance[2], r.wall_distance[3]}},
                 {"height_m", r.height},
                 {"furniture", r.furniture},
                 {"floor_albedo", r.floor_albedo},
                 {"wall_albedo", r.wall_albedo}};
  }
  if (d.clutter.enabled()) {
    j["clutter"] = {{"count", {d.clutter.count_min, d.clutter.count_max}},
                    {"kinds", d.clutter.kinds},
                    {"radius_m", Vec(d.clutter.radius)},
                    {"min_gap", d.clutter.min_gap}};
    // Only when there are any: older scene descriptions keep their JSON (their frames current).
    if (!d.clutter.fixed.empty()) {
      J fixed = J::array();
      for (const sim::FixedProp& f : d.clutter.fixed) {
        fixed.push_back({{"kind", f.kind}, {"at", Vec(f.at)}, {"yaw_deg", f.yaw_deg}});
        if (f.height_m != 0.0) fixed.back()["height_m"] = f.height_m;
      }
      j["clutter"]["fixed"] = fixed;
    }
  }
  // The path only when it is not the default (one hemisphere segment): older scene descriptions
  // keep their JSON, so their rendered frames stay current.
  const sim::CameraPath& path = d.camera_path;
  if (path.segments.size() != 1 || path.segments[0].kind != sim::CameraPathKind::kHemisphere ||
      !path.segments[0].role.empty()) {
    auto view = [](const sim::CameraView& v) {
      J o = {{"eye", Vec(v.eye)}, {"up", Vec(v.up)}};
      o["target"] = v.target ? Vec(*v.target) : J(nullptr);
      return o;
    };
    J segments = J::array();
    for (const sim::CameraSegment& s : path.segments) {
      J o = {
          {"path", std::string(sim::ToString(s.kind))}, {"frames", s.Length()}, {"role", s.role}};
      switch (s.kind) {
        case sim::CameraPathKind::kHemisphere:
          break;
        case sim::CameraPathKind::kFixed:
          o.update(view(s.view));
          break;
        case sim::CameraPathKind::kBurst:
          o.update(view(s.view));
          o["step"] = s.step;
          o["axis"] = Vec(s.axis_in_cam);
          break;
        case sim::CameraPathKind::kOrbit:
          o["target"] = s.view.target ? Vec(*s.view.target) : J(nullptr);
          o["start_azimuth_deg"] = s.start_azimuth_deg;
          o["azimuth_step_deg"] = s.azimuth_step_deg;
          o["elevation_deg"] = s.elevation_deg;
          o["distance"] = s.distance;
          break;
        case sim::CameraPathKind::kViews: {
          J views = J::array();
          for (const sim::CameraView& v : s.views) views.push_back(view(v));
          o["views"] = views;
          break;
        }
      }
      if (s.kind != sim::CameraPathKind::kHemisphere) o["target_object"] = s.target_object;
      segments.push_back(o);
    }
    j["camera"]["segments"] = segments;
  }
  if (d.train) {
    j["train"] = {{"elevation_deg", d.train->elevations_deg},
                  {"azimuths", d.train->azimuths},
                  {"start_azimuth_deg", d.train->start_azimuth_deg},
                  {"distance", d.train->distance},
                  {"clutter", d.train->clutter}};
  }
  const sim::SensorRig& s = first.sensor;
  const sim::CameraIntrinsics& k = s.camera;
  j["sensor"] = {
      {"preset", s.name},
      {"depth_model", std::string(sim::ToString(s.depth.model))},
      {"kind", s.depth.kind == sim::DepthSensorKind::kStructuredLight ? "structured_light"
                                                                      : "active_stereo"},
      {"intrinsics",
       {{"fx", k.fx},
        {"fy", k.fy},
        {"cx", k.cx},
        {"cy", k.cy},
        {"width", k.width},
        {"height", k.height}}},
      {"baseline", s.depth.baseline},
      {"subpixel", s.depth.subpixel},
      {"z_min", s.depth.z_min},
      {"z_max", s.depth.z_max},
      {"window_px", s.depth.window_px},
      {"occlusion_band_px", s.depth.OcclusionBandPx()},
      {"noise", s.depth.noise},
      {"noise_subpixel_rms", s.depth.noise_subpixel_rms},
      {"min_ir_signal", s.depth.min_ir_signal},
      {"max_incidence_deg", s.depth.max_incidence_deg},
      {"glint_cos", s.depth.glint_cos},
      {"surface_return_cos", s.depth.surface_return_cos},
      {"max_window_warp_px", s.depth.max_window_warp_px},
      {"max_layer_gap_px", s.depth.max_layer_gap_px},
      {"max_glass_interfaces", s.depth.max_glass_interfaces},
      {"scatter_coverage", s.depth.scatter_coverage},
      {"scatter_albedo", s.depth.scatter_albedo},
      {"scatter_spot_size", s.depth.scatter_spot_size},
      {"ideal_depth", s.depth.ideal_depth},
      {"rgb", s.rgb}};
  const sim::IrCameraOptions& ir = s.ir;
  const Eigen::Vector3d rotation_deg = Eigen::AngleAxisd(ir.rgb_from_ir.rotation).angle() *
                                       (180.0 / std::numbers::pi) *
                                       Eigen::AngleAxisd(ir.rgb_from_ir.rotation).axis();
  j["sensor"]["ir_camera"] = {{"image", ir.render},
                              {"intrinsics",
                               {{"fx", ir.intrinsics.fx},
                                {"fy", ir.intrinsics.fy},
                                {"cx", ir.intrinsics.cx},
                                {"cy", ir.intrinsics.cy},
                                {"width", ir.intrinsics.width},
                                {"height", ir.intrinsics.height}}},
                              {"translation", Vec(ir.rgb_from_ir.translation)},
                              {"rotation_deg", Vec(rotation_deg)},
                              {"projector_x", ir.projector_x},
                              {"dot_count", ir.pattern.dot_count},
                              {"dot_contrast", ir.pattern.contrast},
                              {"dot_radius_px", ir.pattern.dot_radius_px},
                              {"dot_edge_px", ir.pattern.dot_edge_px},
                              {"dot_jitter", ir.pattern.jitter},
                              {"pattern_seed", ir.pattern.seed},
                              {"ambient", ir.ambient},
                              {"noise", ir.noise},
                              {"electrons_per_unit", ir.electrons_per_unit},
                              {"full_well_electrons", ir.full_well_electrons},
                              {"read_noise_electrons", ir.read_noise_electrons},
                              {"bits", ir.bits}};
  // The sensor-realism knobs only where one is on: the plain presets' descriptions (and so their
  // datasets' scene_meta.json and resumable renders) stay as they were.
  if (s.rgb_realism.Enabled()) {
    const sim::RgbRealismOptions& o = s.rgb_realism;
    j["sensor"]["rgb_realism"] = {{"shot_gain_e_per_dn", o.shot_gain_e_per_dn},
                                  {"read_noise_dn", o.read_noise_dn},
                                  {"blur_sigma_px", o.blur_sigma_px},
                                  {"bayer", o.bayer},
                                  {"exposure_jitter", o.exposure_jitter},
                                  {"white_balance_jitter", o.white_balance_jitter},
                                  {"jpeg_quality", o.jpeg_quality}};
    // Only when on: the `_real` presets' descriptions stay as they were.
    if (o.HasDistortion()) j["sensor"]["rgb_realism"]["distortion"] = o.distortion;
    if (o.exposure != 1.0) j["sensor"]["rgb_realism"]["exposure"] = o.exposure;
    if (o.blur_halo_weight > 0.0) {
      j["sensor"]["rgb_realism"]["blur_halo_sigma_px"] = o.blur_halo_sigma_px;
      j["sensor"]["rgb_realism"]["blur_halo_weight"] = o.blur_halo_weight;
    }
  }
  if (s.depth_realism.Enabled()) {
    const sim::DepthRealismOptions& o = s.depth_realism;
    j["sensor"]["depth_realism"] = {{"lateral_noise_scale", o.lateral_noise_scale},
                                    {"correlated_noise_px", o.correlated_noise_px},
                                    {"edge_hole_px", o.edge_hole_px},
                                    {"edge_jump_px", o.edge_jump_px},
                                    {"edge_hole_scale_px", o.edge_hole_scale_px},
                                    {"speckle_density", o.speckle_density},
                                    {"speckle_exponent", o.speckle_exponent},
                                    {"speckle_max_px", o.speckle_max_px},
                                    {"dropout_ir_signal", o.dropout_ir_signal}};
    // Only when on: older descriptions keep their JSON.
    if (o.lateral_noise_correlation_px > 0.0)
      j["sensor"]["depth_realism"]["lateral_noise_correlation_px"] = o.lateral_noise_correlation_px;
  }
  if (s.registration.enabled) {
    j["sensor"]["registration"] = {
        {"enabled", true},
        {"rotation_error_deg", Vec(s.registration.rotation_error * (180.0 / std::numbers::pi))},
        {"translation_error", Vec(s.registration.translation_error)}};
  }
  if (d.ground_truth_bias.enabled()) {  // absent when exact (older hashes stay as they were)
    j["ground_truth_bias"] = {{"translation_sigma_mm", 1e3 * d.ground_truth_bias.translation_sigma},
                              {"rotation_sigma_deg", d.ground_truth_bias.rotation_sigma_deg}};
  }
  return j.dump();
}

}  // namespace glassbench::scenarios
