// Cost of the classical baselines (engine/methods/depth_icp, ppf, linemod) on one
// simulated 640x480 Kinect v1 frame of an opaque milk carton on a table, on 1 thread:
//  - depth_icp per image with 1 candidate model and with 5 (target: <= 0.1 s per object);
//  - ppf per image with 1 model, and its training per model;
//  - as the reference, OpenCV's own PPF pipeline exactly as its sample
//    (opencv_contrib modules/surface_matching/samples/ppf_load_match.cpp: PPF3DDetector(0.025,
//    0.05), trainModel, match(pc, 1/40, 0.05), ICP(100, 0.005, 2.5, 8).registerModelToScene) on
//    the same input: the model's surface samples and the frame's whole valid cloud with normals
//    (the sample matches a whole scene). Target: ppf within 2x of the sample's match + ICP time.
//  - linemod per image with the frame's object's 72 templates (the baselines suite's grid: 3 rings
//    of 24 views, rendered as the frame), and as the reference OpenCV's own per-frame work in its
//    linemod sample (opencv_contrib modules/rgbd/samples/linemod.cpp: getDefaultLINEMOD(),
//    addTemplate per view, then per frame Detector::match(sources, 80, matches, class_ids,
//    quantized_images)) with the same templates on the same input (the frame's BGR image and its
//    depth in millimetres, prepared once as the sample's capture delivers them). Target: linemod
//    (match, depth conversion, pose, ICP, verification) within 2x of that match.
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <memory>
#include <string>
#include <vector>

#include <opencv2/rgbd/linemod.hpp>
#include <opencv2/surface_matching.hpp>

#include "bench_frames.h"
#include "glassbench/datasets/object_library.h"
#include "glassbench/engine/point_cloud.h"
#include "glassbench/engine/registry.h"
#include "methods/linemod/linemod.h"

