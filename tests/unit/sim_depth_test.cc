// Sensor depth model A against analytic answers (STYLE.md, Tests): a plane at a known distance,
// Kinect quantisation steps of z^2 / (8 f b), a glass slab shifting the wall by t (1 - 1/n), the
// projector shadow of width f b R2 / (R1 (R1 + R2)) px on the side away from the projector
// (SENSORS.md, papers/003). Scenes are built here and traced by the Embree RayScene: the camera
// looks straight down at the table.

#include <cmath>
#include <numbers>
#include <set>
#include <vector>

#include <xmmintrin.h>

#include <gtest/gtest.h>
#include <tbb/task_arena.h>
#include <opencv2/core.hpp>

#include "glassbench/datasets/error.h"
#include "glassbench/datasets/frame.h"
#include "glassbench/datasets/ground_truth.h"
#include "glassbench/simulator/depth_model.h"
#include "glassbench/simulator/ray_scene.h"
#include "sim_meshes.h"
#include "sim_scenes.h"
#include "test_support.h"

namespace glassbench::sim {
namespace {

using datasets::DepthFailReason;
using datasets::Material;
using datasets::ObjectModel;
using datasets::SurfaceKind;
using datasets::TriangleMesh;
using testing::BoxMesh;
using testing::Model;
using testing::SphereMesh;

Material Glass() { return testing::IrGlassMaterial(); }

// The camera `height` metres above the table centre looking straight down (camera x = world x, so
// the projector lies toward +x), with a cropped image of width x height pixels centred on the
// optical axis.
Scene TopDownScene(const std::string& preset, double height, int width, int rows) {
  Scene scene;
  scene.sensor = MakeSensorPreset(preset);
  scene.sensor.depth.noise = false;
  scene.sensor.camera.width = width;
  scene.sensor.camera.height = rows;
  scene.sensor.camera.cx = 0.5 * (width - 1);
  scene.sensor.camera.cy = 0.5 * (rows - 1);
  scene.table.size = Eigen::Vector2d(20.0, 20.0);
  scene.world_from_cam = Rigid3d(datasets::AxisAngle(Eigen::Vector3d::UnitX(), std::numbers::pi),
                                 Eigen::Vector3d(0, 0, height));
  return scene;
}

int CountRow(const cv::Mat& reasons, int row, DepthFailReason reason, int* first = nullptr,
             int* last = nullptr) {
  int count = 0;
  for (int x = 0; x < reasons.cols; ++x) {
    if (reasons.at<unsigned char>(row, x) == static_cast<unsigned char>(reason)) {
      if (count == 0 && first != nullptr) *first = x;
      if (last != nullptr) *last = x;
      ++count;
    }
  }
  return count;
}

TEST(RenderSensorDepth, PlaneAtKnownDistanceReadsItsQuantisedDepth) {
  const std::vector<ObjectModel> models;
  RayScene rays(models);
  Scene scene = TopDownScene("kinect_v1", 1.5, 64, 48);
  rays.SetScene(scene);
  const SensorDepthImages images = RenderSensorDepth(rays, 1);
  ASSERT_EQ(images.depth.type(), CV_32FC1);
  ASSERT_EQ(images.fail_reason.type(), CV_8UC1);
  ASSERT_EQ(images.ir.type(), CV_32FC1);
  const double f = scene.sensor.camera.fx, b = scene.sensor.depth.baseline;
  const double expected = QuantiseDepth(1.5, f, b, 1.0 / 8.0);
  EXPECT_LE(std::abs(expected - 1.5), 0.5 * DepthQuantisationStep(1.5, f, b, 1.0 / 8.0) + 1e-9);
  for (int y = 0; y < 48; ++y) {
    for (int x = 0; x < 64; ++x) {
      ASSERT_EQ(images.fail_reason.at<unsigned char>(y, x), 0) << x << "," << y;
      ASSERT_NEAR(images.depth.at<float>(y, x), expected, 1e-5) << x << "," << y;
      ASSERT_NEAR(images.disparity.at<float>(y, x), f * b / 1.5, 1e-3);
    }
  }
  // IR: white-card units, ir_albedo * cos / r^2 from the projector.
  const double r = std::hypot(1.5, b);
  EXPECT_NEAR(images.ir.at<float>(24, 32), scene.table.texture.ir_albedo * (1.5 / r) / (r * r),
              0.01);
}

// Flush-to-zero is the rendering threads' mode for the task bodies only: the thread that calls
// the depth model (it joins the TBB arena and runs tasks itself) gets its floating-point mode back,
// so that what it computes afterwards (an estimator in the same process) is unchanged.
TEST(RenderSensorDepth, LeavesTheCallersFloatingPointModeAlone) {
  const std::vector<ObjectModel> models = {Model(1, SphereMesh(0.05), datasets::Material{})};
  RayScene rays(models);
  Scene scene = TopDownScene("realsense_d435", 0.5, 64, 48);  // active stereo: the relief pass too
  scene.sensor.depth.noise = true;
  scene.objects = {
      PlacedObject{1, Rigid3d(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 0.1))}};
  rays.SetScene(scene);
  for (const int threads : {1, 2}) {
    tbb::task_arena(threads).execute([&] {
      const unsigned before = _mm_getcsr();
      ASSERT_EQ(before & _MM_FLUSH_ZERO_MASK, 0u);
      (void)RenderSensorDepth(rays, 3);
      EXPECT_EQ(_mm_getcsr(), before) << threads << " threads";
    });
  }
}

TEST(RenderSensorDepth, NoisyPlaneStaysWithinQuantisationPlusThreeSigma) {
  const std::vector<ObjectModel> models;
  RayScene rays(models);
  for (const std::string preset : {"kinect_v1", "realsense_d435"}) {
    for (double z : {1.0, 2.0}) {
      Scene scene = TopDownScene(preset, z, 200, 100);
      scene.sensor.depth.noise = true;
      rays.SetScene(scene);
      const SensorDepthImages images = RenderSensorDepth(rays, 7);
      const DepthSensorOptions& s = scene.sensor.depth;
      const double f = scene.sensor.camera.fx;
      const double sigma = s.kind == DepthSensorKind::kStructuredLight
                               ? KinectAxialSigma(z, 0.0, std::numbers::pi / 3.0)
                               : z * z * s.noise_subpixel_rms / (f * s.baseline);  // Intel RMS_z
      const double step = DepthQuantisationStep(z, f, s.baseline, s.subpixel);
      int valid = 0, inside = 0;
      double sum2 = 0.0;
      for (int y = 0; y < images.depth.rows; ++y) {
        for (int x = 0; x < images.depth.cols; ++x) {
          const float d = images.depth.at<float>(y, x);
          if (d <= 0.0f) continue;
          ++valid;
          const double error = d - z;
          sum2 += error * error;
          if (std::abs(error) <= step + 3.0 * sigma) ++inside;
          ASSERT_LE(std::abs(error), step + 5.5 * sigma) << preset << " z " << z;
        }
      }
      ASSERT_GT(valid, 15000) << preset;
      EXPECT_GE(inside, 0.995 * valid) << preset << " z " << z;
      // The spread is the noise model's (plus the uniform quantisation error step^2 / 12).
      const double rms = std::sqrt(sum2 / valid);
      EXPECT_NEAR(rms, std::sqrt(sigma * sigma + step * step / 12.0), 0.1 * rms)
          << preset << " z " << z;
    }
  }
}

TEST(RenderSensorDepth, KinectQuantisationStepIsZSquaredOverEightFB) {
  const std::vector<ObjectModel> models;
  RayScene rays(models);
  const double f = 580.0, b = 0.075;
  for (double z0 : {1.0, 2.0, 3.0}) {
    std::vector<double> levels;
    for (int i = 0; i <= 400; ++i) {
      Scene scene = TopDownScene("kinect_v1", z0 + i * 1e-4 * z0 * z0, 1, 1);
      rays.SetScene(scene);
      const float d = RenderSensorDepth(rays, 0).depth.at<float>(0, 0);
      ASSERT_GT(d, 0.0f);
      if (levels.empty() || std::abs(d - levels.back()) > 1e-6) levels.push_back(d);
    }
    ASSERT_GE(levels.size(), 3u) << z0;
    for (std::size_t k = 1; k < levels.size(); ++k) {
      const double mid = 0.5 * (levels[k] + levels[k - 1]);
      EXPECT_NEAR(levels[k] - levels[k - 1], mid * mid / (8.0 * f * b),
                  0.01 * mid * mid / (8.0 * f * b))
          << z0;
    }
  }
  // SENSORS.md: 2.9 mm at 1 m, 11.5 mm at 2 m, 46 mm at 4 m.
  EXPECT_NEAR(DepthQuantisationStep(1.0, f, b, 1.0 / 8.0), 0.0029, 0.0001);
  EXPECT_NEAR(DepthQuantisationStep(2.0, f, b, 1.0 / 8.0), 0.0115, 0.0001);
  EXPECT_NEAR(DepthQuantisationStep(4.0, f, b, 1.0 / 8.0), 0.046, 0.0005);
}

TEST(RenderSensorDepth, GlassSlabMovesTheWallCloserByTTimesOneMinusInverseN) {
  for (double t : {0.003, 0.01, 0.02}) {
    const Material glass = Glass();
    const std::vector<ObjectModel> models = {
        Model(1, BoxMesh(Eigen::Vector3d(-3, -3, 0.6), Eigen::Vector3d(3, 3, 0.6 + t)), glass)};
    RayScene rays(models);
    Scene scene = TopDownScene("kinect_v1", 1.5, 21, 21);
    scene.sensor.depth.subpixel = 1e-7;  // quantisation out of the way: this is about the geometry
    // A pane facing the sensor mirrors the projector into the camera (see the glint test); switch
    // that rule off to see the refraction alone.
    scene.sensor.depth.glint_cos = 1.0;
    scene.sensor.depth.surface_return_cos = 1.0;  // and the highlight lobe around it
    scene.objects = {PlacedObject{1, Rigid3d::Identity()}};
    rays.SetScene(scene);
    const SensorDepthImages images = RenderSensorDepth(rays, 0);
    const double expected = 1.5 - t * (1.0 - 1.0 / glass.ior_ir);
    for (int y = 0; y < 21; ++y) {
      for (int x = 0; x < 21; ++x) {
        ASSERT_EQ(images.fail_reason.at<unsigned char>(y, x), 0) << x << "," << y << " t " << t;
        EXPECT_NEAR(images.depth.at<float>(y, x), expected, 2e-4) << x << "," << y << " t " << t;
      }
    }
    // Two interfaces on each of the two paths: (1 - R)^4 of the IR comes back.
    const double r = FresnelDielectric(1.0, 1.0, glass.ior_ir);
    EXPECT_NEAR(images.ir.at<float>(10, 10), 0.6 * std::pow(1.0 - r, 4) / (1.5 * 1.5), 0.01);
  }
}

TEST(RenderSensorDepth, PaneFacingTheSensorGlintsAroundTheProjectorsMirrorImage) {
  const std::vector<ObjectModel> models = {
      Model(1, BoxMesh(Eigen::Vector3d(-3, -3, 0.6), Eigen::Vector3d(3, 3, 0.61)), Glass())};
  RayScene rays(models);
  Scene scene = TopDownScene("kinect_v1", 1.5, 161, 41);
  scene.objects = {PlacedObject{1, Rigid3d::Identity()}};
  rays.SetScene(scene);
  const SensorDepthImages images = RenderSensorDepth(rays, 0);
  const CameraIntrinsics& k = scene.sensor.camera;
  // The normal bisects the directions to the camera and the projector: half the baseline's angle.
  const double u_glint = k.cx + k.fx * 0.5 * scene.sensor.depth.baseline / 0.9;
  const int x = static_cast<int>(std::round(u_glint)), y = static_cast<int>(k.cy);
  EXPECT_EQ(images.fail_reason.at<unsigned char>(y, x),
            static_cast<unsigned char>(DepthFailReason::kSpecularGlint));
  EXPECT_EQ(images.depth.at<float>(y, x), 0.0f);
  EXPECT_FLOAT_EQ(images.ir.at<float>(y, x), DepthModelOptions{}.glint_ir);
  // Far from it the reflection misses the camera and the wall behind the pane is measured.
  EXPECT_EQ(images.fail_reason.at<unsigned char>(y, 0), 0);
  EXPECT_GT(images.depth.at<float>(y, 0), 1.4f);
}

TEST(RenderSensorDepth, ProjectorShadowLiesAwayFromTheProjectorWithThePredictedWidth) {
  struct Case {
    double r1, r2;
  };
  for (const Case c :
       {Case{0.9, 0.1}, Case{1.2, 0.3}, Case{0.8, 0.4}, Case{1.8, 0.2}, Case{1.0, 0.6}}) {
    // The box's left edge at x = -0.02 m: neither the camera (x = 0) nor the projector (x = +b)
    // sees its left face, so the top edge alone casts the shadow.
    const double height = c.r1 + c.r2;
    Material grey;
    const std::vector<ObjectModel> models = {Model(
        1, BoxMesh(Eigen::Vector3d(-0.02, -0.2, 0.0), Eigen::Vector3d(0.05, 0.2, c.r2)), grey)};
    RayScene rays(models);
    Scene scene = TopDownScene("kinect_v1", height, 240, 5);
    scene.objects = {PlacedObject{1, Rigid3d::Identity()}};
    rays.SetScene(scene);
    const SensorDepthImages images = RenderSensorDepth(rays, 0);
    const CameraIntrinsics& k = scene.sensor.camera;
    const double f = k.fx, b = scene.sensor.depth.baseline;
    const double w = f * b * c.r2 / (c.r1 * (c.r1 + c.r2));
    const double u_left = k.cx - f * 0.02 / c.r1, u_right = k.cx + f * 0.05 / c.r1;
    const int row = 2;
    int first = -1, last = -1;
    const int shadow =
        CountRow(images.fail_reason, row, DepthFailReason::kProjectorShadow, &first, &last);
    EXPECT_NEAR(shadow, w, 1.0) << "R1 " << c.r1 << " R2 " << c.r2;
    // Left of the left edge, ending at it; nothing beside the right edge (toward the projector).
    EXPECT_LT(last, u_left) << "R1 " << c.r1;
    EXPECT_GT(last, u_left - 1.5) << "R1 " << c.r1;
    for (int x = static_cast<int>(u_right) + 1; x < k.width; ++x) {
      EXPECT_NE(images.fail_reason.at<unsigned char>(row, x),
                static_cast<unsigned char>(DepthFailReason::kProjectorShadow))
          << x;
    }
    // Half a window (4 px) of occlusion band left of the shadow, on the background.
    int band_first = -1, band_last = -1;
    CountRow(images.fail_reason, row, DepthFailReason::kOcclusionBand, &band_first, &band_last);
    ASSERT_GE(band_first, 0);
    EXPECT_EQ(band_first, first - scene.sensor.depth.window_px / 2);
    // sensor.occlusion_band_px sets the band's width instead (0: none, the shadow alone), and
    // nothing else: the same shadow. One band beside each jump, on its side away from the
    // projector: left of the shadow on the table, and on the box top's right edge.
    for (int band : {0, 2, 6}) {
      Scene banded = scene;
      banded.sensor.depth.occlusion_band_px = band;
      rays.SetScene(banded);
      const SensorDepthImages b_images = RenderSensorDepth(rays, 0);
      int b_first = -1, b_last = -1, s_first = -1, s_last = -1;
      EXPECT_EQ(
          CountRow(b_images.fail_reason, row, DepthFailReason::kOcclusionBand, &b_first, &b_last),
          2 * band)
          << band;
      EXPECT_EQ(
          CountRow(b_images.fail_reason, row, DepthFailReason::kProjectorShadow, &s_first, &s_last),
          shadow)
          << band;
      if (band > 0) {
        EXPECT_EQ(b_first, first - band) << band;
        EXPECT_NEAR(b_last, u_right, 1.5) << band;
      }
    }
    rays.SetScene(scene);
    // The box top reads its depth, the table its own.
    const int on_box = static_cast<int>(std::round(0.5 * (u_left + u_right)));
    EXPECT_NEAR(images.depth.at<float>(row, on_box), c.r1,
                DepthQuantisationStep(c.r1, f, b, 0.125));
    EXPECT_NEAR(images.depth.at<float>(row, first - 6), height,
                DepthQuantisationStep(height, f, b, 0.125));
  }
}

TEST(RenderSensorDepth, D435LosesTheLeftBandTheRightImagerDoesNotSee) {
  const std::vector<ObjectModel> models;
  RayScene rays(models);
  for (double z : {0.5, 1.0, 2.0}) {
    Scene scene = TopDownScene("realsense_d435", z, 848, 3);
    rays.SetScene(scene);
    const SensorDepthImages images = RenderSensorDepth(rays, 0);
    int last = -1;
    const int band =
        CountRow(images.fail_reason, 1, DepthFailReason::kProjectorShadow, nullptr, &last);
    const double expected = scene.sensor.camera.fx * scene.sensor.depth.baseline / z;  // B F / Z
    EXPECT_NEAR(band, expected, 1.0) << z;
    EXPECT_EQ(last, band - 1) << z;  // at the left image edge
  }
}

TEST(RenderSensorDepth, GlassSphereShowsMissingAndBackgroundDepth) {
  const std::vector<ObjectModel> models = {Model(1, SphereMesh(0.05), Glass())};
  RayScene rays(models);
  Scene scene = TopDownScene("kinect_v1", 1.2, 120, 120);
  // Without surface returns (highlight lobe, scattering spots) the glass surface is never read.
  scene.sensor.depth.surface_return_cos = scene.sensor.depth.glint_cos;
  scene.sensor.depth.scatter_coverage = 0.0;
  scene.objects = {
      PlacedObject{1, Rigid3d(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 0.25))}};
  rays.SetScene(scene);
  const SensorDepthImages images = RenderSensorDepth(rays, 3);
  const CameraIntrinsics& k = scene.sensor.camera;
  int on_sphere = 0, missing = 0, behind = 0;
  std::set<int> reasons;
  for (int y = 0; y < k.height; ++y) {
    for (int x = 0; x < k.width; ++x) {
      // Pixels well inside the silhouette (radius about f R / (H - z_c) px).
      if (std::hypot(x - k.cx, y - k.cy) > 0.9 * k.fx * 0.05 / (1.2 - 0.25)) continue;
      ++on_sphere;
      const float d = images.depth.at<float>(y, x);
      reasons.insert(images.fail_reason.at<unsigned char>(y, x));
      if (d <= 0.0f) {
        ++missing;
      } else if (d > 1.2 - 0.3 + 0.01) {
        ++behind;  // behind the sphere's front surface (at most 0.9 m away): background depth
      }
    }
  }
  ASSERT_GT(on_sphere, 1000);
  EXPECT_GT(missing, on_sphere / 5);
  EXPECT_EQ(missing + behind, on_sphere);  // never the glass surface itself
  EXPECT_TRUE(reasons.count(static_cast<int>(DepthFailReason::kDecorrelation))) << "curved glass";
  EXPECT_TRUE(reasons.count(static_cast<int>(DepthFailReason::kSpecularGlint)))
      << "the projector's glint";
}

