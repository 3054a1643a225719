// The sensor-realism stages of simulator/sensor_realism.h, each against its analytic property:
// the noise sigma of a flat patch, the 10-90 % rise of a blurred step edge, the Bayer mosaic's
// layout and round trip, the seeded per-frame gains, JPEG's error against its quality, the lateral
// noise's Gaussian tail at a step, the correlated noise's sigma and window correlation, the edge
// holes' width, the speckle holes' density and size distribution, the low-albedo dropout
// probability, and the registration shift (baseline parallax) of a known plane edge. Then the
// scene YAML keys, and the realistic presets' determinism over thread counts.

#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "glassbench/datasets/error.h"
#include "glassbench/datasets/frame_statistics.h"
#include "glassbench/datasets/object_library.h"
#include "glassbench/scenarios/scene_yaml.h"
#include "glassbench/simulator/optics.h"
#include "glassbench/simulator/renderer.h"
#include "glassbench/simulator/sampler.h"
#include "glassbench/simulator/sensor_realism.h"
#include "test_support.h"

namespace glassbench::sim {
namespace {

double Phi(double x) { return 0.5 * std::erfc(-x / std::numbers::sqrt2); }

void MeanStd(const cv::Mat& m, double* mean, double* stddev) {
  cv::Scalar mu, sigma;
  cv::meanStdDev(m, mu, sigma);
  *mean = mu[0];
  *stddev = sigma[0];
}

// The a-b rise (10-90 % by default), px, of a monotone profile from lo to hi (linear interpolation
// of the crossings).
double Rise(const std::vector<double>& p, double lo, double hi, double a = 0.1, double b = 0.9) {
  auto crossing = [&](double level) {
    for (std::size_t i = 1; i < p.size(); ++i)
      if (p[i - 1] < level && p[i] >= level)
        return (i - 1) + (level - p[i - 1]) / (p[i] - p[i - 1]);
    return -1.0;
  };
  return crossing(lo + b * (hi - lo)) - crossing(lo + a * (hi - lo));
}

TEST(SensorRealism, ShotAndReadNoiseHaveTheirSigmaOnAFlatPatch) {
  for (const double value : {20.0, 100.0}) {
    cv::Mat patch(200, 200, CV_32FC1, cv::Scalar(value));
    AddShotReadNoise(patch, 4.0, 2.0, 11);
    double mean = 0.0, sigma = 0.0;
    MeanStd(patch, &mean, &sigma);
    const double expected = std::sqrt(value / 4.0 + 4.0);
    EXPECT_NEAR(sigma, expected, 0.03 * expected) << value;
    EXPECT_NEAR(mean, value, 0.05);
  }
  // Read noise alone is flat in the signal.
  cv::Mat dark(200, 200, CV_32FC1, cv::Scalar(50.0)), bright(200, 200, CV_32FC1, cv::Scalar(150.0));
  AddShotReadNoise(dark, 0.0, 3.0, 1);
  AddShotReadNoise(bright, 0.0, 3.0, 1);
  double m = 0.0, s_dark = 0.0, s_bright = 0.0;
  MeanStd(dark, &m, &s_dark);
  MeanStd(bright, &m, &s_bright);
  EXPECT_NEAR(s_dark, 3.0, 0.1);
  EXPECT_NEAR(s_bright, 3.0, 0.1);
}

TEST(SensorRealism, BlurOfAStepEdgeRisesOverTheGaussianWidth) {
  for (const double sigma : {1.0, 2.0}) {
    cv::Mat edge(40, 80, CV_32FC1, cv::Scalar(50.0));
    edge(cv::Rect(40, 0, 40, 40)).setTo(200.0);
    const cv::Mat blurred = BlurOptics(edge, sigma);
    std::vector<double> row;
    for (int x = 0; x < 80; ++x) row.push_back(blurred.at<float>(20, x));
    // A Gaussian's 10-90 % rise, 2 x 1.2816 sigma; within 0.12 px, what reading the crossings
    // by linear interpolation between pixel samples costs (2.657 px at sigma 1, 5.100 at 2).
    EXPECT_NEAR(Rise(row, 50.0, 200.0), 2.0 * 1.2816 * sigma, 0.12) << sigma;
  }
  const cv::Mat flat(10, 10, CV_32FC1, cv::Scalar(7.0));
  EXPECT_EQ(cv::countNonZero(BlurOptics(flat, 0.0) != flat), 0);
}

TEST(SensorRealism, HaloPsfRisesAsTheMixtureOfTwoGaussians) {
  // A step under (1 - w) G(s1) + w G(s2) is (1 - w) Phi(x / s1) + w Phi(x / s2); its crossings of
  // q solved by bisection, against the blurred image's (within 0.12 px, the sampling's cost as
  // above: 0.05 and 0.03 px here). The halo widens the 10-90 % rise more than the 25-75 % rise:
  // their ratio falls below one Gaussian's 1.349 / 2.563 = 0.526.
  const double s1 = 1.5, s2 = 4.0, w = 0.3;
  auto level = [&](double x) { return (1.0 - w) * Phi(x / s1) + w * Phi(x / s2); };
  auto solve = [&](double q) {
    double lo = -30.0, hi = 30.0;
    for (int i = 0; i < 100; ++i) (level(0.5 * (lo + hi)) < q ? lo : hi) = 0.5 * (lo + hi);
    return 0.5 * (lo + hi);
  };
  cv::Mat edge(40, 120, CV_32FC1, cv::Scalar(50.0));
  edge(cv::Rect(60, 0, 60, 40)).setTo(200.0);
  const cv::Mat blurred = BlurOptics(edge, s1, s2, w);
  std::vector<double> row;
  for (int x = 0; x < 120; ++x) row.push_back(blurred.at<float>(20, x));
  const double rise_10_90 = solve(0.9) - solve(0.1), rise_25_75 = solve(0.75) - solve(0.25);
  EXPECT_NEAR(Rise(row, 50.0, 200.0), rise_10_90, 0.12);
  EXPECT_NEAR(Rise(row, 50.0, 200.0, 0.25, 0.75), rise_25_75, 0.12);
  EXPECT_GT(rise_10_90, 2.563 * s1 + 1.0);   // the halo's tails
  EXPECT_LT(rise_25_75 / rise_10_90, 0.49);  // a core's middle (0.474 here)
  // Weight 0 is the single Gaussian.
  EXPECT_EQ(cv::countNonZero(BlurOptics(edge, s1, s2, 0.0) != BlurOptics(edge, s1)), 0);
  RgbRealismOptions bad;
  bad.blur_sigma_px = 2.0;
  bad.blur_halo_sigma_px = 1.0;
  bad.blur_halo_weight = 0.3;
  std::string error;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("blur_halo_sigma_px"), std::string::npos) << error;
}

TEST(SensorRealism, BayerMosaicIsRggbAndDemosaicingKeepsFlatColours) {
  const cv::Mat colour(32, 32, CV_32FC3, cv::Scalar(40.0, 120.0, 200.0));  // B G R
  const cv::Mat mosaic = BayerMosaicRggb(colour);
  EXPECT_FLOAT_EQ(mosaic.at<float>(0, 0), 200.0f);  // R
  EXPECT_FLOAT_EQ(mosaic.at<float>(0, 1), 120.0f);  // G
  EXPECT_FLOAT_EQ(mosaic.at<float>(1, 0), 120.0f);  // G
  EXPECT_FLOAT_EQ(mosaic.at<float>(1, 1), 40.0f);   // B
  const cv::Mat back = DemosaicRggb(mosaic);
  for (int y = 2; y < 30; ++y) {
    for (int x = 2; x < 30; ++x) {
      const cv::Vec3f v = back.at<cv::Vec3f>(y, x);
      ASSERT_NEAR(v[0], 40.0, 0.5) << x << "," << y;
      ASSERT_NEAR(v[1], 120.0, 0.5) << x << "," << y;
      ASSERT_NEAR(v[2], 200.0, 0.5) << x << "," << y;
    }
  }
}

TEST(SensorRealism, ExposureAndWhiteBalanceJitterIsSeededPerFrame) {
  RgbRealismOptions o;
  o.exposure_jitter = 0.2;
  o.white_balance_jitter = 0.1;
  EXPECT_EQ(ExposureWhiteBalanceGains(o, 5), ExposureWhiteBalanceGains(o, 5));
  EXPECT_NE(ExposureWhiteBalanceGains(o, 5), ExposureWhiteBalanceGains(o, 6));
  // log gains over many frames: exposure N(0, 0.2); red / green N(0, 0.1).
  double sum_e = 0.0, sum_e2 = 0.0, sum_r2 = 0.0;
  const int n = 4000;
  for (int f = 0; f < n; ++f) {
    const Eigen::Vector3d g = ExposureWhiteBalanceGains(o, 1000 + f);
    const double e = std::log(g[1]), r = std::log(g[2] / g[1]);
    sum_e += e;
    sum_e2 += e * e;
    sum_r2 += r * r;
  }
  EXPECT_NEAR(sum_e / n, 0.0, 0.02);
  EXPECT_NEAR(std::sqrt(sum_e2 / n), 0.2, 0.01);
  EXPECT_NEAR(std::sqrt(sum_r2 / n), 0.1, 0.005);
  o = RgbRealismOptions{};
  EXPECT_EQ(ExposureWhiteBalanceGains(o, 5), Eigen::Vector3d(1.0, 1.0, 1.0));
}

TEST(SensorRealism, ExposureScalesTheLinearImageAndSaturates) {
  // exposure e: each pixel's linear value times e (noise, blur and mosaic off), through the sRGB
  // curve; what exceeds full scale saturates at 255. The jitter's gains are relative to it.
  cv::Mat image(8, 3, CV_8UC3);
  for (int x = 0; x < 3; ++x) image.col(x).setTo(cv::Scalar::all(std::array{30, 90, 200}[x]));
  RgbRealismOptions o;
  o.exposure = 2.5;
  const cv::Mat out = ApplyRgbRealism(image, datasets::CameraIntrinsics{}, o, 3);
  for (int x = 0; x < 3; ++x) {
    const double linear = 255.0 * SrgbToLinear(image.at<cv::Vec3b>(0, x)[0] / 255.0);
    const double expected =
        255.0 * LinearToSrgb(std::min(1.0, 2.5 * linear / 255.0));  // 200: saturated
    EXPECT_NEAR(out.at<cv::Vec3b>(4, x)[1], expected, 1.0) << x;
  }
  EXPECT_EQ(out.at<cv::Vec3b>(4, 2)[1], 255);
  o.exposure_jitter = 0.2;
  EXPECT_NEAR(ExposureWhiteBalanceGains(o, 5)[1] / 2.5,
              ExposureWhiteBalanceGains(RgbRealismOptions{.exposure_jitter = 0.2}, 5)[1], 1e-12);
  o.exposure = 0.0;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("exposure must lie in (0, 100]"), std::string::npos) << error;
}