namespace {

namespace engine = glassbench::engine;
using glassbench::datasets::ObjectModel;

std::vector<ObjectModel> Models(int count) {
  const std::vector<std::string> names = {"milk_box_1", "cereal_box", "cup_noodle", "wooden_cube",
                                          "milk_box_2"};
  std::vector<ObjectModel> models;
  for (int i = 0; i < count; ++i)
    models.push_back(glassbench::datasets::MakeLibraryObject(names[i]));
  return models;
}

const glassbench::datasets::Observation& GlassFrame() {
  static const glassbench::datasets::Observation observation =
      glassbench::bench::RenderKinectFrame("glass");
  return observation;
}

const glassbench::datasets::Observation& Frame() {
  static const glassbench::datasets::Observation observation =
      glassbench::bench::RenderKinectFrame("milk_box_1");
  return observation;
}

// The training views of the carton and of the glass (rendered on first use: about 20 s each).
const std::vector<engine::TrainingView>& TrainingViews(bool glass) {
  static const std::vector<engine::TrainingView> carton =
      glassbench::bench::RenderKinectTrainingViews("milk_box_1");
  if (!glass) return carton;
  static const std::vector<engine::TrainingView> glass_views =
      glassbench::bench::RenderKinectTrainingViews("glass");
  return glass_views;
}

// OpenCV's N x 6 CV_32F cloud of points with normals.
cv::Mat ToCv(const engine::PointCloud& cloud) {
  cv::Mat out(static_cast<int>(cloud.size()), 6, CV_32F);
  for (int i = 0; i < out.rows; ++i) {
    for (int k = 0; k < 3; ++k) {
      out.at<float>(i, k) = static_cast<float>(cloud.points[static_cast<std::size_t>(i)][k]);
      out.at<float>(i, 3 + k) = static_cast<float>(cloud.normals[static_cast<std::size_t>(i)][k]);
    }
  }
  return out;
}

// The model as the ppf method trains on it (5000 surface samples, seed = obj_id) and the frame's
// whole valid cloud (every 2nd pixel) with grid normals: the input of OpenCV's sample pipeline.
const cv::Mat& ModelCloud() {
  static const cv::Mat pc = ToCv(engine::SampleModelSurface(Models(1)[0].mesh, 5000, 1));
  return pc;
}
const cv::Mat& SceneCloud() {
  static const cv::Mat pc =
      ToCv(engine::DepthToPointCloud(Frame().depth, Frame().intrinsics, 2, {}, true));
  return pc;
}

void SetCounters(benchmark::State& state, std::size_t estimates, double per) {
  state.counters["estimates"] = static_cast<double>(estimates);
  state.counters["s_per_object"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * per,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// range(0): threads; range(1): candidate models.
void BM_DepthIcpEstimate(benchmark::State& state) {
  const tbb::global_control threads(tbb::global_control::max_allowed_parallelism,
                                    static_cast<std::size_t>(state.range(0)));
  const std::vector<ObjectModel> models = Models(static_cast<int>(state.range(1)));
  const auto estimator = engine::Registry::Default().Create("depth_icp");
  estimator->Train({models, Frame().intrinsics, {}});
  std::size_t found = 0;
  for (auto _ : state) {
    found = estimator->Estimate(Frame()).estimates.size();
    benchmark::DoNotOptimize(found);
  }
  // One object in the frame: per object is per image.
  SetCounters(state, found, 1.0);
}
BENCHMARK(BM_DepthIcpEstimate)
    ->ArgsProduct({{1, 2}, {1, 5}})
    ->ArgNames({"threads", "models"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Every method on the same two frames (the milk carton, the glass), one thread, the frame's own
// model: the side-by-side per-image times of the baselines and papers/000. range(0): 0 carton, 1
// glass.
void MethodOnFrame(benchmark::State& state, const char* variant) {
  const tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 1);
  const bool glass = state.range(0) == 1;
  const std::vector<ObjectModel> models = {
      glassbench::datasets::MakeLibraryObject(glass ? "glass" : "milk_box_1")};
  const glassbench::datasets::Observation& frame = glass ? GlassFrame() : Frame();
  const auto estimator = engine::Registry::Default().Create(variant);
  const bool views = engine::Registry::Default().Variant(variant).needs.training_views;
  estimator->Train({models, frame.intrinsics,
                    views ? TrainingViews(glass) : std::vector<engine::TrainingView>{}});
  std::size_t found = 0;
  for (auto _ : state) {
    found = estimator->Estimate(frame).estimates.size();
    benchmark::DoNotOptimize(found);
  }
  state.counters["estimates"] = static_cast<double>(found);
}
void BM_Lysenkov2012OnFrame(benchmark::State& state) { MethodOnFrame(state, "lysenkov2012"); }
void BM_DepthIcpOnFrame(benchmark::State& state) { MethodOnFrame(state, "depth_icp"); }
void BM_PpfOnFrame(benchmark::State& state) { MethodOnFrame(state, "ppf"); }
void BM_LinemodOnFrame(benchmark::State& state) { MethodOnFrame(state, "linemod"); }
BENCHMARK(BM_Lysenkov2012OnFrame)
    ->ArgName("glass")
    ->DenseRange(0, 1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_DepthIcpOnFrame)
    ->ArgName("glass")
    ->DenseRange(0, 1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_PpfOnFrame)
    ->ArgName("glass")
    ->DenseRange(0, 1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_LinemodOnFrame)
    ->ArgName("glass")
    ->DenseRange(0, 1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_PpfTrain(benchmark::State& state) {
  const tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 1);
  const std::vector<ObjectModel> models = Models(1);
  const auto estimator = engine::Registry::Default().Create("ppf");
  for (auto _ : state) estimator->Train({models, Frame().intrinsics, {}});
}
BENCHMARK(BM_PpfTrain)->Unit(benchmark::kMillisecond)->UseRealTime();

// range(0): 0 = ppf (the objects above the table), 1 = ppf/whole-scene.
void BM_PpfEstimate(benchmark::State& state) {
  const tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 1);
  const std::vector<ObjectModel> models = Models(1);
  const auto estimator =
      engine::Registry::Default().Create(state.range(0) == 0 ? "ppf" : "ppf/whole-scene");
  estimator->Train({models, Frame().intrinsics, {}});
  std::size_t found = 0;
  std::vector<glassbench::datasets::StageTime> stages;
  for (auto _ : state) {
    const engine::EstimationResult r = estimator->Estimate(Frame());
    found = r.estimates.size();
    stages = r.stage_times;
    benchmark::DoNotOptimize(found);
  }
  SetCounters(state, found, 1.0);
  for (const glassbench::datasets::StageTime& s : stages)
    state.counters[s.stage + "_s"] = s.seconds;
}
BENCHMARK(BM_PpfEstimate)
    ->Arg(0)
    ->Arg(1)
    ->ArgName("whole_scene")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// OpenCV's sample pipeline. One deviation: its detector is trained at our step 0.1, not the
// sample's 0.025, because OpenCV's training on this model takes 91 s at 0.05 and far longer at
// 0.025 (BM_OpenCvSampleTrain shows the cliff). match, the top-2 selection and ICP are the
// sample's.
cv::ppf_match_3d::PPF3DDetector& SampleDetector() {
  static cv::ppf_match_3d::PPF3DDetector* detector = [] {
    auto* d = new cv::ppf_match_3d::PPF3DDetector(0.1, 0.05);
    d->trainModel(ModelCloud());
    return d;
  }();
  return *detector;
}

// range(0): the sampling step x 1000 (100 = 0.1, the step of ppf's default; 80 = 0.08, past the
// cliff). The sample's 0.025 is not run: it does not finish in minutes.
void BM_OpenCvSampleTrain(benchmark::State& state) {
  const tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 1);
  for (auto _ : state) {
    cv::ppf_match_3d::PPF3DDetector detector(static_cast<double>(state.range(0)) / 1000.0, 0.05);
    detector.trainModel(ModelCloud());
  }
}
BENCHMARK(BM_OpenCvSampleTrain)
    ->Arg(100)
    ->Arg(80)
    ->ArgName("step_x1000")
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_OpenCvSampleMatch(benchmark::State& state) {
  const tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 1);
  cv::ppf_match_3d::PPF3DDetector& detector = SampleDetector();
  const cv::Mat& scene = SceneCloud();
  std::size_t poses = 0;
  for (auto _ : state) {
    std::vector<cv::ppf_match_3d::Pose3DPtr> results;
    detector.match(scene, results, 1.0 / 40.0, 0.05);
    // The sample refines its top N = 2 poses.
    std::vector<cv::ppf_match_3d::Pose3DPtr> top(
        results.begin(), results.begin() + std::min<std::size_t>(2, results.size()));
    cv::ppf_match_3d::ICP icp(100, 0.005f, 2.5f, 8);
    icp.registerModelToScene(ModelCloud(), scene, top);
    poses = top.size();
    benchmark::DoNotOptimize(poses);
  }
  state.counters["scene_points"] = scene.rows;
  state.counters["poses"] = static_cast<double>(poses);
}
BENCHMARK(BM_OpenCvSampleMatch)->Unit(benchmark::kMillisecond)->UseRealTime();

// linemod on the carton frame (range(0): 0 = linemod, 1 = linemod/no-icp), with its stage times.
void BM_LinemodEstimate(benchmark::State& state) {
  const tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 1);
  const std::vector<ObjectModel> models = Models(1);
  const auto estimator =
      engine::Registry::Default().Create(state.range(0) == 0 ? "linemod" : "linemod/no-icp");
  estimator->Train({models, Frame().intrinsics, TrainingViews(false)});
  std::size_t found = 0;
  std::vector<glassbench::datasets::StageTime> stages;
  for (auto _ : state) {
    const engine::EstimationResult r = estimator->Estimate(Frame());
    found = r.estimates.size();
    stages = r.stage_times;
    benchmark::DoNotOptimize(found);
  }
  state.counters["estimates"] = static_cast<double>(found);
  state.counters["templates"] =
      dynamic_cast<const engine::LinemodEstimator&>(*estimator).templates();
  for (const glassbench::datasets::StageTime& s : stages)
    state.counters[s.stage + "_s"] = s.seconds;
}
BENCHMARK(BM_LinemodEstimate)
    ->Arg(0)
    ->Arg(1)
    ->ArgName("no_icp")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_LinemodTrain(benchmark::State& state) {
  const tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 1);
  const std::vector<ObjectModel> models = Models(1);
  const auto estimator = engine::Registry::Default().Create("linemod");
  for (auto _ : state) estimator->Train({models, Frame().intrinsics, TrainingViews(false)});
  state.counters["views"] = static_cast<double>(TrainingViews(false).size());
}
BENCHMARK(BM_LinemodTrain)->Unit(benchmark::kMillisecond)->UseRealTime();

