// Cost of teng_surface (engine/methods/teng_surface/, papers/004) on 1 thread, on simulated Kinect
// v1 frames of papers/004's clutter (scenarios/scenes/clutter_touching_boxes.yaml: 3-6 printed
// boxes touching, frames 0 and 1) with its train split (24 views of each of the four boxes alone,
// rendered at 1 sample per pixel):
//  - BM_TengTrainDatabase: building the database from the 96 views (segmentation, ASIFT, the
//    vocabulary's k-means, the bag-of-words histograms), no cache; BM_TengTrainFromCache: the
//    same views read back from the cache file;
//  - BM_TengEstimate/0 (ASIFT, the paper's) and /1 (SIFT, /sift): per image (target <= 10 s; the
//    paper: 60-120 s);
//  - ASIFT on one segment (the largest surface segment of frame 0 lying on a box), on its box crop
//    (spec 004 S2, BM_AsiftSegmentCrop) against the whole frame filtered to the segment
//    (BM_AsiftSegmentFullFrame), in the same run: the ratio is what cropping saves.
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "glassbench/datasets/object_library.h"
#include "glassbench/engine/surface_segmentation.h"
#include "glassbench/scenarios/scene_yaml.h"
#include "glassbench/simulator/renderer.h"
#include "glassbench/simulator/sampler.h"
#include "methods/teng_surface/teng_surface.h"
#include "rendered_views.h"

namespace {

namespace engine = glassbench::engine;
namespace sim = glassbench::sim;
namespace datasets = glassbench::datasets;
namespace fs = std::filesystem;

constexpr std::uint64_t kSeed = 2014;

struct Clutter {
  std::vector<datasets::ObjectModel> models;
  std::vector<engine::TrainingView> views;
  std::vector<datasets::Observation> frames;
  cv::Mat object_segment;  // of frames[0]
};

const Clutter& Data() {
  static const Clutter clutter = [] {
    Clutter c;
    for (const char* name : {"cereal_box", "cup_noodle", "milk_box_1", "milk_box_2"})
      c.models.push_back(datasets::MakeLibraryObject(name));
    for (std::size_t i = 0; i < c.models.size(); ++i) c.models[i].id = static_cast<int>(i) + 1;
    // The scene file beside the sources: __FILE__ (absolute, or relative to the build folder),
    // else from the repository root or the build folder.
    fs::path scene_file;
    for (const fs::path& root : {fs::path(__FILE__).parent_path().parent_path().parent_path(),
                                 fs::path("."), fs::path("..")}) {
      if (fs::exists(root / "scenarios/scenes/clutter_touching_boxes.yaml")) {
        scene_file = root / "scenarios/scenes/clutter_touching_boxes.yaml";
        break;
      }
    }
    GB_CHECK_MSG(!scene_file.empty(), "run from the repository root or the build folder");
    const sim::SceneDescription d = glassbench::scenarios::LoadSceneFile(scene_file);
    sim::RenderOptions options;
    options.samples_per_pixel = 1;
    c.views = glassbench::testing::RenderTrainingViews(d, c.models, options, kSeed);
    const sim::Renderer renderer(c.models, options);
    const sim::SceneSampler sampler(c.models, d);
    datasets::GroundTruth truth;
    for (int frame = 0; frame < 2; ++frame) {
      sim::RenderedFrame r = renderer.Render(sampler.Sample(frame), 1, frame, kSeed);
      if (frame == 0) truth = r.ground_truth;
      c.frames.push_back(r.observation);
    }
    // The largest S1 segment lying (>= 80 %) on one box's visible mask.
    const engine::SurfaceSegmentation s = engine::SegmentSurfaces(
        c.frames[0].depth, c.frames[0].intrinsics, engine::SurfaceSegmentationOptions::Teng2014());
    int best = 0;
    for (std::size_t i = 0; i < s.segments.size(); ++i) {
      const cv::Mat m = s.Mask(static_cast<int>(i));
      for (const datasets::GtInstance& inst : truth.instances) {
        if (cv::countNonZero(m & inst.mask_visib) >= 0.8 * s.segments[i].area_px &&
            s.segments[i].area_px > best) {
          best = s.segments[i].area_px;
          c.object_segment = m;
        }
      }
    }
    GB_CHECK(best > 0);
    return c;
  }();
  return clutter;
}

fs::path CacheDir() { return fs::temp_directory_path() / "glassbench_teng_bench_cache"; }

void BM_TengTrainDatabase(benchmark::State& state) {
  const Clutter& c = Data();
  const tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 1);
  for (auto _ : state) {
    engine::TengSurfaceEstimator e("teng_surface", engine::TengSurfaceOptions{});
    e.Train({c.models, c.frames[0].intrinsics, c.views});
    state.counters["segments"] = e.database_segments();
    state.counters["object_segments"] = e.database_object_segments();
  }
  state.counters["views"] = static_cast<double>(c.views.size());
}
BENCHMARK(BM_TengTrainDatabase)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

void BM_TengTrainFromCache(benchmark::State& state) {
  const Clutter& c = Data();
  const tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 1);
  engine::TengSurfaceOptions o;
  o.database_cache_dir = CacheDir().string();
  {
    engine::TengSurfaceEstimator first("teng_surface", o);
    first.Train({c.models, c.frames[0].intrinsics, c.views});  // writes the cache when absent
  }
  for (auto _ : state) {
    engine::TengSurfaceEstimator e("teng_surface", o);
    e.Train({c.models, c.frames[0].intrinsics, c.views});
    if (!e.database_from_cache()) state.SkipWithError("the cache was not read");
  }
}
BENCHMARK(BM_TengTrainFromCache)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);

void BM_TengEstimate(benchmark::State& state) {
  const Clutter& c = Data();
  const tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 1);
  engine::TengSurfaceOptions o;
  o.detector = state.range(0) == 0 ? "asift" : "sift";
  o.database_cache_dir = CacheDir().string();
  engine::TengSurfaceEstimator e("teng_surface", o);
  e.Train({c.models, c.frames[0].intrinsics, c.views});
  std::size_t i = 0;
  int estimates = 0;
  for (auto _ : state) {
    const engine::EstimationResult r = e.Estimate(c.frames[i++ % c.frames.size()]);
    estimates += static_cast<int>(r.estimates.size());
    benchmark::DoNotOptimize(r);
  }
  state.counters["estimates_per_image"] = static_cast<double>(estimates) / state.iterations();
}
BENCHMARK(BM_TengEstimate)->Arg(0)->Arg(1)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(2);

void AsiftOnSegment(benchmark::State& state, bool crop) {
  const Clutter& c = Data();
  const tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 1);
  engine::TengSurfaceOptions o;
  o.crop_segments = crop;
  int keypoints = 0;
  for (auto _ : state) {
    const engine::SegmentFeatures f =
        engine::ComputeSegmentFeatures(c.frames[0].rgb, c.object_segment, o);
    keypoints = static_cast<int>(f.keypoints.size());
    benchmark::DoNotOptimize(f);
  }
  state.counters["keypoints"] = keypoints;
  state.counters["segment_px"] = cv::countNonZero(c.object_segment);
}
void BM_AsiftSegmentCrop(benchmark::State& state) { AsiftOnSegment(state, true); }
void BM_AsiftSegmentFullFrame(benchmark::State& state) { AsiftOnSegment(state, false); }
BENCHMARK(BM_AsiftSegmentCrop)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_AsiftSegmentFullFrame)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
