// The engine platform end to end through the runner's core (scenarios::EstimateImages and the
// results files), with methods registered into the process's registry by this test alone: an
// image method with an oracle row, a sequence method and a method that learns from training views.
// Each gets what it declares and only that; results never depend on the thread count.
#include <atomic>
#include <filesystem>
#include <map>
#include <sstream>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "glassbench/datasets/bop_results.h"
#include "glassbench/datasets/dataset_writer.h"
#include "glassbench/datasets/detections.h"
#include "glassbench/datasets/error.h"
#include "glassbench/datasets/object_library.h"
#include "glassbench/engine/registry.h"
#include "glassbench/reports/detection_labels.h"
#include "glassbench/reports/evaluation.h"
#include "glassbench/scenarios/commands.h"
#include "test_support.h"

namespace glassbench {
namespace {

namespace fs = std::filesystem;
using engine::EstimationResult;
using engine::OracleInputs;

datasets::CameraIntrinsics Camera() { return {100.0, 100.0, 32.0, 24.0, 64, 48}; }

// A dataset of `frames` images in one scene (test, and train when asked): constant RGB and depth,
// one instance of the cube (obj 1) whose visible mask is the left half of the image, the camera
// moving 1 cm along x per image (world_from_cam given).
void WriteDataset(const fs::path& root, const std::string& split, int frames) {
  datasets::ObjectModel cube = datasets::MakeLibraryObject("wooden_cube");
  cube.id = 1;
  datasets::WriteModels(root, {cube});
  datasets::DatasetWriter writer(root, {Camera(), 1.0}, split);
  for (int f = 0; f < frames; ++f) {
    datasets::Observation obs;
    obs.scene_id = 1;
    obs.im_id = f;
    obs.intrinsics = Camera();
    obs.rgb = cv::Mat(48, 64, CV_8UC3, cv::Scalar(10, 20, 30 + f));
    obs.depth = cv::Mat(48, 64, CV_32FC1, cv::Scalar(0.8 + 0.01 * f));
    datasets::Rigid3d world_from_cam;
    world_from_cam.translation = Eigen::Vector3d(0.01 * f, 0, 0);
    obs.world_from_cam = world_from_cam;
    datasets::GroundTruth gt;
    gt.scene_id = 1;
    gt.im_id = f;
    datasets::GtInstance inst;
    inst.obj_id = 1;
    inst.cam_from_obj.translation = Eigen::Vector3d(0, 0, 0.8);
    inst.mask = cv::Mat::zeros(48, 64, CV_8UC1);
    inst.mask(cv::Rect(0, 0, 32, 48)).setTo(255);
    inst.mask_visib = inst.mask.clone();
    gt.instances.push_back(inst);
    writer.AddFrame(obs, gt);
  }
}

// What the toy methods saw, keyed by variant.
struct Seen {
  std::atomic<int> sequence_calls{0};
  std::atomic<int> oracle_pixels{0};
  std::atomic<int> training_views{0};
};
Seen& seen() {
  static Seen s;
  return s;
}

// One estimate per image at z = the image's median depth; with oracle masks, a detection of the
// mask; as a sequence method, the mean x of the camera path as the estimate's x.
class Toy final : public engine::PoseEstimator {
 public:
  Toy(std::string name, bool sequence) : name_(std::move(name)), sequence_(sequence) {}
  std::string_view Name() const override { return name_; }
  void Train(const engine::TrainingData& data) override {
    obj_id_ = data.models.at(0).id;
    seen().training_views += static_cast<int>(data.views.size());
  }
  EstimationResult Estimate(const datasets::Observation& obs,
                            const OracleInputs& oracle) const override {
    EstimationResult r;
    datasets::Estimate e;
    e.scene_id = obs.scene_id;
    e.im_id = obs.im_id;
    e.obj_id = obj_id_;
    e.cam_from_obj.translation = Eigen::Vector3d(0, 0, obs.depth.at<float>(0, 0));
    r.estimates.push_back(e);
    if (oracle.provided) {
      const cv::Mat mask = oracle.ObjectMask(obs.depth.size());
      seen().oracle_pixels += cv::countNonZero(mask);
      datasets::Detection d;
      d.label = "opaque";
      d.mask = mask;
      d.box = {0, 0, 32, 48};
      r.detections.push_back(d);
    }
    r.stage_times.push_back({.stage = "toy", .seconds = 0.001});
    r.status = engine::EstimationStatus::kOk;
    return r;
  }
  std::vector<EstimationResult> EstimateSequence(
      const std::vector<datasets::Observation>& views,
      const std::vector<OracleInputs>& oracle) const override {
    if (!sequence_) return PoseEstimator::EstimateSequence(views, oracle);
    ++seen().sequence_calls;
    double mean_x = 0.0;
    for (const datasets::Observation& v : views) mean_x += v.world_from_cam->translation.x();
    mean_x /= static_cast<double>(views.size());
    std::vector<EstimationResult> results;
    for (const datasets::Observation& v : views) {
      results.push_back(Estimate(v, {}));
      results.back().estimates[0].cam_from_obj.translation.x() = mean_x;
    }
    return results;
  }

