#pragma once
// Small simulator scenes shared by the RGB tests: a glass material, a camera looking straight down
// at the table, pixel access, and the glass-ball scene (a 5 cm glass sphere 30 cm above a panel
// textured red | blue, seen from 1 m).

#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "glassbench/datasets/object_model.h"
#include "glassbench/datasets/rigid.h"
#include "glassbench/simulator/ray_scene.h"
#include "glassbench/simulator/scene.h"
#include "sim_meshes.h"

namespace glassbench::testing {

// A dielectric with the default (soda-lime) optics.
inline datasets::Material GlassMaterial() {
  datasets::Material m;
  m.name = "glass";
  m.kind = datasets::SurfaceKind::kDielectric;
  return m;
}

// Glass as the depth tests use it: BK7's visible index, 1.510 in the IR band, no IR return of its
// own (the projector's light is refracted or mirrored, never scattered).
inline datasets::Material IrGlassMaterial() {
  datasets::Material m = GlassMaterial();
  m.ior_visible = 1.5168;
  m.ior_ir = 1.510;
  m.ir_albedo = 0.0;
  return m;
}

// A camera `height` metres above the table centre looking straight down (fx = fy = 580 px), no
// area lights.
inline sim::Scene TopDownScene(double height, int width, int rows) {
  sim::Scene scene;
  scene.sensor.camera =
      sim::CameraIntrinsics{580.0, 580.0, 0.5 * (width - 1), 0.5 * (rows - 1), width, rows};
  scene.world_from_cam =
      datasets::Rigid3d(datasets::AxisAngle(Eigen::Vector3d::UnitX(), std::numbers::pi),
                        Eigen::Vector3d(0, 0, height));
  scene.area_lights.clear();
  return scene;
}

// Linear RGB of a linear BGR float image.
inline Eigen::Vector3d Pixel(const cv::Mat& linear_bgr, int x, int y) {
  const cv::Vec3f p = linear_bgr.at<cv::Vec3f>(y, x);
  return {p[2], p[1], p[0]};
}

// The glass ball over its two-colour panel (160 x 120 px, one point light; with_ceiling adds the
// default area light, which the ball reflects).
struct GlassBallScene {
  static constexpr double kRadius = 0.05, kCentreZ = 0.3;
  cv::Mat texture;
  std::vector<datasets::ObjectModel> models;
  std::unique_ptr<sim::RayScene> rays;
  sim::Scene scene;

  explicit GlassBallScene(bool with_ceiling = false) {
    texture = cv::Mat(64, 64, CV_8UC3);
    for (int y = 0; y < 64; ++y) {
      for (int x = 0; x < 64; ++x)
        texture.at<cv::Vec3b>(y, x) = x < 32 ? cv::Vec3b(20, 20, 230) : cv::Vec3b(230, 20, 20);
    }
    datasets::Material panel;
    panel.name = "panel";
    panel.albedo = Eigen::Vector3d::Ones();
    panel.specular = 0.0;
    panel.texture = texture;
    models = {Model(1, SphereMesh(kRadius), GlassMaterial()),
              Model(2, BoxMesh(Eigen::Vector3d(-0.2, -0.2, 0.0), Eigen::Vector3d(0.2, 0.2, 0.002)),
                    panel)};
    rays = std::make_unique<sim::RayScene>(models);
    scene = TopDownScene(1.0, 160, 120);
    scene.table.texture.color = Eigen::Vector3d::Constant(0.03);
    scene.environment.sky_color = Eigen::Vector3d::Constant(0.02);
    scene.environment.ambient = Eigen::Vector3d::Zero();
    scene.point_lights = {
        sim::PointLight{Eigen::Vector3d(0.6, 0.4, 1.2), Eigen::Vector3d::Constant(3.0)}};
    if (with_ceiling) scene.area_lights = {sim::AreaLight{}};
    scene.objects = {sim::PlacedObject{1, datasets::Rigid3d(Eigen::Matrix3d::Identity(),
                                                            Eigen::Vector3d(0, 0, kCentreZ))},
                     sim::PlacedObject{2, datasets::Rigid3d::Identity()}};
    rays->SetScene(scene);
  }
};

// What makes the glass ball of a linear image look like glass: through the ball (a lens focusing
// well before the panel) the panel is inverted, and the rim, which bends the rays past the panel
// (deviation near 90 deg) and reflects more, is darker than the centre.
inline void ExpectGlassBallLooksLikeGlass(const cv::Mat& linear, const sim::Scene& scene) {
  const sim::CameraIntrinsics& k = scene.sensor.camera;
  const double radius_px =
      k.fx * GlassBallScene::kRadius / (1.0 - GlassBallScene::kCentreZ);  // about 41 px
  const int cy = static_cast<int>(k.cy);
  auto at = [&](double dx) { return Pixel(linear, static_cast<int>(std::round(k.cx + dx)), cy); };
  for (double f : {0.2, 0.35, 0.5}) {
    EXPECT_GT(at(-f * radius_px).z(), 2.0 * at(-f * radius_px).x()) << f;
    EXPECT_GT(at(f * radius_px).x(), 2.0 * at(f * radius_px).z()) << f;
  }
  double centre = 0.0, rim = 0.0;
  int n_centre = 0, n_rim = 0;
  for (int y = 0; y < k.height; ++y) {
    for (int x = 0; x < k.width; ++x) {
      const double r = std::hypot(x - k.cx, y - k.cy) / radius_px;
      const double luminance = Pixel(linear, x, y).sum();
      if (r < 0.4) centre += luminance, ++n_centre;
      if (r > 0.88 && r < 0.96) rim += luminance, ++n_rim;
    }
  }
  ASSERT_GT(n_rim, 50);
  EXPECT_LT(rim / n_rim, 0.5 * centre / n_centre);
}

}  // namespace glassbench::testing