// A thin glass shell (a hollow ball, 0.5 mm wall) about the origin: the outer sphere and the inner
// one turned inside out.
TriangleMesh ShellMesh(double radius, double wall) {
  TriangleMesh mesh = SphereMesh(radius);
  TriangleMesh inner = SphereMesh(radius - wall);
  const int base = static_cast<int>(mesh.vertices.size());
  for (std::size_t i = 0; i < inner.vertices.size(); ++i) {
    mesh.vertices.push_back(inner.vertices[i]);
    mesh.normals.push_back(-inner.normals[i]);
    mesh.uvs.push_back(inner.uvs[i]);
  }
  for (const Eigen::Vector3i& f : inner.faces)
    mesh.faces.emplace_back(base + f.x(), base + f.z(), base + f.y());
  return mesh;
}

TEST(RenderSensorDepth, ThinShellShowsTheBackgroundCloseBehindAndLosesItFarBehind) {
  // A D435 0.5 m above the table looks down at a 25 mm hollow glass ball with a 0.5 mm wall (about
  // 1 dioptre): the shell lenses the pattern little, so what decides is how far behind the ball's
  // own image (a convex mirror's, R / 2 behind its top) the table lies, in disparity: 3.8 px when
  // the ball rests on the table (kept: less than max_layer_gap_px, 4.5), 16 px when it is held
  // 0.35 m from the camera (lost; without the rule most of it reads the table).
  const double radius = 0.025, height = 0.5;
  const std::vector<ObjectModel> models = {Model(1, ShellMesh(radius, 0.0005), Glass())};
  RayScene rays(models);
  struct Case {
    double centre_z;  // of the ball above the table
    bool layer_rule;
    bool background_kept;
  };
  for (const Case c : {Case{radius + 0.003, true, true}, Case{height - 0.35 - radius, true, false},
                       Case{height - 0.35 - radius, false, true}}) {
    Scene scene = TopDownScene("realsense_d435", height, 400, 200);
    scene.sensor.depth.surface_return_cos = scene.sensor.depth.glint_cos;
    scene.sensor.depth.scatter_coverage = 0.0;
    if (!c.layer_rule) scene.sensor.depth.max_layer_gap_px = 1e9;
    scene.objects = {
        PlacedObject{1, Rigid3d(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, c.centre_z))}};
    rays.SetScene(scene);
    const SensorDepthImages images = RenderSensorDepth(rays, 0);
    const CameraIntrinsics& k = scene.sensor.camera;
    const double image_radius = k.fx * radius / (height - c.centre_z);
    const double top = height - c.centre_z - radius;  // the ball's top, from the camera
    int inner = 0, background = 0, decorrelated = 0;
    for (int y = 0; y < k.height; ++y) {
      for (int x = 0; x < k.width; ++x) {
        if (std::hypot(x - k.cx, y - k.cy) > 0.5 * image_radius) continue;
        ++inner;
        const float d = images.depth.at<float>(y, x);
        if (d > top + radius) ++background;  // the table seen through the ball
        if (images.fail_reason.at<unsigned char>(y, x) ==
            static_cast<unsigned char>(DepthFailReason::kDecorrelation))
          ++decorrelated;
      }
    }
    ASSERT_GT(inner, 300) << c.centre_z;
    if (c.background_kept) {
      EXPECT_GT(background, 0.8 * inner) << c.centre_z << " layer rule " << c.layer_rule;
    } else {
      EXPECT_EQ(background, 0) << c.centre_z;
      EXPECT_GT(decorrelated, 0.9 * inner) << c.centre_z;
    }
  }
}