TEST(SensorRealism, JpegErrorFallsWithQuality) {
  cv::Mat image(64, 64, CV_8UC3);
  cv::randu(image, cv::Scalar::all(0), cv::Scalar::all(255));
  auto error = [&](int quality) {
    return cv::norm(JpegRoundTrip(image, quality), image, cv::NORM_L2);
  };
  EXPECT_LT(error(95), error(60));
  EXPECT_LT(error(60), error(20));
  EXPECT_GT(error(20), 0.0);
}

// Residual lens distortion: a small bright spot the pinhole image shows at x appears at
// K distort(K^-1 x) (cv::projectPoints with the coefficients) within a tenth of a pixel, barrel
// distortion (k1 < 0) pulling it toward the centre; zero coefficients copy the image unchanged.
TEST(SensorRealism, LensDistortionMovesAPointAsTheBrownConradyModel) {
  const datasets::CameraIntrinsics k{525.0, 525.0, 319.5, 239.5, 640, 480};
  const std::array<double, 5> distortion = {-0.12, 0.03, 0.001, -0.0005, 0.0};
  const cv::Matx33d camera(k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
  for (const cv::Point2d x :
       {cv::Point2d(520.0, 400.0), cv::Point2d(100.0, 80.0), cv::Point2d(330.0, 250.0)}) {
    cv::Mat image(480, 640, CV_32FC1, cv::Scalar(0.0));
    for (int v = 0; v < 480; ++v)
      for (int u = 0; u < 640; ++u)
        image.at<float>(v, u) = static_cast<float>(
            std::exp(-((u - x.x) * (u - x.x) + (v - x.y) * (v - x.y)) / (2.0 * 1.5 * 1.5)));
    const cv::Mat out = ApplyLensDistortion(image, k, distortion);
    double sum = 0.0, su = 0.0, sv = 0.0;
    for (int v = 0; v < 480; ++v) {
      for (int u = 0; u < 640; ++u) {
        const double w = out.at<float>(v, u);
        sum += w;
        su += w * u;
        sv += w * v;
      }
    }
    ASSERT_GT(sum, 1.0);
    std::vector<cv::Point3d> ray = {{(x.x - k.cx) / k.fx, (x.y - k.cy) / k.fy, 1.0}};
    std::vector<cv::Point2d> expected;
    cv::projectPoints(ray, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), camera,
                      std::vector<double>(distortion.begin(), distortion.end()), expected);
    EXPECT_NEAR(su / sum, expected[0].x, 0.1) << x;
    EXPECT_NEAR(sv / sum, expected[0].y, 0.1) << x;
    const double r_in = std::hypot(x.x - k.cx, x.y - k.cy);
    const double r_out = std::hypot(su / sum - k.cx, sv / sum - k.cy);
    if (r_in > 100.0) {
      EXPECT_LT(r_out, r_in - 5.0) << x;  // barrel: toward the centre
    }
  }
  cv::Mat image(48, 64, CV_8UC3);
  cv::randu(image, cv::Scalar::all(0), cv::Scalar::all(255));
  const cv::Mat same = ApplyLensDistortion(image, k, {0.0, 0.0, 0.0, 0.0, 0.0});
  EXPECT_EQ(cv::norm(same, image, cv::NORM_INF), 0.0);
  RgbRealismOptions options;
  options.distortion[0] = 1.5;
  std::string why;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_NE(why.find("distortion"), std::string::npos) << why;
}

