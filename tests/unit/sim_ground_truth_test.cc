// Ground truth (ground_truth.h) for overlapping and border-cut objects, and render determinism.

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "glassbench/datasets/error.h"
#include "glassbench/datasets/ground_truth.h"
#include "glassbench/datasets/mesh_ops.h"
#include "glassbench/datasets/object_library.h"
#include "glassbench/simulator/ground_truth.h"
#include "glassbench/simulator/ray_scene.h"
#include "glassbench/simulator/renderer.h"
#include "glassbench/simulator/sampler.h"
#include "test_support.h"

namespace glassbench::sim {
namespace {

datasets::ObjectModel SphereModel(int id, double radius, int levels, bool glass) {
  datasets::ObjectModel m;
  m.id = id;
  m.name = "sphere" + std::to_string(id);
  m.mesh = datasets::MakeGeodesicSphere(radius, levels);
  if (glass) {
    m.materials[0].kind = datasets::SurfaceKind::kDielectric;
    m.material_class = datasets::MaterialClass::kTransparent;
  }
  return m;
}

// Camera at (0, -distance, 0.3) looking along +y.
Scene SideView(double distance) {
  Scene scene;
  scene.table.size = Eigen::Vector2d(4, 4);
  scene.sensor.camera = CameraIntrinsics{300.0, 300.0, 79.5, 59.5, 160, 120};
  scene.world_from_cam.rotation << 1, 0, 0, 0, 0, 1, 0, -1, 0;
  scene.world_from_cam.translation = Eigen::Vector3d(0, -distance, 0.3);
  return scene;
}

int CountNonZero(const cv::Mat& m) { return cv::countNonZero(m); }

TEST(GroundTruth, TwoOverlappingObjects) {
  const std::vector<datasets::ObjectModel> models = {SphereModel(1, 0.04, 4, true),
                                                     SphereModel(2, 0.04, 4, false)};
  RayScene rays(models);
  Scene scene = SideView(0.6);
  // Sphere 1 in front, sphere 2 behind and 3 cm to the right: partly hidden.
  scene.objects = {
      PlacedObject{1, Rigid3d(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 0.3))},
      PlacedObject{2, Rigid3d(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.05, 0.2, 0.3))}};
  rays.SetScene(scene);
  const datasets::GroundTruth gt = ComputeGroundTruth(rays, 3, 9);
  EXPECT_EQ(gt.scene_id, 3);
  EXPECT_EQ(gt.im_id, 9);
  ASSERT_EQ(gt.instances.size(), 2u);
  const datasets::GtInstance& front = gt.instances[0];
  const datasets::GtInstance& back = gt.instances[1];
  EXPECT_EQ(front.obj_id, 1);
  EXPECT_EQ(back.obj_id, 2);
  EXPECT_DOUBLE_EQ(front.visib_fract, 1.0);
  EXPECT_GT(back.visib_fract, 0.2);
  EXPECT_LT(back.visib_fract, 0.9);
  EXPECT_EQ(back.px_count_all, CountNonZero(back.mask));  // inside the image entirely
  EXPECT_EQ(back.px_count_visib, CountNonZero(back.mask_visib));
  // The back sphere's silhouette has its analytic area even where hidden.
  const double d = 0.8 - 0.0;  // camera-to-centre distance along y is 0.8, x offset small
  const double r_px = 300.0 * 0.04 / std::sqrt(d * d - 0.04 * 0.04);
  EXPECT_NEAR(back.px_count_all, std::numbers::pi * r_px * r_px,
              0.06 * std::numbers::pi * r_px * r_px);
  // mask_visib is inside mask, the visible masks do not overlap, and their union is the union of
  // silhouettes.
  cv::Mat outside, both, all_masks, all_visib;
  cv::bitwise_and(back.mask_visib, ~back.mask, outside);
  EXPECT_EQ(CountNonZero(outside), 0);
  cv::bitwise_and(front.mask_visib, back.mask_visib, both);
  EXPECT_EQ(CountNonZero(both), 0);
  cv::bitwise_or(front.mask, back.mask, all_masks);
  cv::bitwise_or(front.mask_visib, back.mask_visib, all_visib);
  EXPECT_EQ(CountNonZero(all_masks), CountNonZero(all_visib));
  // Boxes: the visible box of the back sphere is narrower than its full box.
  EXPECT_LT(back.bbox_visib.w, back.bbox_obj.w);
  EXPECT_EQ(front.bbox_visib, front.bbox_obj);
  // Material classes: 1 on the glass sphere, 0 on the opaque one, 255 elsewhere.
  const int cx = 80, cy = 60;
  EXPECT_EQ(gt.material_class.at<std::uint8_t>(cy, cx), 1);
  const cv::Rect b =
      cv::Rect(back.bbox_visib.x, back.bbox_visib.y, back.bbox_visib.w, back.bbox_visib.h);
  EXPECT_EQ(gt.material_class.at<std::uint8_t>(b.y + b.height / 2, b.x + b.width - 2), 0);
  EXPECT_EQ(gt.material_class.at<std::uint8_t>(2, 2), 255);
  // Camera-frame pose.
  EXPECT_NEAR(front.cam_from_obj.translation.z(), 0.6, 1e-12);
}