TEST(RenderSensorDepth, IsIndependentOfThreadCount) {
  const std::vector<ObjectModel> models = {Model(1, SphereMesh(0.05), Glass())};
  RayScene rays(models);
  Scene scene = TopDownScene("kinect_v1", 1.2, 80, 60);
  scene.sensor.depth.noise = true;
  scene.objects = {
      PlacedObject{1, Rigid3d(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 0.25))}};
  rays.SetScene(scene);
  SensorDepthImages one, two;
  tbb::task_arena(1).execute([&] { one = RenderSensorDepth(rays, 11); });
  tbb::task_arena(2).execute([&] { two = RenderSensorDepth(rays, 11); });
  EXPECT_EQ(cv::norm(one.depth, two.depth, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(one.fail_reason, two.fail_reason, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(one.ir, two.ir, cv::NORM_INF), 0.0);
  const SensorDepthImages other_seed = RenderSensorDepth(rays, 12);
  EXPECT_GT(cv::norm(one.depth, other_seed.depth, cv::NORM_INF), 0.0);
}

TEST(RenderSensorDepth, RejectsInvalidOptions) {
  const std::vector<ObjectModel> models;
  RayScene rays(models);
  Scene scene = TopDownScene("kinect_v1", 1.0, 4, 4);
  scene.sensor.depth.baseline = -0.1;
  rays.SetScene(scene);
  GB_EXPECT_ERROR(RenderSensorDepth(rays, 0), "DepthSensorOptions", "baseline", "-0.1");
  scene.sensor.depth.baseline = 0.075;
  rays.SetScene(scene);
  DepthModelOptions options;
  options.max_pattern_stretch = 0.5;
  GB_EXPECT_ERROR(RenderSensorDepth(rays, 0, options), "DepthModelOptions", "max_pattern_stretch",
                  "0.5");
  scene.sensor.depth.max_layer_gap_px = -1.0;
  rays.SetScene(scene);
  GB_EXPECT_ERROR(RenderSensorDepth(rays, 0), "DepthSensorOptions", "max_layer_gap_px", "-1");
  scene.sensor.depth.max_layer_gap_px = 4.5;
  scene.sensor.depth.max_window_warp_px = 0.0;
  rays.SetScene(scene);
  GB_EXPECT_ERROR(RenderSensorDepth(rays, 0), "DepthSensorOptions", "max_window_warp_px", "0");
}

TEST(KinectAxialSigma, FollowsNguyenEtAl) {
  EXPECT_NEAR(KinectAxialSigma(0.4, 0.0, std::numbers::pi / 3), 0.0012, 1e-12);
  EXPECT_NEAR(KinectAxialSigma(1.4, 0.5, std::numbers::pi / 3), 0.0012 + 0.0019, 1e-12);
  const double theta = 70.0 * std::numbers::pi / 180.0;
  const double extra =
      0.0001 / std::sqrt(2.0) * theta * theta / std::pow(std::numbers::pi / 2 - theta, 2);
  EXPECT_NEAR(KinectAxialSigma(2.0, theta, std::numbers::pi / 3), 0.0012 + 0.0019 * 2.56 + extra,
              1e-12);
}

}  // namespace
}  // namespace glassbench::sim
