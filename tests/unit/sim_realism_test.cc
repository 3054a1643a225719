// Realism of depth model A against real frames (docs/realism.md): the statistics of SENSORS.md are
// measured here on the real captures in ../shared/data/real and on small renders of the two scene
// files that imitate them.
//
//  - D435 (cleargrasp_real_val_d435, frames 80, 123, 130, 153): over the transparent-object mask
//    pixels where the opaque replica's depth exists, the fraction whose raw depth is missing or
//    more than 1 cm wrong, the fraction missing, the median error where depth exists and the
//    fraction of those behind the true surface, and the median disparity gap (the error in the
//    sensor's own units, free of the viewing distance). The frames of
//    scenarios/scenes/d435_bottles.yaml, pooled, must fall in the range of the four real frames
//    (at native 848x480: window, occlusion band and probe rays are in pixels, so the statistic
//    depends on resolution); single frames are printed beside them.
//  - Kinect (wg_transparent_objects_kinect_sample): the fraction of pixels without depth inside a
//    box around the two glasses (kRealGlassBox, chosen by hand on image.png: the tall glass and the
//    plastic cup with their rims, x 250-349, y 100-264; pixels of registrationMask.png ignored),
//    and the same fraction inside the visible-mask boxes of the glasses of
//    scenarios/scenes/kinect_glasses.yaml, within kKinectTolerance of each other.
//
// With GLASSBENCH_WRITE_REALISM_IMAGES=1 the test writes the contact sheets docs/images/
// realism_kinect.png and docs/images/realism_d435.png (real frame next to a simulated one).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <tbb/task_arena.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "glassbench/datasets/bop_format.h"
#include "glassbench/datasets/depth_statistics.h"
#include "glassbench/datasets/exr.h"
#include "glassbench/datasets/frame.h"
#include "glassbench/datasets/ground_truth.h"
#include "glassbench/datasets/object_library.h"
#include "glassbench/scenarios/scene_yaml.h"
#include "glassbench/simulator/renderer.h"
#include "glassbench/simulator/sampler.h"
#include "test_support.h"

