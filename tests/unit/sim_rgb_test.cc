// The Whitted RGB integrator against analytic answers and the look of glass: a diffuse plane under
// one point light has the radiance albedo / pi * I / r^2 * cos (plus its Phong term); a glass ball
// before a textured panel shows the panel flipped and a rim darker than its centre; the same seed
// gives the same image on 1 and 2 threads. Scenes are traced by the Embree RayScene; the camera
// looks straight down at the table.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>
#include <tbb/task_arena.h>
#include <opencv2/core.hpp>

#include "glassbench/datasets/error.h"
#include "glassbench/simulator/optics.h"
#include "glassbench/simulator/ray_scene.h"
#include "glassbench/simulator/rgb_integrator.h"
#include "sim_meshes.h"
#include "sim_scenes.h"
#include "test_support.h"

namespace glassbench::sim {
namespace {

using datasets::Material;
using datasets::ObjectModel;
using datasets::SurfaceKind;
using datasets::TriangleMesh;
using testing::BoxMesh;
using testing::Model;
using testing::Pixel;
using testing::SphereMesh;
using testing::TopDownScene;
Material Glass() { return testing::GlassMaterial(); }

TEST(RenderRgb, DiffusePlaneUnderOnePointLightHasTheAnalyticRadiance) {
  const std::vector<ObjectModel> models;
  RayScene rays(models);
  Scene scene = TopDownScene(1.0, 41, 41);
  scene.table.texture.color = Eigen::Vector3d(0.5, 0.4, 0.3);
  scene.environment.ambient = Eigen::Vector3d::Zero();
  scene.point_lights = {PointLight{Eigen::Vector3d(0, 0, 1.0), Eigen::Vector3d(2.0, 2.0, 2.0)}};
  rays.SetScene(scene);
  RgbOptions options;
  const cv::Mat linear = RenderRgbLinear(RaySceneTracer(rays), scene, options, 5);
  ASSERT_EQ(linear.type(), CV_32FC3);
  const CameraIntrinsics& k = scene.sensor.camera;
  for (const auto& [x, y] : {std::pair{20, 20}, {0, 20}, {40, 0}}) {
    const Eigen::Vector3d d = CameraRayDirection(k, scene.world_from_cam, x, y);
    const SurfaceHit hit = rays.Intersect(scene.world_from_cam.translation, d);
    ASSERT_EQ(hit.kind, HitKind::kTable);
    const Material& m = *hit.material;
    const double r = hit.t, cos = -d.z();         // the light sits at the camera
    const double cos_rv = 2.0 * cos * cos - 1.0;  // mirror direction of the light against the view
    const Eigen::Vector3d expected =
        (scene.table.texture.color / std::numbers::pi +
         Eigen::Vector3d::Constant(m.specular * (m.shininess + 2.0) / (2.0 * std::numbers::pi) *
                                   std::pow(cos_rv, m.shininess))) *
        2.0 * cos / (r * r);
    const Eigen::Vector3d got = Pixel(linear, x, y);
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(got[c], expected[c], 0.005 * expected[c]) << x << "," << y << " " << c;
  }
  // The 8-bit image is its sRGB encoding.
  const cv::Mat rgb = RenderRgb(rays, options, 5);
  ASSERT_EQ(rgb.type(), CV_8UC3);
  const cv::Vec3b centre = rgb.at<cv::Vec3b>(20, 20);
  const Eigen::Vector3d lin = Pixel(linear, 20, 20);
  EXPECT_NEAR(centre[2], 255.0 * LinearToSrgb(lin.x()), 0.6);
  EXPECT_NEAR(centre[0], 255.0 * LinearToSrgb(lin.z()), 0.6);
}

TEST(RenderRgb, ShadowThroughGlassIsAttenuatedByItsTransmittance) {
  // A pane between the light and the plane: the shadowed radiance is (1 - R)^2 times the open one.
  Material glass = Glass();
  const std::vector<ObjectModel> models = {
      Model(1, BoxMesh(Eigen::Vector3d(-0.5, -0.5, 0.5), Eigen::Vector3d(0.5, 0.5, 0.505)), glass)};
  RayScene rays(models);
  Scene scene = TopDownScene(0.3, 1, 1);  // the camera below the pane
  scene.environment.ambient = Eigen::Vector3d::Zero();
  scene.table.texture.color = Eigen::Vector3d::Constant(0.5);
  scene.point_lights = {PointLight{Eigen::Vector3d(0, 0, 1.0), Eigen::Vector3d::Constant(1.0)}};
  RgbOptions options;
  options.samples_per_pixel = 1;
  rays.SetScene(scene);
  const double open = Pixel(RenderRgbLinear(RaySceneTracer(rays), scene, options, 0), 0, 0).x();
  scene.objects = {PlacedObject{1, Rigid3d::Identity()}};
  rays.SetScene(scene);
  const double shadowed = Pixel(RenderRgbLinear(RaySceneTracer(rays), scene, options, 0), 0, 0).x();
  const double r = FresnelDielectric(1.0, 1.0, glass.ior_visible);
  EXPECT_NEAR(shadowed / open, (1.0 - r) * (1.0 - r), 2e-3);
}

// The shared glass-ball scene (sim_scenes.h).
class GlassBall : public ::testing::Test {
 protected:
  static constexpr double kRadius = testing::GlassBallScene::kRadius;
  static constexpr double kCentreZ = testing::GlassBallScene::kCentreZ;
  testing::GlassBallScene ball_{false};
  std::unique_ptr<RayScene>& rays_ = ball_.rays;
  Scene& scene_ = ball_.scene;
};

TEST_F(GlassBall, ShowsTheBackgroundFlippedAndARimDarkerThanItsCentre) {
  RgbOptions options;
  const cv::Mat linear = RenderRgbLinear(RaySceneTracer(*rays_), scene_, options, 1);
  const CameraIntrinsics& k = scene_.sensor.camera;
  const double radius_px = k.fx * kRadius / (1.0 - kCentreZ);  // silhouette radius, about 41 px
  const int cy = static_cast<int>(k.cy);
  auto at = [&](double dx) { return Pixel(linear, static_cast<int>(std::round(k.cx + dx)), cy); };
  // Beside the ball the panel is seen directly: red on the left, blue on the right.
  EXPECT_GT(at(-1.4 * radius_px).x(), 3.0 * at(-1.4 * radius_px).z());
  EXPECT_GT(at(1.4 * radius_px).z(), 3.0 * at(1.4 * radius_px).x());
  testing::ExpectGlassBallLooksLikeGlass(linear, scene_);
}

TEST_F(GlassBall, HasASpecularHighlight) {
  RgbOptions options;
  const cv::Mat linear = RenderRgbLinear(RaySceneTracer(*rays_), scene_, options, 1);
  const CameraIntrinsics& k = scene_.sensor.camera;
  const double radius_px = k.fx * kRadius / (1.0 - kCentreZ);
  double brightest_on_ball = 0.0, brightest_elsewhere = 0.0;
  for (int y = 0; y < k.height; ++y) {
    for (int x = 0; x < k.width; ++x) {
      const double value = Pixel(linear, x, y).minCoeff();  // white, not the coloured panel
      double& brightest =
          std::hypot(x - k.cx, y - k.cy) < radius_px ? brightest_on_ball : brightest_elsewhere;
      brightest = std::max(brightest, value);
    }
  }
  EXPECT_GT(brightest_on_ball, 1.0);  // saturates the 8-bit image
  EXPECT_LT(brightest_elsewhere, 0.2);
}

TEST_F(GlassBall, SameSeedGivesTheSameImageOnOneAndTwoThreads) {
  RgbOptions options;
  options.noise = true;
  cv::Mat one, two;
  tbb::task_arena(1).execute([&] { one = RenderRgb(*rays_, options, 42); });
  tbb::task_arena(2).execute([&] { two = RenderRgb(*rays_, options, 42); });
  ASSERT_EQ(one.type(), CV_8UC3);
  EXPECT_EQ(cv::norm(one, two, cv::NORM_INF), 0.0);
  const cv::Mat other = RenderRgb(*rays_, options, 43);
  EXPECT_GT(cv::norm(one, other, cv::NORM_INF), 0.0);
}

// RgbOptions::primary_area_light_samples = 1 (the default): one shadow ray per pixel sample to a
// 4-sample area light, the 4 samples of a pixel on its 4 strata, against 0's 4 rays of every
// sample. The soft shadow of a box keeps its mean (the same stratified estimator with one ray per
// stratum instead of four) and gets noisier; the lit table is the same within its noise.
TEST(RenderRgb, OneAreaLightRayPerSampleKeepsTheSoftShadow) {
  Material grey;
  grey.name = "grey";
  grey.albedo = Eigen::Vector3d::Constant(0.5);
  grey.specular = 0.0;
  // A 10 cm x 10 cm x 20 cm box: its penumbra reaches 9.4 cm from its centre, the image 13 cm to
  // the left and right.
  const std::vector<ObjectModel> models = {Model(
      1, BoxMesh(Eigen::Vector3d(-0.05, -0.05, 0.0), Eigen::Vector3d(0.05, 0.05, 0.2)), grey)};
  RayScene rays(models);
  Scene scene = TopDownScene(1.0, 160, 120);
  scene.objects = {PlacedObject{1, Rigid3d::Identity()}};
  scene.point_lights.clear();
  scene.area_lights = {AreaLight{}};  // 0.6 m square, 1.8 m up, 4 samples
  scene.environment.ambient = Eigen::Vector3d::Zero();
  scene.table.texture.color = Eigen::Vector3d::Constant(0.5);
  rays.SetScene(scene);
  RgbOptions every;  // the light's own 4 rays per sample
  every.primary_area_light_samples = 0;
  const RgbOptions one;  // the default: 1 ray per sample
  ASSERT_EQ(one.primary_area_light_samples, 1);
  const cv::Mat a = RenderRgbLinear(rays, every, 5);
  const cv::Mat b = RenderRgbLinear(rays, one, 5);
  // The open table, lit by the whole light: the left edge's middle.
  const double open = Pixel(a, 2, 60).x();
  ASSERT_GT(open, 0.0);
  EXPECT_NEAR(Pixel(b, 2, 60).x() / open, 1.0, 0.02);
  double sum_a = 0.0, sum_b = 0.0, worst = 0.0, penumbra_difference = 0.0;
  int penumbra = 0;
  for (int y = 0; y < a.rows; ++y) {
    for (int x = 0; x < a.cols; ++x) {
      const double la = Pixel(a, x, y).x(), lb = Pixel(b, x, y).x();
      sum_a += la, sum_b += lb;
      worst = std::max(worst, std::abs(la - lb));
      if (la > 0.1 * open && la < 0.9 * open) {
        ++penumbra;
        penumbra_difference += std::abs(la - lb);
      }
    }
  }
  ASSERT_GT(penumbra, 1000);
  EXPECT_NEAR(sum_b / sum_a, 1.0, 0.005);
  // Fewer rays: another estimate of the same shadow. A pixel's 4 rays instead of 16 each see their
  // stratum or not: measured 0.135 of the open table on average over the penumbra (binary strata
  // half hidden give 0.1-0.2), and at the box's silhouette, where only some of a pixel's samples
  // reach the table, 0.54.
  EXPECT_GT(worst, 0.0);
  EXPECT_LT(penumbra_difference / penumbra, 0.2 * open);
  EXPECT_LT(worst, 0.6 * open);
  std::printf("penumbra %d px: mean |difference| %.4f, worst %.4f of the open table\n", penumbra,
              penumbra_difference / penumbra / open, worst / open);
}

TEST(RenderRgb, RejectsInvalidOptions) {
  const std::vector<ObjectModel> models;
  RayScene rays(models);
  rays.SetScene(TopDownScene(1.0, 4, 4));
  RgbOptions options;
  options.samples_per_pixel = 0;
  GB_EXPECT_ERROR(RenderRgb(rays, options, 0), "RgbOptions", "samples_per_pixel", "0");
  options = RgbOptions{};
  options.exposure = -1.0;
  GB_EXPECT_ERROR(RenderRgb(rays, options, 0), "RgbOptions", "exposure", "-1");
  options = RgbOptions{};
  options.primary_area_light_samples = -1;
  GB_EXPECT_ERROR(RenderRgb(rays, options, 0), "RgbOptions", "primary_area_light_samples", "-1");
}

}  // namespace
}  // namespace glassbench::sim
