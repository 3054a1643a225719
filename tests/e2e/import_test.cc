// `glassbench import`: the real Kinect frame of papers/000's authors (the wg-perception sample) as
// a BOP dataset that `glassbench estimate` reads, its registration mask carried in depth_ignore/
// (issue 22: before it, the CLI found nothing on this frame while the unit test, which passes
// the mask, found both glasses).

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "glassbench/datasets/bop_dataset.h"
#include "glassbench/datasets/bop_format.h"
#include "glassbench/datasets/bop_results.h"
#include "glassbench/datasets/exr.h"
#include "glassbench/datasets/frame_statistics.h"
#include "glassbench/datasets/ground_truth.h"
#include "test_support.h"

namespace glassbench {
namespace {

namespace fs = std::filesystem;

fs::path WgSample() { return testing::RealDataDir() / "wg_transparent_objects_kinect_sample"; }

TEST(Import, TheWgKinectFrameGivesBothGlassesThroughTheCli) {
  testing::ScratchDir dir("e2e-import");
  const fs::path data = dir / "wg";
  const auto imported =
      testing::RunGlassbench("import wg " + WgSample().string() + " --out " + data.string());
  ASSERT_EQ(imported.exit_code, 0) << imported.output;

  // What was carried over: the frame, the camera, the mask, the two models.
  const datasets::BopDataset ds = datasets::BopDataset::Open(data);
  EXPECT_EQ(ds.camera().intrinsics, (datasets::CameraIntrinsics{525, 525, 320.5, 240.5, 640, 480}));
  ASSERT_EQ(ds.LoadModels().size(), 2u);
  const datasets::Observation obs = ds.LoadObservation(1, 0);
  const cv::Mat mask = datasets::ReadGrayImage(WgSample() / "registrationMask.png");
  ASSERT_EQ(obs.depth_ignore_mask.size(), mask.size());
  EXPECT_EQ(cv::countNonZero(obs.depth_ignore_mask != mask), 0);
  EXPECT_EQ(obs.sensor, "kinect_v1");

  // glassbench's method through the CLI finds both glasses within 1.5 cm of where the authors' own
  // implementation puts them (the sample's README: not ground truth, the only answer there is). The
  // two overlap in the image and form one segment: the paper's method (one object per silhouette)
  // finds one of them there (tests/unit/engine_lysenkov_test.cc).
  const fs::path results = dir / "lysenkov2012_wg-test.csv";
  const auto estimated = testing::RunGlassbench(
      "estimate --dataset " + data.string() + " --variant lysenkov2012/glassbench --quiet --out " +
      results.string());
  ASSERT_EQ(estimated.exit_code, 0) << estimated.output;
  const std::vector<datasets::Estimate> estimates = datasets::ReadBopResults(results);
  const Eigen::Vector3d authors[] = {{0.007, -0.064, 0.869}, {-0.030, 0.007, 0.829}};
  for (int obj_id : {1, 2}) {
    double nearest = 1e9;
    for (const datasets::Estimate& e : estimates)
      if (e.obj_id == obj_id)
        nearest = std::min(nearest, (e.cam_from_obj.translation - authors[obj_id - 1]).norm());
    EXPECT_LT(nearest, 0.015) << "obj_id " << obj_id;
  }

  // Without the mask the registration border joins the glasses' invalid regions: nothing is found.
  fs::remove_all(data / "test" / "000001" / "depth_ignore");
  const auto unmasked = testing::RunGlassbench("estimate --dataset " + data.string() +
                                               " --variant lysenkov2012/glassbench --quiet --out " +
                                               (dir / "unmasked_wg-test.csv").string());
  ASSERT_EQ(unmasked.exit_code, 0) << unmasked.output;
  EXPECT_LT(datasets::ReadBopResults(dir / "unmasked_wg-test.csv").size(), estimates.size());
}

// ClearGrasp's real D435 frames: raw depth as the sensor depth, the opaque replicas' depth as
// depth_gt/, the masks as material/. The sample's README measured, over the mask pixels with
// ground-truth depth, the raw depth missing on 45 / 22 / 75 / 58 % and missing or more than 1 cm
// wrong on 92 / 64 / 92 / 95 % of frames 80, 123, 130, 153: the imported dataset gives the same.
// `inspect --frame-statistics` on the imported real frame: the statistics docs/realism.md
// calibrates the sensor presets on, the same as the library's functions give on the sample's own
// files, and the whole-frame invalid fraction the sample's README states (5.1 %).
TEST(Import, InspectMeasuresTheRealFramesCalibrationStatistics) {
  testing::ScratchDir dir("e2e-import-statistics");
  const fs::path data = dir / "wg";
  ASSERT_EQ(testing::RunGlassbench("import wg " + WgSample().string() + " --out " + data.string())
                .exit_code,
            0);
  const auto r = testing::RunGlassbench(
      "inspect --json --frame-statistics --edge-baselines "
      "0.05,0.025 " +
          data.string(),
      dir / "inspect.json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json image = nlohmann::json::parse(r.output)["scenes"][0]["image_summaries"][0];
  const cv::Mat rgb = datasets::ReadColorImage(WgSample() / "image.png");
  const cv::Mat mask = datasets::ReadGrayImage(WgSample() / "registrationMask.png");
  const datasets::BopDataset ds = datasets::BopDataset::Open(data);
  const cv::Mat depth = ds.LoadObservation(1, 0).depth;
  const datasets::RgbFrameStatistics c = datasets::MeasureRgbFrame(rgb);
  EXPECT_DOUBLE_EQ(image["rgb_statistics"]["flat_noise_dn"].get<double>(), c.flat_noise_dn);
  EXPECT_DOUBLE_EQ(image["rgb_statistics"]["edge_width_px"].get<double>(), c.edge_width_px);
  EXPECT_DOUBLE_EQ(image["rgb_statistics"]["canny_density"].get<double>(), c.canny_density);
  EXPECT_EQ(image["rgb_statistics"]["edge_profiles"].get<int>(), c.edges);
  const datasets::DepthHoleStatistics h = datasets::MeasureDepthHoles(depth, mask);
  EXPECT_NEAR(image["depth_holes"]["invalid_fraction"].get<double>(), 0.051, 0.001);
  EXPECT_EQ(image["depth_holes"]["holes"].get<int>(), h.holes);
  EXPECT_DOUBLE_EQ(image["depth_holes"]["hole_share"]["1"].get<double>(), h.hole_share[0]);
  const datasets::RegistrationMaskStatistics m = datasets::MeasureRegistrationMask(mask);
  EXPECT_EQ(image["registration_mask"]["left"].get<double>(), m.left);
  EXPECT_EQ(image["registration_mask"]["top"].get<double>(), m.top);
  const datasets::DepthEdgeRunStatistics e =
      datasets::MeasureDepthEdgeRuns(depth, 525.0, 0.05, 0.025, mask);
  ASSERT_GT(e.shadow_runs, 100);
  EXPECT_EQ(image["depth_edge_runs"]["shadow_runs"].get<int>(), e.shadow_runs);
  EXPECT_DOUBLE_EQ(image["depth_edge_runs"]["parallax_excess_px"].get<double>(),
                   e.parallax_excess_px);
  // The text form prints one row per image; baselines need the statistics and two numbers.
  const auto text = testing::RunGlassbench("inspect --frame-statistics " + data.string());
  EXPECT_NE(text.output.find("frame statistics"), std::string::npos) << text.output;
  EXPECT_EQ(
      testing::RunGlassbench("inspect --edge-baselines 0.05,0.025 " + data.string()).exit_code, 2);
  EXPECT_EQ(
      testing::RunGlassbench("inspect --frame-statistics --edge-baselines 0.05 " + data.string())
          .exit_code,
      2);
}

TEST(Import, ClearGraspRealFramesKeepTheirDepthFailures) {
  testing::ScratchDir dir("e2e-import-cleargrasp");
  const fs::path source = testing::RealDataDir() / "cleargrasp_real_val_d435";
  const fs::path data = dir / "cg";
  const auto imported = testing::RunGlassbench("import cleargrasp " + source.string() +
                                               " --sensor realsense_d435 --out " + data.string());
  ASSERT_EQ(imported.exit_code, 0) << imported.output;
  const datasets::AnnotatedDataset ds = datasets::AnnotatedDataset::Open(data);
  EXPECT_EQ(ds.dataset().camera().intrinsics,
            (datasets::CameraIntrinsics{921, 921, 642, 359, 1280, 720}));
  const std::map<int, std::pair<double, double>> readme = {
      {80, {0.45, 0.92}}, {123, {0.22, 0.64}}, {130, {0.75, 0.92}}, {153, {0.58, 0.95}}};
  ASSERT_EQ(ds.dataset().scene(1).image_ids, (std::vector<int>{80, 123, 130, 153}));
  for (const auto& [im_id, expected] : readme) {
    const datasets::Observation obs = ds.dataset().LoadObservation(1, im_id);
    const datasets::GroundTruth gt = datasets::LoadGroundTruth(ds, 1, im_id);
    EXPECT_EQ(obs.sensor, "realsense_d435");
    // The raw depth is the EXR's to the 0.1 mm steps of the PNG.
    char name[64];
    std::snprintf(name, sizeof name, "%09d-transparent-depth-img.exr", im_id);
    cv::Mat raw = datasets::ReadExr(source / name);
    cv::extractChannel(raw, raw, 0);
    EXPECT_LE(cv::norm(raw, obs.depth, cv::NORM_INF), 0.5e-4) << im_id;
    int pixels = 0, missing = 0, bad = 0;
    for (int v = 0; v < obs.depth.rows; ++v) {
      for (int u = 0; u < obs.depth.cols; ++u) {
        const float truth = gt.depth_ideal.at<float>(v, u), z = obs.depth.at<float>(v, u);
        const bool transparent = gt.material_class.at<std::uint8_t>(v, u) ==
                                 static_cast<int>(datasets::MaterialClass::kTransparent);
        if (!transparent || !(truth > 0.0f)) continue;
        ++pixels;
        missing += z <= 0.0f;
        bad += z <= 0.0f || std::abs(z - truth) > 0.01f;
      }
    }
    ASSERT_GT(pixels, 10000) << im_id;
    EXPECT_NEAR(static_cast<double>(missing) / pixels, expected.first, 0.006) << im_id;
    EXPECT_NEAR(static_cast<double>(bad) / pixels, expected.second, 0.006) << im_id;
  }
}

// A float64 matrix as a NumPy .npy file (format version 1.0, C order), as numpy.save writes it.
void WriteNpy(const fs::path& path, const cv::Mat& m64) {
  std::string header = "{'descr': '<f8', 'fortran_order': False, 'shape': (" +
                       std::to_string(m64.rows) + ", " + std::to_string(m64.cols) + "), }";
  while ((10 + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  std::string bytes = "\x93NUMPY\x01";
  bytes += '\0';
  bytes += static_cast<char>(header.size() & 0xff);
  bytes += static_cast<char>(header.size() >> 8);
  bytes += header;
  bytes.append(reinterpret_cast<const char*>(m64.data), m64.total() * sizeof(double));
  testing::WriteText(path, bytes);
}

cv::Mat Millimetres(const cv::Mat& depth_m) {
  cv::Mat mm;
  depth_m.convertTo(mm, CV_16UC1, 1000.0);  // rounds to the nearest millimetre
  return mm;
}

// A TransCG-style capture written from a glassbench-rendered scene (so every answer is known):
// the layout of TransCG's own loader (datasets/transcg.py) and of the released dataset
// (camera_intrinsics/1-camIntrinsics-D435.npy, corrected_pose/OBJ.npy with ids from 0). The
// import gives back the images, the millimetre depths, the mask, the poses and the intrinsics
// exactly.
TEST(Import, TransCgCaptureRoundTripsExactly) {
  testing::ScratchDir dir("e2e-import-transcg");
  testing::WriteText(dir / "scene.yaml", R"(objects: [milk_box_2, glass]
frames: 2
seed: 5
sensor: {preset: realsense_d435, resolution: [160, 120]}
placement: {region: [[-0.1, -0.08], [0.1, 0.08]]}
)");
  const auto rendered = testing::RunGlassbench("render " + (dir / "scene.yaml").string() +
                                               " --spp 1 --quiet --out " + (dir / "sim").string());
  ASSERT_EQ(rendered.exit_code, 0) << rendered.output;
  const datasets::AnnotatedDataset sim = datasets::AnnotatedDataset::Open(dir / "sim");
  const datasets::CameraIntrinsics k = sim.dataset().camera().intrinsics;
  const fs::path src = dir / "transcg";
  testing::WriteText(src / "metadata.json",
                     R"({"total_scenes": 1, "perspective_num": 2, "train": [], "test": [1],
 "train_samples": 0, "test_samples": 2})");
  // Perspectives 3 and 7 of scene 1 (the rendered images 0 and 1).
  testing::WriteText(src / "scene1" / "metadata.json",
                     R"({"type": "cluttered", "split": "test",
 "D435_valid_perspective_list": [7, 3], "L515_valid_perspective_list": []})");
  cv::Mat kmat = (cv::Mat_<double>(3, 3) << k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
  fs::create_directories(src / "camera_intrinsics");
  WriteNpy(src / "camera_intrinsics" / "1-camIntrinsics-D435.npy", kmat);
  const std::map<int, int> perspective_of = {{0, 3}, {1, 7}};
  std::map<int, datasets::Observation> frames;
  std::map<int, datasets::GroundTruth> truths;
  for (const auto& [im_id, perspective] : perspective_of) {
    const fs::path p = src / "scene1" / std::to_string(perspective);
    fs::create_directories(p / "corrected_pose");
    const datasets::Observation obs = sim.dataset().LoadObservation(1, im_id);
    const datasets::GroundTruth gt = datasets::LoadGroundTruth(sim, 1, im_id);
    ASSERT_TRUE(cv::imwrite((p / "rgb1.png").string(), obs.rgb));
    ASSERT_TRUE(cv::imwrite((p / "depth1.png").string(), Millimetres(obs.depth)));
    ASSERT_TRUE(cv::imwrite((p / "depth1-gt.png").string(), Millimetres(gt.depth_ideal)));
    const cv::Mat mask =
        gt.material_class == static_cast<int>(datasets::MaterialClass::kTransparent);
    ASSERT_GT(cv::countNonZero(mask), 50) << "the glass is in view";
    ASSERT_TRUE(cv::imwrite((p / "depth1-gt-mask.png").string(), mask));
    for (const datasets::GtInstance& instance : gt.instances) {
      cv::Mat t = cv::Mat::eye(4, 4, CV_64F);
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) t.at<double>(i, j) = instance.cam_from_obj.rotation(i, j);
        t.at<double>(i, 3) = instance.cam_from_obj.translation[i];
      }
      // TransCG's object ids count from 0.
      WriteNpy(p / "corrected_pose" / (std::to_string(instance.obj_id - 1) + ".npy"), t);
    }
    frames[perspective] = obs;
    truths[perspective] = gt;
  }

  const fs::path data = dir / "imported";
  const auto imported =
      testing::RunGlassbench("import transcg " + src.string() + " --out " + data.string());
  ASSERT_EQ(imported.exit_code, 0) << imported.output;
  const datasets::AnnotatedDataset ds = datasets::AnnotatedDataset::Open(data);
  EXPECT_EQ(ds.dataset().camera().intrinsics, k);
  ASSERT_EQ(ds.dataset().scene(1).image_ids, (std::vector<int>{3, 7}));
  for (const auto& [perspective, original] : frames) {
    const datasets::Observation obs = ds.dataset().LoadObservation(1, perspective);
    const datasets::GroundTruth gt = datasets::LoadGroundTruth(ds, 1, perspective);
    const datasets::GroundTruth& truth = truths[perspective];
    EXPECT_EQ(obs.sensor, "realsense_d435");
    EXPECT_EQ(obs.intrinsics, k);
    EXPECT_EQ(cv::norm(obs.rgb, original.rgb, cv::NORM_INF), 0.0) << perspective;
    EXPECT_EQ(cv::norm(Millimetres(obs.depth), Millimetres(original.depth), cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(Millimetres(gt.depth_ideal), Millimetres(truth.depth_ideal), cv::NORM_INF),
              0.0);
    const auto transparent = static_cast<int>(datasets::MaterialClass::kTransparent);
    EXPECT_EQ(cv::countNonZero((gt.material_class == transparent) !=
                               (truth.material_class == transparent)),
              0);
    ASSERT_EQ(truth.instances.size(), 2u);
    ASSERT_EQ(gt.instances.size(), truth.instances.size());
    std::map<int, datasets::Rigid3d> expected;
    for (const datasets::GtInstance& i : truth.instances) expected[i.obj_id] = i.cam_from_obj;
    for (const datasets::GtInstance& i : gt.instances) {
      ASSERT_TRUE(expected.contains(i.obj_id));
      EXPECT_LT((i.cam_from_obj.rotation - expected[i.obj_id].rotation).norm(), 1e-12);
      EXPECT_LT((i.cam_from_obj.translation - expected[i.obj_id].translation).norm(), 1e-12);
    }
  }

  // A pose that is no rigid transform, and a missing mask, are named with the file.
  cv::Mat sheared = cv::Mat::eye(4, 4, CV_64F);
  sheared.at<double>(0, 1) = 0.5;
  WriteNpy(src / "scene1" / "3" / "corrected_pose" / "9.npy", sheared);
  const auto bad_pose = testing::RunGlassbench("import transcg " + src.string() + " --out " +
                                               (dir / "bad1").string());
  EXPECT_EQ(bad_pose.exit_code, 2);
  EXPECT_NE(bad_pose.output.find("corrected_pose/9.npy: not a rigid transform"), std::string::npos)
      << bad_pose.output;
  fs::remove(src / "scene1" / "3" / "corrected_pose" / "9.npy");
  fs::remove(src / "scene1" / "7" / "depth1-gt-mask.png");
  const auto no_mask = testing::RunGlassbench("import transcg " + src.string() + " --out " +
                                              (dir / "bad2").string());
  EXPECT_EQ(no_mask.exit_code, 2);
  EXPECT_NE(no_mask.output.find("7/depth1-gt-mask.png: missing"), std::string::npos)
      << no_mask.output;
  EXPECT_FALSE(fs::exists(dir / "bad2"));
}

TEST(Import, BadCapturesAndOutputsAreRefusedBeforeAnythingIsWritten) {
  testing::ScratchDir dir("e2e-import-bad");
  const auto unknown = testing::RunGlassbench("import tum " + WgSample().string() + " --out " +
                                              (dir / "a").string());
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.output.find("unknown format 'tum' (known: wg, cleargrasp, transcg)"),
            std::string::npos)
      << unknown.output;
  // A capture without its camera file.
  fs::create_directories(dir / "partial");
  fs::copy_file(WgSample() / "image.png", dir / "partial" / "image.png");
  const auto partial = testing::RunGlassbench("import wg " + (dir / "partial").string() +
                                              " --out " + (dir / "b").string());
  EXPECT_EQ(partial.exit_code, 2);
  EXPECT_NE(partial.output.find("partial/camera.yml: missing"), std::string::npos)
      << partial.output;
  EXPECT_FALSE(fs::exists(dir / "b"));
  // Into an existing dataset.
  ASSERT_EQ(
      testing::RunGlassbench("import wg " + WgSample().string() + " --out " + (dir / "c").string())
          .exit_code,
      0);
  const auto again =
      testing::RunGlassbench("import wg " + WgSample().string() + " --out " + (dir / "c").string());
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_NE(again.output.find("holds a dataset already"), std::string::npos) << again.output;
}

}  // namespace
}  // namespace glassbench
