// `glassbench render`: a scene file -> a BOP dataset (models, camera.json, one scene folder with
// rgb/, depth/, masks, glassbench extras and scene_meta.json), optional contact-sheet previews.

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "glassbench/datasets/atomic_file.h"
#include "glassbench/datasets/bop_dataset.h"
#include "glassbench/datasets/bop_format.h"
#include "glassbench/datasets/bop_gt_format.h"
#include "glassbench/datasets/dataset_writer.h"
#include "glassbench/datasets/error.h"
#include "glassbench/datasets/ground_truth.h"
#include "glassbench/datasets/object_library.h"
#include "glassbench/scenarios/progress.h"
#include "glassbench/scenarios/scene_yaml.h"
#include "glassbench/simulator/renderer.h"
#include "glassbench/simulator/sampler.h"
#include "hashing.h"

namespace glassbench::scenarios {
namespace {

// Distinct colours (BGR) for instances and fail reasons.
const std::array<cv::Vec3b, 12> kPalette = {
    cv::Vec3b(60, 180, 75),  cv::Vec3b(48, 130, 245), cv::Vec3b(75, 25, 230),
    cv::Vec3b(25, 225, 255), cv::Vec3b(200, 130, 0),  cv::Vec3b(180, 30, 145),
    cv::Vec3b(240, 240, 70), cv::Vec3b(230, 50, 240), cv::Vec3b(60, 245, 210),
    cv::Vec3b(128, 128, 0),  cv::Vec3b(40, 110, 170), cv::Vec3b(255, 190, 220)};

cv::Vec3b FailColor(int code) {
  if (code == 0) return cv::Vec3b(90, 90, 90);  // valid: grey, so the failures stand out
  return kPalette[static_cast<std::size_t>(code - 1) % kPalette.size()];
}

cv::Mat ColorDepth(const cv::Mat& depth, cv::Size size) {
  cv::Mat out(size, CV_8UC3, cv::Scalar(0, 0, 0));
  if (depth.empty()) return out;
  double lo = 1e30, hi = 0.0;
  for (int y = 0; y < depth.rows; ++y) {
    for (int x = 0; x < depth.cols; ++x) {
      const float d = depth.at<float>(y, x);
      if (d > 0.0f) {
        lo = std::min(lo, static_cast<double>(d));
        hi = std::max(hi, static_cast<double>(d));
      }
    }
  }
  if (hi <= lo) hi = lo + 1e-3;
  cv::Mat gray(depth.size(), CV_8UC1, cv::Scalar(0));
  for (int y = 0; y < depth.rows; ++y) {
    for (int x = 0; x < depth.cols; ++x) {
      const float d = depth.at<float>(y, x);
      if (d > 0.0f)
        gray.at<std::uint8_t>(y, x) =
            static_cast<std::uint8_t>(std::lround(255.0 * (d - lo) / (hi - lo)));
    }
  }
  cv::applyColorMap(gray, out, cv::COLORMAP_TURBO);
  for (int y = 0; y < depth.rows; ++y) {
    for (int x = 0; x < depth.cols; ++x) {
      if (!(depth.at<float>(y, x) > 0.0f)) out.at<cv::Vec3b>(y, x) = cv::Vec3b(0, 0, 0);
    }
  }
  return out;
}

// RGB | sensor depth (invalid black) | fail reasons (legend below) | masks (visible part full,
// hidden part of the silhouette dimmed).
cv::Mat ContactSheet(const sim::RenderedFrame& frame) {
  const datasets::CameraIntrinsics& k = frame.observation.intrinsics;
  const cv::Size size(k.width, k.height);
  cv::Mat rgb = frame.observation.rgb.empty() ? cv::Mat(size, CV_8UC3, cv::Scalar(0, 0, 0))
                                              : frame.observation.rgb;
  cv::Mat depth = ColorDepth(frame.observation.depth, size);
  cv::Mat fail(size, CV_8UC3, cv::Scalar(0, 0, 0));
  const cv::Mat& codes = frame.ground_truth.fail_reason;
  for (int y = 0; y < k.height; ++y) {
    for (int x = 0; x < k.width; ++x) {
      fail.at<cv::Vec3b>(y, x) = FailColor(codes.empty() ? 0 : codes.at<std::uint8_t>(y, x));
    }
  }
  cv::Mat masks(size, CV_8UC3, cv::Scalar(0, 0, 0));
  for (std::size_t i = 0; i < frame.ground_truth.instances.size(); ++i) {
    const datasets::GtInstance& inst = frame.ground_truth.instances[i];
    const cv::Vec3b c = kPalette[i % kPalette.size()];
    for (int y = 0; y < k.height; ++y) {
      for (int x = 0; x < k.width; ++x) {
        if (!inst.mask_visib.empty() && inst.mask_visib.at<std::uint8_t>(y, x)) {
          masks.at<cv::Vec3b>(y, x) = c;
        } else if (!inst.mask.empty() && inst.mask.at<std::uint8_t>(y, x) &&
                   masks.at<cv::Vec3b>(y, x) == cv::Vec3b(0, 0, 0)) {
          masks.at<cv::Vec3b>(y, x) = c / 3;
        }
      }
    }
  }
  cv::Mat row;
  cv::hconcat(std::vector<cv::Mat>{rgb, depth, fail, masks}, row);
  const int legend_h = 22;
  cv::Mat sheet(row.rows + legend_h, row.cols, CV_8UC3, cv::Scalar(255, 255, 255));
  row.copyTo(sheet(cv::Rect(0, 0, row.cols, row.rows)));
  int x = 4;
  for (int code = 0; code < datasets::kNumDepthFailReasons; ++code) {
    const cv::Vec3b c = FailColor(code);
    cv::rectangle(sheet, cv::Rect(x, row.rows + 5, 12, 12), cv::Scalar(c[0], c[1], c[2]),
                  cv::FILLED);
    const std::string name(datasets::ToString(static_cast<datasets::DepthFailReason>(code)));
    cv::putText(sheet, name, cv::Point(x + 15, row.rows + 16), cv::FONT_HERSHEY_SIMPLEX, 0.35,
                cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    x += 20 + 7 * static_cast<int>(name.size());
  }
  return sheet;
}

// What scene_meta.json records of how a scene's frames were made besides the scene description:
// the render settings that change the images, the models' hash (a model file may change under the
// same name) and the program.
std::string RenderSettingsJson(const RenderSceneOptions& options, const std::string& models_hash) {
  return nlohmann::ordered_json{
      {"samples_per_pixel", options.samples_per_pixel},
      {"area_light_rays", options.area_light_rays},
      {"adaptive", options.adaptive},
      {"adaptive_threshold", options.adaptive_threshold},
      {"shadow_rays", options.refracted_shadow_rays ? "refracted" : "straight"},
      {"models", models_hash},
      {"program", internal::StageCodeHash(internal::Stage::kRender)}}
      .dump();
}

// The hash of the PLY files the dataset at `root` holds for `models` (WriteModels wrote them).
std::string ModelsHash(const std::filesystem::path& root,
                       const std::vector<datasets::ObjectModel>& models) {
  internal::Hasher h;
  for (const datasets::ObjectModel& m : models) {
    h.Add(std::to_string(m.id))
        .Add(datasets::ReadFileToString(root / "models" / datasets::ModelFileName(m.id)));
  }
  return h.Hex();
}

// The contact sheets of a scene: preview/SCENE_IM.png, preview/train_SCENE_IM.png for training
// views.
std::string PreviewPrefix(const std::string& split, int scene_id) {
  return (split == "test" ? "" : split + "_") + datasets::FormatId(scene_id) + "_";
}

// Two JSON objects with the same content (key order and the top-level keys `ignored` aside);
// unreadable ones are never the same.
bool SameJson(const std::string& a, const std::string& b, const char* ignored = nullptr) {
  try {
    nlohmann::json x = nlohmann::json::parse(a), y = nlohmann::json::parse(b);
    if (ignored != nullptr && x.is_object() && y.is_object()) {
      x.erase(ignored);
      y.erase(ignored);
    }
    return x == y;
  } catch (const nlohmann::json::exception&) {
    return false;
  }
}

// The frames of a scene folder a render may keep: those listed in its scene_camera.json and
// scene_gt.json (a frame is listed only once all its images are written) when its scene_meta.json
// has the same scene description and render settings and every listed frame is one of the
// `frames` wanted. Empty (after removing the folder and its previews) when anything differs; the
// reason goes to `why`.
std::vector<int> KeptFrames(const std::filesystem::path& root, const std::string& split,
                            int scene_id, int frames, const std::string& description_json,
                            const std::string& render_json, std::string* why) {
  namespace fs = std::filesystem;
  const fs::path dir = root / split / datasets::FormatId(scene_id);
  if (!fs::exists(dir)) return {};
  std::vector<int> kept;
  try {
    const datasets::SceneMeta meta = datasets::ReadSceneMeta(dir / "scene_meta.json");
    // The frame count aside: frame f is the same image whatever the count.
    if (!SameJson(meta.scene_description_json, description_json, "frames")) {
      *why = "its frames are of another scene description (scene file, --seed or defaults)";
    } else if (!SameJson(meta.render_json, render_json)) {
      *why =
          "its frames were made with other render settings (--spp, --area-light-rays), models or "
          "program";
    } else {
      const datasets::CameraIntrinsics k = datasets::ReadBopCamera(root / "camera.json").intrinsics;
      const datasets::SceneCamera cameras =
          datasets::ReadSceneCamera(dir / "scene_camera.json", k.width, k.height);
      const datasets::SceneGt gt = datasets::ReadSceneGt(dir / "scene_gt.json");
      for (const auto& [im_id, entry] : cameras) {
        if (!gt.count(im_id)) continue;
        if (im_id >= frames) {
          *why = "it holds frames beyond the " + std::to_string(frames) + " asked for";
          kept.clear();
          break;
        }
        kept.push_back(im_id);
      }
    }
  } catch (const Error& e) {
    *why = std::string("its files cannot be read (") + e.what() + ")";
  }
  if (why->empty()) return kept;
  fs::remove_all(dir);
  const fs::path preview = root / "preview";
  if (fs::exists(preview)) {
    const std::string prefix = PreviewPrefix(split, scene_id);
    for (const fs::directory_entry& e : fs::directory_iterator(preview)) {
      if (e.path().filename().string().rfind(prefix, 0) == 0) fs::remove(e.path());
    }
  }
  return {};
}

// "640x480, fx 580, fy 580, cx 319.5, cy 239.5, depth_scale 0.1 mm" for error messages.
std::string CameraText(const datasets::BopCamera& camera) {
  const datasets::CameraIntrinsics& k = camera.intrinsics;
  std::ostringstream text;
  text << k.width << "x" << k.height << ", fx " << k.fx << ", fy " << k.fy << ", cx " << k.cx
       << ", cy " << k.cy << ", depth_scale " << camera.depth_scale << " mm";
  return text.str();
}

// "3 objects", "3-6 objects" (random counts), for messages.
std::string InstancesText(const sim::SceneDescription& description) {
  const sim::CountRange n = description.InstanceCount();
  return (n.min == n.max ? std::to_string(n.min)
                         : std::to_string(n.min) + "-" + std::to_string(n.max)) +
         " objects";
}

}  // namespace

std::vector<datasets::ObjectModel> SceneModels(const std::vector<std::string>& names,
                                               const std::vector<datasets::ObjectModel>* user) {
  std::vector<datasets::ObjectModel> models;
  for (const std::string& name : names) {
    const bool seen = std::any_of(models.begin(), models.end(),
                                  [&](const datasets::ObjectModel& m) { return m.name == name; });
    if (seen) continue;
    const auto it =
        user == nullptr
            ? models.end()
            : std::find_if(user->begin(), user->end(),
                           [&](const datasets::ObjectModel& m) { return m.name == name; });
    models.push_back(user != nullptr && it != user->end() ? *it
                                                          : datasets::MakeLibraryObject(name));
    if (models.back().mesh.faces.empty()) {
      throw Error("objects: " + name,
                  "the model has no faces (a point cloud): it cannot be rendered; give a mesh");
    }
  }
  std::sort(
      models.begin(), models.end(),
      [](const datasets::ObjectModel& a, const datasets::ObjectModel& b) { return a.id < b.id; });
  return models;
}

double DepthScaleFor(double z_max_m) { return z_max_m * 1e4 < 65000.0 ? 0.1 : 1.0; }

datasets::BopCamera DatasetCameraOf(const sim::SceneDescription& description) {
  datasets::BopCamera camera;
  camera.intrinsics = description.sensor.camera;
  camera.depth_scale = DepthScaleFor(description.sensor.depth.z_max);
  return camera;
}

std::string ResolvedSceneJson(const sim::SceneDescription& description,
                              const std::vector<datasets::ObjectModel>* user_models) {
  const std::vector<datasets::ObjectModel> models =
      SceneModels(description.ModelNames(), user_models);
  const sim::SceneSampler sampler(models, description);
  return SceneDescriptionToJson(description, sampler.Sample(0));
}

int RenderSceneFrames(const sim::SceneDescription& description, const std::filesystem::path& root,
                      const RenderSceneOptions& options, std::ostream& progress) {
  if (options.scene_id < 0) throw Error("--scene-id", "must be >= 0");
  const std::vector<datasets::ObjectModel> models =
      SceneModels(description.ModelNames(), options.user_models);
  const sim::SceneSampler sampler(models, description);
  const sim::Scene first = sampler.Sample(0);
  // The renderer draws the props too (props.h); the dataset's models stay the objects'.
  std::vector<datasets::ObjectModel> drawn = models;
  drawn.insert(drawn.end(), sampler.prop_models().begin(), sampler.prop_models().end());
  sim::RenderOptions render_options;
  render_options.threads = options.threads;
  render_options.samples_per_pixel = options.samples_per_pixel;
  render_options.rgb.primary_area_light_samples = options.area_light_rays;
  render_options.rgb.adaptive = options.adaptive;
  render_options.rgb.adaptive_threshold = options.adaptive_threshold;
  render_options.rgb.refracted_shadow_rays = options.refracted_shadow_rays;
  const sim::Renderer renderer(drawn, render_options);

  datasets::DatasetWriter writer(root, DatasetCameraOf(description), options.split);
  datasets::SceneMeta meta;
  meta.sensor = description.sensor.name;
  for (const datasets::ObjectModel& m : models) meta.material_classes[m.id] = m.material_class;
  meta.scene_description_json = SceneDescriptionToJson(description, first);
  meta.factors = options.factors;
  meta.render_json = RenderSettingsJson(options, ModelsHash(root, models));
  if (description.camera_path.HasRoles()) {
    for (int f = 0; f < description.frames; ++f)
      meta.image_roles[f] = description.camera_path.RoleOf(f);
  }
  writer.SetSceneMeta(options.scene_id, meta);
  const std::filesystem::path preview_dir = root / "preview";
  if (options.preview) std::filesystem::create_directories(preview_dir);

  std::vector<int> frames = options.frames;
  if (frames.empty()) {
    for (int f = 0; f < description.frames; ++f) frames.push_back(f);
  }
  ProgressBar bar(progress, options.progress_label.empty() ? "render" : options.progress_label,
                  static_cast<int>(frames.size()), options.progress);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const int f = frames[i];
    const sim::Scene scene = f == 0 ? first : sampler.Sample(f);
    sim::RenderedFrame frame = renderer.Render(scene, options.scene_id, f, description.seed);
    // The recorded poses with the scene's ground-truth bias (the images show the true ones).
    for (std::size_t k = 0; k < frame.ground_truth.instances.size(); ++k) {
      datasets::GtInstance& inst = frame.ground_truth.instances[k];
      inst.cam_from_obj =
          inst.cam_from_obj * sim::GroundTruthBiasOf(description, f, static_cast<int>(k));
    }
    // Props are not annotated (a real frame's furniture is not): their instances go.
    std::erase_if(frame.ground_truth.instances,
                  [](const datasets::GtInstance& inst) { return sim::IsProp(inst.obj_id); });
    writer.AddFrame(frame.observation, frame.ground_truth);
    if (options.preview) {
      const std::filesystem::path path =
          preview_dir /
          (PreviewPrefix(options.split, options.scene_id) + datasets::FormatId(f) + ".png");
      datasets::WriteImageAtomically(path, ContactSheet(frame));
    }
    bar.Update(static_cast<int>(i) + 1);
  }
  return static_cast<int>(frames.size());
}

namespace {

// Renders the frames of one scene folder that are not there yet (resume, see KeptFrames) and
// says what it did.
void RenderOneScene(const sim::SceneDescription& description, const std::string& what,
                    RenderSceneOptions options, const std::filesystem::path& root,
                    std::ostream& out, std::ostream& progress) {
  // The hash of this scene's models, as RenderSceneFrames records it.
  const std::string models_hash =
      ModelsHash(root, SceneModels(description.ModelNames(), options.user_models));
  const std::filesystem::path scene_dir =
      root / options.split / datasets::FormatId(options.scene_id);
  std::string why;
  const std::vector<int> kept =
      KeptFrames(root, options.split, options.scene_id, description.frames,
                 ResolvedSceneJson(description, options.user_models),
                 RenderSettingsJson(options, models_hash), &why);
  if (!why.empty()) {
    out << scene_dir.string() << ": " << why << "; rendering all " << description.frames
        << " frames afresh\n";
  }
  options.frames.clear();
  for (int f = 0; f < description.frames; ++f) {
    if (!std::binary_search(kept.begin(), kept.end(), f)) options.frames.push_back(f);
  }
  const auto start = std::chrono::steady_clock::now();
  if (!options.frames.empty()) RenderSceneFrames(description, root, options, progress);
  out << "rendered " << options.frames.size() << " frames of " << what << " ("
      << description.sensor.name << ", " << InstancesText(description) << ") to "
      << scene_dir.string() << " in "
      << FormatDuration(
             std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  if (!kept.empty()) {
    out << " (resumed: " << kept.size() << " of " << description.frames
        << " frames were there already)";
  }
  out << "\n";
}

int RenderSceneFile(const RenderCommandOptions& options, std::ostream& out,
                    std::ostream& progress) {
  namespace fs = std::filesystem;
  const SceneFile scene_file = LoadScene(options.scene_file);
  sim::SceneDescription description = scene_file.description;
  if (options.frames < 0)
    throw Error("--frames", "must be >= 0 (got " + std::to_string(options.frames) + ")");
  if (options.frames > 0) {
    const int length = description.camera_path.Length();
    if (length > 0 && options.frames > length) {
      throw Error("--frames", "the scene's camera path has " + std::to_string(length) +
                                  " images (got " + std::to_string(options.frames) + ")");
    }
    description.frames = options.frames;
  }
  if (options.seed) description.seed = *options.seed;
  if (options.scene.scene_id < 0) throw Error("--scene-id", "must be >= 0");
  // Everything that could fail is checked before a file is touched (the resume below may remove
  // a scene folder).
  if (options.scene.threads < 0)
    throw Error("--jobs", "must be >= 0 (got " + std::to_string(options.scene.threads) + ")");
  if (options.scene.samples_per_pixel < 1) {
    throw Error("--spp",
                "must be >= 1 (got " + std::to_string(options.scene.samples_per_pixel) + ")");
  }
  if (options.scene.area_light_rays < 0) {
    throw Error("--area-light-rays",
                "must be >= 0 (got " + std::to_string(options.scene.area_light_rays) + ")");
  }
  if (!(options.scene.adaptive_threshold >= 0.0 && options.scene.adaptive_threshold <= 255.0)) {
    throw Error("--adaptive-threshold", "must lie in [0, 255] levels (got " +
                                            std::to_string(options.scene.adaptive_threshold) + ")");
  }
  const fs::path camera_path = options.out / "camera.json";
  if (fs::exists(camera_path)) {
    const datasets::BopCamera have = datasets::ReadBopCamera(camera_path);
    const datasets::BopCamera want = DatasetCameraOf(description);
    if (!(have.intrinsics == want.intrinsics) || have.depth_scale != want.depth_scale) {
      throw Error(camera_path.string(),
                  "holds the camera " + CameraText(have) + ", the scene's sensor (" +
                      description.sensor.name + ") is " + CameraText(want) +
                      "; a dataset has one camera: render into another folder (nothing "
                      "was changed)");
    }
  }

  // A dataset may gather several scenes (--scene-id): its models folder is the union of theirs.
  const std::vector<datasets::ObjectModel> models =
      SceneModels(description.ModelNames(), &scene_file.models);
  std::vector<datasets::ObjectModel> all_models = models;
  if (std::filesystem::exists(options.out / "models" / "models_info.json")) {
    for (datasets::ObjectModel& m : datasets::LoadBopModels(options.out)) {
      const bool have = std::any_of(models.begin(), models.end(),
                                    [&](const datasets::ObjectModel& n) { return n.id == m.id; });
      if (!have) all_models.push_back(std::move(m));
    }
    std::sort(
        all_models.begin(), all_models.end(),
        [](const datasets::ObjectModel& a, const datasets::ObjectModel& b) { return a.id < b.id; });
  }
  datasets::WriteModels(options.out, all_models);
  // The targets file lists what is on disk: gone while frames are added, written after.
  datasets::RemoveTestTargets(options.out);
  RenderSceneOptions scene_options = options.scene;
  scene_options.user_models = &scene_file.models;
  RenderOneScene(description, options.scene_file.string(), scene_options, options.out, out,
                 progress);
  if (description.train) {
    // The training views: one train scene per model, scene_id = obj_id.
    for (const datasets::ObjectModel& m : models) {
      RenderSceneOptions train_options = scene_options;
      train_options.split = "train";
      train_options.scene_id = m.id;
      train_options.progress_label = "render train " + m.name;
      RenderOneScene(sim::TrainingSceneOf(description, m.name),
                     options.scene_file.string() + " (training views of " + m.name + ")",
                     train_options, options.out, out, progress);
    }
  }
  datasets::WriteTestTargetsOfSplit(options.out);
  return 0;
}

}  // namespace

int RenderCommand(const RenderCommandOptions& options, std::ostream& out, std::ostream& progress) {
  try {
    return RenderSceneFile(options, out, progress);
  } catch (const Error& e) {
    // The sampler's and the models' errors ("placement: could not place ...", "objects: NAME:
    // ...") name no file.
    if (e.where() != "placement" && e.where().rfind("objects: ", 0) != 0) throw;
    throw Error(options.scene_file.string() + ": " + e.where(), e.message());
  }
}

}  // namespace glassbench::scenarios
