// `glassbench estimate`: a variant of the pose engine over every image of a BOP dataset -> a BOP
// results file, its stage-time side file and optional overlays.

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <mutex>
#include <ostream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <opencv2/imgproc.hpp>

#include "glassbench/datasets/atomic_file.h"
#include "glassbench/datasets/bop_dataset.h"
#include "glassbench/datasets/bop_results.h"
#include "glassbench/datasets/error.h"
#include "glassbench/engine/variants.h"
#include "glassbench/scenarios/commands.h"
#include "glassbench/scenarios/progress.h"

namespace glassbench::scenarios {
namespace {

namespace fs = std::filesystem;

// The models --models names (library names or obj ids), or all of the dataset's.
std::vector<datasets::ObjectModel> SelectModels(const datasets::BopDataset& dataset,
                                                const std::vector<std::string>& wanted) {
  std::vector<datasets::ObjectModel> all = dataset.LoadModels();
  if (all.empty()) throw Error(dataset.root().string(), "the dataset has no models/ folder");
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

cv::Mat OracleMask(const datasets::BopDataset& dataset, int scene_id, int im_id,
                   const std::set<int>& obj_ids, cv::Size size) {
  datasets::GroundTruthLoadOptions load;
  load.extras = false;
  const datasets::GroundTruth gt = dataset.LoadGroundTruth(scene_id, im_id, load);
  cv::Mat mask = cv::Mat::zeros(size, CV_8UC1);
  for (const datasets::GtInstance& inst : gt.instances) {
    if (!obj_ids.count(inst.obj_id)) continue;
    if (inst.mask_visib.empty()) {
      throw Error(dataset.root().string(), "the oracle mask needs mask_visib/ of scene " +
                                               std::to_string(scene_id) + " image " +
                                               std::to_string(im_id));
    }
    mask |= inst.mask_visib;
  }
  return mask;
}

}  // namespace

cv::Mat DrawEstimationOverlay(const datasets::Observation& obs,
                              const engine::EstimationResult& result) {
  cv::Mat canvas = obs.rgb.empty() ? cv::Mat(obs.intrinsics.height, obs.intrinsics.width, CV_8UC3,
                                             cv::Scalar(0, 0, 0))
                                   : obs.rgb.clone();
  for (const engine::Detection& d : result.detections) {
    std::vector<std::vector<cv::Point>> contours = {d.segment_contour};
    cv::drawContours(canvas, contours, 0, cv::Scalar(0, 255, 255), 1, cv::LINE_AA);  // yellow
  }
  for (const engine::Detection& d : result.detections) {
    if (!d.recognised) continue;
    std::vector<std::vector<cv::Point>> contours = {d.fitted_contour};
    if (!d.fitted_contour.empty()) {
      cv::drawContours(canvas, contours, 0, cv::Scalar(0, 220, 0), 2, cv::LINE_AA);  // green
    }
    for (const cv::Point2f& p : d.surface_edge_points) {
      cv::circle(canvas, p, 1, cv::Scalar(0, 0, 255), cv::FILLED, cv::LINE_AA);  // red
    }
    if (!d.fitted_contour.empty()) {
      const cv::Rect box = cv::boundingRect(d.fitted_contour);
      std::ostringstream label;
      label << "obj " << d.obj_id << "  cost " << std::fixed;
      label.precision(2);
      label << d.cost;
      cv::putText(canvas, label.str(), cv::Point(box.x, std::max(12, box.y - 4)),
                  cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 220, 0), 1, cv::LINE_AA);
    }
  }
  return canvas;
}

std::string StageTimesCsv(const std::vector<StageTimeRow>& rows) {
  std::ostringstream csv;
  csv.precision(9);
  csv << "scene_id,im_id,stage,seconds\n";
  for (const StageTimeRow& r : rows) {
    csv << r.scene_id << "," << r.im_id << "," << r.stage << "," << r.seconds << "\n";
  }
  return csv.str();
}

int ListVariantsCommand(std::ostream& out) {
  for (const engine::VariantInfo& v : engine::ListVariants()) {
    out << v.name << "\t" << v.description << "\n";
  }
  return 0;
}

void EstimateImages(const datasets::BopDataset& dataset,
                    const std::vector<std::pair<int, int>>& images,
                    const EstimateImagesOptions& options, std::ostream& progress,
                    const std::function<void(std::vector<ImageEstimates>)>& on_batch) {
  if (options.threads < 0) {
    throw Error("--threads", "must be >= 0 (got " + std::to_string(options.threads) + ")");
  }
  std::unique_ptr<engine::PoseEstimator> estimator =
      engine::CreatePoseEstimator(options.variant, options.estimator);
  const std::vector<datasets::ObjectModel> models = SelectModels(dataset, options.models);
  std::set<int> obj_ids;
  for (const auto& m : models) obj_ids.insert(m.id);
  if (images.empty()) return;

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
  std::size_t begin = 0;
  const std::size_t batch =
      options.batch > 0 ? static_cast<std::size_t>(options.batch) : images.size();
  while (begin < images.size()) {
    std::size_t group_end = begin + 1;
    while (group_end < images.size() && cameras[group_end] == cameras[begin]) ++group_end;
    estimator->Train(models, cameras[begin]);
    for (std::size_t b = begin; b < group_end; b += batch) {
      const std::size_t e = std::min(group_end, b + batch);
      std::vector<ImageEstimates> outcomes(e - b);
      tbb::parallel_for(b, e, [&](std::size_t i) {
        const auto [scene_id, im_id] = images[i];
        const datasets::Observation obs = dataset.LoadObservation(scene_id, im_id);
        engine::OracleInputs oracle;
        if (estimator->UsesOracleMask()) {
          oracle.object_mask = OracleMask(dataset, scene_id, im_id, obj_ids, obs.rgb.size());
        }
        const auto start = std::chrono::steady_clock::now();
        const engine::EstimationResult result = estimator->Estimate(obs, oracle);
        ImageEstimates& o = outcomes[i - b];
        o.scene_id = scene_id;
        o.im_id = im_id;
        o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        o.estimates = result.estimates;
        for (datasets::Estimate& est : o.estimates) est.time_s = o.seconds;
        o.stage_times = result.stage_times;
        if (!overlay_dir.empty()) {
          datasets::WriteImageAtomically(overlay_dir / (datasets::FormatId(scene_id) + "_" +
                                                        datasets::FormatId(im_id) + ".png"),
                                         DrawEstimationOverlay(obs, result));
        }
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
  std::vector<StageTimeRow> stages;
  for (const ImageEstimates& o : images) {
    estimates.insert(estimates.end(), o.estimates.begin(), o.estimates.end());
    for (const engine::StageTime& t : o.stage_times)
      stages.push_back({o.scene_id, o.im_id, t.stage, t.seconds});
  }
  datasets::WriteBopResults(results, estimates);
  datasets::WriteFileAtomically(SideFileOf(results, "stages"), StageTimesCsv(stages));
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
  // An RGB-D estimator needs both images: one of the two missing is a broken dataset (say which
  // file before estimating anything).
  for (const auto& [scene_id, im_id] : images) {
    const bool rgb = !dataset.RgbFile(scene_id, im_id).empty();
    const bool depth = !dataset.DepthFile(scene_id, im_id).empty();
    if (!rgb || !depth) {
      const std::string name = datasets::FormatId(im_id) + ".png";
      throw Error((dataset.scene(scene_id).dir / (rgb ? "depth" : "rgb") / name).string(),
                  "missing (image " + std::to_string(im_id) + " of scene " +
                      std::to_string(scene_id) + " has its " + (rgb ? "RGB" : "depth") +
                      " image; the estimators need both)");
    }
  }
  EstimateImagesOptions run;
  run.variant = options.variant;
  run.estimator.lysenkov.report_every_model = options.every_model;
  run.models = options.models;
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