TEST(SensorRealism, OffLeavesTheImagesUntouched) {
  cv::Mat image(16, 16, CV_8UC3);
  cv::randu(image, cv::Scalar::all(0), cv::Scalar::all(255));
  const cv::Mat out = ApplyRgbRealism(image, {500, 500, 8, 8, 16, 16}, RgbRealismOptions{}, 3);
  EXPECT_EQ(out.data, image.data);  // the same image, not even a copy
  const cv::Mat depth(16, 16, CV_32FC1, cv::Scalar(1.0));
  const DepthRealismResult r = ApplyDepthRealism(depth, cv::Mat(), {500, 500, 8, 8, 16, 16}, 37.5,
                                                 9, 0.125, DepthRealismOptions{}, 3);
  EXPECT_EQ(r.depth.data, depth.data);
  // The sRGB conversions are inverse on every 8-bit level.
  cv::Mat levels(1, 256, CV_8UC3);
  for (int i = 0; i < 256; ++i) levels.at<cv::Vec3b>(0, i) = cv::Vec3b(i, i, i);
  EXPECT_EQ(cv::norm(LinearDnToSrgb(SrgbToLinearDn(levels)), levels, cv::NORM_INF), 0.0);
}

const datasets::CameraIntrinsics kCamera{580.0, 580.0, 319.5, 239.5, 640, 480};

