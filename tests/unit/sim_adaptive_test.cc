// Adaptive sampling of the RGB image (RgbOptions::adaptive): threshold 0 refines every pixel and
// gives the bytes of the image with every sample; a refined pixel is the pixel of that image, bit
// for bit; a flat uniform region takes one sample per pixel, the silhouette of a glass ball and
// its refracted background take them all; the same seed gives the same bytes on 1 and 2 threads;
// the coherent camera packets change at most a few pixels.
// Scenes: the render benchmark's glass objects on a wood table at a quarter of its resolution,
// and a glass ball over its two-colour panel.

#include <cstring>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "glassbench/datasets/object_library.h"
#include "glassbench/simulator/ray_scene.h"
#include "glassbench/simulator/renderer.h"
#include "glassbench/simulator/rgb_integrator.h"
#include "glassbench/simulator/sampler.h"
#include "sim_meshes.h"
#include "sim_scenes.h"

namespace glassbench::sim {
namespace {

const std::vector<datasets::ObjectModel>& Models() {
  static const std::vector<datasets::ObjectModel> models = {
      datasets::MakeLibraryObject("glass"), datasets::MakeLibraryObject("wine_glass"),
      datasets::MakeLibraryObject("bottle")};
  return models;
}

// The render benchmark's scene at 160 x 120.
Scene BenchScene() {
  SceneDescription d;
  d.objects = {"glass", "wine_glass", "bottle"};
  d.seed = 2012;
  d.table.texture.kind = TextureKind::kWood;
  d.table.texture.color = Eigen::Vector3d(0.55, 0.38, 0.20);
  d.camera.distance = Eigen::Vector2d(0.85, 0.85);
  d.sensor = MakeSensorPreset("kinect_v1");
  Scene scene = SceneSampler(Models(), d).Sample(0);
  CameraIntrinsics& k = scene.sensor.camera;
  k.width /= 4, k.height /= 4, k.fx /= 4, k.fy /= 4, k.cx /= 4, k.cy /= 4;
  return scene;
}

bool SameBytes(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() &&
         std::memcmp(a.data, b.data, a.total() * a.elemSize()) == 0;
}

RgbOptions Adaptive(double threshold) {
  RgbOptions options;
  options.adaptive = true;
  options.adaptive_threshold = threshold;
  return options;
}

TEST(AdaptiveSampling, ThresholdZeroIsByteIdenticalToEverySample) {
  RayScene rays(Models());
  rays.SetScene(BenchScene());
  RgbStats stats;
  const cv::Mat adaptive = RenderRgbLinear(rays, Adaptive(0.0), 11, &stats);
  const cv::Mat full = RenderRgbLinear(rays, RgbOptions{}, 11);
  EXPECT_TRUE(SameBytes(adaptive, full));
  EXPECT_EQ(stats.pixels, 160 * 120);
  EXPECT_EQ(stats.refined_pixels, stats.pixels);
  EXPECT_EQ(stats.samples, 4 * stats.pixels);
}

TEST(AdaptiveSampling, RefinedPixelsAreThoseOfEverySampleAndTheOthersOneSample) {
  RayScene rays(Models());
  rays.SetScene(BenchScene());
  RgbStats stats;
  const cv::Mat adaptive = RenderRgbLinear(rays, Adaptive(6.0), 11, &stats);
  const cv::Mat full = RenderRgbLinear(rays, RgbOptions{}, 11);
  ASSERT_EQ(stats.refined.type(), CV_8UC1);
  ASSERT_EQ(stats.refined.size(), full.size());
  EXPECT_EQ(cv::countNonZero(stats.refined), stats.refined_pixels);
  EXPECT_EQ(stats.samples, stats.pixels + 3 * stats.refined_pixels);
  // Some pixels of this frame are refined and some not.
  EXPECT_GT(stats.refined_pixels, stats.pixels / 20);
  EXPECT_LT(stats.refined_pixels, stats.pixels * 19 / 20);
  int refined_differing = 0, kept_differing = 0;
  for (int y = 0; y < full.rows; ++y) {
    for (int x = 0; x < full.cols; ++x) {
      const bool same = std::memcmp(adaptive.ptr(y, x), full.ptr(y, x), sizeof(cv::Vec3f)) == 0;
      if (stats.refined.at<std::uint8_t>(y, x) != 0) {
        refined_differing += !same;
      } else {
        kept_differing += !same;
      }
    }
  }
  EXPECT_EQ(refined_differing, 0);
  // One sample is not the mean of four (jitter, texture, light samples).
  EXPECT_GT(kept_differing, 0);
}

TEST(AdaptiveSampling, FlatUniformRegionTakesOneSamplePerPixel) {
  const std::vector<datasets::ObjectModel> models;
  RayScene rays(models);
  Scene scene = testing::TopDownScene(1.0, 64, 48);
  scene.table.texture.color = Eigen::Vector3d(0.5, 0.4, 0.3);
  scene.point_lights.clear();  // ambient light only: every pixel the same value
  rays.SetScene(scene);
  RgbStats stats;
  const cv::Mat rgb = RenderRgb(rays, Adaptive(6.0), 3, &stats);
  EXPECT_EQ(stats.refined_pixels, 0);
  EXPECT_EQ(stats.samples, stats.pixels);
  EXPECT_DOUBLE_EQ(stats.SamplesPerPixel(), 1.0);
  // And the image is that of every sample.
  EXPECT_TRUE(SameBytes(rgb, RenderRgb(rays, RgbOptions{}, 3)));
}

TEST(AdaptiveSampling, GlassSilhouetteAndRefractedBackgroundTakeEverySample) {
  // The glass ball (5 cm radius, 70 cm below the camera: 41 px across) over its two-colour panel.
  testing::GlassBallScene ball;
  RgbStats stats;
  RenderRgb(*ball.rays, Adaptive(6.0), 3, &stats);
  const CameraIntrinsics& k = ball.scene.sensor.camera;
  // The ball's radius in pixels as seen from the camera 0.7 m above its centre.
  const double radius_px = k.fx * std::tan(std::asin(testing::GlassBallScene::kRadius / 0.7));
  int rim = 0, rim_refined = 0, far = 0, far_refined = 0;
  for (int y = 0; y < k.height; ++y) {
    for (int x = 0; x < k.width; ++x) {
      const double r = std::hypot(x - k.cx, y - k.cy);
      const bool refined = stats.refined.at<std::uint8_t>(y, x) != 0;
      if (std::abs(r - radius_px) < 0.5) rim += 1, rim_refined += refined;
      // Far from the ball and from the panel's edges and colour boundary: flat.
      const bool on_panel_flat = std::abs(x - k.cx) > radius_px + 4 &&
                                 std::abs(x - k.cx) < 0.2 * k.fx / 0.998 - 4 &&
                                 std::abs(y - k.cy) < 0.2 * k.fy / 0.998 - 4 && r > radius_px + 4;
      if (on_panel_flat) far += 1, far_refined += refined;
    }
  }
  ASSERT_GT(rim, 100);
  EXPECT_EQ(rim_refined, rim);  // an edge: every pixel on the silhouette
  ASSERT_GT(far, 1000);
  EXPECT_LT(far_refined, far / 10);      // the panel under one point light is smooth
  EXPECT_GT(stats.refined_pixels, rim);  // the refracted panel boundary inside the ball too
}

TEST(AdaptiveSampling, ByteIdenticalWithOneAndTwoThreads) {
  const Scene scene = BenchScene();
  auto render = [&](int threads) {
    RenderOptions options;
    options.threads = threads;
    options.rgb.adaptive = true;
    options.render_depth = options.render_ground_truth = false;
    const Renderer renderer(Models(), options);
    return renderer.Render(scene, 1, 2, 42);
  };
  const RenderedFrame a = render(1), b = render(2);
  ASSERT_FALSE(a.observation.rgb.empty());
  EXPECT_TRUE(SameBytes(a.observation.rgb, b.observation.rgb));
  EXPECT_TRUE(SameBytes(a.rgb_stats.refined, b.rgb_stats.refined));
  EXPECT_GT(a.rgb_stats.samples, a.rgb_stats.pixels);
  EXPECT_LT(a.rgb_stats.samples, 4 * a.rgb_stats.pixels);
}

// RgbOptions::coherent_camera_packets: the same camera rays in Embree's coherent context give the
// same image but where a ray on a shared edge hits the other triangle (none or a few pixels).
TEST(AdaptiveSampling, CoherentCameraPacketsChangeAtMostAFewPixels) {
  RayScene rays(Models());
  rays.SetScene(BenchScene());
  RgbOptions coherent;
  coherent.coherent_camera_packets = true;
  const cv::Mat a = RenderRgb(rays, RgbOptions{}, 11), b = RenderRgb(rays, coherent, 11);
  int differs = 0;
  for (int y = 0; y < a.rows; ++y) {
    for (int x = 0; x < a.cols; ++x) differs += a.at<cv::Vec3b>(y, x) != b.at<cv::Vec3b>(y, x);
  }
  EXPECT_LE(differs, a.rows * a.cols / 1000);
}

TEST(AdaptiveSampling, ThresholdOutsideTheByteRangeIsInvalid) {
  std::string error;
  EXPECT_TRUE(Adaptive(6.0).IsValid(&error));
  EXPECT_FALSE(Adaptive(-1.0).IsValid(&error));
  EXPECT_NE(error.find("adaptive_threshold"), std::string::npos) << error;
  EXPECT_FALSE(Adaptive(300.0).IsValid(&error));
}

}  // namespace
}  // namespace glassbench::sim