TEST(GroundTruth, ObjectCutByTheImageBorder) {
  const std::vector<datasets::ObjectModel> models = {SphereModel(1, 0.04, 4, false)};
  RayScene rays(models);
  Scene scene = SideView(0.6);
  // Centre on the left image border: x such that u = 0 (cx = 79.5 px at f = 300, z = 0.6).
  const double x = -79.5 / 300.0 * 0.6;
  scene.objects = {
      PlacedObject{1, Rigid3d(Eigen::Matrix3d::Identity(), Eigen::Vector3d(x, 0, 0.3))}};
  rays.SetScene(scene);
  const datasets::GtInstance inst = ComputeGroundTruth(rays, 1, 0).instances.at(0);
  const double r_px = 300.0 * 0.04 / std::sqrt(0.6 * 0.6 - 0.04 * 0.04);
  // Off axis by theta the disc stretches radially by about 1 / cos(theta).
  const double cos_theta = 300.0 / std::hypot(300.0, 79.5);
  const double area = std::numbers::pi * r_px * r_px / cos_theta;
  EXPECT_NEAR(inst.px_count_all, area, 0.02 * area);  // counted on the enlarged canvas
  EXPECT_GT(inst.px_count_all, CountNonZero(inst.mask));
  EXPECT_EQ(inst.px_count_visib, CountNonZero(inst.mask_visib));
  EXPECT_NEAR(inst.visib_fract, 0.5, 0.05);
  EXPECT_LT(inst.bbox_obj.x, 0);
  EXPECT_EQ(inst.bbox_visib.x, 0);
  EXPECT_NEAR(inst.bbox_obj.w, 2.0 * r_px, 2.0);
}

TEST(GroundTruth, ObjectOutsideTheImageHasNoVisiblePixels) {
  const std::vector<datasets::ObjectModel> models = {SphereModel(1, 0.02, 3, false)};
  RayScene rays(models);
  Scene scene = SideView(0.6);
  scene.objects = {
      PlacedObject{1, Rigid3d(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.4, 0, 0.3))}};
  rays.SetScene(scene);
  const datasets::GtInstance inst = ComputeGroundTruth(rays, 1, 0).instances.at(0);
  EXPECT_GT(inst.px_count_all, 0);
  EXPECT_EQ(inst.px_count_visib, 0);
  EXPECT_EQ(inst.visib_fract, 0.0);
  EXPECT_EQ(inst.bbox_visib, datasets::PixelBox{});
}

TEST(Renderer, ByteIdenticalWithOneAndTwoThreads) {
  const std::vector<datasets::ObjectModel> models = {datasets::MakeLibraryObject("glass"),
                                                     datasets::MakeLibraryObject("wine_glass")};
  SceneDescription d;
  d.objects = {"glass", "wine_glass"};
  d.seed = 42;
  d.table.texture.kind = TextureKind::kWood;
  d.wall.enabled = true;
  d.camera.distance = Eigen::Vector2d(0.8, 0.9);
  d.sensor.camera = CameraIntrinsics{145.0, 145.0, 79.5, 59.5, 160, 120};
  const SceneSampler sampler(models, d);
  const Scene scene = sampler.Sample(2);
  auto render = [&](int threads) {
    RenderOptions options;
    options.threads = threads;
    const Renderer renderer(models, options);
    return renderer.Render(scene, 1, 2, 42);
  };
  const RenderedFrame a = render(1);
  const RenderedFrame b = render(2);
  auto same = [](const cv::Mat& x, const cv::Mat& y) {
    return x.size() == y.size() && x.type() == y.type() &&
           std::equal(x.datastart, x.dataend, y.datastart);
  };
  ASSERT_FALSE(a.observation.rgb.empty());
  ASSERT_FALSE(a.observation.depth.empty());
  EXPECT_TRUE(same(a.observation.rgb, b.observation.rgb));
  EXPECT_TRUE(same(a.observation.depth, b.observation.depth));
  EXPECT_TRUE(same(a.ground_truth.depth_ideal, b.ground_truth.depth_ideal));
  EXPECT_TRUE(same(a.ground_truth.normals, b.ground_truth.normals));
  EXPECT_TRUE(same(a.ground_truth.material_class, b.ground_truth.material_class));
  EXPECT_TRUE(same(a.ground_truth.fail_reason, b.ground_truth.fail_reason));
  ASSERT_EQ(a.ground_truth.instances.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_TRUE(same(a.ground_truth.instances[i].mask, b.ground_truth.instances[i].mask));
    EXPECT_TRUE(
        same(a.ground_truth.instances[i].mask_visib, b.ground_truth.instances[i].mask_visib));
    EXPECT_EQ(a.ground_truth.instances[i].px_count_all, b.ground_truth.instances[i].px_count_all);
    EXPECT_GT(a.ground_truth.instances[i].px_count_visib, 0);
  }
  // The glass is transparent: material class 1 somewhere.
  EXPECT_GT(cv::countNonZero(a.ground_truth.material_class == 1), 0);
  EXPECT_EQ(a.observation.sensor, "kinect_v1");
  ASSERT_TRUE(a.observation.world_from_cam.has_value());
}