namespace glassbench::sim {
namespace {

namespace fs = std::filesystem;
using datasets::DepthFailReason;

// The D435 preset's focal length times baseline (px m): the unit in which disparity gaps are
// compared, whatever the camera that took the frame (the real frames are registered to a 1280x720
// colour camera).
constexpr double kD435FocalBaseline = 425.0 * 0.050;

// SENSORS.md's statistic (datasets/depth_statistics.h), every pool with the median gap at the D435
// preset's f b.
using GlassStatistic = datasets::DepthErrorStatistic;

GlassStatistic Measure(const cv::Mat& depth, const cv::Mat& ideal, const cv::Mat& mask) {
  datasets::DepthErrorPool pool(kD435FocalBaseline);
  pool.Add(depth, ideal, mask);
  return pool.Result();
}

void Print(const std::string& what, const GlassStatistic& s) {
  std::printf(
      "%-26s pixels %6d  missing_or_>1cm_wrong %.3f  missing %.3f  median_error %.2f cm  "
      "behind %.3f  median_gap %.2f px\n",
      what.c_str(), s.pixels, s.missing_or_wrong, s.missing, s.median_error_m * 100.0, s.behind,
      s.median_gap_px);
}

// The ranges of the four real D435 frames (SENSORS.md, checked by
// RealD435FramesHaveTheReadmeNumbers).
constexpr double kRealMissingOrWrongMin = 0.64, kRealMissingOrWrongMax = 0.95;
constexpr double kRealMedianErrorMin = 0.011, kRealMedianErrorMax = 0.049;
constexpr double kRealMissingMin = 0.22, kRealMissingMax = 0.75;
constexpr double kRealBehindMin = 0.80, kRealBehindMax = 0.99;
constexpr double kRealMedianGapMin = 0.49, kRealMedianGapMax = 3.62;  // px, see GlassStatistic

void PrintRealRange() {
  std::printf(
      "%-26s               missing_or_>1cm_wrong %.2f-%.2f  missing %.2f-%.2f  median_error "
      "%.1f-%.1f cm  behind %.2f-%.2f  median_gap %.2f-%.2f px\n",
      "real D435 range", kRealMissingOrWrongMin, kRealMissingOrWrongMax, kRealMissingMin,
      kRealMissingMax, kRealMedianErrorMin * 100.0, kRealMedianErrorMax * 100.0, kRealBehindMin,
      kRealBehindMax, kRealMedianGapMin, kRealMedianGapMax);
}

fs::path ClearGraspDir() { return testing::RealDataDir() / "cleargrasp_real_val_d435"; }
fs::path WgDir() { return testing::RealDataDir() / "wg_transparent_objects_kinect_sample"; }

cv::Mat FirstChannel(const cv::Mat& image) {
  if (image.channels() == 1) return image;
  cv::Mat channel;
  cv::extractChannel(image, channel, 0);
  return channel;
}

struct RealD435Frame {
  cv::Mat rgb, depth, ideal, mask;
};

RealD435Frame LoadRealD435(const std::string& id) {
  RealD435Frame f;
  f.rgb = datasets::ReadColorImage(ClearGraspDir() / (id + "-transparent-rgb-img.jpg"));
  f.depth = FirstChannel(datasets::ReadExr(ClearGraspDir() / (id + "-transparent-depth-img.exr")));
  f.ideal = FirstChannel(datasets::ReadExr(ClearGraspDir() / (id + "-opaque-depth-img.exr")));
  f.mask = datasets::ReadGrayImage(ClearGraspDir() / (id + "-mask.png"));
  return f;
}

TEST(SimRealism, RealD435FramesHaveTheReadmeNumbers) {
  struct Expected {
    const char* id;
    double missing_or_wrong, missing, median_cm, behind, median_gap_px;
  };
  // cleargrasp_real_val_d435/README.md; the median gaps measured here (kRealMedianGap*).
  for (const Expected e : {Expected{"000000080", 0.92, 0.45, 4.8, 0.97, 3.62},
                           Expected{"000000123", 0.64, 0.22, 1.1, 0.85, 0.49},
                           Expected{"000000130", 0.92, 0.75, 1.9, 0.80, 0.83},
                           Expected{"000000153", 0.95, 0.58, 4.9, 0.99, 2.53}}) {
    const RealD435Frame f = LoadRealD435(e.id);
    const GlassStatistic s = Measure(f.depth, f.ideal, f.mask);
    Print(std::string("real D435 ") + e.id, s);
    EXPECT_NEAR(s.missing_or_wrong, e.missing_or_wrong, 0.006) << e.id;
    EXPECT_NEAR(s.missing, e.missing, 0.006) << e.id;
    EXPECT_NEAR(s.median_error_m * 100.0, e.median_cm, 0.06) << e.id;
    EXPECT_NEAR(s.behind, e.behind, 0.006) << e.id;
    EXPECT_NEAR(s.median_gap_px, e.median_gap_px, 0.01) << e.id;
  }
}

// The four real frames pooled (every pixel alike), the reference of the simulated scene's pooled
// statistic (D435BottlesSceneFallsInTheRealRange) in docs/realism.md.
TEST(SimRealism, RealD435FramesPooled) {
  datasets::DepthErrorPool pool(kD435FocalBaseline);
  for (const char* id : {"000000080", "000000123", "000000130", "000000153"}) {
    const RealD435Frame f = LoadRealD435(id);
    pool.Add(f.depth, f.ideal, f.mask);
  }
  const GlassStatistic s = pool.Result();
  Print("real D435 pooled", s);
  EXPECT_EQ(s.pixels, 101269 + 24846 + 45152 + 52471);
  EXPECT_NEAR(s.missing_or_wrong, 0.896, 0.001);
  EXPECT_NEAR(s.missing, 0.516, 0.001);
  EXPECT_NEAR(s.median_error_m * 100.0, 3.56, 0.01);
  EXPECT_NEAR(s.behind, 0.936, 0.001);
  EXPECT_NEAR(s.median_gap_px, 2.03, 0.01);
}

// The real Kinect frame: invalid (NaN) depth inside the hand-chosen box around the two glasses.
const cv::Rect kRealGlassBox(250, 100, 100, 165);

struct RealKinectFrame {
  cv::Mat rgb, depth, registration;
};

RealKinectFrame LoadRealKinect() {
  RealKinectFrame f;
  cv::FileStorage storage((WgDir() / "depth.xml.gz").string(), cv::FileStorage::READ);
  EXPECT_TRUE(storage.isOpened());
  storage["depth_image"] >> f.depth;
  f.rgb = datasets::ReadColorImage(WgDir() / "image.png");
  f.registration = datasets::ReadGrayImage(WgDir() / "registrationMask.png");
  return f;
}

// Fraction of pixels in `box` (minus `ignore` where non-empty) whose depth is missing (0 or NaN).
double InvalidFraction(const cv::Mat& depth, const cv::Rect& box, const cv::Mat& ignore) {
  int pixels = 0, invalid = 0;
  for (int y = box.y; y < box.y + box.height; ++y) {
    for (int x = box.x; x < box.x + box.width; ++x) {
      if (!ignore.empty() && ignore.at<std::uint8_t>(y, x) != 0) continue;
      ++pixels;
      invalid += !(depth.at<float>(y, x) > 0.0f);
    }
  }
  return pixels > 0 ? static_cast<double>(invalid) / pixels : 0.0;
}

// The real frame's number (RealKinectFrameInvalidFractions measures it; docs/realism.md quotes it)
// and how far a simulated frame may be from it.
constexpr double kRealKinectGlassInvalid = 0.413;
constexpr double kKinectTolerance = 0.10;

TEST(SimRealism, RealKinectFrameInvalidFractions) {
  const RealKinectFrame f = LoadRealKinect();
  ASSERT_EQ(f.depth.type(), CV_32FC1);
  ASSERT_EQ(f.depth.size(), cv::Size(640, 480));
  const double glass = InvalidFraction(f.depth, kRealGlassBox, f.registration);
  const double all = InvalidFraction(f.depth, cv::Rect(0, 0, 640, 480), f.registration);
  std::printf(
      "real Kinect: invalid in the glass box %.3f, whole frame (registration ignored) %.3f\n",
      glass, all);
  EXPECT_NEAR(glass, kRealKinectGlassInvalid, 0.001);
  EXPECT_LT(all, 0.1);  // the rest of the desk is measured
}

// ---- simulated frames

struct SimulatedFrames {
  std::vector<datasets::ObjectModel> models;
  std::vector<RenderedFrame> frames;
  double render_seconds = 0.0;  // Renderer::Render (depth and ground truth), summed
  double depth_seconds = 0.0;   // RenderSensorDepth alone on the last frame's scene
};

// The first `frames` frames of a scene file, or all of its own frames (its `frames` key).
SimulatedFrames RenderScene(const std::string& scene_file, std::optional<int> frames = {}) {
  SceneDescription description = scenarios::LoadSceneFile(testing::SourceDir() / scene_file);
  const int count = frames.value_or(description.frames);
  SimulatedFrames out;
  for (const std::string& name : description.ModelNames()) {
    if (std::none_of(out.models.begin(), out.models.end(),
                     [&](const datasets::ObjectModel& m) { return m.name == name; }))
      out.models.push_back(datasets::MakeLibraryObject(name));
  }
  std::sort(out.models.begin(), out.models.end(),
            [](const auto& a, const auto& b) { return a.id < b.id; });
  const SceneSampler sampler(out.models, description);
  RenderOptions options;
  options.render_rgb = false;  // the sheets show the simulated IR image instead
  options.threads = 2;
  const Renderer renderer(out.models, options);
  for (int f = 0; f < count; ++f) {
    const auto start = std::chrono::steady_clock::now();
    out.frames.push_back(renderer.Render(sampler.Sample(f), 1, f, description.seed));
    out.render_seconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  const auto start = std::chrono::steady_clock::now();
  tbb::task_arena(2).execute([&] { (void)RenderSensorDepth(renderer.ray_scene(), 1); });
  out.depth_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

// Pixels of the transparent objects' visible masks (ClearGrasp's mask: the whole object).
cv::Mat TransparentMask(const SimulatedFrames& sim, const RenderedFrame& frame) {
  cv::Mat mask(frame.ground_truth.depth_ideal.size(), CV_8UC1, cv::Scalar(0));
  for (const datasets::GtInstance& inst : frame.ground_truth.instances) {
    const auto model = std::find_if(sim.models.begin(), sim.models.end(),
                                    [&](const auto& m) { return m.id == inst.obj_id; });
    if (model == sim.models.end() || model->material_class != datasets::MaterialClass::kTransparent)
      continue;
    mask |= inst.mask_visib;
  }
  return mask;
}

void PrintReasons(const RenderedFrame& frame, const cv::Mat& mask) {
  int counts[datasets::kNumDepthFailReasons] = {};
  int total = 0;
  for (int y = 0; y < mask.rows; ++y) {
    for (int x = 0; x < mask.cols; ++x) {
      if (!mask.at<std::uint8_t>(y, x)) continue;
      ++total;
      ++counts[frame.ground_truth.fail_reason.at<std::uint8_t>(y, x)];
    }
  }
  std::printf("    reasons:");
  for (int c = 0; c < datasets::kNumDepthFailReasons; ++c) {
    if (counts[c] > 0)
      std::printf(" %s %.3f",
                  std::string(datasets::ToString(static_cast<DepthFailReason>(c))).c_str(),
                  static_cast<double>(counts[c]) / total);
  }
  std::printf("\n");
}

// Colours the statistic's classes onto `rgb`: no depth black, more than 1 cm wrong red, within
// 1 cm green (pixels of `mask` with ideal depth); `ideal` empty: every invalid pixel of `mask` red.
cv::Mat Overlay(const cv::Mat& rgb, const cv::Mat& depth, const cv::Mat& ideal,
                const cv::Mat& mask) {
  cv::Mat out = rgb.clone();
  for (int y = 0; y < out.rows; ++y) {
    for (int x = 0; x < out.cols; ++x) {
      if (!mask.at<std::uint8_t>(y, x)) continue;
      const float d = depth.at<float>(y, x);
      cv::Vec3b& px = out.at<cv::Vec3b>(y, x);
      if (ideal.empty()) {
        if (!(d > 0.0f)) px = cv::Vec3b(0, 0, 255);
        continue;
      }
      const float truth = ideal.at<float>(y, x);
      if (!(truth > 0.0f)) continue;
      if (!(d > 0.0f)) {
        px = cv::Vec3b(0, 0, 0);
      } else {
        px = std::abs(d - truth) > 0.01f ? cv::Vec3b(0, 0, 255) : cv::Vec3b(0, 200, 0);
      }
    }
  }
  return out;
}

// The simulated pattern-free IR image as 8-bit BGR (1.5 = white), the background of the sheets.
cv::Mat IrAsBgr(const cv::Mat& ir) {
  cv::Mat grey, bgr;
  ir.convertTo(grey, CV_8UC1, 255.0 / 1.5);
  cv::cvtColor(grey, bgr, cv::COLOR_GRAY2BGR);
  return bgr;
}

// Real | simulated, each scaled to `height` rows, with a caption, written when asked for.
void WriteSheet(const std::string& name, const cv::Mat& real, const cv::Mat& sim,
                const std::string& caption, int height) {
  if (std::getenv("GLASSBENCH_WRITE_REALISM_IMAGES") == nullptr) return;
  auto scaled = [&](const cv::Mat& m) {
    cv::Mat out;
    cv::resize(m, out, cv::Size(m.cols * height / m.rows, height), 0, 0, cv::INTER_AREA);
    return out;
  };
  cv::Mat row;
  cv::hconcat(scaled(real), scaled(sim), row);
  cv::Mat sheet(row.rows + 20, row.cols, CV_8UC3, cv::Scalar(255, 255, 255));
  row.copyTo(sheet(cv::Rect(0, 0, row.cols, row.rows)));
  cv::putText(sheet, caption, cv::Point(4, row.rows + 14), cv::FONT_HERSHEY_SIMPLEX, 0.4,
              cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  const fs::path path = testing::SourceDir() / "docs" / "images" / name;
  fs::create_directories(path.parent_path());
  ASSERT_TRUE(cv::imwrite(path.string(), sheet, {cv::IMWRITE_PNG_COMPRESSION, 9}));
  std::printf("wrote %s (%ju bytes)\n", path.string().c_str(),
              static_cast<std::uintmax_t>(fs::file_size(path)));
}

// Where on the upright plastic bottles the transparent pixels read within 1 cm: the top fifth of
// the bottle's height (neck finish and upper shoulder) against the rest. Real D435 frames 80 and
// 153 (docs/realism.md): the top two tenths read within 1 cm on 0.33-0.98 of their pixels, the
// lower eight tenths on almost none, and 80-90 % of the within-1 cm pixels lie on the top fifth.
struct UprightBottleRegions {
  int top = 0, top_good = 0, rest = 0, rest_good = 0;
};

void CountUprightBottleRegions(const SimulatedFrames& sim, const RenderedFrame& frame,
                               const Rigid3d& world_from_cam, const CameraIntrinsics& camera,
                               UprightBottleRegions& regions) {
  const cv::Mat& depth = frame.observation.depth;
  const cv::Mat& ideal = frame.ground_truth.depth_ideal;
  for (const datasets::GtInstance& inst : frame.ground_truth.instances) {
    const auto model = std::find_if(sim.models.begin(), sim.models.end(),
                                    [&](const auto& m) { return m.id == inst.obj_id; });
    if (model == sim.models.end() || model->name != "plastic_bottle") continue;
    const Eigen::Vector3d up_in_world = world_from_cam.rotation * inst.cam_from_obj.rotation.col(2);
    if (up_in_world.z() < 0.9) continue;  // lying or tilted
    double height = 0.0;
    for (const auto& v : model->mesh.vertices)
      height = std::max(height, static_cast<double>(v.z()));
    for (int y = 0; y < depth.rows; ++y) {
      for (int x = 0; x < depth.cols; ++x) {
        const float truth = ideal.at<float>(y, x);
        if (!inst.mask_visib.at<std::uint8_t>(y, x) || !(truth > 0.0f)) continue;
        const Eigen::Vector3d p_in_cam((x - camera.cx) * truth / camera.fx,
                                       (y - camera.cy) * truth / camera.fy, truth);
        const Eigen::Vector3d p_in_obj =
            inst.cam_from_obj.rotation.transpose() * (p_in_cam - inst.cam_from_obj.translation);
        const float measured = depth.at<float>(y, x);
        const bool good = measured > 0.0f && std::abs(measured - truth) <= 0.01f;
        if (p_in_obj.z() > 0.8 * height) {
          ++regions.top;
          regions.top_good += good;
        } else {
          ++regions.rest;
          regions.rest_good += good;
        }
      }
    }
  }
}

// Statistics of the first two simulated D435 frames one by one, printed under the real range
// (docs/realism.md). Asserted here: what holds on both frames, the missing and behind fractions and
// the median gap inside the real range. The error in metres is asserted on the scene
// (D435BottlesSceneFallsInTheRealRange): frame 0 meets it alone, frame 1's objects lie at 0.70 m,
// beyond the real frames' 0.51-0.68 m, where its median gap of 2.1 px is 5.7 cm.
TEST(SimRealism, D435BottlesStatistics) {
  const SimulatedFrames sim = RenderScene("scenarios/scenes/d435_bottles.yaml", 2);
  PrintRealRange();
  for (std::size_t f = 0; f < sim.frames.size(); ++f) {
    const RenderedFrame& frame = sim.frames[f];
    const cv::Mat object_mask = TransparentMask(sim, frame);
    const GlassStatistic s =
        Measure(frame.observation.depth, frame.ground_truth.depth_ideal, object_mask);
    Print("sim D435 frame " + std::to_string(f), s);
    PrintReasons(frame, object_mask);
    ASSERT_GT(s.pixels, 1000);
    EXPECT_GE(s.missing_or_wrong, kRealMissingOrWrongMin) << f;
    EXPECT_GE(s.missing, kRealMissingMin) << f;
    EXPECT_LE(s.missing, kRealMissingMax) << f;
    EXPECT_GE(s.behind, kRealBehindMin) << f;
    EXPECT_GE(s.median_gap_px, kRealMedianGapMin) << f;
    EXPECT_LE(s.median_gap_px, kRealMedianGapMax) << f;
    // Surface returns exist: some transparent pixels read within 1 cm, and not all lie behind.
    EXPECT_LT(s.missing_or_wrong, 0.99) << f;
    EXPECT_LT(s.behind, kRealBehindMax) << f;
    if (f == 0) {
      const RealD435Frame real = LoadRealD435("000000080");
      WriteSheet("realism_d435.png", Overlay(real.rgb, real.depth, real.ideal, real.mask),
                 Overlay(IrAsBgr(frame.observation.ir), frame.observation.depth,
                         frame.ground_truth.depth_ideal, object_mask),
                 "left: real D435 frame 80 (RGB), right: simulated d435_bottles frame 0 (IR); "
                 "transparent pixels: black no depth, red > 1 cm wrong, green within 1 cm",
                 300);
    }
  }
  std::printf("Render (depth + ground truth, 2 threads) %.3f s per frame; depth alone %.3f s\n",
              sim.render_seconds / sim.frames.size(), sim.depth_seconds);
}

// Moulded relief (depth_model.h, step 4c): upright bottles read within 1 cm on their neck finish
// and shoulder, like the real frames, and hardly on their body.
TEST(SimRealism, D435UprightBottlesReadTheirTopFifth) {
  const std::string file = "scenarios/scenes/d435_bottles.yaml";
  const SimulatedFrames sim = RenderScene(file, 2);
  const SceneDescription description = scenarios::LoadSceneFile(testing::SourceDir() / file);
  const SceneSampler sampler(sim.models, description);
  UprightBottleRegions regions;
  for (std::size_t f = 0; f < sim.frames.size(); ++f) {
    const Scene scene = sampler.Sample(static_cast<int>(f));
    CountUprightBottleRegions(sim, sim.frames[f], scene.world_from_cam, scene.sensor.camera,
                              regions);
  }
  ASSERT_GT(regions.top, 500);
  ASSERT_GT(regions.rest, 2000);
  const double top = static_cast<double>(regions.top_good) / regions.top;
  const double rest = static_cast<double>(regions.rest_good) / regions.rest;
  const double share =
      static_cast<double>(regions.top_good) / std::max(regions.top_good + regions.rest_good, 1);
  std::printf(
      "upright plastic bottles: within 1 cm on the top fifth %.3f (%d px), below it %.3f (%d px); "
      "share of the within-1 cm pixels on the top fifth %.2f\n",
      top, regions.top, rest, regions.rest, share);
  EXPECT_GE(top, 0.33);  // real: 0.33-0.98 on the top two tenths
  EXPECT_LE(top, 0.98);
  EXPECT_LT(rest, 0.10);  // real: about 0 below
  EXPECT_GT(share, 0.4);  // real: 0.8-0.9 (the simulated bodies keep their scattering spots)
}

// The requirement of SENSORS.md (issue 3) on the scene as a whole: its own frames (the `frames` of
// d435_bottles.yaml) pooled, against the ranges of the real frames. Single frames spread around it
// as the real ones do (docs/realism.md: 0.5-5.7 cm over eight frames, the real four 1.1-4.9 cm);
// the per-frame ranges that hold on every test frame are asserted by D435BottlesStatistics.
TEST(SimRealism, D435BottlesSceneFallsInTheRealRange) {
  const SimulatedFrames sim = RenderScene("scenarios/scenes/d435_bottles.yaml");
  ASSERT_EQ(sim.frames.size(), 4u);
  PrintRealRange();
  datasets::DepthErrorPool pool(kD435FocalBaseline);
  for (std::size_t f = 0; f < sim.frames.size(); ++f) {
    const RenderedFrame& frame = sim.frames[f];
    const cv::Mat mask = TransparentMask(sim, frame);
    Print("sim D435 frame " + std::to_string(f),
          Measure(frame.observation.depth, frame.ground_truth.depth_ideal, mask));
    pool.Add(frame.observation.depth, frame.ground_truth.depth_ideal, mask);
  }
  const GlassStatistic s = pool.Result();
  Print("sim D435 scene, pooled", s);
  EXPECT_GE(s.missing_or_wrong, kRealMissingOrWrongMin);
  EXPECT_LE(s.missing_or_wrong, kRealMissingOrWrongMax);
  EXPECT_GE(s.missing, kRealMissingMin);
  EXPECT_LE(s.missing, kRealMissingMax);
  EXPECT_GE(s.median_error_m, kRealMedianErrorMin);
  EXPECT_LE(s.median_error_m, kRealMedianErrorMax);
  EXPECT_GE(s.behind, kRealBehindMin);
  EXPECT_LE(s.behind, kRealBehindMax);
  EXPECT_GE(s.median_gap_px, kRealMedianGapMin);
  EXPECT_LE(s.median_gap_px, kRealMedianGapMax);
}

TEST(SimRealism, KinectGlassesInvalidLikeTheRealFrame) {
  const SimulatedFrames sim = RenderScene("scenarios/scenes/kinect_glasses.yaml", 2);
  for (std::size_t f = 0; f < sim.frames.size(); ++f) {
    const RenderedFrame& frame = sim.frames[f];
    const cv::Mat object_mask = TransparentMask(sim, frame);
    cv::Rect box;  // the box around the glasses, as kRealGlassBox on the real frame
    for (int y = 0; y < object_mask.rows; ++y)
      for (int x = 0; x < object_mask.cols; ++x)
        if (object_mask.at<std::uint8_t>(y, x)) box |= cv::Rect(x, y, 1, 1);
    ASSERT_GT(box.area(), 1000);
    const double in_box = InvalidFraction(frame.observation.depth, box, cv::Mat());
    const GlassStatistic s =
        Measure(frame.observation.depth, frame.ground_truth.depth_ideal, object_mask);
    std::printf("sim Kinect frame %zu: invalid in the glasses' box %.3f (real %.3f)\n", f, in_box,
                kRealKinectGlassInvalid);
    Print("  object mask", s);
    PrintReasons(frame, object_mask);
    EXPECT_NEAR(in_box, kRealKinectGlassInvalid, kKinectTolerance) << f;
    if (f == 0) {
      const RealKinectFrame real = LoadRealKinect();
      cv::Mat everywhere(real.depth.size(), CV_8UC1, cv::Scalar(255));
      everywhere.setTo(0, real.registration);
      cv::Mat real_sheet = Overlay(real.rgb, real.depth, cv::Mat(), everywhere);
      cv::rectangle(real_sheet, kRealGlassBox, cv::Scalar(255, 255, 0), 1);
      cv::Mat sim_sheet =
          Overlay(IrAsBgr(frame.observation.ir), frame.observation.depth, cv::Mat(),
                  cv::Mat(frame.observation.depth.size(), CV_8UC1, cv::Scalar(255)));
      cv::rectangle(sim_sheet, box, cv::Scalar(255, 255, 0), 1);
      char caption[200];
      std::snprintf(
          caption, sizeof(caption),
          "left: real Kinect frame (RGB), right: simulated kinect_glasses frame 0 (IR); red: no "
          "depth; box: glasses, invalid %.2f real, %.2f sim",
          kRealKinectGlassInvalid, in_box);
      WriteSheet("realism_kinect.png", real_sheet, sim_sheet, caption, 300);
    }
  }
  std::printf("Render (depth + ground truth, 2 threads) %.3f s per frame; depth alone %.3f s\n",
              sim.render_seconds / sim.frames.size(), sim.depth_seconds);
}

}  // namespace
}  // namespace glassbench::sim
