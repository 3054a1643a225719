// The detections side file (issue 14): every field round-trips (masks by their run lengths,
// positions through millimetres), empty fields stay unknown, and malformed files are errors naming
// FILE:LINE and the field.
#include "glassbench/datasets/detections.h"

#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "glassbench/datasets/error.h"
#include "test_support.h"

namespace glassbench::datasets {
namespace {

namespace fs = std::filesystem;

TEST(Detections, EveryFieldRoundTrips) {
  testing::ScratchDir dir("detections");
  Detection full;
  full.scene_id = 2;
  full.im_id = 7;
  full.obj_id = 0;
  full.label = "partly_transparent";
  full.score = 0.1 + 0.2;  // a double without a short decimal form
  full.box = {10, 20, 30, 40};
  full.position_in_cam = Eigen::Vector3d(0.0123, -0.04, 0.8811);
  full.mask = cv::Mat::zeros(48, 64, CV_8UC1);
  cv::circle(full.mask, {30, 20}, 9, cv::Scalar(255), cv::FILLED);
  full.mask.at<std::uint8_t>(0, 0) = 255;    // a run at the very start
  full.mask.at<std::uint8_t>(47, 63) = 255;  // and at the very end
  Detection bare;
  bare.scene_id = 2;
  bare.im_id = 8;
  bare.obj_id = 5;
  bare.label = "my label 2";
  WriteDetections(dir.path() / "r.detections.csv", {full, bare});
  const std::vector<Detection> back = ReadDetections(dir.path() / "r.detections.csv");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].scene_id, 2);
  EXPECT_EQ(back[0].im_id, 7);
  EXPECT_EQ(back[0].label, "partly_transparent");
  EXPECT_EQ(back[0].score, full.score);
  EXPECT_EQ(back[0].box, full.box);
  ASSERT_TRUE(back[0].position_in_cam);
  EXPECT_NEAR((*back[0].position_in_cam - *full.position_in_cam).norm(), 0.0, 1e-15);
  ASSERT_EQ(back[0].mask.size(), full.mask.size());
  EXPECT_EQ(cv::countNonZero(back[0].mask != full.mask), 0);
  EXPECT_EQ(back[1].obj_id, 5);
  EXPECT_EQ(back[1].label, "my label 2");
  EXPECT_EQ(back[1].box, PixelBox{});
  EXPECT_FALSE(back[1].position_in_cam);
  EXPECT_TRUE(back[1].mask.empty());
  // An empty and a full mask.
  for (const cv::Mat& m :
       {cv::Mat(cv::Mat::zeros(3, 4, CV_8UC1)), cv::Mat(3, 4, CV_8UC1, cv::Scalar(255))}) {
    const cv::Mat decoded = DecodeMaskRuns(EncodeMaskRuns(m), "test");
    EXPECT_EQ(cv::countNonZero(decoded != m), 0) << EncodeMaskRuns(m);
  }
  EXPECT_EQ(EncodeMaskRuns(cv::Mat(2, 2, CV_8UC1, cv::Scalar(255))), "2x2:0 4");
}

TEST(Detections, MalformedFilesAreErrorsNamingLineAndField) {
  testing::ScratchDir dir("detections-bad");
  const std::string header = "scene_id,im_id,obj_id,label,score,box,position,mask\n";
  struct Case {
    std::string text;
    std::vector<std::string> message;
  };
  const std::vector<Case> cases = {
      {"", {"empty"}},
      {"scene,im\n", {":1", "expected the header"}},
      {header + "1,0,0,glass,0.5,,\n", {":2", "expected 8 comma-separated fields"}},
      {header + "1,0,0,glass,x,,,\n", {":2", "field score", "'x'"}},
      {header + "1,0,-1,glass,0.5,,,\n", {":2", "non-negative"}},
      {header + "1,0,0,gl\"ass,0.5,,,\n", {":2", "field label"}},
      {header + "1,0,0,glass,0.5,1 2 3,,\n", {":2", "field box", "4"}},
      {header + "1,0,0,glass,0.5,1 2 -3 4,,\n", {":2", "field box", "negative"}},
      // Found by tests/fuzz/results_csv_fuzz.cc: a box beyond int was an undefined cast.
      {header + "1,0,0,glass,0.5,6.66667e+32 2 3 4,,\n", {":2", "field box", "+-1000000"}},
      {header + "1,0,0,glass,0.5,,1 2,\n", {":2", "field position", "3"}},
      {header + "1,0,0,glass,0.5,,,4x2:3 3\n", {":2", "field mask", "6 of 8"}},
      {header + "1,0,0,glass,0.5,,,4x2:3 9\n", {":2", "field mask", "exceed"}},
      {header + "1,0,0,glass,0.5,,,42\n", {":2", "field mask", "WxH"}},
      // Found by tests/fuzz/image_fuzz.cc: the size was allocated before the runs were read.
      {header + "1,0,0,glass,0.5,,,40000x30000:1200000000\n", {":2", "field mask", "16777216"}},
      {header + "\n1,9,0,glass,0.5,,,\n", {":3", "scene 1 image 9", "not in the dataset"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    const fs::path path = dir.path() / "r.detections.csv";
    testing::WriteText(path, c.text);
    try {
      ReadDetections(path, {{1, 0}});
      ADD_FAILURE() << "no error";
    } catch (const Error& e) {
      for (const std::string& part : c.message) {
        EXPECT_NE(std::string(e.what()).find(part), std::string::npos)
            << e.what() << " lacks " << part;
      }
    }
  }
  Detection bad;
  bad.label = "a,b";
  GB_EXPECT_ERROR(WriteDetections(dir.path() / "w.csv", {bad}), "label 'a,b'");
}

}  // namespace
}  // namespace glassbench::datasets
