// Segmentation of transparent objects from invalid depth (engine/segmentation.h, papers/000 V-A):
// each step on synthetic masks and images made with seeded generators, then the whole chain on the
// real Kinect frame of ../shared/data/real/wg_transparent_objects_kinect_sample.

#include "glassbench/engine/segmentation.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "glassbench/datasets/bop_format.h"
#include "glassbench/datasets/camera.h"
#include "glassbench/datasets/error.h"
#include "glassbench/engine/support_plane.h"
#include "test_support.h"

namespace glassbench::engine {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

double IoU(const cv::Mat& a, const cv::Mat& b) {
  const int inter = cv::countNonZero((a != 0) & (b != 0));
  const int uni = cv::countNonZero((a != 0) | (b != 0));
  return uni > 0 ? static_cast<double>(inter) / uni : 1.0;
}

cv::Mat Ellipse(cv::Size size, cv::Point centre, cv::Size axes) {
  cv::Mat m = cv::Mat::zeros(size, CV_8UC1);
  cv::ellipse(m, centre, axes, 0.0, 0.0, 360.0, cv::Scalar(255), cv::FILLED);
  return m;
}

// ---- InvalidDepthMask

TEST(InvalidDepthMask, MarksZeroAndNanExceptIgnoredPixels) {
  cv::Mat depth(3, 4, CV_32FC1, cv::Scalar(1.2f));
  depth.at<float>(0, 0) = 0.0f;
  depth.at<float>(0, 1) = kNaN;
  depth.at<float>(1, 2) = 0.0f;
  depth.at<float>(2, 3) = kNaN;
  depth.at<float>(2, 0) = 0.4f;
  cv::Mat ignore = cv::Mat::zeros(3, 4, CV_8UC1);
  ignore.at<std::uint8_t>(1, 2) = 255;  // a zero that is ignored
  ignore.at<std::uint8_t>(2, 0) = 1;    // a valid pixel that is ignored stays 0

  const cv::Mat invalid = InvalidDepthMask(depth, ignore);
  ASSERT_EQ(invalid.type(), CV_8UC1);
  ASSERT_EQ(invalid.size(), depth.size());
  for (int y = 0; y < 3; ++y) {
    for (int x = 0; x < 4; ++x) {
      const bool expected = (y == 0 && x == 0) || (y == 0 && x == 1) || (y == 2 && x == 3);
      EXPECT_EQ(invalid.at<std::uint8_t>(y, x), expected ? 255 : 0) << "pixel " << x << "," << y;
    }
  }
  // Without an ignore mask the ignored zero counts.
  EXPECT_EQ(InvalidDepthMask(depth).at<std::uint8_t>(1, 2), 255);
  EXPECT_EQ(cv::countNonZero(InvalidDepthMask(depth)), 4);
}

TEST(InvalidDepthMask, RejectsWrongTypesAndSizes) {
  GB_EXPECT_ERROR(InvalidDepthMask(cv::Mat(4, 4, CV_16UC1, cv::Scalar(0))), "InvalidDepthMask",
                  "depth must be CV_32FC1", "got CV_16UC1");
  GB_EXPECT_ERROR(InvalidDepthMask(cv::Mat()), "InvalidDepthMask", "depth must not be empty");
  const cv::Mat depth(4, 6, CV_32FC1, cv::Scalar(1.0f));
  GB_EXPECT_ERROR(InvalidDepthMask(depth, cv::Mat(4, 6, CV_32FC1, cv::Scalar(0))), "ignore_mask",
                  "CV_8UC1", "got CV_32FC1");
  GB_EXPECT_ERROR(InvalidDepthMask(depth, cv::Mat(4, 5, CV_8UC1, cv::Scalar(0))), "ignore_mask",
                  "6x4", "got 5x4");
}

// ---- SegmentationOptions

TEST(SegmentationOptions, DefaultsAreTheAuthorsAndValid) {
  const SegmentationOptions options;
  std::string why;
  EXPECT_TRUE(options.IsValid(&why)) << why;
  EXPECT_EQ(options.closing_iterations, 12);
  EXPECT_EQ(options.opening_iterations, 6);
  EXPECT_EQ(options.final_closing_radius_px, 15);  // a 31x31 ellipse
  EXPECT_TRUE(options.use_grabcut);
  EXPECT_EQ(options.grabcut_iterations, 2);
  EXPECT_EQ(options.grabcut_erosion_iterations, 6);
}

TEST(SegmentationOptions, IsValidNamesFieldValueAndRule) {
  struct Case {
    SegmentationOptions options;
    std::vector<std::string> parts;
  };
  std::vector<Case> cases(6);
  cases[0].options.closing_iterations = -1;
  cases[0].parts = {"closing_iterations", ">= 0", "got -1"};
  cases[1].options.min_area_px = -5.0;
  cases[1].parts = {"min_area_px", "got -5"};
  cases[2].options.min_area_px = std::numeric_limits<double>::quiet_NaN();
  cases[2].parts = {"min_area_px", "finite"};
  cases[3].options.grabcut_iterations = 0;
  cases[3].parts = {"grabcut_iterations", ">= 1", "got 0"};
  cases[4].options.grabcut_margin_px = 12;
  cases[4].parts = {"grabcut_margin_px", "> grabcut_ring_px = 12", "got 12"};
  cases[5].options.final_closing_radius_px = -3;
  cases[5].parts = {"final_closing_radius_px", "got -3"};
  for (const Case& c : cases) {
    std::string why;
    EXPECT_FALSE(c.options.IsValid(&why));
    for (const std::string& part : c.parts) EXPECT_NE(why.find(part), std::string::npos) << why;
    EXPECT_FALSE(c.options.IsValid(nullptr));
  }
  SegmentationOptions bad;
  bad.opening_iterations = -2;
  GB_EXPECT_ERROR(CleanInvalidMask(cv::Mat::zeros(8, 8, CV_8UC1), bad), "CleanInvalidMask",
                  "opening_iterations", "got -2");
}

// ---- CleanInvalidMask

// A glass-like invalid region (an ellipse with 40 % of its pixels valid, a big hole of valid depth
// in the middle), a 20x20 invalid square (400 px, kept), a 14x14 one (196 px, below the default
// min area), two thin invalid bands and isolated invalid pixels scattered far from all of them.
struct SpeckledScene {
  cv::Mat invalid;
  cv::Mat ideal;  // what the cleaning should give: the filled ellipse and the big square
  cv::Mat hole;   // the valid disk inside the ellipse
  cv::Rect small_square;
  int speckle_count = 0;
};

SpeckledScene MakeSpeckledScene() {
  const cv::Size size(640, 480);
  SpeckledScene s;
  s.ideal = Ellipse(size, {300, 240}, {70, 110});
  s.hole = cv::Mat::zeros(size, CV_8UC1);
  cv::circle(s.hole, {300, 240}, 25, cv::Scalar(255), cv::FILLED);
  cv::RNG rng(20240611);
  cv::Mat random(size, CV_8UC1);
  rng.fill(random, cv::RNG::UNIFORM, 0, 100);
  s.invalid = s.ideal & (random < 60) & ~s.hole;
  const cv::Rect big_square(520, 60, 20, 20);
  s.ideal(big_square).setTo(255);
  s.invalid(big_square).setTo(255);
  s.small_square = cv::Rect(520, 380, 14, 14);
  s.invalid(s.small_square).setTo(255);
  // Thin invalid bands, as along depth edges: 3 px wide, 120 px long.
  cv::line(s.invalid, {40, 40}, {160, 40}, cv::Scalar(255), 3);
  cv::line(s.invalid, {60, 300}, {100, 420}, cv::Scalar(255), 3);
  // Speckles: single pixels at least 40 px away from the regions and 36 px from each other (the
  // 25x25 reach of the closing would join closer ones into a region, as it should).
  cv::Mat keep_out;
  cv::dilate(s.ideal | s.invalid, keep_out, cv::Mat(), cv::Point(-1, -1), 40);
  std::vector<cv::Point> speckles;
  for (int i = 0; i < 2000 && speckles.size() < 150; ++i) {
    const cv::Point p(rng.uniform(0, size.width), rng.uniform(0, size.height));
    if (keep_out.at<std::uint8_t>(p) != 0) continue;
    const bool isolated = std::none_of(speckles.begin(), speckles.end(),
                                       [&](const cv::Point& q) { return cv::norm(p - q) < 36.0; });
    if (isolated) speckles.push_back(p);
  }
  for (const cv::Point& p : speckles) s.invalid.at<std::uint8_t>(p) = 255;
  s.speckle_count = static_cast<int>(speckles.size());
  return s;
}

TEST(CleanInvalidMask, RemovesSpecklesAndSmallRegionsFillsHolesKeepsTheBlob) {
  const SpeckledScene s = MakeSpeckledScene();
  const SegmentationOptions options;
  ASSERT_LT(options.min_area_px, 400.0);
  ASSERT_GT(options.min_area_px, 14.0 * 14.0);
  ASSERT_GE(s.speckle_count, 100);

  const cv::Mat clean = CleanInvalidMask(s.invalid, options);
  ASSERT_EQ(clean.type(), CV_8UC1);
  EXPECT_GT(IoU(clean, s.ideal), 0.95);
  // Nothing far from the ideal regions survives: the speckles and the small square are gone.
  cv::Mat near_ideal;
  cv::dilate(s.ideal, near_ideal, cv::Mat(), cv::Point(-1, -1), 3);
  EXPECT_EQ(cv::countNonZero(clean & ~near_ideal), 0);
  EXPECT_EQ(cv::countNonZero(clean(s.small_square)), 0);
  // The hole of valid depth is filled.
  EXPECT_EQ(cv::countNonZero(clean & s.hole), cv::countNonZero(s.hole));
  EXPECT_EQ(SegmentsFromMask(clean, 0.0).size(), 2u);

  // The hole is too big for the closings: it is the hole filling that closes it.
  SegmentationOptions no_fill = options;
  no_fill.fill_holes = false;
  const cv::Mat holed = CleanInvalidMask(s.invalid, no_fill);
  EXPECT_LT(cv::countNonZero(holed & s.hole), cv::countNonZero(s.hole) / 2);
  // A higher min area also drops the 20x20 square.
  SegmentationOptions strict = options;
  strict.min_area_px = 500.0;
  EXPECT_EQ(SegmentsFromMask(CleanInvalidMask(s.invalid, strict), 0.0).size(), 1u);
}

TEST(CleanInvalidMask, EmptyMaskGivesEmptyMaskAndWrongTypeThrows) {
  const cv::Mat clean = CleanInvalidMask(cv::Mat::zeros(48, 64, CV_8UC1), SegmentationOptions());
  EXPECT_EQ(clean.size(), cv::Size(64, 48));
  EXPECT_EQ(cv::countNonZero(clean), 0);
  GB_EXPECT_ERROR(CleanInvalidMask(cv::Mat(4, 4, CV_32FC1), SegmentationOptions()),
                  "CleanInvalidMask", "invalid must be CV_8UC1", "got CV_32FC1");
}

// ---- RefineWithGrabCut

// A textured orange-ish ellipse on a textured blue-grey background, both with pixel noise, and the
// noisy mask a depth-based segmentation would give: too big and shifted, with a notch cut out of
// its left side and blobs added and removed along its boundary.
struct GrabCutScene {
  cv::Mat bgr, truth, noisy;
};

GrabCutScene MakeGrabCutScene() {
  const cv::Size size(320, 240);
  GrabCutScene s;
  cv::RNG rng(77);
  s.truth = Ellipse(size, {160, 120}, {45, 70});
  cv::Mat noise(size, CV_8UC3);
  rng.fill(noise, cv::RNG::NORMAL, cv::Scalar::all(0), cv::Scalar::all(10));
  s.bgr.create(size, CV_8UC3);
  for (int y = 0; y < size.height; ++y) {
    for (int x = 0; x < size.width; ++x) {
      const bool object = s.truth.at<std::uint8_t>(y, x) != 0;
      const double texture = 15.0 * std::sin(0.35 * x + 0.2 * y) * std::cos(0.15 * y);
      const cv::Vec3d base = object ? cv::Vec3d(60, 150, 210) : cv::Vec3d(130, 110, 95);
      const cv::Vec3b n = noise.at<cv::Vec3b>(y, x);
      for (int c = 0; c < 3; ++c)
        s.bgr.at<cv::Vec3b>(y, x)[c] = cv::saturate_cast<std::uint8_t>(
            base[c] + texture + static_cast<double>(static_cast<std::int8_t>(n[c])));
    }
  }
  s.noisy = Ellipse(size, {163, 118}, {52, 77});
  s.noisy(cv::Rect(100, 100, 24, 40)).setTo(0);  // 9 px deep notch into the object
  for (int i = 0; i < 30; ++i) {
    const double a = rng.uniform(0.0, 2.0 * CV_PI);
    const cv::Point p(cvRound(163 + 52 * std::cos(a)), cvRound(118 + 77 * std::sin(a)));
    cv::circle(s.noisy, p, rng.uniform(2, 5), cv::Scalar(i % 2 == 0 ? 255 : 0), cv::FILLED);
  }
  return s;
}

TEST(RefineWithGrabCut, ImprovesTheIoUOfANoisyMask) {
  const GrabCutScene s = MakeGrabCutScene();
  const double noisy_iou = IoU(s.noisy, s.truth);
  const cv::Mat refined = RefineWithGrabCut(s.bgr, s.noisy, SegmentationOptions());
  ASSERT_EQ(refined.type(), CV_8UC1);
  ASSERT_EQ(refined.size(), s.noisy.size());
  const double refined_iou = IoU(refined, s.truth);
  std::printf("GrabCut refinement: IoU %.3f -> %.3f\n", noisy_iou, refined_iou);
  EXPECT_LT(noisy_iou, 0.85);
  EXPECT_GT(refined_iou, 0.93);
  EXPECT_GT(refined_iou, noisy_iou + 0.1);
  // The notch is recovered (GrabCut may grow into the probable-background ring).
  EXPECT_GT(cv::countNonZero(refined(cv::Rect(115, 110, 9, 20))), 0.8 * 9 * 20);
}

TEST(RefineWithGrabCut, IsDeterministicWhateverRanBefore) {
  const GrabCutScene s = MakeGrabCutScene();
  const SegmentationOptions options;
  const cv::Mat first = RefineWithGrabCut(s.bgr, s.noisy, options);
  const cv::Mat second = RefineWithGrabCut(s.bgr, s.noisy, options);
  EXPECT_EQ(cv::countNonZero(first != second), 0);
  // The thread's OpenCV generator in another state changes nothing, and is left as it was.
  cv::theRNG().state = 12345;
  const cv::Mat third = RefineWithGrabCut(s.bgr, s.noisy, options);
  EXPECT_EQ(cv::countNonZero(first != third), 0);
  EXPECT_EQ(cv::theRNG().state, 12345u);
}

TEST(RefineWithGrabCut, StaysInsideTheRingAndRejectsBadInputs) {
  const GrabCutScene s = MakeGrabCutScene();
  const SegmentationOptions options;
  const cv::Mat refined = RefineWithGrabCut(s.bgr, s.noisy, options);
  cv::Mat ring;
  cv::dilate(s.noisy, ring, cv::Mat(), cv::Point(-1, -1), options.grabcut_ring_px);
  EXPECT_EQ(cv::countNonZero(refined & ~ring), 0);
  EXPECT_EQ(
      cv::countNonZero(RefineWithGrabCut(s.bgr, cv::Mat::zeros(s.noisy.size(), CV_8UC1), options)),
      0);

  cv::Mat gray;
  cv::cvtColor(s.bgr, gray, cv::COLOR_BGR2GRAY);
  GB_EXPECT_ERROR(RefineWithGrabCut(gray, s.noisy, options), "RefineWithGrabCut",
                  "bgr must be CV_8UC3", "got CV_8UC1");
  GB_EXPECT_ERROR(RefineWithGrabCut(s.bgr, s.noisy(cv::Rect(0, 0, 100, 100)), options), "bgr",
                  "100x100", "got 320x240");
}

// ---- SegmentsFromMask

TEST(SegmentsFromMask, OneSegmentPerComponentSortedByBox) {
  cv::Mat mask = cv::Mat::zeros(200, 300, CV_8UC1);
  mask(cv::Rect(200, 20, 30, 40)).setTo(255);  // top right, 1200 px
  mask(cv::Rect(10, 20, 20, 10)).setTo(255);   // top left, 200 px
  mask(cv::Rect(50, 120, 50, 50)).setTo(255);  // bottom, 2500 px
  mask(cv::Rect(280, 190, 3, 3)).setTo(255);   // 9 px, dropped
  const std::vector<Segment> segments = SegmentsFromMask(mask, 100.0);
  ASSERT_EQ(segments.size(), 3u);
  EXPECT_EQ(segments[0].box, cv::Rect(10, 20, 20, 10));
  EXPECT_EQ(segments[1].box, cv::Rect(200, 20, 30, 40));
  EXPECT_EQ(segments[2].box, cv::Rect(50, 120, 50, 50));
  EXPECT_DOUBLE_EQ(segments[2].area_px, 2500.0);
  EXPECT_NEAR(segments[2].centroid_px.x, 74.5, 1e-9);
  EXPECT_NEAR(segments[2].centroid_px.y, 144.5, 1e-9);
  for (const Segment& s : segments) {
    ASSERT_EQ(s.mask.type(), CV_8UC1);
    EXPECT_EQ(s.mask.size(), mask.size());
    EXPECT_EQ(cv::countNonZero(s.mask), static_cast<int>(s.area_px));
    EXPECT_EQ(cv::boundingRect(s.contour), s.box);
    for (const cv::Point& p : s.contour) EXPECT_EQ(s.mask.at<std::uint8_t>(p), 255);
  }
  EXPECT_EQ(SegmentsFromMask(mask, 0.0).size(), 4u);
  GB_EXPECT_ERROR(SegmentsFromMask(mask, -1.0), "SegmentsFromMask", "min_area_px", "got -1");
  GB_EXPECT_ERROR(SegmentsFromMask(cv::Mat(5, 5, CV_16UC1), 0.0), "SegmentsFromMask", "CV_8UC1");
}

// ---- SegmentTransparentObjects

TEST(SegmentTransparentObjects, FindsASyntheticGlassInInvalidDepth) {
  const GrabCutScene s = MakeGrabCutScene();
  // A wall at 1.5 m; over the object two thirds of the pixels have no depth (0 or NaN) and the
  // rest see the wall through it.
  cv::Mat depth(s.truth.size(), CV_32FC1, cv::Scalar(1.5f));
  cv::RNG rng(5);
  for (int y = 0; y < depth.rows; ++y) {
    for (int x = 0; x < depth.cols; ++x) {
      if (s.truth.at<std::uint8_t>(y, x) == 0) continue;
      const int r = rng.uniform(0, 3);
      if (r == 0) depth.at<float>(y, x) = 0.0f;
      if (r == 1) depth.at<float>(y, x) = kNaN;
    }
  }
  const std::vector<Segment> with = SegmentTransparentObjects(s.bgr, depth, cv::Mat(), {});
  ASSERT_EQ(with.size(), 1u);
  EXPECT_GT(IoU(with[0].mask, s.truth), 0.93);
  EXPECT_NEAR(with[0].centroid_px.x, 160.0, 2.0);
  EXPECT_NEAR(with[0].centroid_px.y, 120.0, 2.0);

  SegmentationOptions no_grabcut;
  no_grabcut.use_grabcut = false;
  const std::vector<Segment> without =
      SegmentTransparentObjects(cv::Mat(), depth, cv::Mat(), no_grabcut);
  ASSERT_EQ(without.size(), 1u);
  EXPECT_GT(IoU(without[0].mask, s.truth), 0.9);

  // Everything ignored: nothing found, not an error.
  const cv::Mat ignore_all(depth.size(), CV_8UC1, cv::Scalar(255));
  EXPECT_TRUE(SegmentTransparentObjects(s.bgr, depth, ignore_all, {}).empty());
  GB_EXPECT_ERROR(SegmentTransparentObjects(cv::Mat(), depth, cv::Mat(), {}),
                  "SegmentTransparentObjects", "bgr must be CV_8UC3", "use_grabcut");
}

// ---- The real Kinect frame

struct RealKinectFrame {
  cv::Mat bgr, depth, registration;
  datasets::CameraIntrinsics camera{525.0, 525.0, 320.5, 240.5, 640, 480};
};

RealKinectFrame LoadRealKinect() {
  const auto dir = testing::RealDataDir() / "wg_transparent_objects_kinect_sample";
  RealKinectFrame f;
  cv::FileStorage storage((dir / "depth.xml.gz").string(), cv::FileStorage::READ);
  EXPECT_TRUE(storage.isOpened());
  storage["depth_image"] >> f.depth;
  f.bgr = datasets::ReadColorImage(dir / "image.png");
  f.registration = datasets::ReadGrayImage(dir / "registrationMask.png");
  return f;
}

TEST(SegmentTransparentObjects, RealKinectFrameSegmentsBothGlassesOnTheDesk) {
  const RealKinectFrame f = LoadRealKinect();
  ASSERT_EQ(f.depth.type(), CV_32FC1);
  ASSERT_EQ(f.bgr.size(), f.depth.size());

  const std::optional<SupportPlane> desk = FindSupportPlane(f.depth, f.camera, {});
  ASSERT_TRUE(desk.has_value());
  const std::vector<Segment> all = SegmentTransparentObjects(f.bgr, f.depth, f.registration, {});
  std::vector<Segment> on_desk;
  for (const Segment& s : all) {
    const bool on = SegmentOnTable(s, *desk);
    std::printf("segment box (%d, %d, %d x %d), %.0f px, centroid (%.0f, %.0f), on the desk: %d\n",
                s.box.x, s.box.y, s.box.width, s.box.height, s.area_px, s.centroid_px.x,
                s.centroid_px.y, on);
    if (on) on_desk.push_back(s);
  }
  ASSERT_FALSE(on_desk.empty());

  // The authors' implementation puts the bottom centres of the glass (0.178 m tall) and the
  // middle cup (0.126 m) here (sample README, for orientation): the column from the bottom centre
  // up along the desk normal projects inside the silhouette, so it must lie in one segment.
  struct Glass {
    const char* name;
    Eigen::Vector3d bottom_in_cam;
    double height_m;
  };
  for (const Glass& g : {Glass{"glass", {0.007, -0.064, 0.869}, 0.178},
                         Glass{"middle_cup", {-0.030, 0.007, 0.829}, 0.126}}) {
    EXPECT_LT(std::abs(desk->plane.SignedDistance(g.bottom_in_cam)), 0.01) << g.name;
    constexpr int kSamples = 21;
    std::map<int, int> hits;  // segment index -> samples of the column inside it
    for (int k = 0; k < kSamples; ++k) {
      const Eigen::Vector3d p =
          g.bottom_in_cam + g.height_m * (k / (kSamples - 1.0)) * desk->plane.normal;
      const Eigen::Vector2d uv = f.camera.Project(p);
      const cv::Point px(cvRound(uv.x()), cvRound(uv.y()));
      for (std::size_t i = 0; i < on_desk.size(); ++i) {
        if (on_desk[i].mask.at<std::uint8_t>(px) != 0) ++hits[static_cast<int>(i)];
      }
    }
    int best = 0;
    for (const auto& [index, count] : hits) best = std::max(best, count);
    std::printf("%s: %d of %d column samples in one segment\n", g.name, best, kSamples);
    EXPECT_GE(best, 0.8 * kSamples)
        << g.name << ": " << best << " of " << kSamples << " column samples in one segment";
  }
}

}  // namespace
}  // namespace glassbench::engine
