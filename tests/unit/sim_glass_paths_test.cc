// The fast glass paths of the RGB integrator (issue 3): the one-traversal shadow query through
// glass (RayScene::VisitDielectricHits) against the hit-by-hit walk, the Embree path of the
// integrator (what the Renderer calls) against the analytic shadow of a pane, the pruned ray tree
// (RgbOptions::split_depth) against the full Whitted tree, and the split hashes.

#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "glassbench/datasets/error.h"
#include "glassbench/simulator/optics.h"
#include "glassbench/simulator/random.h"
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
using testing::BoxMesh;
using testing::Model;
using testing::Pixel;
using testing::SphereMesh;
using testing::TopDownScene;
Material Glass() { return testing::GlassMaterial(); }

Material Opaque() {
  Material m;
  m.name = "opaque";
  m.kind = SurfaceKind::kDiffuse;
  return m;
}

// The glass surfaces along a segment by one Intersect per interface (the reference walk), with t
// from the segment's origin; false when an opaque surface lies on it.
bool WalkDielectricHits(const RayScene& rays, Eigen::Vector3d origin,
                        const Eigen::Vector3d& direction, double distance,
                        std::vector<SurfaceHit>* hits) {
  double travelled = 0.0;
  for (int k = 0; k < 64; ++k) {
    SurfaceHit hit = rays.Intersect(origin, direction, 0.0, distance - travelled);
    if (!hit.hit()) return true;
    if (hit.material->kind != SurfaceKind::kDielectric) return false;
    travelled += hit.t;
    hit.t = travelled;
    hits->push_back(hit);
    origin = OffsetRayOrigin(hit.point, hit.normal, direction, 1e-7);
  }
  return false;
}

struct Visited {
  std::vector<SurfaceHit> hits;
  static void Add(const SurfaceHit& hit, void* user) {
    static_cast<Visited*>(user)->hits.push_back(hit);
  }
};

TEST(RayScene, VisitDielectricHitsFindsTheGlassSurfacesOfTheHitByHitWalkInOrder) {
  const std::vector<ObjectModel> models = {
      Model(1, SphereMesh(0.05), Glass()),
      Model(2, BoxMesh(Eigen::Vector3d(-0.02, -0.02, 0.0), Eigen::Vector3d(0.02, 0.02, 0.01)),
            Opaque())};
  RayScene rays(models);
  Scene scene = TopDownScene(1.0, 4, 4);
  scene.objects = {
      PlacedObject{1, Rigid3d(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 0.3))},
      PlacedObject{1, Rigid3d(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.03, 0.0, 0.42))},
      PlacedObject{2, Rigid3d(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.0, 0.1, 0.0))}};
  rays.SetScene(scene);
  const RandomStream rng(11, "shadow rays");
  int through_glass = 0, blocked = 0;
  for (int i = 0; i < 400; ++i) {
    const auto b = 4 * static_cast<std::uint64_t>(i);
    const Eigen::Vector3d origin(rng.Uniform(b, -0.08, 0.08), rng.Uniform(b + 1, -0.06, 0.16),
                                 0.001);
    const Eigen::Vector3d target(rng.Uniform(b + 2, -0.05, 0.08), rng.Uniform(b + 3, -0.05, 0.05),
                                 0.8);
    const Eigen::Vector3d direction = (target - origin).normalized();
    const double distance = (target - origin).norm();
    std::vector<SurfaceHit> walked;
    const bool open = WalkDielectricHits(rays, origin, direction, distance, &walked);
    Visited visited;
    const bool visited_open =
        rays.VisitDielectricHits(origin, direction, 0.0, distance, 16, &Visited::Add, &visited);
    ASSERT_EQ(visited_open, open) << i;
    if (!open) {
      EXPECT_TRUE(visited.hits.empty());
      ++blocked;
      continue;
    }
    ASSERT_EQ(visited.hits.size(), walked.size()) << i;
    through_glass += !walked.empty();
    for (std::size_t k = 0; k < walked.size(); ++k) {
      EXPECT_EQ(visited.hits[k].instance, walked[k].instance) << i << " " << k;
      EXPECT_EQ(visited.hits[k].primitive, walked[k].primitive) << i << " " << k;
      EXPECT_EQ(visited.hits[k].front_face, walked[k].front_face) << i << " " << k;
      // The walk restarts 1e-7 m off each surface: its t drifts by that over the cosine.
      EXPECT_NEAR(visited.hits[k].t, walked[k].t, 1e-5) << i << " " << k;
    }
  }
  EXPECT_GT(through_glass, 50);
  EXPECT_GT(blocked, 10);
}

TEST(RayScene, VisitDielectricHitsCountsAsBlockedBeyondMaxHits) {
  const std::vector<ObjectModel> models = {Model(1, SphereMesh(0.05), Glass())};
  RayScene rays(models);
  Scene scene = TopDownScene(1.0, 4, 4);
  scene.objects = {
      PlacedObject{1, Rigid3d(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 0.2))},
      PlacedObject{1, Rigid3d(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 0.4))}};
  rays.SetScene(scene);
  const Eigen::Vector3d origin(0.001, 0.002, 0.01), direction = Eigen::Vector3d::UnitZ();
  Visited four, three;
  EXPECT_TRUE(rays.VisitDielectricHits(origin, direction, 0.0, 1.0, 4, &Visited::Add, &four));
  EXPECT_EQ(four.hits.size(), 4u);
  EXPECT_FALSE(rays.VisitDielectricHits(origin, direction, 0.0, 1.0, 3, &Visited::Add, &three));
  EXPECT_TRUE(three.hits.empty());
  // Past the first ball only its two surfaces.
  Visited near;
  EXPECT_TRUE(rays.VisitDielectricHits(origin, direction, 0.0, 0.3, 4, &Visited::Add, &near));
  ASSERT_EQ(near.hits.size(), 2u);
  EXPECT_TRUE(near.hits[0].front_face);
  EXPECT_FALSE(near.hits[1].front_face);
  EXPECT_LT(near.hits[0].t, near.hits[1].t);
}

