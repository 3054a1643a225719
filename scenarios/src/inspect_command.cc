#include <algorithm>
#include <iomanip>
#include <ostream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "glassbench/datasets/bop_dataset.h"
#include "glassbench/datasets/bop_format.h"
#include "glassbench/datasets/depth_statistics.h"
#include "glassbench/datasets/error.h"
#include "glassbench/datasets/frame_statistics.h"
#include "glassbench/datasets/ground_truth.h"
#include "glassbench/scenarios/commands.h"

namespace glassbench::scenarios {

namespace {

// SENSORS.md's real-D435 statistic on a simulated frame (see ImageSummary), over the pixels of
// transparent material.
void GlassDepthStatistic(const cv::Mat& depth, const datasets::GroundTruth& gt, ImageSummary& im,
                         datasets::DepthErrorPool* pooled) {
  if (depth.empty() || gt.material_class.empty() || gt.depth_ideal.empty()) return;
  const cv::Mat transparent =
      gt.material_class == static_cast<int>(datasets::MaterialClass::kTransparent);
  datasets::DepthErrorPool pool;
  pool.Add(depth, gt.depth_ideal, transparent);
  pooled->Add(depth, gt.depth_ideal, transparent);
  const datasets::DepthErrorStatistic s = pool.Result();
  if (s.pixels == 0) return;
  im.glass_pixels = s.pixels;
  im.glass_missing = s.missing;
  im.glass_missing_or_wrong = s.missing_or_wrong;
  im.glass_median_error_m = s.median_error_m;
  im.glass_behind = s.behind;
  im.glass_statistic = s;
}

ModelSummary Summarize(const datasets::ObjectModel& m) {
  return {m.name,
          std::string(datasets::ToString(m.material_class)),
          m.diameter,
          static_cast<int>(m.mesh.vertices.size()),
          static_cast<int>(m.mesh.faces.size()),
          static_cast<int>(m.eval_points_in_obj.size())};
}

}  // namespace

namespace {

// "burst x3 (detect), views x2 (locate), fixed x1 (reference)" from a scene description's
// camera.segments (SceneDescriptionToJson), "" without.
std::string CameraPathText(const std::string& description_json) {
  const nlohmann::json d = nlohmann::json::parse(description_json, nullptr, false);
  if (!d.is_object() || !d.contains("camera") || !d["camera"].is_object() ||
      !d["camera"].contains("segments") || !d["camera"]["segments"].is_array())
    return "";
  std::string text;
  for (const nlohmann::json& seg : d["camera"]["segments"]) {
    if (!seg.is_object()) continue;
    const int frames = seg.value("frames", 0);
    const std::string role = seg.value("role", std::string());
    text += (text.empty() ? "" : ", ") + seg.value("path", std::string("?")) +
            (frames > 0 ? " x" + std::to_string(frames) : std::string(" (every frame)")) +
            (role.empty() ? "" : " (" + role + ")");
  }
  return text;
}

// The splits of a dataset: folders of ROOT holding scene folders with a scene_camera.json.
std::vector<DatasetSummary::Split> ListSplits(const std::filesystem::path& root,
                                              const std::string& inspected,
                                              const datasets::BopDataset& dataset) {
  namespace fs = std::filesystem;
  std::vector<DatasetSummary::Split> splits;
  for (const fs::directory_entry& e : fs::directory_iterator(root)) {
    if (!e.is_directory()) continue;
    const std::string name = e.path().filename().string();
    bool has_scene = false;
    for (const fs::directory_entry& sc : fs::directory_iterator(e.path()))
      has_scene |= fs::exists(sc.path() / "scene_camera.json");
    if (!has_scene) continue;
    DatasetSummary::Split split{name, 0, 0};
    const datasets::BopDataset ds =
        name == inspected ? dataset : datasets::BopDataset::Open(root, name);
    for (const auto& [scene_id, scene] : ds.scenes()) {
      ++split.scenes;
      split.images += static_cast<int>(scene.image_ids.size());
    }
    splits.push_back(split);
  }
  std::sort(splits.begin(), splits.end(),
            [](const auto& a, const auto& b) { return a.name < b.name; });
  return splits;
}

// datasets/frame_statistics.h on one image, as the realism calibration measures real and
// simulated frames (docs/realism.md): the whole frame, the pixels of depth_ignore/ left out.
void MeasureFrame(const datasets::Observation& obs, double fx,
                  const std::vector<double>& edge_baselines, ImageSummary& im) {
  if (!obs.rgb.empty()) im.rgb_statistics = datasets::MeasureRgbFrame(obs.rgb);
  if (!obs.depth.empty()) {
    im.depth_holes = datasets::MeasureDepthHoles(obs.depth, obs.depth_ignore_mask);
    if (edge_baselines.size() == 2) {
      im.depth_edges = datasets::MeasureDepthEdgeRuns(obs.depth, fx, edge_baselines[0],
                                                      edge_baselines[1], obs.depth_ignore_mask);
    }
  }
  if (!obs.depth_ignore_mask.empty())
    im.registration = datasets::MeasureRegistrationMask(obs.depth_ignore_mask);
}

}  // namespace

DatasetSummary InspectDataset(const std::filesystem::path& root, const InspectOptions& options) {
  DatasetSummary s;
  s.root = root;
  s.split = options.split;
  if (!std::filesystem::exists(root / "camera.json") &&
      std::filesystem::exists(root / "models" / "models_info.json")) {
    s.models_only = true;
    for (const datasets::ObjectModel& m : datasets::LoadBopModels(root))
      s.models[m.id] = Summarize(m);
    return s;
  }
  const datasets::AnnotatedDataset annotated =
      datasets::AnnotatedDataset::Open(root, options.split);
  const datasets::BopDataset& ds = annotated.dataset();
  const datasets::CameraIntrinsics& k = ds.camera().intrinsics;
  s.width = k.width;
  s.height = k.height;
  s.fx = k.fx;
  s.fy = k.fy;
  s.cx = k.cx;
  s.cy = k.cy;
  s.depth_scale = ds.camera().depth_scale;
  for (const auto& [obj_id, info] : ds.models_info()) {
    if (options.load_models) {
      s.models[obj_id] = Summarize(ds.LoadModel(obj_id));
    } else {
      s.models[obj_id].diameter_m = info.diameter;
    }
  }
  if (ds.test_targets()) s.test_targets = static_cast<int>(ds.test_targets()->size());
  s.splits = ListSplits(root, options.split, ds);
  s.has_completed = !options.completed_depth.empty();
  if (s.has_completed && !std::filesystem::is_directory(options.completed_depth))
    throw Error(options.completed_depth.string(),
                "not a folder (--completed-depth: SCENE/depth/IM.png per image)");
  datasets::DepthErrorPool glass_pool, completed_pool;

  for (const auto& [scene_id, scene] : ds.scenes()) {
    const datasets::SceneAnnotations& annotations = annotated.annotations(scene_id);
    SceneSummary sc;
    sc.scene_id = scene_id;
    sc.images = static_cast<int>(scene.image_ids.size());
    if (scene.meta) {
      sc.sensor = scene.meta->sensor;
      sc.camera_path = CameraPathText(scene.meta->scene_description_json);
    }
    for (int im_id : scene.image_ids) {
      ImageSummary im;
      im.im_id = im_id;
      if (scene.meta) {
        const auto role = scene.meta->image_roles.find(im_id);
        if (role != scene.meta->image_roles.end()) im.role = role->second;
      }
      if (const auto& cam = scene.camera.at(im_id).cam_from_world)
        im.camera_in_world = cam->Inverse().translation;
      if (auto it = annotations.gt.find(im_id); it != annotations.gt.end()) {
        im.instances = static_cast<int>(it->second.size());
        std::set<int> ids;
        for (const datasets::GtPose& p : it->second) {
          ids.insert(p.obj_id);
          ++s.instances_per_object[p.obj_id];
        }
        im.obj_ids.assign(ids.begin(), ids.end());
      }
      sc.instances += im.instances;
      if (ds.HasImageFiles(scene_id, im_id)) {
        ++sc.images_with_files;
        const datasets::Observation obs = ds.LoadObservation(scene_id, im_id);
        const datasets::GroundTruth gt =
            datasets::LoadGroundTruth(annotated, scene_id, im_id);  // masks, extras load too
        GlassDepthStatistic(obs.depth, gt, im, &glass_pool);
        if (s.has_completed && !obs.depth.empty()) {
          const std::filesystem::path file = options.completed_depth / scene.dir.filename() /
                                             "depth" / ds.DepthFile(scene_id, im_id).filename();
          if (!std::filesystem::is_regular_file(file))
            throw Error(file.string(), "missing (--completed-depth needs one per depth image)");
          const cv::Mat completed = datasets::ReadDepthPng(file, scene.camera.at(im_id).depth_scale,
                                                           &scene.camera.at(im_id).intrinsics);
          ImageSummary c;
          GlassDepthStatistic(completed, gt, c, &completed_pool);
          im.completed_statistic = c.glass_statistic;
        }
        im.has_rgb = !obs.rgb.empty();
        im.has_depth = !obs.depth.empty();
        if (options.frame_statistics)
          MeasureFrame(obs, scene.camera.at(im_id).intrinsics.fx, options.edge_baselines, im);
        if (im.has_depth) {
          im.valid_depth_fraction =
              static_cast<double>(cv::countNonZero(obs.depth > 0.0f)) / obs.depth.total();
        }
        sc.image_summaries.push_back(im);
      } else if (options.all_images) {
        sc.image_summaries.push_back(im);
      }
    }
    s.images += sc.images;
    s.images_with_files += sc.images_with_files;
    s.instances += sc.instances;
    s.scenes.push_back(std::move(sc));
  }
  s.glass_pooled = glass_pool.Result();
  s.completed_pooled = completed_pool.Result();
  return s;
}

namespace {

void PrintModelsTable(const DatasetSummary& s, std::ostream& out) {
  out << "  " << std::left << std::setw(8) << "obj_id" << std::setw(22) << "name" << std::setw(20)
      << "class" << std::setw(13) << "diameter_mm" << std::setw(10) << "vertices" << std::setw(9)
      << "faces"
      << "eval_points\n";
  for (const auto& [obj_id, m] : s.models) {
    std::ostringstream d;
    d << std::fixed << std::setprecision(1) << m.diameter_m * 1000.0;
    out << "  " << std::left << std::setw(8) << obj_id << std::setw(22)
        << (m.name.empty() ? "-" : m.name) << std::setw(20)
        << (m.material_class.empty() ? "-" : m.material_class) << std::setw(13) << d.str()
        << std::setw(10) << m.vertices << std::setw(9) << m.faces << m.eval_points << "\n";
  }
}

}  // namespace

namespace {

bool HasEdges(const DatasetSummary& s) {
  for (const SceneSummary& sc : s.scenes)
    for (const ImageSummary& im : sc.image_summaries)
      if (im.depth_edges) return true;
  return false;
}

// The frame statistics of every image that has them (`--frame-statistics`), one row each.
void PrintFrameStatisticsText(const DatasetSummary& s, std::ostream& out) {
  bool header = false;
  for (const SceneSummary& sc : s.scenes) {
    for (const ImageSummary& im : sc.image_summaries) {
      if (!im.rgb_statistics && !im.depth_holes) continue;
      if (!header) {
        out << "\nframe statistics (datasets/frame_statistics.h; docs/realism.md):\n"
            << "  scene  im_id  noise_dn  edge_10_90  edge_25_75  peak_step  profiles  canny    "
               "invalid  holes  share 1 / 2-4 / 5-16 / 17-64 / 65-256 / >256   "
               "registration fraction, left right top bottom (right spread)"
            << (HasEdges(s) ? "   edge runs: shadow n excess_px, parallax n excess_px" : "")
            << "\n";
        header = true;
      }
      std::ostringstream row;
      row << std::fixed << "  " << std::left << std::setw(7) << sc.scene_id << std::setw(7)
          << im.im_id;
      if (const auto& r = im.rgb_statistics) {
        row << std::setprecision(2) << std::setw(10) << r->flat_noise_dn << std::setw(12)
            << r->edge_width_px << std::setw(12) << r->edge_core_width_px << std::setprecision(3)
            << std::setw(11) << r->edge_peak_step << std::setw(10) << r->edges
            << std::setprecision(4) << std::setw(9) << r->canny_density;
      } else {
        row << std::setw(71) << "-";
      }
      if (const auto& h = im.depth_holes) {
        row << std::setprecision(4) << std::setw(9) << h->invalid_fraction << std::setw(7)
            << h->holes << std::setprecision(3);
        std::ostringstream shares;
        shares << std::fixed << std::setprecision(3);
        for (int b = 0; b < datasets::kHoleSizeBins; ++b)
          shares << (b ? " " : "") << h->hole_share[b];
        row << std::setw(46) << shares.str();
      } else {
        row << std::setw(62) << "-";
      }
      if (const auto& g = im.registration) {
        row << std::setprecision(4) << g->fraction << std::setprecision(0) << ", " << g->left << " "
            << g->right << " " << g->top << " " << g->bottom << " (" << g->right_spread << ")";
      } else {
        row << "-";
      }
      if (const auto& e = im.depth_edges) {
        row << std::setprecision(2) << "   " << e->shadow_runs << " " << e->shadow_excess_px << ", "
            << e->parallax_runs << " " << e->parallax_excess_px;
      }
      out << row.str() << "\n";
    }
  }
}

}  // namespace

void PrintSummaryText(const DatasetSummary& s, std::ostream& out) {
  if (s.models_only) {
    out << "models folder  " << (s.root / "models").string()
        << " (no camera.json: not a dataset)\n";
    out << "models   " << s.models.size() << "\n";
    PrintModelsTable(s, out);
    return;
  }
  out << "dataset  " << s.root.string() << " (split " << s.split << ")\n";
  out << "camera   " << s.width << "x" << s.height << ", fx " << s.fx << ", fy " << s.fy << ", cx "
      << s.cx << ", cy " << s.cy << ", depth_scale " << s.depth_scale << "\n";
  out << "models   " << s.models.size() << "\n";
  if (!s.models.empty()) PrintModelsTable(s, out);
  out << "scenes   " << s.scenes.size() << "\nimages   " << s.images << " annotated, "
      << s.images_with_files << " with image files\ninstances " << s.instances << " (";
  bool first = true;
  for (const auto& [obj_id, n] : s.instances_per_object) {
    out << (first ? "" : ", ") << "obj " << obj_id << ": " << n;
    first = false;
  }
  out << ")\n";
  if (s.test_targets >= 0) out << "targets  " << s.test_targets << " (test_targets_bop19.json)\n";
  if (s.splits.size() > 1 || (s.splits.size() == 1 && s.splits[0].name != s.split)) {
    out << "splits  ";
    for (const DatasetSummary::Split& split : s.splits) {
      out << " " << split.name << " (" << split.scenes << " scenes, " << split.images << " images)"
          << (split.name == s.split ? " *" : "");
    }
    out << "  (* inspected; --split NAME for another)\n";
  }
  for (const SceneSummary& sc : s.scenes) {
    out << "\nscene " << sc.scene_id << ": " << sc.images << " images, " << sc.images_with_files
        << " with files, " << sc.instances << " instances"
        << (sc.sensor.empty() ? "" : ", sensor " + sc.sensor) << "\n";
    if (!sc.camera_path.empty()) out << "  camera path: " << sc.camera_path << "\n";
    if (sc.image_summaries.empty()) continue;
    const bool roles = std::any_of(sc.image_summaries.begin(), sc.image_summaries.end(),
                                   [](const ImageSummary& im) { return !im.role.empty(); });
    out << "  " << std::left << std::setw(8) << "im_id" << std::setw(11) << "instances"
        << std::setw(6) << "rgb" << std::setw(13) << "valid_depth" << (roles ? "role       " : "")
        << std::setw(25) << "camera (world, m)"
        << "objects\n";
    for (const ImageSummary& im : sc.image_summaries) {
      out << "  " << std::left << std::setw(8) << im.im_id << std::setw(11) << im.instances
          << std::setw(6) << (im.has_rgb ? "yes" : "no") << std::setw(13);
      if (im.valid_depth_fraction >= 0.0) {
        std::ostringstream f;
        f << std::fixed << std::setprecision(3) << im.valid_depth_fraction;
        out << f.str();
      } else {
        out << "-";
      }
      if (roles) out << std::setw(11) << (im.role.empty() ? "-" : im.role);
      std::ostringstream eye;
      if (im.camera_in_world) {
        eye << std::fixed << std::setprecision(3) << im.camera_in_world->x() << " "
            << im.camera_in_world->y() << " " << im.camera_in_world->z();
      } else {
        eye << "-";
      }
      out << std::setw(25) << eye.str();
      for (std::size_t i = 0; i < im.obj_ids.size(); ++i) out << (i ? " " : "") << im.obj_ids[i];
      out << "\n";
    }
    bool header = false;
    for (const ImageSummary& im : sc.image_summaries) {
      if (im.glass_pixels == 0) continue;
      if (!header) {
        out << "  transparent-surface depth (pixels showing glass with ideal depth; SENSORS.md's "
               "statistic):\n"
            << "  " << std::left << std::setw(8) << "im_id" << std::setw(9) << "pixels"
            << std::setw(22) << "missing_or_>1cm_wrong" << std::setw(10) << "missing"
            << std::setw(18) << "median_error_cm" << std::setw(16) << "behind_surface"
            << "rmse_cm  rel    d<1.05  d<1.10  d<1.25 (where depth exists)\n";
        header = true;
      }
      std::ostringstream row;
      row << std::fixed << std::setprecision(3) << "  " << std::left << std::setw(8) << im.im_id
          << std::setw(9) << im.glass_pixels << std::setw(22) << im.glass_missing_or_wrong
          << std::setw(10) << im.glass_missing;
      // No glass pixel with depth: no error to take a median of.
      if (im.glass_missing >= 1.0) {
        row << std::setw(18) << "-"
            << "-\n";
      } else {
        const datasets::DepthErrorStatistic& g = im.glass_statistic;
        row << std::setw(18) << im.glass_median_error_m * 100.0 << std::setw(16) << im.glass_behind
            << std::setw(9) << g.rmse_m * 100.0 << std::setw(7) << g.rel << std::setw(8)
            << g.delta_105 << std::setw(8) << g.delta_110 << g.delta_125 << "\n";
      }
      const datasets::DepthErrorStatistic& c = im.completed_statistic;
      if (s.has_completed && c.pixels > 0) {
        row << "  " << std::left << std::setw(8) << "compl." << std::setw(9) << c.pixels
            << std::setw(22) << c.missing_or_wrong << std::setw(10) << c.missing;
        if (c.missing >= 1.0) {
          row << "-\n";
        } else {
          row << std::setw(18) << c.median_error_m * 100.0 << std::setw(16) << c.behind
              << std::setw(9) << c.rmse_m * 100.0 << std::setw(7) << c.rel << std::setw(8)
              << c.delta_105 << std::setw(8) << c.delta_110 << c.delta_125 << "\n";
        }
      }
      out << row.str();
    }
  }
  if (s.glass_pooled.pixels > 0) {
    const auto line = [&](const char* name, const datasets::DepthErrorStatistic& g) {
      std::ostringstream row;
      row << std::fixed << std::setprecision(3) << "  " << name << ": " << g.pixels
          << " pixels, missing " << g.missing;
      if (g.missing < 1.0) {
        row << ", rmse_cm " << g.rmse_m * 100.0 << ", mae_cm " << g.mae_m * 100.0 << ", rel "
            << g.rel << ", d<1.05 " << g.delta_105 << ", d<1.10 " << g.delta_110 << ", d<1.25 "
            << g.delta_125;
      }
      out << row.str() << "\n";
    };
    out << "\ntransparent-surface depth, all images pooled (where depth exists):\n";
    line("raw      ", s.glass_pooled);
    if (s.has_completed) line("completed", s.completed_pooled);
  }
  PrintFrameStatisticsText(s, out);
}

// The depth-completion metrics of one statistic as JSON; null metrics when no pixel has depth.
nlohmann::ordered_json CompletionJson(const datasets::DepthErrorStatistic& g) {
  nlohmann::ordered_json j{{"pixels", g.pixels}, {"missing", g.missing}};
  if (g.missing >= 1.0) {
    j["completion"] = nullptr;
  } else {
    j["completion"] = {
        {"rmse_m", g.rmse_m},       {"mae_m", g.mae_m},         {"rel", g.rel},
        {"delta_105", g.delta_105}, {"delta_110", g.delta_110}, {"delta_125", g.delta_125}};
  }
  return j;
}

void PrintSummaryJson(const DatasetSummary& s, std::ostream& out) {
  nlohmann::ordered_json j;
  j["format"] = "glassbench-inspect";
  j["version"] = 1;
  j["root"] = s.root.string();
  j["split"] = s.split;
  j["camera"] = {
      {"width", s.width}, {"height", s.height},          {"fx", s.fx}, {"fy", s.fy}, {"cx", s.cx},
      {"cy", s.cy},       {"depth_scale", s.depth_scale}};
  j["models_only"] = s.models_only;
  nlohmann::ordered_json models = nlohmann::ordered_json::object();
  for (const auto& [obj_id, m] : s.models) {
    models[std::to_string(obj_id)] = {{"name", m.name},
                                      {"material_class", m.material_class},
                                      {"diameter_m", m.diameter_m},
                                      {"vertices", m.vertices},
                                      {"faces", m.faces},
                                      {"eval_points", m.eval_points}};
  }
  j["models"] = models;
  j["images"] = s.images;
  j["images_with_files"] = s.images_with_files;
  j["instances"] = s.instances;
  nlohmann::ordered_json per_object = nlohmann::ordered_json::object();
  for (const auto& [obj_id, n] : s.instances_per_object) per_object[std::to_string(obj_id)] = n;
  j["instances_per_object"] = per_object;
  if (s.test_targets >= 0) j["test_targets"] = s.test_targets;
  j["splits"] = nlohmann::ordered_json::array();
  for (const DatasetSummary::Split& split : s.splits)
    j["splits"].push_back(
        {{"name", split.name}, {"scenes", split.scenes}, {"images", split.images}});
  if (s.glass_pooled.pixels > 0) {
    j["transparent_depth"] = {{"raw", CompletionJson(s.glass_pooled)}};
    if (s.has_completed) j["transparent_depth"]["completed"] = CompletionJson(s.completed_pooled);
  }
  j["scenes"] = nlohmann::ordered_json::array();
  for (const SceneSummary& sc : s.scenes) {
    nlohmann::ordered_json scene{{"scene_id", sc.scene_id},
                                 {"images", sc.images},
                                 {"images_with_files", sc.images_with_files},
                                 {"instances", sc.instances},
                                 {"sensor", sc.sensor},
                                 {"camera_path", sc.camera_path}};
    scene["image_summaries"] = nlohmann::ordered_json::array();
    for (const ImageSummary& im : sc.image_summaries) {
      nlohmann::ordered_json e{{"im_id", im.im_id},
                               {"instances", im.instances},
                               {"obj_ids", im.obj_ids},
                               {"has_rgb", im.has_rgb},
                               {"has_depth", im.has_depth}};
      if (!im.role.empty()) e["role"] = im.role;
      if (const auto& r = im.rgb_statistics) {
        e["rgb_statistics"] = {{"flat_noise_dn", r->flat_noise_dn},
                               {"edge_width_px", r->edge_width_px},
                               {"edge_core_width_px", r->edge_core_width_px},
                               {"edge_peak_step", r->edge_peak_step},
                               {"edge_profiles", r->edges},
                               {"canny_density", r->canny_density}};
      }
      if (const auto& h = im.depth_holes) {
        nlohmann::ordered_json shares = nlohmann::ordered_json::object();
        for (int b = 0; b < datasets::kHoleSizeBins; ++b)
          shares[datasets::HoleSizeBinName(b)] = h->hole_share[b];
        e["depth_holes"] = {{"pixels", h->pixels},
                            {"invalid_fraction", h->invalid_fraction},
                            {"holes", h->holes},
                            {"hole_share", shares}};
      }
      if (const auto& g = im.depth_edges) {
        e["depth_edge_runs"] = {{"shadow_runs", g->shadow_runs},
                                {"shadow_excess_px", g->shadow_excess_px},
                                {"parallax_runs", g->parallax_runs},
                                {"parallax_excess_px", g->parallax_excess_px}};
      }
      if (const auto& g = im.registration) {
        e["registration_mask"] = {{"fraction", g->fraction},
                                  {"left", g->left},
                                  {"right", g->right},
                                  {"top", g->top},
                                  {"bottom", g->bottom},
                                  {"left_spread", g->left_spread},
                                  {"right_spread", g->right_spread},
                                  {"top_spread", g->top_spread},
                                  {"bottom_spread", g->bottom_spread}};
      }
      if (im.camera_in_world) {
        e["camera_in_world"] = {im.camera_in_world->x(), im.camera_in_world->y(),
                                im.camera_in_world->z()};
      }
      if (im.valid_depth_fraction >= 0.0) e["valid_depth_fraction"] = im.valid_depth_fraction;
      if (im.glass_pixels > 0) {
        e["transparent_depth"] = {{"pixels", im.glass_pixels},
                                  {"missing_or_wrong_1cm", im.glass_missing_or_wrong},
                                  {"missing", im.glass_missing},
                                  {"median_error_m", im.glass_median_error_m},
                                  {"behind_surface", im.glass_behind}};
        const datasets::DepthErrorStatistic& g = im.glass_statistic;
        e["transparent_depth"]["completion"] = {
            {"rmse_m", g.rmse_m},       {"mae_m", g.mae_m},         {"rel", g.rel},
            {"delta_105", g.delta_105}, {"delta_110", g.delta_110}, {"delta_125", g.delta_125}};
        if (im.glass_missing >= 1.0) {  // no glass pixel with depth: undefined, not 0
          e["transparent_depth"]["median_error_m"] = nullptr;
          e["transparent_depth"]["behind_surface"] = nullptr;
          e["transparent_depth"]["completion"] = nullptr;
        }
        if (s.has_completed)
          e["transparent_depth"]["completed"] = CompletionJson(im.completed_statistic);
      }
      scene["image_summaries"].push_back(e);
    }
    j["scenes"].push_back(scene);
  }
  out << j.dump(2) << "\n";
}

int Inspect(const std::filesystem::path& root, const InspectOptions& options, bool json,
            std::ostream& out) {
  const DatasetSummary summary = InspectDataset(root, options);
  if (json) {
    PrintSummaryJson(summary, out);
  } else {
    PrintSummaryText(summary, out);
  }
  return 0;
}

}  // namespace glassbench::scenarios