// DepthSensorOptions::ideal_depth, the oracle sensor: its depth is the ideal depth, glass included,
// with every pixel that has a surface valid; the same scene's modelled sensor loses much of the
// glass. Without ground truth (or its per-pixel images) asked for, it still reads the ideal depth.
TEST(Renderer, IdealDepthSensorReadsTheGroundTruthDepth) {
  const std::vector<datasets::ObjectModel> models = {datasets::MakeLibraryObject("glass")};
  SceneDescription d;
  d.objects = {"glass"};
  d.seed = 5;
  d.camera.distance = Eigen::Vector2d(0.8, 0.8);
  d.sensor.camera = CameraIntrinsics{145.0, 145.0, 79.5, 59.5, 160, 120};
  Scene scene = SceneSampler(models, d).Sample(0);
  const Renderer renderer(models, RenderOptions{});
  const RenderedFrame modelled = renderer.Render(scene, 1, 0, 5);
  scene.sensor.depth.ideal_depth = true;
  const RenderedFrame oracle = renderer.Render(scene, 1, 0, 5);
  const cv::Mat& ideal = oracle.ground_truth.depth_ideal;
  EXPECT_EQ(cv::norm(oracle.observation.depth, ideal, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(ideal, modelled.ground_truth.depth_ideal, cv::NORM_INF), 0.0);
  const cv::Mat glass = oracle.ground_truth.material_class == 1;
  const cv::Mat has_surface = ideal > 0.0f;
  ASSERT_GT(cv::countNonZero(glass), 100);
  EXPECT_EQ(cv::countNonZero(oracle.ground_truth.fail_reason == 0), cv::countNonZero(has_surface));
  EXPECT_EQ(cv::countNonZero(oracle.ground_truth.fail_reason == 1),
            static_cast<int>(ideal.total()) - cv::countNonZero(has_surface));
  // The modelled sensor: a good part of the glass without depth.
  const int glass_lost = cv::countNonZero(glass & (modelled.observation.depth <= 0.0f));
  EXPECT_GT(glass_lost, cv::countNonZero(glass) / 4);
  EXPECT_FALSE(oracle.observation.ir.empty());  // the model's IR image
  // Depth without ground truth.
  RenderOptions depth_only;
  depth_only.render_rgb = false;
  depth_only.render_ground_truth = false;
  const RenderedFrame alone = Renderer(models, depth_only).Render(scene, 1, 0, 5);
  EXPECT_EQ(cv::norm(alone.observation.depth, ideal, cv::NORM_INF), 0.0);
  EXPECT_TRUE(alone.ground_truth.depth_ideal.empty());
  RenderOptions instances_only;  // ground truth without its per-pixel images
  instances_only.ground_truth.per_pixel = false;
  const RenderedFrame masks = Renderer(models, instances_only).Render(scene, 1, 0, 5);
  EXPECT_EQ(cv::norm(masks.observation.depth, ideal, cv::NORM_INF), 0.0);
  EXPECT_TRUE(masks.ground_truth.depth_ideal.empty());
  // Up to the sensor's far limit only (the depth PNGs' range is chosen from it): beyond, the
  // oracle reads nothing, out_of_range.
  double near = 0.0, far = 0.0;
  cv::minMaxLoc(ideal, nullptr, &far, nullptr, nullptr, has_surface);
  cv::minMaxLoc(ideal, &near, nullptr, nullptr, nullptr, has_surface);
  scene.sensor.depth.z_max = 0.5 * (near + far);
  const RenderedFrame limited = renderer.Render(scene, 1, 0, 5);
  const cv::Mat beyond = ideal > static_cast<float>(scene.sensor.depth.z_max);
  ASSERT_GT(cv::countNonZero(beyond), 0);
  EXPECT_EQ(cv::countNonZero(beyond & (limited.observation.depth > 0.0f)), 0);
  EXPECT_EQ(cv::countNonZero(limited.ground_truth.fail_reason ==
                             static_cast<int>(datasets::DepthFailReason::kOutOfRange)),
            cv::countNonZero(beyond));
  const cv::Mat within = has_surface & ~beyond;
  EXPECT_EQ(cv::norm(limited.observation.depth, ideal, cv::NORM_INF, within), 0.0);
}

TEST(Renderer, InvalidOptionsAreErrors) {
  RenderOptions options;
  options.samples_per_pixel = 0;
  const std::vector<datasets::ObjectModel> none;
  GB_EXPECT_ERROR(Renderer r(none, options), "samples_per_pixel");
}

}  // namespace
}  // namespace glassbench::sim
