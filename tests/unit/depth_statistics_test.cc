// SENSORS.md's depth statistic on transparent objects (datasets/depth_statistics.h) on hand-made
// frames whose answer is counted by hand, pooled over two frames, and on malformed input.

#include <cmath>
#include <limits>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "glassbench/datasets/depth_statistics.h"
#include "glassbench/datasets/error.h"
#include "test_support.h"

namespace glassbench::datasets {
namespace {

// A 4x2 frame with ideal depth 1 m: row 0 is the mask. Pixel (0,0) has no depth, (1,0) NaN,
// (2,0) reads 1.005 m (within 1 cm, behind), (3,0) 1.05 m (wrong, behind); row 1 is outside the
// mask and reads nonsense.
struct Frame {
  cv::Mat depth = cv::Mat(2, 4, CV_32FC1, cv::Scalar(7.0));
  cv::Mat ideal = cv::Mat(2, 4, CV_32FC1, cv::Scalar(1.0));
  cv::Mat mask = cv::Mat(2, 4, CV_8UC1, cv::Scalar(0));
  Frame() {
    mask.row(0).setTo(255);
    depth.at<float>(0, 0) = 0.0f;
    depth.at<float>(0, 1) = std::numeric_limits<float>::quiet_NaN();
    depth.at<float>(0, 2) = 1.005f;
    depth.at<float>(0, 3) = 1.05f;
  }
};

TEST(DepthErrorPool, CountsByHand) {
  const Frame f;
  DepthErrorPool pool(10.0);
  pool.Add(f.depth, f.ideal, f.mask);
  const DepthErrorStatistic s = pool.Result();
  EXPECT_EQ(s.pixels, 4);
  EXPECT_DOUBLE_EQ(s.missing, 0.5);
  EXPECT_DOUBLE_EQ(s.missing_or_wrong, 0.75);
  // Two errors, 0.005 and 0.05 m: the upper median.
  EXPECT_NEAR(s.median_error_m, 0.05, 1e-6);
  EXPECT_DOUBLE_EQ(s.behind, 1.0);
  EXPECT_NEAR(s.median_gap_px, 10.0 * (1.0 - 1.0 / 1.05), 1e-6);
}

TEST(DepthErrorPool, PoolsFramesPixelByPixelAndSkipsPixelsWithoutIdealDepth) {
  Frame a, b;
  // b: every masked pixel reads 0.99 m (within 1 cm, in front); one has no ideal depth.
  b.depth.row(0).setTo(0.99);
  b.ideal.at<float>(0, 0) = 0.0f;
  DepthErrorPool pool;  // no f b: no gap
  pool.Add(a.depth, a.ideal, a.mask);
  pool.Add(b.depth, b.ideal, b.mask);
  const DepthErrorStatistic s = pool.Result();
  EXPECT_EQ(s.pixels, 7);
  EXPECT_DOUBLE_EQ(s.missing, 2.0 / 7.0);
  EXPECT_DOUBLE_EQ(s.missing_or_wrong, 3.0 / 7.0);
  EXPECT_DOUBLE_EQ(s.behind, 2.0 / 5.0);
  EXPECT_NEAR(s.median_error_m, 0.01, 1e-6);  // of 0.005, 0.05, 0.01, 0.01, 0.01
  EXPECT_EQ(s.median_gap_px, 0.0);
  EXPECT_EQ(DepthErrorPool().Result().pixels, 0);
}

TEST(DepthErrorPool, RejectsMismatchedImages) {
  const Frame f;
  DepthErrorPool pool;
  GB_EXPECT_ERROR(pool.Add(f.depth, f.ideal, cv::Mat(3, 4, CV_8UC1, cv::Scalar(0))),
                  "DepthErrorPool::Add", "one size", "4x3");
  cv::Mat depth16;
  f.depth.convertTo(depth16, CV_16UC1);
  GB_EXPECT_ERROR(pool.Add(depth16, f.ideal, f.mask), "DepthErrorPool::Add", "CV_32FC1");
}

}  // namespace
}  // namespace glassbench::datasets
