// papers/003 (unmeasurable_area): the time of one frame on one thread at the Fig. 12 rig (target
// <= 50 ms, spec 9) against the region growing alone in the same run (the reference: the shared
// block, surface_segmentation.h, is most of it), and the occupancy update of 12 orbit views
// (target <= 0.3 s).
//   ./build/tests/bench/unmeasurable_benchmark --benchmark_min_time=1
#include <vector>

#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include "glassbench/scenarios/scene_yaml.h"
#include "glassbench/simulator/renderer.h"
#include "glassbench/simulator/sampler.h"
#include "methods/unmeasurable_area/occupancy_grid.h"
#include "methods/unmeasurable_area/unmeasurable_area.h"

namespace glassbench::bench {
namespace {

// The front-centre cell of Fig. 12 (scenarios/scenes/paper003_fixed_kinect.yaml's rig).
const char* kRigScene = R"(name: bench003
objects: [OBJECT]
frames: 12
seed: 2003
table: {size: [4.0, 4.0], texture: uniform, color: [0.6, 0.6, 0.6], ir_albedo: 0.6}
background: {wall: true, distance: 0.61, height: 0.5, width: 4.0, texture: uniform}
placement: {region: [[0, 0.41], [0, 0.41]], yaw: 0}
camera: {path: fixed, eye: [0, -0.5, 0.3], target: [0, 0.83, 0.1]}
sensor: {preset: kinect_v1, rgb: false}
)";
// Fig. 13's orbit.
const char* kOrbitScene = R"(name: bench003orbit
objects: [plastic_bottle]
frames: 12
seed: 2013
table: {size: [3.0, 3.0], texture: uniform, color: [0.6, 0.6, 0.6], ir_albedo: 0.6}
placement: {region: [[0, 0], [0, 0]], yaw: 0}
camera: {path: orbit, target: [0, 0, 0.1], azimuth_step_deg: 30, elevation_deg: 25, distance: 1.0}
sensor: {preset: kinect_v1, rgb: false}
)";

std::vector<datasets::Observation> Render(std::string text, const std::string& object, int n) {
  if (const auto at = text.find("OBJECT"); at != std::string::npos) text.replace(at, 6, object);
  const sim::SceneDescription d = scenarios::ParseSceneYaml(text, "bench");
  const std::vector<datasets::ObjectModel> models = scenarios::SceneModels(d.ModelNames());
  sim::Renderer renderer(models, sim::RenderOptions{});
  std::vector<datasets::Observation> out;
  for (int f = 0; f < n; ++f)
    out.push_back(renderer.Render(sim::SceneSampler(models, d).Sample(f), 1, f, 7).observation);
  return out;
}

const datasets::Observation& RigFrame() {
  static const datasets::Observation frame = Render(kRigScene, "labelled_bottle", 1).front();
  return frame;
}

void BM_UnmeasurableEstimate(benchmark::State& state) {
  const tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 1);
  engine::UnmeasurableOptions options;
  options.analytic_table = true;
  engine::UnmeasurableAreaEstimator estimator("unmeasurable_area/analytic-table", options);
  estimator.Train({});
  const datasets::Observation& frame = RigFrame();
  for (auto _ : state) benchmark::DoNotOptimize(estimator.Estimate(frame));
}
BENCHMARK(BM_UnmeasurableEstimate)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_UnmeasurableRegionGrowingReference(benchmark::State& state) {
  const tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 1);
  const datasets::Observation& frame = RigFrame();
  const engine::SurfaceSegmentationOptions growing =
      engine::UnmeasurableGrowingOptions(engine::UnmeasurableOptions{}, frame.intrinsics);
  for (auto _ : state)
    benchmark::DoNotOptimize(engine::SegmentSurfaces(frame.depth, frame.intrinsics, growing));
}
BENCHMARK(BM_UnmeasurableRegionGrowingReference)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_OccupancyUpdate12Views(benchmark::State& state) {
  const tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 1);
  static const std::vector<datasets::Observation> views = Render(kOrbitScene, "", 12);
  engine::UnmeasurableOptions options;
  options.analytic_table = true;
  engine::UnmeasurableAreaEstimator estimator("unmeasurable_area/multiview", options);
  estimator.Train({});
  static std::vector<cv::Mat> candidates;
  std::vector<datasets::Rigid3d> poses;
  for (const datasets::Observation& v : views) {
    cv::Mat c;
    estimator.Analyse(v, {}, &c, nullptr);
    candidates.push_back(c);
    poses.push_back(*v.world_from_cam);
  }
  const Eigen::Vector3d centre = engine::AxesCentre(poses);
  for (auto _ : state) {
    engine::OccupancyGrid grid(centre.head<2>(), engine::OccupancyGridOptions{});
    for (std::size_t i = 0; i < views.size(); ++i)
      grid.Integrate(views[i].depth, candidates[i], views[i].intrinsics, poses[i]);
    benchmark::DoNotOptimize(grid.TransparentVoxels());
  }
}
BENCHMARK(BM_OccupancyUpdate12Views)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace glassbench::bench

BENCHMARK_MAIN();