TEST(SensorRealism, LateralNoiseSigmaFollowsNguyen) {
  EXPECT_DOUBLE_EQ(LateralNoiseSigmaPx(0.0), 0.8);
  EXPECT_NEAR(LateralNoiseSigmaPx(std::numbers::pi / 3), 0.8 + 0.035 * 2.0, 1e-12);
}

TEST(SensorRealism, LateralNoiseMovesAStepEdgeByAGaussianTail) {
  // Near plane (1 m) left of column 320, far plane (2 m) right: a far pixel k columns right of the
  // edge takes the near depth when its displacement is below -(k - 0.5) px (rounding), with
  // probability Phi(-(k - 0.5) / sigma); both planes face the camera (sigma = scale x 0.8 px).
  cv::Mat depth(480, 640, CV_32FC1, cv::Scalar(2.0));
  depth(cv::Rect(0, 0, 320, 480)).setTo(1.0);
  const double scale = 2.0, sigma = scale * 0.8;
  const cv::Mat noisy = LateralNoise(depth, kCamera, scale, 17);
  for (const int k : {2, 3}) {
    int flipped = 0;
    for (int y = 10; y < 470; ++y) flipped += noisy.at<float>(y, 320 + k - 1) == 1.0f;
    const double expected = Phi(-(k - 0.5) / sigma);
    EXPECT_NEAR(flipped / 460.0, expected, 4.0 * std::sqrt(expected / 460.0) + 0.005) << k;
  }
  // Far from the edge nothing changes.
  EXPECT_EQ(cv::countNonZero(noisy(cv::Rect(400, 0, 240, 480)) != 2.0f), 0);
}