 private:
  std::string name_;
  bool sequence_;
  int obj_id_ = 0;
};

engine::MethodEntry ToyMethod(const std::string& name, engine::MethodNeeds needs) {
  engine::MethodEntry m;
  m.info = {name, "", "a toy method of the platform test", needs};
  m.variants = {{"", "the toy", {}, {}},
                {"oracle-mask", "ORACLE: the toy with the visible masks", {}, {.masks = true}}};
  m.factory = [needs](const engine::EstimatorConfig& c) -> std::unique_ptr<engine::PoseEstimator> {
    return std::make_unique<Toy>(c.variant, needs.sequence);
  };
  return m;
}

void RegisterToysOnce() {
  static const bool done = [] {
    engine::Registry& r = engine::Registry::Default();
    r.Register(ToyMethod("toy_image", {}));
    r.Register(ToyMethod("toy_sequence", {.sequence = true}));
    r.Register(ToyMethod("toy_trained", {.training_views = true}));
    return true;
  }();
  (void)done;
}

std::vector<scenarios::ImageEstimates> Estimate(const fs::path& root, const std::string& variant,
                                                int threads) {
  const datasets::BopDataset dataset = datasets::BopDataset::Open(root, "test");
  std::vector<std::pair<int, int>> images;
  for (int f = 0; f < 4; ++f) images.emplace_back(1, f);
  scenarios::EstimateImagesOptions options;
  options.variant = variant;
  options.threads = threads;
  options.progress = false;
  options.batch = 2;
  std::vector<scenarios::ImageEstimates> all;
  std::ostringstream progress;
  scenarios::EstimateImages(dataset, images, options, progress,
                            [&](std::vector<scenarios::ImageEstimates> batch) {
                              for (auto& b : batch) all.push_back(std::move(b));
                            });
  return all;
}

TEST(EnginePlatform, MethodsRegisteredByATestRunThroughTheRunnersCore) {
  RegisterToysOnce();
  testing::ScratchDir dir("engine-platform");
  WriteDataset(dir.path(), "test", 4);

  // An image method: one result per image, in image order, the same with 1 and 2 threads.
  const auto one = Estimate(dir.path(), "toy_image", 1);
  const auto two = Estimate(dir.path(), "toy_image", 2);
  ASSERT_EQ(one.size(), 4u);
  for (std::size_t i = 0; i < one.size(); ++i) {
    EXPECT_EQ(one[i].im_id, static_cast<int>(i));
    ASSERT_EQ(one[i].estimates.size(), 1u);
    EXPECT_FLOAT_EQ(one[i].estimates[0].cam_from_obj.translation.z(), 0.8f + 0.01f * i);
    EXPECT_EQ(two[i].estimates[0].cam_from_obj.translation,
              one[i].estimates[0].cam_from_obj.translation);
    EXPECT_TRUE(one[i].detections.empty());  // no oracle: no masks reached it
  }
  EXPECT_EQ(seen().oracle_pixels, 0);

  // Its oracle row gets the visible masks (half the image, each of the 4 images) and returns
  // them as detections, which the results files carry in the detections side file.
  const auto oracle = Estimate(dir.path(), "toy_image/oracle-mask", 1);
  EXPECT_EQ(seen().oracle_pixels, 4 * 32 * 48);
  ASSERT_EQ(oracle[2].detections.size(), 1u);
  EXPECT_EQ(oracle[2].detections[0].im_id, 2);
  const fs::path results = dir.path() / "toy-image-oracle-mask_x-test.csv";
  scenarios::WriteResultsFiles(results, oracle);
  const std::vector<datasets::Detection> side =
      datasets::ReadDetections(scenarios::SideFileOf(results, "detections"));
  ASSERT_EQ(side.size(), 4u);
  EXPECT_EQ(cv::countNonZero(side[3].mask), 32 * 48);
  EXPECT_EQ(datasets::ReadStageTimes(scenarios::SideFileOf(results, "stages")).size(), 4u);
  // Written again without detections, the stale side file goes.
  scenarios::WriteResultsFiles(results, one);
  EXPECT_FALSE(fs::exists(scenarios::SideFileOf(results, "detections")));

  // A sequence method gets the whole scene in one call, whatever the batch size, with the
  // camera poses: every estimate carries the mean camera x, 0.015 m.
  const auto sequence = Estimate(dir.path(), "toy_sequence", 2);
  EXPECT_EQ(seen().sequence_calls, 1);
  ASSERT_EQ(sequence.size(), 4u);
  for (const auto& image : sequence) {
    EXPECT_NEAR(image.estimates[0].cam_from_obj.translation.x(), 0.015, 1e-12);
  }

  // A method that learns from training views refuses a dataset without a train split, naming it,
  // and gets one view per annotated instance of its train split.
  GB_EXPECT_ERROR(Estimate(dir.path(), "toy_trained", 1), "train", "training views");
  WriteDataset(dir.path(), "train", 3);
  Estimate(dir.path(), "toy_trained", 1);
  EXPECT_EQ(seen().training_views, 3);
}

// The detections of the oracle row reach the evaluation: each matches its instance by mask IoU,
// labels are scored per material class, and the evaluation folder keeps them.
TEST(EnginePlatform, PoseFreeDetectionsAreMatchedAndTheirLabelsScored) {
  RegisterToysOnce();
  testing::ScratchDir dir("engine-platform-detections");
  WriteDataset(dir.path(), "test", 4);
  const fs::path results = dir.path() / "toy-oracle_x-test.csv";
  scenarios::WriteResultsFiles(results, Estimate(dir.path(), "toy_image/oracle-mask", 1));
  const datasets::AnnotatedDataset dataset = datasets::AnnotatedDataset::Open(dir.path(), "test");
  std::vector<reports::MethodResults> methods = {
      scenarios::ReadMethodResults(dataset.dataset(), results, "toy", nullptr)};
  ASSERT_EQ(methods[0].detections.size(), 4u);
  // A second method whose detections miss: a box on the other half of the image.
  reports::MethodResults wrong = methods[0];
  wrong.name = "wrong";
  for (datasets::Detection& d : wrong.detections) {
    d.mask = cv::Mat();
    d.box = {32, 0, 32, 48};
    d.label = "transparent";
  }
  methods.push_back(wrong);
  const reports::EvaluationData data =
      scenarios::EvaluateMethods(dataset, methods, 1, dir.path() / "eval");
  ASSERT_EQ(data.detection_matches.size(), 8u);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(data.detection_matches[i].gt_id, 0);
    EXPECT_DOUBLE_EQ(data.detection_matches[i].overlap, 1.0);  // the mask is the visible mask
    EXPECT_EQ(data.detection_matches[4 + i].gt_id, -1);        // IoU 0 < 0.5
  }
  const reports::DetectionLabelScore toy = reports::ScoreDetectionLabels(data, "toy");
  EXPECT_EQ(toy.overall.successes, 4);
  EXPECT_EQ(toy.overall.trials, 4);
  EXPECT_EQ(toy.accuracy.at("opaque").value, 1.0);
  const reports::DetectionLabelScore miss = reports::ScoreDetectionLabels(data, "wrong");
  EXPECT_EQ(miss.overall.successes, 0);
  EXPECT_EQ(miss.confusion.at("opaque").at("missed"), 4);
  // The folder reads back to the same matches and scores.
  const reports::EvaluationData back = reports::ReadEvaluation(dir.path() / "eval");
  ASSERT_EQ(back.detection_matches.size(), 8u);
  EXPECT_EQ(back.methods[0].detections.size(), 4u);
  EXPECT_EQ(cv::countNonZero(back.methods[0].detections[1].mask), 32 * 48);
  EXPECT_EQ(reports::ScoreDetectionLabels(back, "toy").overall.successes, 4);
  EXPECT_EQ(reports::ScoreDetectionLabels(back, "wrong").confusion.at("opaque").at("missed"), 4);
}

}  // namespace
}  // namespace glassbench
