// Shadow rays through glass (RgbOptions::refracted_shadow_rays, docs/pathtrace.md bias (a)). The
// refracted ray is the light's path traced backwards: a pane passes (1 - R)^2 of a point light at
// any angle (Stokes: the inner interface reflects as much as the outer one), a solid ball passes
// its central ray and sends the others away from the light. The straight rays of before went
// through the glass unbent and met its inner surface at the outer angle: total internal
// reflection beyond 41.8 deg (a pane lit at 50 deg cast a black shadow) and a ball that let the
// light through nearly everywhere.

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "glassbench/simulator/optics.h"
#include "glassbench/simulator/ray_scene.h"
#include "glassbench/simulator/rgb_integrator.h"
#include "sim_meshes.h"
#include "sim_scenes.h"

namespace glassbench::sim {
namespace {

using datasets::ObjectModel;
using datasets::Rigid3d;
using testing::BoxMesh;
using testing::Model;
using testing::SphereMesh;

// The red radiance of the table point `p` (z = 0) seen from just above it, lit by `light` alone.
double TableRadiance(const RayScene& rays, const Scene& scene, const RgbOptions& options,
                     const Eigen::Vector3d& p) {
  const RaySceneTracer tracer(rays);
  return TraceRadiance(tracer, scene, options, p + Eigen::Vector3d(0, 0, 0.01),
                       Eigen::Vector3d(0, 0, -1), 0)
      .x();
}

Scene LitTable(const Eigen::Vector3d& light) {
  Scene scene = testing::TopDownScene(1.0, 8, 8);
  scene.environment.ambient = Eigen::Vector3d::Zero();
  scene.environment.sky_color = Eigen::Vector3d::Zero();
  scene.table.size = Eigen::Vector2d(6.0, 6.0);
  scene.table.texture.color = Eigen::Vector3d::Constant(0.5);
  scene.point_lights = {PointLight{light, Eigen::Vector3d::Constant(1.0)}};
  return scene;
}

// shadowed / open radiance at the table point `p` for the glass object `model` placed at `pose`.
double ShadowRatio(const std::vector<ObjectModel>& models, const Rigid3d& pose,
                   const Eigen::Vector3d& light, const Eigen::Vector3d& p, bool refracted) {
  RayScene rays(models);
  Scene scene = LitTable(light);
  RgbOptions options;
  options.refracted_shadow_rays = refracted;
  rays.SetScene(scene);
  const double open = TableRadiance(rays, scene, options, p);
  scene.objects = {PlacedObject{1, pose}};
  rays.SetScene(scene);
  return TableRadiance(rays, scene, options, p) / open;
}

TEST(RefractedShadowRays, APaneLitAtFiftyDegreesPassesFresnelSquared) {
  const datasets::Material glass = testing::GlassMaterial();
  const std::vector<ObjectModel> models = {
      Model(1, BoxMesh(Eigen::Vector3d(-2, -2, 0.5), Eigen::Vector3d(2, 2, 0.505)), glass)};
  const double angle = 50.0 * std::numbers::pi / 180.0;
  const Eigen::Vector3d light(std::tan(angle), 0.0, 1.0);
  const double r = FresnelDielectric(std::cos(angle), 1.0, glass.ior_visible);
  EXPECT_NEAR(ShadowRatio(models, Rigid3d::Identity(), light, Eigen::Vector3d::Zero(), true),
              (1.0 - r) * (1.0 - r), 2e-3);
  // Straight: the unbent ray meets the inner surface at 50 deg, beyond the critical angle.
  EXPECT_EQ(ShadowRatio(models, Rigid3d::Identity(), light, Eigen::Vector3d::Zero(), false), 0.0);
}

TEST(RefractedShadowRays, ASolidBallPassesItsCentralRayAndBendsTheOthersAway) {
  const datasets::Material glass = testing::GlassMaterial();
  const double radius = 0.05;
  const std::vector<ObjectModel> models = {Model(1, SphereMesh(radius), glass)};
  const Rigid3d pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 0.5));
  const Eigen::Vector3d light(0, 0, 1.0);
  // A ray 0.6 mm off the centre (not through the mesh's pole vertex): two interfaces at nearly
  // normal incidence (Beer is 0 for this glass), bent by h / f = 0.4 deg (f = n R / (2 (n - 1))).
  const double r = FresnelDielectric(1.0, 1.0, glass.ior_visible);
  const Eigen::Vector3d centre(0.001, 0.0007, 0.0);
  EXPECT_NEAR(ShadowRatio(models, pose, light, centre, true), (1.0 - r) * (1.0 - r), 5e-3);
  // A table point whose ray to the light passes at half the radius from the centre: refracted by
  // about 2 (30 - 19.5) = 21 deg, far beyond RgbOptions::shadow_refraction_tolerance_deg.
  const Eigen::Vector3d half(radius, 0, 0);
  EXPECT_EQ(ShadowRatio(models, pose, light, half, true), 0.0);
  // Straight: the unbent ray meets the inner surface at 30 deg and passes (1 - R(30 deg))^2.
  const double r30 =
      FresnelDielectric(std::cos(30.0 * std::numbers::pi / 180.0), 1.0, glass.ior_visible);
  EXPECT_NEAR(ShadowRatio(models, pose, light, half, false), (1.0 - r30) * (1.0 - r30), 2e-2);
}

TEST(RefractedShadowRays, RejectsAToleranceOutOfRange) {
  RgbOptions options;
  options.shadow_refraction_tolerance_deg = -1.0;
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("shadow_refraction_tolerance_deg"), std::string::npos) << error;
  options.shadow_refraction_tolerance_deg = 1.0;
  EXPECT_TRUE(options.IsValid(&error)) << error;
}

}  // namespace
}  // namespace glassbench::sim