TEST(RenderRgb, EmbreePathShadowThroughGlassIsAttenuatedByItsTransmittance) {
  // The pane test of sim_rgb_test.cc through RenderRgbLinear(RayScene), which shades with one
  // traversal per shadow ray: still (1 - R)^2 of the open radiance.
  Material glass = Glass();
  const std::vector<ObjectModel> models = {
      Model(1, BoxMesh(Eigen::Vector3d(-0.5, -0.5, 0.5), Eigen::Vector3d(0.5, 0.5, 0.505)), glass)};
  RayScene rays(models);
  Scene scene = TopDownScene(0.3, 1, 1);
  scene.environment.ambient = Eigen::Vector3d::Zero();
  scene.table.texture.color = Eigen::Vector3d::Constant(0.5);
  scene.point_lights = {PointLight{Eigen::Vector3d(0, 0, 1.0), Eigen::Vector3d::Constant(1.0)}};
  RgbOptions options;
  options.samples_per_pixel = 1;
  rays.SetScene(scene);
  const double open = Pixel(RenderRgbLinear(rays, options, 0), 0, 0).x();
  scene.objects = {PlacedObject{1, Rigid3d::Identity()}};
  rays.SetScene(scene);
  const double shadowed = Pixel(RenderRgbLinear(rays, options, 0), 0, 0).x();
  const double r = FresnelDielectric(1.0, 1.0, glass.ior_visible);
  EXPECT_NEAR(shadowed / open, (1.0 - r) * (1.0 - r), 2e-3);
}

// The shared glass-ball scene (sim_scenes.h), with the ceiling light it reflects.
class PrunedGlassBall : public ::testing::Test {
 protected:
  static constexpr double kRadius = testing::GlassBallScene::kRadius;
  static constexpr double kCentreZ = testing::GlassBallScene::kCentreZ;
  testing::GlassBallScene ball_{true};
  std::unique_ptr<RayScene>& rays_ = ball_.rays;
  Scene& scene_ = ball_.scene;
};

TEST_F(PrunedGlassBall, LooksLikeTheFullWhittedTree) {
  RgbOptions full;
  full.split_depth = full.max_bounces;
  full.secondary_area_light_samples = 0;
  const RgbOptions pruned;
  const cv::Mat a = RenderRgbLinear(*rays_, full, 1);
  const cv::Mat b = RenderRgbLinear(*rays_, pruned, 1);
  const CameraIntrinsics& k = scene_.sensor.camera;
  const double radius_px = k.fx * kRadius / (1.0 - kCentreZ);
  // Over the ball: the same mean radiance within 5 %, and no pixel off by more than 0.1 of the
  // mean (the pruned tree drops weak reflections off the ball's back wall).
  double sum_a = 0.0, sum_b = 0.0, worst = 0.0;
  int n = 0;
  for (int y = 0; y < k.height; ++y) {
    for (int x = 0; x < k.width; ++x) {
      if (std::hypot(x - k.cx, y - k.cy) >= radius_px) continue;
      const double la = Pixel(a, x, y).sum(), lb = Pixel(b, x, y).sum();
      sum_a += la, sum_b += lb, ++n;
      worst = std::max(worst, std::abs(la - lb));
    }
  }
  ASSERT_GT(n, 1000);
  EXPECT_NEAR(sum_b / sum_a, 1.0, 0.05);
  EXPECT_LT(worst, 0.1 * sum_a / n + 0.05);
}

TEST_F(PrunedGlassBall, StillShowsTheBackgroundFlippedAndARimDarkerThanItsCentre) {
  const cv::Mat linear = RenderRgbLinear(*rays_, RgbOptions{}, 1);
  testing::ExpectGlassBallLooksLikeGlass(linear, scene_);
}

TEST(RgbOptions, RejectsNegativeSplitDepthAndSecondaryAreaLightSamples) {
  const std::vector<ObjectModel> models;
  RayScene rays(models);
  rays.SetScene(TopDownScene(1.0, 4, 4));
  RgbOptions options;
  options.split_depth = -1;
  GB_EXPECT_ERROR(RenderRgb(rays, options, 0), "RgbOptions", "split_depth", "-1");
  options = RgbOptions{};
  options.secondary_area_light_samples = -2;
  GB_EXPECT_ERROR(RenderRgb(rays, options, 0), "RgbOptions", "secondary_area_light_samples", "-2");
}

TEST(HashPrefix, SplitsHashUniformBitForBit) {
  for (std::uint64_t seed : {0ull, 7ull, 0xfedcba9876543210ull}) {
    for (std::uint64_t c = 0; c < 20; ++c) {
      const std::uint64_t prefix = HashPrefix(seed, 12345, 3);
      EXPECT_EQ(HashUniformAfter(prefix, c, 4), HashUniform(seed, 12345, 3, c, 4));
    }
  }
}

}  // namespace
}  // namespace glassbench::sim
