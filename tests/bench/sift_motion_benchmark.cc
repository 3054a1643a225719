// Cost of sift_motion (papers/001) on one trial of its suites: the smoke suite's scene
// (scenarios/suites/sift_motion/smoke.yaml: goblet, beaker, cup and the depth-less black mug on a
// painted table, RealSense D435 848x480), its 8 images (reference view, 4-image burst, 3 side
// views) rendered once at 2 samples per pixel, then the whole sequence estimated on 1 thread with
// every candidate classified and every transparent one located (the threshold set to 0, so that
// all candidates go through the reconstruction: the worst case). The spec's target is <= 3 s per
// trial. Per-stage seconds are counters (mean per trial), and BM_Reference times one full-frame
// GrabCut (2 iterations) and one full-frame SIFT on the reference image in the same run, the
// references the spec's estimates are made of.

#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <map>
#include <string>
#include <vector>

#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "glassbench/datasets/object_library.h"
#include "glassbench/engine/registry.h"
#include "glassbench/engine/segmentation.h"
#include "glassbench/scenarios/scene_yaml.h"
#include "glassbench/simulator/renderer.h"
#include "glassbench/simulator/sampler.h"

namespace {

namespace engine = glassbench::engine;
namespace sim = glassbench::sim;
using glassbench::datasets::ObjectModel;
using glassbench::datasets::Observation;

constexpr const char* kScene = R"(name: s1
objects: [goblet, beaker, cup, black_mug]
seed: 30011
table: {size: [2.0, 1.2], texture: painting, feature_size: 0.01}
background: {wall: true, distance: 0.6, width: 4.0, texture: painting}
lighting: {preset: office}
placement: {pose: upright, region: [[-0.4, -0.01], [0.4, 0.01]], min_gap: 0.05, yaw: random}
sensor: {preset: realsense_d435}
camera:
  segments:
    - {path: fixed, eye: [0, -0.4243, 0.4843], target: [0, 0, 0.06], role: reference}
    - {path: burst, frames: 4, eye: [0.01, -0.4243, 0.4843], target: [0.01, 0, 0.06], step: 0.01, axis: [1, 0, 0], role: detect}
    - path: views
      role: locate
      views:
        - {eye: [-0.1042, -0.5909, 0.08], target: [0, 0, 0.08]}
        - {eye: [0.0000, -0.6000, 0.08], target: [0, 0, 0.08]}
        - {eye: [0.1042, -0.5909, 0.08], target: [0, 0, 0.08]}
)";

struct Trial {
  std::vector<ObjectModel> models;
  std::vector<Observation> views;
};

const Trial& GetTrial() {
  static const Trial trial = [] {
    Trial t;
    const sim::SceneDescription d =
        glassbench::scenarios::ParseSceneYaml(kScene, "sift_motion_benchmark");
    for (const sim::ObjectEntry& entry : d.objects)
      t.models.push_back(glassbench::datasets::MakeLibraryObject(entry.names.front()));
    sim::RenderOptions render;
    render.samples_per_pixel = 2;
    const sim::Renderer renderer(t.models, render);
    const sim::SceneSampler sampler(t.models, d);
    for (int i = 0; i < d.camera_path.Length(); ++i) {
      Observation o = renderer.Render(sampler.Sample(i), 1, i, d.seed).observation;
      o.role = d.camera_path.RoleOf(i);
      t.views.push_back(std::move(o));
    }
    return t;
  }();
  return trial;
}

void BM_SiftMotionTrial(benchmark::State& state, const std::string& variant) {
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  const Trial& trial = GetTrial();
  const engine::Registry& registry = engine::Registry::Default();
  engine::MethodOptions options = registry.DefaultOptions(variant);
  options.Set("k_threshold_px4", 0.0);
  auto estimator = registry.Create(variant, options);
  estimator->Train({trial.models, trial.views.front().intrinsics, {}});
  const std::vector<engine::OracleInputs> oracle(trial.views.size());
  std::map<std::string, double> stages;
  int candidates = 0;
  for (auto _ : state) {
    const std::vector<engine::EstimationResult> results =
        estimator->EstimateSequence(trial.views, oracle);
    for (const engine::EstimationResult& r : results) {
      for (const auto& t : r.stage_times) stages[t.stage] += t.seconds;
      candidates += static_cast<int>(r.detections.size());
    }
    benchmark::DoNotOptimize(results);
  }
  const double n = static_cast<double>(state.iterations());
  for (const auto& [stage, seconds] : stages) state.counters["s_" + stage] = seconds / n;
  state.counters["candidates"] = candidates / n;
}

void BM_Reference(benchmark::State& state) {
  const Trial& trial = GetTrial();
  const Observation& ref = trial.views.front();
  cv::Mat grey;
  cv::cvtColor(ref.rgb, grey, cv::COLOR_BGR2GRAY);
  cv::Ptr<cv::SIFT> sift = cv::SIFT::create(0, 3, 0.04, 10, 1.6);
  for (auto _ : state) {
    if (state.range(0) == 0) {
      std::vector<cv::KeyPoint> kp;
      cv::Mat desc;
      sift->detectAndCompute(grey, cv::noArray(), kp, desc);
      benchmark::DoNotOptimize(kp);
    } else {
      cv::Mat mask(ref.rgb.size(), CV_8UC1, cv::Scalar(cv::GC_PR_BGD)), bgd, fgd;
      mask(cv::Rect(mask.cols / 3, mask.rows / 3, mask.cols / 3, mask.rows / 3))
          .setTo(cv::GC_PR_FGD);
      cv::theRNG().state = 1;
      cv::grabCut(ref.rgb, mask, cv::Rect(), bgd, fgd, 2, cv::GC_INIT_WITH_MASK);
      benchmark::DoNotOptimize(mask);
    }
  }
}

}  // namespace

BENCHMARK_CAPTURE(BM_SiftMotionTrial, full, std::string("sift_motion"))
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_SiftMotionTrial, rgb_only, std::string("sift_motion/rgb-only"))
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK(BM_Reference)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(3);

BENCHMARK_MAIN();