TEST(SensorRealism, CorrelatedLateralNoiseKeepsItsSigmaAndMovesNeighboursTogether) {
  // The step edge of the test above, 4000 rows tall: with the displacements correlated over c px
  // the far pixel k columns right of the edge still flips with probability Phi(-(k - 0.5) / sigma)
  // (each displacement is standard-normal), but flips come in runs along the edge: the next row
  // flips with it far more often than chance. Per pixel (c = 0) the rows are independent.
  cv::Mat depth(4000, 64, CV_32FC1, cv::Scalar(2.0));
  depth(cv::Rect(0, 0, 32, 4000)).setTo(1.0);
  // A long focal length: every ray meets the planes at normal incidence (sigma = scale x 0.8).
  const datasets::CameraIntrinsics camera{58000.0, 58000.0, 31.5, 1999.5, 64, 4000};
  // k = 3: the pixel at k = 1 takes its incidence from a neighbour across the jump (a larger
  // sigma); at k = 3 both neighbours lie on the far plane.
  const double scale = 2.0, sigma = scale * 0.8;
  const int k = 3;
  for (const double c : {0.0, 3.0}) {
    // Eight seeds: along the edge a correlated field holds about 3980 / (2 sqrt(pi) c) = 375
    // independent draws per seed.
    int flipped = 0, both = 0, rows = 0;
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
      const cv::Mat noisy = LateralNoise(depth, camera, scale, seed, nullptr, c);
      for (int y = 10; y < 3990; ++y, ++rows) {
        const bool f = noisy.at<float>(y, 32 + k - 1) == 1.0f;
        flipped += f;
        both += f && noisy.at<float>(y + 1, 32 + k - 1) == 1.0f;
      }
    }
    const double p = static_cast<double>(flipped) / rows, expected = Phi(-(k - 0.5) / sigma);
    const double independent = c > 0.0 ? rows / (2.0 * std::sqrt(std::numbers::pi) * c) : rows;
    EXPECT_NEAR(p, expected, 4.0 * std::sqrt(expected * (1.0 - expected) / independent)) << c;
    const double next_given_this = flipped > 0 ? static_cast<double>(both) / flipped : 0.0;
    if (c > 0.0) {
      EXPECT_GT(next_given_this, 0.6) << "runs along the edge";
    } else {
      EXPECT_NEAR(next_given_this, expected, 0.1) << "independent rows";
    }
  }
}

TEST(SensorRealism, CorrelatedNoiseHasItsSigmaAndTheWindowCorrelation) {
  const double fb = 580.0 * 0.075, sigma = 0.3;
  const int window = 9;
  const cv::Mat plane(480, 640, CV_32FC1, cv::Scalar(1.0));
  const cv::Mat noisy = CorrelatedDisparityNoise(plane, fb, sigma, window, 0.0, 23);
  cv::Mat error(plane.size(), CV_64FC1);
  for (int y = 0; y < 480; ++y)
    for (int x = 0; x < 640; ++x) error.at<double>(y, x) = fb / noisy.at<float>(y, x) - fb;
  double mean = 0.0, s = 0.0;
  MeanStd(error, &mean, &s);
  EXPECT_NEAR(s, sigma, 0.05 * sigma);
  auto correlation = [&](int lag) {
    double sum = 0.0;
    int n = 0;
    for (int y = 20; y < 460; ++y)
      for (int x = 20; x + lag < 620; ++x, ++n)
        sum += (error.at<double>(y, x) - mean) * (error.at<double>(y, x + lag) - mean);
    return sum / n / (s * s);
  };
  // A box of n: neighbours one pixel apart share (n - 1) / n of their window, n apart none.
  EXPECT_NEAR(correlation(1), (window - 1.0) / window, 0.03);
  EXPECT_NEAR(correlation(window), 0.0, 0.05);
  // Quantised to the sensor's steps.
  const cv::Mat steps = CorrelatedDisparityNoise(plane, fb, sigma, window, 0.125, 23);
  const double d = fb / steps.at<float>(100, 100);
  EXPECT_NEAR(d / 0.125, std::round(d / 0.125), 1e-3);
}

