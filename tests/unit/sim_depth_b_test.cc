// Sensor depth model B (depth_model_b.h: the projected pattern matched as the sensor matches it)
// against the analytic answers model A meets (sim_depth_test.cc; STYLE.md, Tests): a plane at a
// known distance, Kinect quantisation steps of z^2 / (8 f b), a glass slab shifting the wall by
// t (1 - 1/n), the projector shadow of width f b R2 / (R1 (R1 + R2)) px; and the fail reasons
// the matcher's own outcome gives. Scenes are built here and traced by the Embree RayScene: the
// camera looks straight down at the table.

#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>
#include <tbb/task_arena.h>
#include <opencv2/core.hpp>

#include "glassbench/datasets/error.h"
#include "glassbench/datasets/ground_truth.h"
#include "glassbench/simulator/depth_model.h"
#include "glassbench/simulator/depth_model_b.h"
#include "glassbench/simulator/ir_camera.h"
#include "glassbench/simulator/ray_scene.h"
#include "sim_meshes.h"
#include "sim_scenes.h"
#include "test_support.h"

namespace glassbench::sim {
namespace {

using datasets::DepthFailReason;
using datasets::Material;
using datasets::ObjectModel;
using testing::BoxMesh;
using testing::Model;

Material Glass() { return testing::IrGlassMaterial(); }

// The camera `height` metres above the table centre looking straight down (camera x = world x, so
// the projector lies toward +x), a width x rows image centred on the optical axis, depth model B.
Scene TopDownScene(const std::string& preset, double height, int width, int rows) {
  Scene scene;
  scene.sensor = MakeSensorPreset(preset);
  scene.sensor.depth.model = DepthModelKind::kMatched;
  scene.sensor.camera.width = width;
  scene.sensor.camera.height = rows;
  scene.sensor.camera.cx = 0.5 * (width - 1);
  scene.sensor.camera.cy = 0.5 * (rows - 1);
  scene.sensor.ir.intrinsics = scene.sensor.camera;
  // The pattern's density per pixel as on the full image (dot_count is per the camera's field).
  const CameraIntrinsics full = MakeSensorPreset(preset).camera;
  scene.sensor.ir.pattern.dot_count =
      static_cast<int>(std::lround(scene.sensor.ir.pattern.dot_count * static_cast<double>(width) *
                                   rows / (static_cast<double>(full.width) * full.height)));
  scene.table.size = Eigen::Vector2d(20.0, 20.0);
  scene.world_from_cam = Rigid3d(datasets::AxisAngle(Eigen::Vector3d::UnitX(), std::numbers::pi),
                                 Eigen::Vector3d(0, 0, height));
  return scene;
}

// The Kinect's depth lattice: 1 / z = 1 / z0 + d / (f b) with d a multiple of 1/8 px.
double LatticeDepth(double d, const Scene& scene) {
  const double fb = scene.sensor.camera.fx * scene.sensor.depth.baseline;
  return 1.0 / (1.0 / MatchedDepthOptions{}.reference_distance + d / fb);
}

SensorDepthImages Render(const RayScene& rays, std::uint64_t seed) {
  return RenderDepthOfModel(RaySceneTracer(rays), rays.scene(), seed);
}

int Count(const cv::Mat& reasons, DepthFailReason reason) {
  return cv::countNonZero(reasons == static_cast<int>(reason));
}

// Pixels whose 9x9 window lies inside the image (at the border a clipped window shifts the
// parabola's peak by up to one step).
bool FullWindow(const Scene& scene, int x, int y) {
  const int half = scene.sensor.depth.window_px / 2;
  return x >= half && y >= half && x < scene.sensor.camera.width - half &&
         y < scene.sensor.camera.height - half;
}

double Step(const Scene& scene, double z) {
  return DepthQuantisationStep(z, scene.sensor.camera.fx, scene.sensor.depth.baseline,
                               scene.sensor.depth.subpixel);
}

// A plane at a depth of the lattice (an integer disparity relative to the reference plane) shows
// the reference pattern shifted by whole pixels: the correlation peaks there symmetrically and the
// matcher reads the depth exactly.
TEST(MatchedDepth, KinectPlaneAtALatticeDepthReadsItExactly) {
  const std::vector<ObjectModel> models;
  RayScene rays(models);
  for (const double d : {-12.0, 0.0, 10.0, 25.0}) {
    const double z = LatticeDepth(d, TopDownScene("kinect_v1", 1.0, 64, 48));
    Scene scene = TopDownScene("kinect_v1", z, 64, 48);
    scene.sensor.ir.noise = false;
    rays.SetScene(scene);
    const SensorDepthImages images = Render(rays, 1);
    ASSERT_EQ(images.depth.type(), CV_32FC1);
    ASSERT_EQ(images.fail_reason.type(), CV_8UC1);
    ASSERT_EQ(images.ir.type(), CV_32FC1);
    for (int y = 0; y < 48; ++y) {
      for (int x = 0; x < 64; ++x) {
        ASSERT_EQ(images.fail_reason.at<unsigned char>(y, x), 0) << x << "," << y << " z " << z;
        const float v = images.depth.at<float>(y, x);
        if (FullWindow(scene, x, y)) {
          ASSERT_FLOAT_EQ(v, static_cast<float>(z)) << x << "," << y << " z " << z;
        } else {
          ASSERT_NEAR(v, z, 1.01 * Step(scene, z)) << x << "," << y << " z " << z;
        }
      }
    }
    // The pattern-free IR: about model A's ir_albedo * cos / r^2 from the projector.
    const double r = std::hypot(z, scene.sensor.depth.baseline);
    EXPECT_NEAR(images.ir.at<float>(24, 32), scene.table.texture.ir_albedo * (z / r) / (r * r),
                0.1 * scene.table.texture.ir_albedo / (z * z))
        << z;
  }
}

// Between lattice depths, with the IR camera's shot and read noise: within the quantisation
// around the truth, up to the parabola's pull toward whole pixels ("pixel locking", about 0.1 px
// here: one step).
TEST(MatchedDepth, KinectNoisyPlaneReadsWithinTheQuantisation) {
  const std::vector<ObjectModel> models;
  RayScene rays(models);
  for (const double z : {0.9, 1.2, 1.5, 2.0}) {
    Scene scene = TopDownScene("kinect_v1", z, 96, 64);
    rays.SetScene(scene);
    const SensorDepthImages images = Render(rays, 5);
    const double step = Step(scene, z);
    int valid = 0, within = 0;
    double sum = 0.0;
    for (int y = 0; y < images.depth.rows; ++y) {
      for (int x = 0; x < images.depth.cols; ++x) {
        const float v = images.depth.at<float>(y, x);
        if (v <= 0.0f) continue;
        ++valid;
        sum += v - z;
        if (std::abs(v - z) <= 2.0 * step) ++within;
      }
    }
    ASSERT_GT(valid, 0.9 * images.depth.total()) << z;
    EXPECT_GT(within, 0.9 * valid) << z;
    EXPECT_LE(std::abs(sum / valid), step) << z;
  }
}

TEST(MatchedDepth, KinectDepthsLieOnTheEighthPixelLatticeInStepsOfZSquaredOverEightFB) {
  const std::vector<ObjectModel> models;
  RayScene rays(models);
  const double f = 580.0, b = 0.075, fb = f * b;
  for (const double z0 : {1.0, 2.0}) {
    std::vector<double> levels;
    for (int i = 0; i <= 60; ++i) {
      Scene scene = TopDownScene("kinect_v1", z0 + i * 1e-4 * z0 * z0, 21, 15);
      scene.sensor.ir.noise = false;
      rays.SetScene(scene);
      const SensorDepthImages images = Render(rays, 0);
      const float d = images.depth.at<float>(7, 10);
      ASSERT_GT(d, 0.0f) << "reason " << int(images.fail_reason.at<unsigned char>(7, 10));
      const double eighths = 8.0 * fb * (1.0 / d - 1.0 / MatchedDepthOptions{}.reference_distance);
      EXPECT_NEAR(eighths, std::round(eighths), 2e-3) << d;
      if (levels.empty() || std::abs(d - levels.back()) > 1e-6) levels.push_back(d);
    }
    ASSERT_GE(levels.size(), 3u) << z0;
    for (std::size_t k = 1; k < levels.size(); ++k) {
      const double mid = 0.5 * (levels[k] + levels[k - 1]);
      EXPECT_NEAR(levels[k] - levels[k - 1], mid * mid / (8.0 * fb), 0.01 * mid * mid / (8.0 * fb))
          << z0;
    }
  }
}

// The wall behind a flat glass slab reads closer by t (1 - 1/n). Slab and wall are placed so that
// the wall's image lies at a lattice depth and the bare wall m whole pixels of disparity behind
// it, at another: the matcher reads each exactly (whole-pixel shifts of the reference pattern).
TEST(MatchedDepth, GlassSlabMovesTheWallCloserByTTimesOneMinusInverseN) {
  const Material glass = Glass();
  const Scene probe = TopDownScene("kinect_v1", 1.0, 31, 21);
  const double image = LatticeDepth(22.0, probe);
  for (const int m : {1, 2}) {
    const double wall = LatticeDepth(22.0 - m, probe);
    const double t = (wall - image) / (1.0 - 1.0 / glass.ior_ir);
    const std::vector<ObjectModel> models = {
        Model(1, BoxMesh(Eigen::Vector3d(-3, -3, 0.5), Eigen::Vector3d(3, 3, 0.5 + t)), glass)};
    RayScene rays(models);
    Scene scene = TopDownScene("kinect_v1", wall, 31, 21);
    scene.sensor.ir.noise = false;
    scene.sensor.depth.glint_cos = 1.0;  // the pane mirrors the projector: not this test's point
    scene.objects = {PlacedObject{1, Rigid3d::Identity()}};
    rays.SetScene(scene);
    const SensorDepthImages images = Render(rays, 0);
    scene.objects.clear();
    rays.SetScene(scene);
    const SensorDepthImages bare = Render(rays, 0);
    for (int y = 0; y < 21; ++y) {
      for (int x = 0; x < 31; ++x) {
        if (!FullWindow(scene, x, y)) continue;
        ASSERT_EQ(images.fail_reason.at<unsigned char>(y, x), 0) << x << "," << y << " t " << t;
        ASSERT_FLOAT_EQ(images.depth.at<float>(y, x), static_cast<float>(image))
            << x << "," << y << " t " << t;
        ASSERT_FLOAT_EQ(bare.depth.at<float>(y, x), static_cast<float>(wall))
            << x << "," << y << " t " << t;
      }
    }
  }
}

struct ShadowCase {
  double r1, r2;
};

// Invalid pixels on `row` in [u_left - w - window, u_left + 2]: the projector's shadow (and for
// active stereo the right imager's occlusion) left of a box's left edge.
int InvalidLeftOfEdge(const SensorDepthImages& images, int row, double u_left, double w,
                      int window) {
  int count = 0;
  for (int x = static_cast<int>(std::floor(u_left - w - window));
       x <= static_cast<int>(u_left + 2.0); ++x) {
    if (images.depth.at<float>(row, x) <= 0.0f) ++count;
  }
  return count;
}

TEST(MatchedDepth, KinectProjectorShadowHasThePredictedWidth) {
  for (const ShadowCase c :
       {ShadowCase{0.9, 0.1}, ShadowCase{1.2, 0.3}, ShadowCase{0.8, 0.4}, ShadowCase{1.0, 0.6}}) {
    const double height = c.r1 + c.r2;
    const std::vector<ObjectModel> models = {
        Model(1, BoxMesh(Eigen::Vector3d(-0.02, -0.2, 0.0), Eigen::Vector3d(0.05, 0.2, c.r2)), {})};
    RayScene rays(models);
    Scene scene = TopDownScene("kinect_v1", height, 240, 21);
    scene.objects = {PlacedObject{1, Rigid3d::Identity()}};
    rays.SetScene(scene);
    const SensorDepthImages images = Render(rays, 0);
    const CameraIntrinsics& k = scene.sensor.camera;
    const double f = k.fx, b = scene.sensor.depth.baseline;
    const double w = f * b * c.r2 / (c.r1 * (c.r1 + c.r2));
    const double u_left = k.cx - f * 0.02 / c.r1, u_right = k.cx + f * 0.05 / c.r1;
    const int row = 10;
    // The dark band is matched where the window still holds enough of the lit pattern: within
    // 2.5 px of the width (a quarter of the window on either side, about).
    EXPECT_NEAR(InvalidLeftOfEdge(images, row, u_left, w, scene.sensor.depth.window_px), w, 2.5)
        << "R1 " << c.r1 << " R2 " << c.r2;
    // Nothing lost right of the box (toward the projector) but at the far side of the jump.
    int lost_right = 0;
    for (int x = static_cast<int>(u_right) + 6; x < k.width - 5; ++x)
      lost_right += images.depth.at<float>(row, x) <= 0.0f;
    EXPECT_LE(lost_right, 1) << "R1 " << c.r1;
    const int on_box = static_cast<int>(std::round(0.5 * (u_left + u_right)));
    EXPECT_NEAR(images.depth.at<float>(row, on_box), c.r1, 2.0 * Step(scene, c.r1));
    EXPECT_NEAR(images.depth.at<float>(row, static_cast<int>(u_left - w) - 12), height,
                2.0 * Step(scene, height));
  }
}

// Active stereo: the right imager does not see a band of the same width left of the edge (the
// projector, at half the baseline, casts half of it): lost to the left-right check and to
// matches that fail, widened by at most a window.
TEST(MatchedDepth, D435LosesTheBandTheRightImagerDoesNotSee) {
  for (const ShadowCase c : {ShadowCase{0.5, 0.1}, ShadowCase{0.8, 0.4}, ShadowCase{0.6, 0.3}}) {
    const double height = c.r1 + c.r2;
    const std::vector<ObjectModel> models = {
        Model(1, BoxMesh(Eigen::Vector3d(-0.02, -0.2, 0.0), Eigen::Vector3d(0.05, 0.2, c.r2)), {})};
    RayScene rays(models);
    Scene scene = TopDownScene("realsense_d435", height, 320, 21);
    scene.objects = {PlacedObject{1, Rigid3d::Identity()}};
    rays.SetScene(scene);
    const SensorDepthImages images = Render(rays, 0);
    const CameraIntrinsics& k = scene.sensor.camera;
    const double w = k.fx * scene.sensor.depth.baseline * c.r2 / (c.r1 * (c.r1 + c.r2));
    const double u_left = k.cx - k.fx * 0.02 / c.r1;
    const int lost = InvalidLeftOfEdge(images, 10, u_left, w, scene.sensor.depth.window_px);
    EXPECT_GE(lost, w - 1.0) << "R1 " << c.r1 << " R2 " << c.r2;
    EXPECT_LE(lost, w + scene.sensor.depth.window_px) << "R1 " << c.r1 << " R2 " << c.r2;
    // The left-right check fires in the band (it also does on 9 % of the open table in one case:
    // 59 of 660 pixels at 0.6 m, where about one dot falls in a window).
    int inconsistent_near = 0;
    for (int y = 5; y < 16; ++y) {
      for (int x = 0; x < k.width; ++x) {
        if (images.fail_reason.at<unsigned char>(y, x) ==
                static_cast<unsigned char>(DepthFailReason::kOcclusionBand) &&
            std::abs(x - u_left) <= w + scene.sensor.depth.window_px)
          ++inconsistent_near;
      }
    }
    EXPECT_GT(inconsistent_near, 0) << "R1 " << c.r1;
  }
}

// The left image band f b / z wide, which the right imager does not see, has no depth; the plane
// beyond it reads its depth.
TEST(MatchedDepth, D435PlaneReadsItsDepthRightOfTheLeftBand) {
  const std::vector<ObjectModel> models;
  RayScene rays(models);
  for (const double z : {0.3, 0.5}) {
    Scene scene = TopDownScene("realsense_d435", z, 848, 24);
    rays.SetScene(scene);
    const SensorDepthImages images = Render(rays, 5);
    const double fb = scene.sensor.camera.fx * scene.sensor.depth.baseline;
    // The band's edge: the median over the rows of each row's first valid column (one row's
    // first match depends on the noise there).
    std::vector<int> first_valid;
    for (int y = 0; y < 24; ++y) {
      for (int x = 0; x < 848; ++x) {
        if (images.depth.at<float>(y, x) > 0.0f) {
          first_valid.push_back(x);
          break;
        }
      }
    }
    ASSERT_EQ(first_valid.size(), 24u) << z;
    std::nth_element(first_valid.begin(), first_valid.begin() + 12, first_valid.end());
    EXPECT_NEAR(first_valid[12], fb / z, scene.sensor.depth.window_px / 2 + 1) << z;
    std::vector<double> errors;
    for (int y = 0; y < 24; ++y) {
      for (int x = static_cast<int>(fb / z) + 10; x < 848; ++x) {
        const float v = images.depth.at<float>(y, x);
        if (v > 0.0f) errors.push_back(std::abs(v - z));
      }
    }
    ASSERT_GT(errors.size(), 0.8 * 24 * (848 - fb / z - 10)) << z;
    std::nth_element(errors.begin(), errors.begin() + errors.size() / 2, errors.end());
    // Median error within half a pixel of disparity: SGBM's subpixel fit on the sparse pattern
    // (5000 dots: about one per 9x9 window) reads about 0.38 px (docs/realism.md, model B), four
    // times the D4xx's 0.08 px (SENSORS.md).
    EXPECT_LT(errors[errors.size() / 2], 0.5 * z * z / fb) << z;
  }
}

TEST(MatchedDepth, FailReasonsComeFromTheMatchersOutcome) {
  const std::vector<ObjectModel> models = {
      Model(1, BoxMesh(Eigen::Vector3d(-0.1, -0.1, 0.0), Eigen::Vector3d(0.1, 0.1, 0.2)), [] {
        Material black;
        black.ir_albedo = 0.0;
        return black;
      }())};
  RayScene rays(models);
  auto fraction = [](const SensorDepthImages& images, DepthFailReason reason) {
    return static_cast<double>(Count(images.fail_reason, reason)) / images.fail_reason.total();
  };
  // Closer than z_min (the search still covers it) and farther than z_max: out of range.
  Scene near = TopDownScene("kinect_v1", 0.7, 64, 48);
  rays.SetScene(near);
  EXPECT_GT(fraction(Render(rays, 5), DepthFailReason::kOutOfRange), 0.95);
  Scene far = TopDownScene("kinect_v1", 1.25, 64, 48);
  far.sensor.depth.z_max = 1.2;
  rays.SetScene(far);
  EXPECT_GT(fraction(Render(rays, 5), DepthFailReason::kOutOfRange), 0.95);
  // A regular dot grid repeats every cell along the row: ambiguous matches.
  Scene periodic = TopDownScene("kinect_v1", 1.5, 64, 48);
  periodic.sensor.ir.pattern.jitter = 0.0;
  rays.SetScene(periodic);
  EXPECT_GT(fraction(Render(rays, 5), DepthFailReason::kDecorrelation), 0.95);
  // A surface black in the IR band shows only the read noise: low texture.
  for (const char* preset : {"kinect_v1", "realsense_d435"}) {
    Scene black = TopDownScene(preset, 1.0, 64, 48);
    black.objects = {PlacedObject{1, Rigid3d::Identity()}};
    rays.SetScene(black);
    const SensorDepthImages images = Render(rays, 5);
    int weak = 0, inside = 0;
    for (int y = 10; y < 38; ++y) {
      for (int x = 10; x < 54; ++x) {
        ++inside;
        weak += images.fail_reason.at<unsigned char>(y, x) ==
                static_cast<unsigned char>(DepthFailReason::kWeakSignal);
      }
    }
    EXPECT_GT(weak, 0.9 * inside) << preset;
  }
}

TEST(MatchedDepth, InvalidOptionsAreRejectedNamingTheField) {
  const std::vector<ObjectModel> models;
  RayScene rays(models);
  Scene scene = TopDownScene("kinect_v1", 1.0, 32, 24);
  rays.SetScene(scene);
  MatchedDepthOptions options;
  options.num_disparities = 100;
  GB_EXPECT_ERROR(RenderMatchedDepth(RaySceneTracer(rays), scene, 0, {}, options),
                  "MatchedDepthOptions", "num_disparities", "multiple of 16", "100");
  options = MatchedDepthOptions{};
  options.min_ncc = 1.5;
  GB_EXPECT_ERROR(RenderMatchedDepth(RaySceneTracer(rays), scene, 0, {}, options), "min_ncc",
                  "1.5");
  GB_EXPECT_ERROR(ParseDepthModelKind("c"), "unknown depth model", "a or analytic");
}

// Model A is what a scene gets unless it asks for B, and the dispatch changes nothing of it.
TEST(MatchedDepth, ModelAStaysTheDefaultAndIsUnchangedByTheDispatch) {
  EXPECT_EQ(DepthSensorOptions{}.model, DepthModelKind::kAnalytic);
  EXPECT_EQ(MakeSensorPreset("realsense_d435_real").depth.model, DepthModelKind::kAnalytic);
  const std::vector<ObjectModel> models = {Model(
      1, BoxMesh(Eigen::Vector3d(-0.05, -0.05, 0.0), Eigen::Vector3d(0.05, 0.05, 0.1)), Glass())};
  RayScene rays(models);
  Scene scene = TopDownScene("kinect_v1", 0.9, 64, 48);
  scene.sensor.depth.model = DepthModelKind::kAnalytic;
  scene.objects = {PlacedObject{1, Rigid3d::Identity()}};
  rays.SetScene(scene);
  const SensorDepthImages a = RenderSensorDepth(rays, 4);
  const SensorDepthImages dispatched = Render(rays, 4);
  EXPECT_EQ(cv::norm(a.depth, dispatched.depth, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::countNonZero(a.fail_reason != dispatched.fail_reason), 0);
}

// Model B's IR images carry the layer the first glass surface mirrors (ir_camera.h,
// first_reflection): it only adds light, and only where the camera ray first meets glass (the
// sphere's flanks mirror the lit table).
TEST(MatchedDepth, FirstReflectionAddsTheMirroredLayerOnGlassOnly) {
  const std::vector<ObjectModel> models = {Model(1, testing::SphereMesh(0.05), Glass())};
  RayScene rays(models);
  Scene scene = TopDownScene("kinect_v1", 0.9, 120, 120);
  scene.sensor.ir.noise = false;
  scene.objects = {
      PlacedObject{1, Rigid3d(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 0.05))}};
  rays.SetScene(scene);
  const IrCameraImages off = RenderIrCameraImage(rays, 3, {}, false);
  const IrCameraImages on = RenderIrCameraImage(rays, 3, {}, true);
  int added = 0;
  const CameraIntrinsics& k = scene.sensor.ir.intrinsics;
  const Rigid3d world_from_ir = scene.world_from_cam * scene.sensor.ir.rgb_from_ir;
  for (int y = 0; y < k.height; ++y) {
    for (int x = 0; x < k.width; ++x) {
      const float a = off.signal.at<float>(y, x), b = on.signal.at<float>(y, x);
      const SurfaceHit first = rays.Intersect(
          world_from_ir.translation, CameraRayDirection(k, world_from_ir, x, y), 0.0, 1e30);
      const bool glass = first.hit() && first.material->kind == datasets::SurfaceKind::kDielectric;
      if (!glass) {
        ASSERT_EQ(a, b) << x << "," << y;
        continue;
      }
      ASSERT_GE(b, a) << x << "," << y;
      added += b > a;
    }
  }
  EXPECT_GT(added, 100);
}

TEST(MatchedDepth, SameImagesWithOneOrTwoThreads) {
  const std::vector<ObjectModel> models = {Model(
      1, BoxMesh(Eigen::Vector3d(-0.05, -0.05, 0.0), Eigen::Vector3d(0.05, 0.05, 0.1)), Glass())};
  RayScene rays(models);
  for (const char* preset : {"kinect_v1", "realsense_d435"}) {
    Scene scene = TopDownScene(preset, 0.9, 160, 120);
    scene.objects = {PlacedObject{1, Rigid3d::Identity()}};
    rays.SetScene(scene);
    std::vector<SensorDepthImages> runs;
    for (const int threads : {1, 2}) {
      const int saved = cv::getNumThreads();
      cv::setNumThreads(threads);
      tbb::task_arena(threads).execute([&] { runs.push_back(Render(rays, 9)); });
      cv::setNumThreads(saved);
    }
    EXPECT_EQ(cv::norm(runs[0].depth, runs[1].depth, cv::NORM_INF), 0.0) << preset;
    EXPECT_EQ(cv::countNonZero(runs[0].fail_reason != runs[1].fail_reason), 0) << preset;
    EXPECT_EQ(cv::norm(runs[0].ir, runs[1].ir, cv::NORM_INF), 0.0) << preset;
    EXPECT_GT(cv::countNonZero(runs[0].depth), 1000) << preset;
  }
}

}  // namespace
}  // namespace glassbench::sim