// OpenCV's linemod sample's per-frame work: Detector::match at its threshold 80 with the
// quantized images it draws, the templates added from the same views (sources {BGR, depth mm},
// the view's mask), on the frame's sources prepared once.
void BM_OpenCvLinemodSampleMatch(benchmark::State& state) {
  const tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 1);
  const cv::Ptr<cv::linemod::Detector> detector = cv::linemod::getDefaultLINEMOD();
  int templates = 0;
  for (const engine::TrainingView& view : TrainingViews(false)) {
    const std::vector<cv::Mat> sources = engine::LinemodSources(view.observation);
    templates += detector->addTemplate(sources, "milk_box_1", view.mask) >= 0 ? 1 : 0;
  }
  const std::vector<cv::Mat> sources = engine::LinemodSources(Frame());
  const std::vector<cv::String> class_ids = {"milk_box_1"};
  std::size_t found = 0;
  for (auto _ : state) {
    std::vector<cv::linemod::Match> matches;
    std::vector<cv::Mat> quantized_images;
    detector->match(sources, 80.0f, matches, class_ids, quantized_images);
    found = matches.size();
    benchmark::DoNotOptimize(found);
  }
  state.counters["matches"] = static_cast<double>(found);
  state.counters["templates"] = templates;
}
BENCHMARK(BM_OpenCvLinemodSampleMatch)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