TEST(SensorRealism, EdgeHolesFollowTheDiscontinuityWithTheirWidth) {
  cv::Mat depth(480, 640, CV_32FC1, cv::Scalar(2.0));
  depth(cv::Rect(0, 0, 320, 480)).setTo(1.0);  // 43.5 - 21.75 px of disparity jump
  DepthRealismOptions o;
  o.edge_hole_px = 3.0;
  cv::Mat lost;
  const cv::Mat out = EdgeHoles(depth, 580.0 * 0.075, o, 5, &lost);
  // Per row and side: the pixels at distance 0, 1, ... from the discontinuity pixel (the column
  // next to the jump) below w, w uniform in [1.5, 4.5]: ceil(w), mean 3.5.
  double left = 0.0, right = 0.0;
  int widest = 0;
  for (int y = 0; y < 480; ++y) {
    int l = 0, r = 0;
    for (int x = 0; x < 640; ++x) {
      if (lost.at<std::uint8_t>(y, x) == 0) continue;
      ASSERT_EQ(out.at<float>(y, x), 0.0f);
      (x < 320 ? l : r) += 1;
    }
    left += l;
    right += r;
    widest = std::max({widest, l, r});
  }
  EXPECT_NEAR(left / 480.0, 3.5, 0.35);
  EXPECT_NEAR(right / 480.0, 3.5, 0.35);
  EXPECT_LE(widest, 5);
  // A plane without a jump keeps every pixel.
  const cv::Mat plane(100, 100, CV_32FC1, cv::Scalar(1.0));
  cv::Mat none;
  EXPECT_EQ(cv::countNonZero(EdgeHoles(plane, 43.5, o, 5, &none) != 1.0f), 0);
}

TEST(SensorRealism, SpeckleHolesHaveTheirDensityAndSizeDistribution) {
  const cv::Mat plane(480, 640, CV_32FC1, cv::Scalar(1.0));
  DepthRealismOptions o;
  o.speckle_density = 0.0005;
  o.speckle_exponent = 2.0;
  o.speckle_max_px = 100;
  cv::Mat lost;
  const cv::Mat out = SpeckleHoles(plane, o, 9, &lost);
  double h = 0.0, mean_area = 0.0;
  for (int a = 1; a <= 100; ++a) {
    h += std::pow(a, -2.0);
    mean_area += a * std::pow(a, -2.0);
  }
  mean_area /= h;
  const double n = 640.0 * 480.0;
  const datasets::DepthHoleStatistics s = datasets::MeasureDepthHoles(out);
  const double seeds = o.speckle_density * n;  // 154
  EXPECT_NEAR(s.holes, seeds, 4.0 * std::sqrt(seeds));
  EXPECT_NEAR(s.invalid_fraction, o.speckle_density * mean_area,
              0.25 * o.speckle_density * mean_area);
  EXPECT_NEAR(s.hole_share[0], 1.0 / h, 0.08);  // single pixels: 1 / H(100, 2) = 0.61
  EXPECT_EQ(cv::countNonZero(lost), static_cast<int>(std::lround(s.invalid_fraction * n)));
}

TEST(SensorRealism, LowAlbedoDropoutsLoseDarkPixelsWithTheirProbability) {
  const cv::Mat plane(200, 200, CV_32FC1, cv::Scalar(1.0));
  cv::Mat ir(200, 200, CV_32FC1, cv::Scalar(0.02));
  ir(cv::Rect(100, 0, 100, 200)).setTo(0.08);
  cv::Mat lost;
  const cv::Mat out = LowAlbedoDropouts(plane, ir, 0.05, 4, &lost);
  const double dark = 1.0 - cv::countNonZero(out(cv::Rect(0, 0, 100, 200))) / 20000.0;
  EXPECT_NEAR(dark, 1.0 - 0.02 / 0.05, 0.02);
  EXPECT_EQ(cv::countNonZero(out(cv::Rect(100, 0, 100, 200)) != 1.0f), 0);
}

