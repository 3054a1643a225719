// Parsing and expanding suite files (issue 23, unbounded work): a suite of n scenes made by one
// sweep must cost O(n). yaml-cpp copied the whole document's node set into every node the
// expansion made, so that 2000 sweep values took 14 s and 1.2 GB to validate; compare the time
// per scene at n = 250 and n = 2000 (BM_ExpandSweep/250 and /2000: equal per-scene time is
// linear; the old code grew 5x).
#include <string>

#include <benchmark/benchmark.h>

#include "glassbench/scenarios/suite.h"

namespace {

std::string SweepSuite(int n) {
  std::string values;
  for (int i = 0; i < n; ++i) {
    values += (i ? ", " : "") + std::string("[") + std::to_string(0.8 + i * 1e-4) + ", " +
              std::to_string(0.9 + i * 1e-4) + "]";
  }
  return "suite: sweep\nscenes:\n  - name: s\n    objects: [glass]\n    frames: 1\n"
         "    sweep: {key: camera.distance, values: [" +
         values + "]}\nvariants: [lysenkov2012]\n";
}

void BM_ExpandSweep(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const std::string text = SweepSuite(n);
  for (auto _ : state) {
    const glassbench::scenarios::Suite suite =
        glassbench::scenarios::ParseSuiteYaml(text, "sweep.yaml");
    benchmark::DoNotOptimize(suite.scenes.size());
  }
  state.SetItemsProcessed(state.iterations() * n);  // items/s = scenes per second
}
BENCHMARK(BM_ExpandSweep)->Arg(250)->Arg(2000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
