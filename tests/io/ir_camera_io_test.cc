// The IR camera's files: ir_pattern/ (16-bit PNG) and the ir_* keys of scene_camera.json round-trip
// through DatasetWriter and BopDataset into the Observation; a dataset without rgb/ (a depth-only
// sensor) loads; malformed IR keys are clear errors.

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "glassbench/datasets/bop_dataset.h"
#include "glassbench/datasets/bop_format.h"
#include "glassbench/datasets/dataset_writer.h"
#include "glassbench/datasets/error.h"
#include "glassbench/datasets/ground_truth.h"
#include "test_support.h"

namespace glassbench::datasets {
namespace {

CameraIntrinsics Rgb() { return {500.0, 501.5, 31.5, 23.25, 64, 48}; }
CameraIntrinsics Ir() { return {250.0, 251.0, 15.5, 11.5, 32, 24}; }
Rigid3d RgbFromIr() {
  return Rigid3d(AxisAngle(Eigen::Vector3d(0.1, 1.0, 0.0), 0.01),
                 Eigen::Vector3d(-0.025, 0.0005, 0.001));
}

TEST(IrCameraFiles, SceneCameraIrKeysRoundTrip) {
  testing::ScratchDir dir("ir-scene-camera");
  SceneCamera cams;
  cams[0] = {Rgb(), 0.1, std::nullopt, IrCameraEntry{Ir(), RgbFromIr()}};
  cams[1] = {Rgb(), 0.1, std::nullopt};
  WriteSceneCamera(dir / "scene_camera.json", cams);
  const SceneCamera back = ReadSceneCamera(dir / "scene_camera.json", 64, 48);
  ASSERT_TRUE(back.at(0).ir.has_value());
  EXPECT_EQ(back.at(0).ir->intrinsics, Ir());
  EXPECT_EQ(back.at(0).ir->rgb_from_ir.rotation, RgbFromIr().rotation);
  EXPECT_EQ(back.at(0).ir->rgb_from_ir.translation, RgbFromIr().translation);
  EXPECT_FALSE(back.at(1).ir.has_value());
}

TEST(IrCameraFiles, DepthOnlyFrameWithIrPatternLoadsIntoTheObservation) {
  testing::ScratchDir dir("ir-dataset");
  BopCamera camera;
  camera.intrinsics = Rgb();
  camera.depth_scale = 0.1;
  Observation obs;
  obs.scene_id = 2;
  obs.im_id = 5;
  obs.intrinsics = Rgb();
  obs.depth = cv::Mat(48, 64, CV_32FC1, cv::Scalar(0.9));
  obs.ir_pattern = cv::Mat(24, 32, CV_16UC1);
  cv::randu(obs.ir_pattern, 0, 1024);
  obs.ir_intrinsics = Ir();
  obs.rgb_from_ir = RgbFromIr();
  GroundTruth gt;
  gt.scene_id = 2;
  gt.im_id = 5;
  {
    DatasetWriter writer(dir.path(), camera);
    writer.AddFrame(obs, gt);
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "test/000002/rgb"));
  const BopDataset ds = BopDataset::Open(dir.path());
  EXPECT_TRUE(ds.HasImageFiles(2, 5));
  const Observation back = ds.LoadObservation(2, 5);
  EXPECT_TRUE(back.rgb.empty());
  EXPECT_EQ(back.depth.size(), cv::Size(64, 48));
  ASSERT_EQ(back.ir_pattern.type(), CV_16UC1);
  EXPECT_EQ(cv::norm(back.ir_pattern, obs.ir_pattern, cv::NORM_INF), 0.0);
  ASSERT_TRUE(back.ir_intrinsics && back.rgb_from_ir);
  EXPECT_EQ(*back.ir_intrinsics, Ir());
  EXPECT_EQ(back.rgb_from_ir->translation, RgbFromIr().translation);

  // An ir_pattern/ image whose scene_camera.json lacks the IR camera, or of the wrong size.
  SceneCamera cams = ReadSceneCamera(dir / "test/000002/scene_camera.json", 64, 48);
  cams[5].ir->intrinsics.width = 40;
  WriteSceneCamera(dir / "test/000002/scene_camera.json", cams);
  GB_EXPECT_ERROR(BopDataset::Open(dir.path()).LoadObservation(2, 5), "ir_pattern/000005.png");
  cams[5].ir.reset();
  WriteSceneCamera(dir / "test/000002/scene_camera.json", cams);
  GB_EXPECT_ERROR(BopDataset::Open(dir.path()).LoadObservation(2, 5), "scene_camera.json",
                  "image 5", "no IR camera");
}

TEST(IrCameraFiles, MalformedIrKeysAreErrors) {
  testing::ScratchDir dir("ir-malformed");
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return dir / name;
  };
  const std::string k = R"("cam_K": [500, 0, 32, 0, 500, 24, 0, 0, 1])";
  GB_EXPECT_ERROR(
      ReadSceneCamera(
          write("a.json", "{\"0\": {" + k + R"(, "ir_cam_K": [250, 0, 16, 0, 250, 12, 0, 0, 1]}})"),
          64, 48),
      "a.json", "image 0", "must be given together");
  const std::string rest =
      R"(, "ir_R_rgb2ir": [1, 0, 0, 0, 1, 0, 0, 0, 1], "ir_t_rgb2ir": [-25, 0, 0])";
  GB_EXPECT_ERROR(
      ReadSceneCamera(
          write(
              "b.json",
              "{\"0\": {" + k +
                  R"(, "ir_cam_K": [250, 0, 16, 0, 250, 12, 0, 0, 1], "ir_resolution": [32.5, 24])" +
                  rest + "}}"),
          64, 48),
      "b.json", "ir_resolution", "whole numbers");
  GB_EXPECT_ERROR(
      ReadSceneCamera(
          write(
              "c.json",
              "{\"0\": {" + k +
                  R"(, "ir_cam_K": [250, 0, 16, 0, 250, 12, 0, 0, 1], "ir_resolution": [32, 24], "ir_R_rgb2ir": [2, 0, 0, 0, 1, 0, 0, 0, 1], "ir_t_rgb2ir": [-25, 0, 0]}})"),
          64, 48),
      "c.json", "ir_R_rgb2ir", "not a rotation");
}

}  // namespace
}  // namespace glassbench::datasets