TEST(SensorRealism, RegistrationShiftsAPlaneEdgeByTheParallax) {
  // IR camera 2.5 cm along -x of the RGB camera, same intrinsics: a point at depth z moves
  // f 0.025 / z px left. Near plane (1 m) on the IR image's left half, far plane (2 m) right.
  cv::Mat depth(480, 640, CV_32FC1, cv::Scalar(2.0));
  depth(cv::Rect(0, 0, 320, 480)).setTo(1.0);
  const Rigid3d rgb_from_ir(Eigen::Matrix3d::Identity(), Eigen::Vector3d(-0.025, 0.0, 0.0));
  const RegisteredDepth r =
      RegisterDepth(depth, cv::Mat(), cv::Mat(), kCamera, kCamera, rgb_from_ir);
  const double near_shift = 580.0 * 0.025 / 1.0, far_shift = 580.0 * 0.025 / 2.0;  // 14.5, 7.25
  const int y = 240;
  int near_end = -1, far_start = -1;
  for (int x = 0; x < 640; ++x) {
    if (r.depth.at<float>(y, x) == 1.0f) near_end = x;
    if (far_start < 0 && r.depth.at<float>(y, x) == 2.0f) far_start = x;
  }
  // The near plane's last IR column 319 lands at 319 - 14.5; the far plane's first, 320, at 312.75.
  EXPECT_NEAR(near_end, 319 - near_shift, 1.0);
  EXPECT_NEAR(far_start, 320 - far_shift, 1.0);
  // Between them the occlusion shadow of the reprojection; at the right border the IR field ends.
  int shadow = 0;
  for (int x = 0; x < 640; ++x) shadow += r.shadow.at<std::uint8_t>(y, x) != 0;
  EXPECT_NEAR(shadow, near_shift - far_shift, 1.5);
  int outside_right = 0;
  for (int x = 639; x >= 0 && r.outside.at<std::uint8_t>(y, x) != 0; --x) ++outside_right;
  EXPECT_NEAR(outside_right, far_shift, 1.0);
  // A calibration error of 5 mm along x moves the near edge 2.9 px further.
  const Rigid3d error(Eigen::Matrix3d::Identity(), Eigen::Vector3d(-0.005, 0.0, 0.0));
  const RegisteredDepth e =
      RegisterDepth(depth, cv::Mat(), cv::Mat(), kCamera, kCamera, rgb_from_ir * error);
  int near_end_error = -1;
  for (int x = 0; x < 640; ++x)
    if (e.depth.at<float>(y, x) == 1.0f) near_end_error = x;
  EXPECT_NEAR(near_end_error - near_end, -580.0 * 0.005, 1.0);
}

