// `glassbench estimate`: a variant of the pose engine over every image of a BOP dataset -> a BOP
// results file, its stage-time side file and optional overlays.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <mutex>
#include <optional>
#include <ostream>
#include <set>
#include <string>
#include <vector>

#include <tbb/global_control.h>
#include <opencv2/imgproc.hpp>

#include "glassbench/datasets/atomic_file.h"
#include "glassbench/datasets/bop_dataset.h"
#include "glassbench/datasets/bop_format.h"
#include "glassbench/datasets/bop_results.h"
#include "glassbench/datasets/detections.h"
#include "glassbench/datasets/error.h"
#include "glassbench/datasets/ground_truth.h"
#include "glassbench/datasets/parallel.h"
#include "glassbench/engine/registry.h"
#include "glassbench/scenarios/commands.h"
#include "glassbench/scenarios/progress.h"

namespace glassbench::scenarios {
namespace {

namespace fs = std::filesystem;

// The models --models names (library names or obj ids), or all of the dataset's.
std::vector<datasets::ObjectModel> SelectModels(const datasets::BopDataset& dataset,
                                                const std::vector<std::string>& wanted) {
  std::vector<datasets::ObjectModel> all = dataset.LoadModels();
  if (all.empty()) {
    // A dataset of background scenes only (`objects: []`) has a models folder listing none.
    throw Error(dataset.root().string(),
                fs::exists(dataset.root() / "models" / "models_info.json")
                    ? "the dataset has no models (models/models_info.json lists none: a dataset "
                      "of background scenes only): nothing to look for"
                    : "the dataset has no models/ folder");
  }
  if (wanted.empty()) return all;
  std::vector<datasets::ObjectModel> chosen;
  std::set<int> ids;
  for (const std::string& w : wanted) {
    const auto it = std::find_if(all.begin(), all.end(), [&](const datasets::ObjectModel& m) {
      return m.name == w || std::to_string(m.id) == w;
    });
    if (it == all.end()) {
      std::string known;
      for (const auto& m : all) known += (known.empty() ? "" : ", ") + m.name;
      throw Error("--models", "no model '" + w + "' in the dataset (known: " + known + ")");
    }
    if (ids.insert(it->id).second) chosen.push_back(*it);
  }
  return chosen;
}

// The oracle inputs a variant reads, from the image's ground truth (only oracle variants get any;
// `annotated` is made for them only).
engine::OracleInputs LoadOracleInputs(const std::optional<datasets::AnnotatedDataset>& annotated,
                                      int scene_id, int im_id, const std::set<int>& obj_ids,
                                      const engine::OracleNeeds& needs) {
  engine::OracleInputs oracle;
  if (!needs.Any()) return oracle;
  GB_CHECK(annotated.has_value());
  const datasets::BopDataset& dataset = annotated->dataset();
  oracle.provided = true;
  datasets::GroundTruthLoadOptions load;
  load.masks = needs.masks;
  load.extras = needs.normals || needs.ideal_depth;
  const datasets::GroundTruth gt = datasets::LoadGroundTruth(*annotated, scene_id, im_id, load);
  const std::string image = "scene " + std::to_string(scene_id) + " image " + std::to_string(im_id);
  if (needs.masks) {
    for (const datasets::GtInstance& inst : gt.instances) {
      if (!obj_ids.count(inst.obj_id)) continue;
      if (inst.mask_visib.empty()) {
        throw Error(dataset.root().string(), "the oracle masks need mask_visib/ of " + image);
      }
      oracle.instances.push_back({inst.obj_id, inst.mask_visib});
    }
  }
  if (needs.normals) {
    if (gt.normals.empty()) throw Error(dataset.root().string(), "no normals/ for " + image);
    oracle.normals = gt.normals;
  }
  if (needs.ideal_depth) {
    if (gt.depth_ideal.empty()) throw Error(dataset.root().string(), "no depth_gt/ for " + image);
    oracle.depth_ideal = gt.depth_ideal;
  }
  return oracle;
}

// The training views of the dataset's train split: every annotated instance of the models in
// every image that has image files (its observation, pose and visible mask).
std::vector<engine::TrainingView> LoadTrainingViews(const datasets::BopDataset& test,
                                                    const std::set<int>& obj_ids) {
  const fs::path root = test.root();
  if (!fs::is_directory(root / "train")) {
    throw Error((root / "train").string(),
                "missing: the method learns from training views (a train split)");
  }
  const datasets::AnnotatedDataset annotated_train =
      datasets::AnnotatedDataset::Open(root, "train");
  const datasets::BopDataset& train = annotated_train.dataset();
  std::vector<engine::TrainingView> views;
  for (const auto& [scene_id, scene] : train.scenes()) {
    for (int im_id : scene.image_ids) {
      if (!train.HasImageFiles(scene_id, im_id)) continue;
      const datasets::Observation obs = train.LoadObservation(scene_id, im_id);
      datasets::GroundTruthLoadOptions load;
      load.extras = false;
      for (const datasets::GtInstance& inst :
           datasets::LoadGroundTruth(annotated_train, scene_id, im_id, load).instances) {
        if (obj_ids.count(inst.obj_id))
          views.push_back({obs, inst.obj_id, inst.cam_from_obj, inst.mask_visib});
      }
    }
  }
  if (views.empty()) throw Error((root / "train").string(), "holds no view of the models");
  return views;
}

}  // namespace

cv::Mat DrawEstimationOverlay(const datasets::Observation& obs,
                              const engine::EstimationResult& result) {
  cv::Mat canvas = obs.rgb.empty() ? cv::Mat(obs.intrinsics.height, obs.intrinsics.width, CV_8UC3,
                                             cv::Scalar(0, 0, 0))
                                   : obs.rgb.clone();
  for (const engine::DebugPrimitive& p : result.debug) {
    switch (p.kind) {
      case engine::DebugPrimitive::Kind::kContour: {
        if (p.points.empty()) break;
        std::vector<std::vector<cv::Point>> contours(1);
        for (const cv::Point2f& q : p.points) contours[0].emplace_back(cvRound(q.x), cvRound(q.y));
        cv::drawContours(canvas, contours, 0, p.colour, p.thickness, cv::LINE_AA);
        break;
      }
      case engine::DebugPrimitive::Kind::kPoints:
        for (const cv::Point2f& q : p.points) {
          cv::circle(canvas, q, p.thickness, p.colour, cv::FILLED, cv::LINE_AA);
        }
        break;
      case engine::DebugPrimitive::Kind::kText:
        if (p.points.empty()) break;
        cv::putText(canvas, p.text, p.points.front(), cv::FONT_HERSHEY_SIMPLEX, 0.4, p.colour,
                    p.thickness, cv::LINE_AA);
        break;
    }
  }
  return canvas;
}

int ListVariantsCommand(std::ostream& out) {
  for (const engine::VariantInfo& v : engine::Registry::Default().ListVariants()) {
    out << v.name << "\t" << v.description << "\n";
  }
  return 0;
}

int ListOptionsCommand(const std::string& method, std::ostream& out) {
  const engine::Registry& registry = engine::Registry::Default();
  std::vector<engine::MethodInfo> methods;
  if (method.empty()) {
    methods = registry.ListMethods();
  } else {
    methods.push_back(registry.Method(method).info);
  }
  for (const engine::MethodInfo& m : methods) {
    const engine::MethodEntry& entry = registry.Method(m.name);
    out << m.name << (m.paper.empty() ? "" : " (" + m.paper + ")") << ": " << m.description
        << "\n  reads:";
    if (m.needs.rgb) out << " rgb";
    if (m.needs.depth) out << " depth";
    if (m.needs.ir) out << " ir";
    if (m.needs.sequence) out << " sequence";
    if (m.needs.training_views) out << " training-views";
    out << "\n";
    for (const engine::OptionSpec& o : entry.options) {
      out << "  " << m.name << "." << o.name << "\t" << engine::ToString(o.type);
      if (o.type == engine::OptionType::kInt || o.type == engine::OptionType::kDouble) {
        out << " ["
            << engine::OptionValueText(o.type == engine::OptionType::kInt
                                           ? engine::OptionValue(static_cast<std::int64_t>(o.min))
                                           : engine::OptionValue(o.min))
            << ", "
            << engine::OptionValueText(o.type == engine::OptionType::kInt
                                           ? engine::OptionValue(static_cast<std::int64_t>(o.max))
                                           : engine::OptionValue(o.max))
            << "]";
      }
      out << "\tdefault " << engine::OptionValueText(o.default_value) << "\t" << o.help << "\n";
    }
    for (const engine::VariantSpec& v : entry.variants) {
      if (v.row.empty()) continue;
      out << "  variant " << m.name << "/" << v.row << ":";
      for (const auto& [name, value] : v.set)
        out << " " << name << "=" << engine::OptionValueText(value);
      if (v.oracle.Any()) out << " (oracle)";
      out << "\n";
    }
  }
  return 0;
}

void EstimateImages(const datasets::BopDataset& dataset,
                    const std::vector<std::pair<int, int>>& images,
                    const EstimateImagesOptions& options, std::ostream& progress,
                    const std::function<void(std::vector<ImageEstimates>)>& on_batch) {
  if (options.threads < 0) {
    throw Error("--jobs", "must be >= 0 (got " + std::to_string(options.threads) + ")");
  }
  const engine::Registry& registry = engine::Registry::Default();
  const engine::VariantInfo variant = registry.Variant(options.variant);
  // The images the method reads must be there: one missing is a broken dataset or a scene whose
  // sensor lacks it (a depth-only sensor has no rgb/); say which file and scene before estimating
  // anything (`glassbench estimate` and the suite's estimate stage alike).
  for (const auto& [scene_id, im_id] : images) {
    const bool rgb = !dataset.RgbFile(scene_id, im_id).empty() || !variant.needs.rgb;
    const bool depth = !dataset.DepthFile(scene_id, im_id).empty() || !variant.needs.depth;
    if (!rgb || !depth) {
      const std::string name = datasets::FormatId(im_id) + ".png";
      throw Error((dataset.scene(scene_id).dir / (rgb ? "depth" : "rgb") / name).string(),
                  "missing (image " + std::to_string(im_id) + " of scene " +
                      std::to_string(scene_id) + " has no " + (rgb ? "depth" : "RGB") + " image; " +
                      options.variant + " reads it)");
    }
  }
  const engine::MethodOptions method_options =
      options.options.method().empty() ? registry.DefaultOptions(options.variant) : options.options;
  std::unique_ptr<engine::PoseEstimator> estimator =
      registry.Create(options.variant, method_options);
  std::vector<datasets::ObjectModel> models = SelectModels(dataset, options.models);
  if (!options.models_root.empty()) {
    // The same objects, trained from another models folder (a capture): nothing of the exact
    // meshes reaches the estimator.
    const fs::path info = options.models_root / "models" / "models_info.json";
    if (!fs::exists(info)) throw Error(info.string(), "missing (the models to train on)");
    const datasets::ModelsInfo infos = datasets::ReadModelsInfo(info);
    std::vector<datasets::ObjectModel> replaced;
    for (const datasets::ObjectModel& m : models) {
      const auto it = infos.find(m.id);
      if (it == infos.end()) {
        throw Error(info.string(), "has no object " + std::to_string(m.id) + " (" + m.name +
                                       ", a model of the dataset)");
      }
      replaced.push_back(datasets::LoadBopModel(options.models_root, m.id, it->second));
    }
    models = std::move(replaced);
  }
  std::set<int> obj_ids;
  for (const auto& m : models) obj_ids.insert(m.id);
  if (images.empty()) return;
  std::vector<engine::TrainingView> views;
  if (variant.needs.training_views) views = LoadTrainingViews(dataset, obj_ids);
  // The ground truth of the images, for an oracle variant only (a copy of the dataset's description
  // with its annotations; a method never gets more of it than its OracleInputs).
  std::optional<datasets::AnnotatedDataset> annotated;
  if (variant.oracle.Any()) annotated.emplace(dataset);

  // One training per distinct camera (BOP scenes may differ in intrinsics); the estimator is
  // trained on the first image's camera and trained again only when another camera comes up, so
  // images are grouped by camera.
  std::vector<datasets::CameraIntrinsics> cameras(images.size());
  for (std::size_t i = 0; i < images.size(); ++i) {
    cameras[i] = dataset.scene(images[i].first).camera.at(images[i].second).intrinsics;
  }
  const fs::path overlay_dir = options.overlays;
  if (!overlay_dir.empty()) fs::create_directories(overlay_dir);

  std::unique_ptr<tbb::global_control> limit;
  if (options.threads > 0) {
    limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                  static_cast<std::size_t>(options.threads));
  }
  ProgressBar bar(
      progress,
      options.progress_label.empty() ? "estimate " + options.variant : options.progress_label,
      static_cast<int>(images.size()), options.progress, "images");
  std::mutex progress_mutex;
  int done = 0;
  // The outcome of one image from its result (time_s: the wall seconds of the image; a sequence's
  // time is shared out evenly over its views).
  auto outcome = [&](const datasets::Observation& obs, const engine::EstimationResult& result,
                     double seconds) {
    ImageEstimates o;
    o.scene_id = obs.scene_id;
    o.im_id = obs.im_id;
    o.seconds = seconds;
    o.estimates = result.estimates;
    for (datasets::Estimate& est : o.estimates) {
      est.time_s = o.seconds;
      // A method's broken output is an error naming it, never a journal line that cannot be read.
      if (!std::isfinite(est.score) || !est.cam_from_obj.rotation.allFinite() ||
          !est.cam_from_obj.translation.allFinite() || est.obj_id <= 0) {
        throw Error(options.variant + ": scene " + std::to_string(obs.scene_id) + " image " +
                        std::to_string(obs.im_id),
                    "returned an estimate with a non-finite score or pose, or obj_id <= 0 (a bug "
                    "of the method)");
      }
    }
    o.detections = result.detections;
    for (datasets::Detection& d : o.detections) {
      d.scene_id = obs.scene_id;
      d.im_id = obs.im_id;
    }
    o.stage_times = result.stage_times;
    if (!overlay_dir.empty()) {
      datasets::WriteImageAtomically(overlay_dir / (datasets::FormatId(obs.scene_id) + "_" +
                                                    datasets::FormatId(obs.im_id) + ".png"),
                                     DrawEstimationOverlay(obs, result));
    }
    return o;
  };
  auto seconds_since = [](std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  std::size_t begin = 0;
  const std::size_t batch =
      options.batch > 0 ? static_cast<std::size_t>(options.batch) : images.size();
  while (begin < images.size()) {
    std::size_t group_end = begin + 1;
    while (group_end < images.size() && cameras[group_end] == cameras[begin]) ++group_end;
    estimator->Train({models, cameras[begin], views});
    if (variant.needs.sequence) {
      // Whole scenes: the views of one scene in the given (im_id) order, one call each.
      for (std::size_t b = begin; b < group_end;) {
        std::size_t e = b + 1;
        while (e < group_end && images[e].first == images[b].first) ++e;
        std::vector<datasets::Observation> obs;
        std::vector<engine::OracleInputs> oracle;
        for (std::size_t i = b; i < e; ++i) {
          obs.push_back(dataset.LoadObservation(images[i].first, images[i].second));
          oracle.push_back(LoadOracleInputs(annotated, images[i].first, images[i].second, obj_ids,
                                            variant.oracle));
        }
        const auto start = std::chrono::steady_clock::now();
        const std::vector<engine::EstimationResult> results =
            estimator->EstimateSequence(obs, oracle);
        const double seconds = seconds_since(start) / static_cast<double>(obs.size());
        if (results.size() != obs.size()) {
          throw Error(options.variant, "returned " + std::to_string(results.size()) +
                                           " results for a sequence of " +
                                           std::to_string(obs.size()) + " views");
        }
        std::vector<ImageEstimates> outcomes;
        for (std::size_t i = 0; i < obs.size(); ++i) {
          outcomes.push_back(outcome(obs[i], results[i], seconds));
        }
        done += static_cast<int>(obs.size());
        bar.Update(done);
        on_batch(std::move(outcomes));
        b = e;
      }
      begin = group_end;
      continue;
    }
    for (std::size_t b = begin; b < group_end; b += batch) {
      const std::size_t e = std::min(group_end, b + batch);
      std::vector<ImageEstimates> outcomes(e - b);
      datasets::ParallelFor(b, e, [&](std::size_t i) {
        const auto [scene_id, im_id] = images[i];
        const datasets::Observation obs = dataset.LoadObservation(scene_id, im_id);
        const engine::OracleInputs oracle =
            LoadOracleInputs(annotated, scene_id, im_id, obj_ids, variant.oracle);
        const auto start = std::chrono::steady_clock::now();
        const engine::EstimationResult result = estimator->Estimate(obs, oracle);
        outcomes[i - b] = outcome(obs, result, seconds_since(start));
        const std::lock_guard<std::mutex> lock(progress_mutex);
        bar.Update(++done);
      });
      on_batch(std::move(outcomes));
    }
    begin = group_end;
  }
}

void WriteResultsFiles(const std::filesystem::path& results,
                       const std::vector<ImageEstimates>& images) {
  std::vector<datasets::Estimate> estimates;
  std::vector<datasets::StageTime> stages;
  for (const ImageEstimates& o : images) {
    estimates.insert(estimates.end(), o.estimates.begin(), o.estimates.end());
    for (const datasets::StageTime& t : o.stage_times)
      stages.push_back({o.scene_id, o.im_id, t.stage, t.seconds});
  }
  datasets::WriteBopResults(results, estimates);
  // The detections side file only for methods that report pose-free findings; a stale one goes.
  std::vector<datasets::Detection> detections;
  for (const ImageEstimates& o : images)
    detections.insert(detections.end(), o.detections.begin(), o.detections.end());
  if (detections.empty()) {
    fs::remove(SideFileOf(results, "detections"));
  } else {
    datasets::WriteDetections(SideFileOf(results, "detections"), detections);
  }
  datasets::WriteStageTimes(SideFileOf(results, "stages"), stages);
}

int EstimateCommand(const EstimateCommandOptions& options, std::ostream& out,
                    std::ostream& progress) {
  if (options.out.empty()) throw Error("--out", "a results CSV path is required");
  const datasets::BopDataset dataset = datasets::BopDataset::Open(options.dataset, options.split);
  std::vector<std::pair<int, int>> images;
  for (const auto& [scene_id, scene] : dataset.scenes()) {
    for (int im_id : scene.image_ids) {
      if (dataset.HasImageFiles(scene_id, im_id)) images.emplace_back(scene_id, im_id);
    }
  }
  if (images.empty()) throw Error(options.dataset.string(), "no images with image files");
  EstimateImagesOptions run;
  run.variant = options.variant;
  run.options = engine::Registry::Default().DefaultOptions(options.variant);
  if (options.every_model) {
    if (!run.options.Has("report_every_model")) {
      throw Error("--every-model", run.options.method() + " has no report_every_model option");
    }
    run.options.Set("report_every_model", true);
  }
  for (const std::string& assignment : options.set) {
    const std::size_t eq = assignment.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw Error("--set", "expected NAME=VALUE (got \"" + assignment + "\")");
    }
    run.options.SetFromText(assignment.substr(0, eq), assignment.substr(eq + 1));
  }
  run.models = options.models;
  run.models_root = options.models_root;
  run.threads = options.threads;
  run.overlays = options.overlays;
  run.progress = options.progress;
  const auto start = std::chrono::steady_clock::now();
  std::vector<ImageEstimates> outcomes;
  EstimateImages(dataset, images, run, progress, [&](std::vector<ImageEstimates> batch) {
    for (ImageEstimates& o : batch) outcomes.push_back(std::move(o));
  });
  WriteResultsFiles(options.out, outcomes);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  double total = 0.0;
  int found_images = 0, estimates = 0;
  for (const ImageEstimates& o : outcomes) {
    total += o.seconds;
    found_images += o.estimates.empty() ? 0 : 1;
    estimates += static_cast<int>(o.estimates.size());
  }
  out << options.variant << ": " << estimates << " estimates in " << found_images << " of "
      << outcomes.size() << " images (" << (total / static_cast<double>(outcomes.size()))
      << " s per image, " << FormatDuration(wall) << " with training) -> " << options.out.string()
      << "\n";
  return 0;
}

}  // namespace glassbench::scenarios
