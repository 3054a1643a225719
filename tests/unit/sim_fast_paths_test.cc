// The render-speed paths give the bytes of the plain ones: RenderRgb(RayScene) encodes each pixel
// as its tile finishes, which must equal EncodeRgb of the linear image; a DepthWorkspace reused
// from frame to frame (other scenes, other sizes) must not leak into the images; TextureSampler
// remembers the last lattice cell of each noise per thread, which must not change a value
// whatever order the points come in. Scenes: the library's glass objects on a wood table, as the
// render benchmark, at a quarter of the resolution.

#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "glassbench/datasets/object_library.h"
#include "glassbench/simulator/depth_model.h"
#include "glassbench/simulator/ray_scene.h"
#include "glassbench/simulator/rgb_integrator.h"
#include "glassbench/simulator/sampler.h"
#include "glassbench/simulator/texture.h"

namespace glassbench::sim {
namespace {

const std::vector<datasets::ObjectModel>& Models() {
  static const std::vector<datasets::ObjectModel> models = {
      datasets::MakeLibraryObject("glass"), datasets::MakeLibraryObject("wine_glass"),
      datasets::MakeLibraryObject("bottle")};
  return models;
}

// Frame `frame` of the benchmark's scene with `sensor`, its image shrunk `shrink` times.
Scene SmallScene(const std::string& sensor, int frame, int shrink) {
  SceneDescription d;
  d.objects = {"glass", "wine_glass", "bottle"};
  d.seed = 2012;
  d.table.texture.kind = TextureKind::kWood;
  d.table.texture.color = Eigen::Vector3d(0.55, 0.38, 0.20);
  d.camera.distance = Eigen::Vector2d(0.85, 0.85);
  d.sensor = MakeSensorPreset(sensor);
  Scene scene = SceneSampler(Models(), d).Sample(frame);
  CameraIntrinsics& k = scene.sensor.camera;
  k.width /= shrink;
  k.height /= shrink;
  k.fx /= shrink;
  k.fy /= shrink;
  k.cx /= shrink;
  k.cy /= shrink;
  return scene;
}

bool SameBytes(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return false;
  for (int y = 0; y < a.rows; ++y) {
    const std::size_t row_bytes = static_cast<std::size_t>(a.cols) * a.elemSize();
    if (std::memcmp(a.ptr(y), b.ptr(y), row_bytes) != 0) return false;
  }
  return true;
}

TEST(RenderRgb, EmbreePathEncodedPerTileEqualsEncodeRgbOfItsLinearImage) {
  RayScene rays(Models());
  rays.SetScene(SmallScene("kinect_v1", 0, 4));
  for (const bool noise : {false, true}) {
    RgbOptions options;
    options.noise = noise;
    const cv::Mat fused = RenderRgb(rays, options, 11);
    const cv::Mat two_steps = EncodeRgb(RenderRgbLinear(rays, options, 11), options, 11);
    EXPECT_TRUE(SameBytes(fused, two_steps)) << "noise " << noise;
  }
}

TEST(RenderSensorDepth, WorkspaceReusedAcrossScenesAndSizesLeavesNoTrace) {
  RayScene rays(Models());
  DepthWorkspace workspace;
  // Larger frames first, so that the workspace holds stale records beyond the next frame's size.
  const Scene scenes[] = {SmallScene("realsense_d435", 0, 2), SmallScene("kinect_v1", 1, 4),
                          SmallScene("realsense_d435", 1, 4), SmallScene("kinect_v1", 0, 4)};
  for (const Scene& scene : scenes) {
    rays.SetScene(scene);
    const SensorDepthImages reused = RenderSensorDepth(rays, 3, {}, &workspace);
    const SensorDepthImages fresh = RenderSensorDepth(rays, 3);
    EXPECT_TRUE(SameBytes(reused.depth, fresh.depth)) << scene.sensor.name;
    EXPECT_TRUE(SameBytes(reused.ir, fresh.ir)) << scene.sensor.name;
    EXPECT_TRUE(SameBytes(reused.fail_reason, fresh.fail_reason)) << scene.sensor.name;
    EXPECT_TRUE(SameBytes(reused.disparity, fresh.disparity)) << scene.sensor.name;
  }
}

TEST(TextureSampler, ValuesDoNotDependOnTheOrderOfThePoints) {
  for (const TextureKind kind : {TextureKind::kWood, TextureKind::kPainting, TextureKind::kDesk}) {
    SurfaceTexture texture, other;
    texture.kind = other.kind = kind;
    texture.seed = 5;
    other.seed = 6;
    const TextureSampler sampler(texture), other_sampler(other);
    std::vector<Eigen::Vector2d> points;
    for (int i = 0; i < 400; ++i) points.emplace_back(-0.3 + 0.0016 * i, 0.1 - 0.0007 * i);
    std::vector<Eigen::Vector3d> forward;
    for (const Eigen::Vector2d& p : points) forward.push_back(sampler.Albedo(p));
    // Backwards, every point after one of another texture (each lookup misses the cache).
    for (int i = static_cast<int>(points.size()) - 1; i >= 0; --i) {
      other_sampler.Albedo(points[static_cast<std::size_t>(i)]);
      const Eigen::Vector3d a = sampler.Albedo(points[static_cast<std::size_t>(i)]);
      EXPECT_EQ(a, forward[static_cast<std::size_t>(i)]) << i;
      EXPECT_EQ(a, TextureAlbedo(texture, points[static_cast<std::size_t>(i)])) << i;
      EXPECT_EQ(sampler.IrAlbedo(points[static_cast<std::size_t>(i)]),
                TextureIrAlbedo(texture, points[static_cast<std::size_t>(i)]));
    }
  }
}

}  // namespace
}  // namespace glassbench::sim