TEST(SensorRealism, SceneYamlKeysAndPresets) {
  const SceneDescription d = scenarios::ParseSceneYaml(R"(objects: [glass]
sensor:
  preset: kinect_v1
  rgb_realism: {shot_gain_e_per_dn: 5, read_noise_dn: 1.5, blur_sigma_px: 1.2, bayer: true,
                exposure_jitter: 0.1, white_balance_jitter: 0.05, jpeg_quality: 80,
                distortion: [-0.12, 0.03, 0.001, -0.0005, 0]}
  depth_realism: {lateral_noise_scale: 1, correlated_noise_px: 0.1, edge_hole_px: 2,
                  speckle_density: 0.001, speckle_exponent: 1.8, speckle_max_px: 500,
                  dropout_ir_signal: 0.04}
  registration: {enabled: true, rotation_error_deg: [0, 0.2, 0], translation_error: [0.002, 0, 0]}
)",
                                                       "s.yaml");
  EXPECT_DOUBLE_EQ(d.sensor.rgb_realism.shot_gain_e_per_dn, 5.0);
  EXPECT_TRUE(d.sensor.rgb_realism.bayer);
  EXPECT_EQ(d.sensor.rgb_realism.jpeg_quality, 80);
  EXPECT_DOUBLE_EQ(d.sensor.rgb_realism.distortion[0], -0.12);
  EXPECT_DOUBLE_EQ(d.sensor.rgb_realism.distortion[3], -0.0005);
  GB_EXPECT_ERROR(
      scenarios::ParseSceneYaml(
          "objects: [glass]\nsensor:\n  rgb_realism: {distortion: [0.1, 0]}\n", "s.yaml"),
      "s.yaml:3", "sensor.rgb_realism.distortion", "5 numbers");
  EXPECT_DOUBLE_EQ(d.sensor.depth_realism.speckle_exponent, 1.8);
  EXPECT_EQ(d.sensor.depth_realism.speckle_max_px, 500);
  EXPECT_TRUE(d.sensor.registration.enabled);
  EXPECT_NEAR(d.sensor.registration.rotation_error.y(), 0.2 * std::numbers::pi / 180.0, 1e-12);
  EXPECT_THROW(
      scenarios::ParseSceneYaml("objects: [glass]\nsensor: {rgb_realism: {blurr: 1}}\n", "s.yaml"),
      Error);
  EXPECT_THROW(scenarios::ParseSceneYaml(
                   "objects: [glass]\nsensor: {rgb_realism: {jpeg_quality: 101}}\n", "s.yaml"),
               Error);
  // The plain presets have every knob off, the realistic ones on.
  for (const char* name : {"kinect_v1", "realsense_d435"}) {
    const SensorRig rig = MakeSensorPreset(name);
    EXPECT_FALSE(rig.rgb_realism.Enabled()) << name;
    EXPECT_FALSE(rig.depth_realism.Enabled()) << name;
    EXPECT_FALSE(rig.registration.enabled) << name;
  }
  EXPECT_TRUE(MakeSensorPreset("kinect_v1_real").registration.enabled);
  EXPECT_TRUE(MakeSensorPreset("realsense_d435_real").rgb_realism.Enabled());
  // A scaled realistic Kinect scales its own IR camera too.
  const SceneDescription half = scenarios::ParseSceneYaml(
      "objects: [glass]\nsensor: {preset: kinect_v1_real, resolution: [320, 240]}\n", "s.yaml");
  EXPECT_EQ(half.sensor.ir.intrinsics.width, 320);
  EXPECT_NEAR(half.sensor.ir.intrinsics.fx, MakeSensorPreset("kinect_v1_real").ir.intrinsics.fx / 2,
              1e-9);
}

// The realistic presets render the same bytes with 1 and 2 threads (every draw keyed by the
// scene seed, frame and pixel).
TEST(SensorRealism, RealisticPresetsRenderTheSameWithAnyThreadCount) {
  for (const char* preset : {"kinect_v1_real", "realsense_d435_real"}) {
    const SceneDescription d = scenarios::ParseSceneYaml(
        std::string("objects: [glass]\nsensor: {preset: ") + preset + ", resolution: [160, 120]}\n",
        "s.yaml");
    const std::vector<datasets::ObjectModel> models = {datasets::MakeLibraryObject("glass")};
    const Scene scene = SceneSampler(models, d).Sample(0);
    std::vector<RenderedFrame> frames;
    for (const int threads : {1, 2}) {
      RenderOptions options;
      options.threads = threads;
      options.samples_per_pixel = 1;
      frames.push_back(Renderer(models, options).Render(scene, 1, 0, 7));
    }
    const datasets::Observation &a = frames[0].observation, &b = frames[1].observation;
    EXPECT_EQ(cv::norm(a.rgb, b.rgb, cv::NORM_INF), 0.0) << preset;
    EXPECT_EQ(cv::countNonZero(a.depth != b.depth), 0) << preset;
    EXPECT_EQ(
        cv::countNonZero(frames[0].ground_truth.fail_reason != frames[1].ground_truth.fail_reason),
        0)
        << preset;
    if (std::string(preset) == "kinect_v1_real") {
      ASSERT_FALSE(a.depth_ignore_mask.empty());
      EXPECT_EQ(cv::countNonZero(a.depth_ignore_mask != b.depth_ignore_mask), 0);
      EXPECT_GT(cv::countNonZero(a.depth_ignore_mask), 0);  // the registration border
      EXPECT_EQ(cv::countNonZero(a.depth_ignore_mask & (a.depth > 0.0f)), 0);
    }
    // Depth exists exactly where the fail reason says valid.
    EXPECT_EQ(
        cv::countNonZero((a.depth > 0.0f) != (frames[0].ground_truth.fail_reason ==
                                              static_cast<int>(datasets::DepthFailReason::kValid))),
        0)
        << preset;
  }
}

}  // namespace
}  // namespace glassbench::sim
