// datasets/frame_statistics.h on frames whose answers are known by construction: the hole-size
// histogram of painted holes, the registration mask's bands, and the depth-edge runs against the
// shadow and the disocclusion a step's geometry makes.

#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "glassbench/datasets/frame_statistics.h"

namespace glassbench::datasets {
namespace {

TEST(FrameStatistics, HoleHistogramCountsPaintedHolesInTheirBins) {
  cv::Mat depth(100, 100, CV_32FC1, cv::Scalar(1.0f));
  depth.at<float>(10, 10) = 0.0f;                        // 1 px
  depth(cv::Rect(30, 30, 2, 2)).setTo(0.0f);             // 4 px
  depth(cv::Rect(50, 50, 10, 10)).setTo(std::nanf(""));  // 100 px, NaN = none
  const DepthHoleStatistics s = MeasureDepthHoles(depth);
  EXPECT_EQ(s.pixels, 10000);
  EXPECT_EQ(s.holes, 3);
  EXPECT_NEAR(s.invalid_fraction, 105.0 / 10000, 1e-12);
  EXPECT_NEAR(s.hole_share[0], 1.0 / 3, 1e-12);
  EXPECT_NEAR(s.hole_share[1], 1.0 / 3, 1e-12);
  EXPECT_NEAR(s.hole_share[4], 1.0 / 3, 1e-12);
  // Ignored pixels are not counted and cut the holes they cover.
  cv::Mat ignore(depth.size(), CV_8UC1, cv::Scalar(0));
  ignore(cv::Rect(50, 50, 10, 10)).setTo(255);
  const DepthHoleStatistics t = MeasureDepthHoles(depth, ignore);
  EXPECT_EQ(t.pixels, 9900);
  EXPECT_EQ(t.holes, 2);
}

TEST(FrameStatistics, RegistrationMaskBandsHaveTheirWidths) {
  cv::Mat mask(120, 160, CV_8UC1, cv::Scalar(0));
  mask(cv::Rect(0, 0, 7, 120)).setTo(255);          // left 7
  mask(cv::Rect(160 - 20, 0, 20, 120)).setTo(255);  // right 20
  mask(cv::Rect(0, 0, 160, 11)).setTo(255);         // top 11
  const RegistrationMaskStatistics s = MeasureRegistrationMask(mask);
  EXPECT_EQ(s.left, 7);
  EXPECT_EQ(s.right, 20);
  EXPECT_EQ(s.top, 11);
  EXPECT_EQ(s.bottom, 0);
  EXPECT_EQ(s.right_spread, 0);
  EXPECT_NEAR(s.fraction, static_cast<double>(cv::countNonZero(mask)) / mask.total(), 1e-12);
}

// A background plane at z_far with a foreground block at z_near in its middle, the projector to
// the right: the background's shadow on the block's left is f b_s (1/z_near - 1/z_far) px wide,
// the disocclusion on its right f b_p (...) px; `extra` px more are cut on each side.
cv::Mat StepFrame(double fx, double b_s, double b_p, double z_near, double z_far, int extra) {
  cv::Mat depth(60, 200, CV_32FC1, cv::Scalar(static_cast<float>(z_far)));
  const int x0 = 80, x1 = 120;  // the block's columns [x0, x1)
  depth(cv::Rect(x0, 10, x1 - x0, 40)).setTo(static_cast<float>(z_near));
  const double d = 1.0 / z_near - 1.0 / z_far;
  const int shadow = static_cast<int>(std::lround(fx * b_s * d)) + extra;
  const int parallax = static_cast<int>(std::lround(fx * b_p * d)) + extra;
  depth(cv::Rect(x0 - shadow, 10, shadow, 40)).setTo(0.0f);
  depth(cv::Rect(x1, 10, parallax, 40)).setTo(0.0f);
  return depth;
}

TEST(FrameStatistics, DepthEdgeRunsMeasureWhatIsLostBeyondTheGeometry) {
  const double fx = 525.0, b_s = 0.05, b_p = 0.025, z_near = 0.7, z_far = 1.1;
  const double d = 1.0 / z_near - 1.0 / z_far;  // 14.3 px of shadow, 7.1 of disocclusion
  for (int extra : {0, 3}) {
    const DepthEdgeRunStatistics s =
        MeasureDepthEdgeRuns(StepFrame(fx, b_s, b_p, z_near, z_far, extra), fx, b_s, b_p);
    EXPECT_EQ(s.shadow_runs, 40) << extra;  // one per row of the block
    EXPECT_EQ(s.parallax_runs, 40) << extra;
    // The painted widths are rounded: within half a pixel of `extra` (the depths are floats).
    EXPECT_NEAR(s.shadow_excess_px, extra + std::lround(fx * b_s * d) - fx * b_s * d, 1e-4);
    EXPECT_NEAR(s.parallax_excess_px, extra + std::lround(fx * b_p * d) - fx * b_p * d, 1e-4);
    EXPECT_LE(std::abs(s.shadow_excess_px - extra), 0.5);
  }
  // Runs touching ignored pixels, jumps under 2 cm and the image border are left out.
  cv::Mat depth = StepFrame(fx, b_s, b_p, z_near, z_far, 0);
  cv::Mat ignore(depth.size(), CV_8UC1, cv::Scalar(0));
  ignore(cv::Rect(0, 10, 75, 20)).setTo(255);  // covers the left runs of rows 10-29
  const DepthEdgeRunStatistics s = MeasureDepthEdgeRuns(depth, fx, b_s, b_p, ignore);
  EXPECT_EQ(s.shadow_runs, 20);
  EXPECT_EQ(s.parallax_runs, 40);
  const DepthEdgeRunStatistics flat =
      MeasureDepthEdgeRuns(StepFrame(fx, b_s, b_p, 1.09, 1.1, 2), fx, b_s, b_p);
  EXPECT_EQ(flat.shadow_runs + flat.parallax_runs, 0);
}

}  // namespace
}  // namespace glassbench::datasets
