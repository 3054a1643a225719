// Cost of a captured model (simulator/captured_model.h): the library glass scanned by the Kinect
// (plain and `_real` preset) from 24 views at 2 mm voxels (the suites' setting) and at 4 mm, on 1
// and 2 threads: the depth renders, the TSDF fusion and the marching tetrahedra together, once per
// object of a suite run. Counters: the scan's triangles and the grid's voxels.

#include <benchmark/benchmark.h>

#include <string>

#include "glassbench/datasets/object_library.h"
#include "glassbench/simulator/captured_model.h"
#include "glassbench/simulator/scene.h"

namespace {

namespace sim = glassbench::sim;

// Args: voxel size in tenths of a mm, threads, preset (0 kinect_v1, 1 kinect_v1_real).
void BM_CaptureModel(benchmark::State& state) {
  const glassbench::datasets::ObjectModel glass = glassbench::datasets::MakeLibraryObject("glass");
  const sim::SensorRig sensor =
      sim::MakeSensorPreset(state.range(2) == 0 ? "kinect_v1" : "kinect_v1_real");
  sim::CaptureOptions options;
  options.voxel_size = 1e-4 * static_cast<double>(state.range(0));
  options.threads = static_cast<int>(state.range(1));
  sim::CaptureReport report;
  for (auto _ : state) {
    benchmark::DoNotOptimize(sim::CaptureModel(glass, sensor, options, &report));
  }
  state.counters["triangles"] = report.triangles;
  state.counters["voxels"] = report.voxels;
  state.SetLabel(sensor.name);
}
BENCHMARK(BM_CaptureModel)
    ->Args({20, 1, 0})
    ->Args({20, 2, 0})
    ->Args({20, 2, 1})
    ->Args({40, 2, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
