// Cost of the lysenkov2012 pipeline (papers/000) on one simulated 640x480 Kinect v1 frame: a glass
// on a uniform table, as the pose-accuracy scenes (scenarios/scenes/lysenkov2012/). Per frame with
// one candidate model (the glass) and with the five of papers/000 Fig. 8 (bank, bottle, bucket,
// glass, wine_glass), on 1 and 2 threads (the models of a segment are fitted in parallel). For
// comparison, the authors' implementation takes 14-18 s to estimate two models on one frame
// (issue 5); the target is under 0.3 s per model per frame. Training is in training_benchmark.cc.
// BM_EstimateFrameCaptured: the same frame with the glass's captured model (simulator/
// captured_model.h: 2 mm voxels, 24 views; the scan's mesh with an open base, about 11 times the
// exact mesh's triangles, or the scan as a 1,080-point cloud, the realistic suites' setting)
// against the exact mesh in the same run: the cost a suite pays per model for its scans.

#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <string>
#include <vector>

#include "bench_frames.h"
#include "glassbench/datasets/object_library.h"
#include "glassbench/engine/registry.h"
#include "glassbench/simulator/captured_model.h"
#include "glassbench/simulator/scene.h"

namespace {

namespace engine = glassbench::engine;
using glassbench::datasets::ObjectModel;

std::vector<ObjectModel> Models(bool five) {
  std::vector<ObjectModel> models;
  const std::vector<std::string> names =
      five ? std::vector<std::string>{"bank", "bottle", "bucket", "glass", "wine_glass"}
           : std::vector<std::string>{"glass"};
  for (const std::string& name : names)
    models.push_back(glassbench::datasets::MakeLibraryObject(name));
  return models;
}

const glassbench::datasets::Observation& Frame() {
  static const glassbench::datasets::Observation observation =
      glassbench::bench::RenderKinectFrame("glass");
  return observation;
}

// Trains lysenkov2012 on `models` and estimates the frame once per iteration; the number of
// estimates of the last one.
std::size_t TrainAndEstimate(benchmark::State& state, const std::vector<ObjectModel>& models) {
  const std::unique_ptr<engine::PoseEstimator> estimator =
      engine::Registry::Default().Create("lysenkov2012");
  estimator->Train({models, Frame().intrinsics, {}});
  std::size_t found = 0;
  for (auto _ : state) {
    const engine::EstimationResult result = estimator->Estimate(Frame());
    found = result.estimates.size();
    benchmark::DoNotOptimize(found);
  }
  return found;
}

// range(0): threads; range(1): 1 or 5 candidate models.
void BM_EstimateFrame(benchmark::State& state) {
  const tbb::global_control threads(tbb::global_control::max_allowed_parallelism,
                                    static_cast<std::size_t>(state.range(0)));
  const std::vector<ObjectModel> models = Models(state.range(1) == 5);
  state.counters["estimates"] = static_cast<double>(TrainAndEstimate(state, models));
  state.counters["s_per_model"] =
      benchmark::Counter(static_cast<double>(state.iterations() * models.size()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_EstimateFrame)
    ->ArgsProduct({{1, 2}, {1, 5}})
    ->ArgNames({"threads", "models"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// range(0): threads; range(1): 0 the exact glass, 1 its captured mesh, 2 its captured cloud of
// 1,080 points (the realistic suites' `points: 1080, base: closed`).
void BM_EstimateFrameCaptured(benchmark::State& state) {
  const tbb::global_control threads(tbb::global_control::max_allowed_parallelism,
                                    static_cast<std::size_t>(state.range(0)));
  std::vector<ObjectModel> models = Models(false);
  if (state.range(1) > 0) {
    glassbench::sim::CaptureOptions capture;
    if (state.range(1) == 2) {
      capture.points = 1080;
      capture.base = glassbench::sim::CaptureBase::kClosed;
    }
    models[0] = glassbench::sim::CaptureModel(
        models[0], glassbench::sim::MakeSensorPreset("kinect_v1_real"), capture);
  }
  state.counters["estimates"] = static_cast<double>(TrainAndEstimate(state, models));
  state.counters["triangles"] = static_cast<double>(models[0].mesh.faces.size());
  state.counters["points"] = static_cast<double>(models[0].mesh.vertices.size());
  state.SetLabel(state.range(1) == 0   ? "exact"
                 : state.range(1) == 1 ? "captured mesh"
                                       : "captured cloud");
}
BENCHMARK(BM_EstimateFrameCaptured)
    ->ArgsProduct({{1}, {0, 1, 2}})
    ->ArgNames({"threads", "captured"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Training of the five models (templates, edge models) on 1 and 2 threads (models train in
// parallel); per model is the time divided by 5.
void BM_TrainFiveModels(benchmark::State& state) {
  const tbb::global_control threads(tbb::global_control::max_allowed_parallelism,
                                    static_cast<std::size_t>(state.range(0)));
  const std::vector<ObjectModel> models = Models(true);
  const std::unique_ptr<engine::PoseEstimator> estimator =
      engine::Registry::Default().Create("lysenkov2012");
  for (auto _ : state) estimator->Train({models, Frame().intrinsics, {}});
  state.counters["s_per_model"] =
      benchmark::Counter(static_cast<double>(state.iterations() * models.size()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_TrainFiveModels)
    ->Arg(1)
    ->Arg(2)
    ->ArgName("threads")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
