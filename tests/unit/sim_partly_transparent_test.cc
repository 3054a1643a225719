// Partly transparent and specular opaque objects through the whole renderer: the library's
// labelled_bottle (papers/003) has a glass body, an opaque paper label band (50-130 mm above its
// base, on the 33 mm outer radius) and a specular metal cap (above 194 mm). The label renders in
// its own colour and the Kinect measures it, while through the glass above it the depth fails or
// reads the background; the cap is opaque (the sensor sees it, not what lies behind).

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "glassbench/datasets/object_library.h"
#include "glassbench/simulator/renderer.h"
#include "glassbench/simulator/sampler.h"

namespace glassbench::sim {
namespace {

struct BottleView {
  std::vector<datasets::ObjectModel> models;
  RenderedFrame frame;
  Scene scene;
};

BottleView Render() {
  BottleView v;
  v.models = {datasets::MakeLibraryObject("labelled_bottle")};
  SceneDescription d;
  d.objects = {"labelled_bottle"};
  d.seed = 3;
  d.table.texture.kind = TextureKind::kUniform;
  d.table.texture.color = Eigen::Vector3d(0.30, 0.30, 0.32);
  d.camera.distance = Eigen::Vector2d(0.9, 0.9);
  d.camera.elevation_deg = Eigen::Vector2d(20.0, 20.0);
  d.camera.azimuth_deg = Eigen::Vector2d(0.0, 0.0);
  d.camera.look_at_jitter = 0.0;
  d.sensor = MakeSensorPreset("kinect_v1");
  v.scene = SceneSampler(v.models, d).Sample(0);
  RenderOptions options;
  options.samples_per_pixel = 2;
  v.frame = Renderer(v.models, options).Render(v.scene, 1, 0, d.seed);
  return v;
}

// The pixel where the point at `height` above the base on the bottle's surface facing the camera
// projects (the axis point at that height, moved by `radius` towards the camera).
cv::Point SurfacePixel(const BottleView& v, double height, double radius) {
  const Rigid3d cam_from_obj = v.frame.ground_truth.instances.at(0).cam_from_obj;
  const Eigen::Vector3d axis_in_cam = cam_from_obj * Eigen::Vector3d(0, 0, height);
  const Eigen::Vector3d towards_camera = -axis_in_cam.normalized();
  const Eigen::Vector3d up = cam_from_obj.rotation * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d outward = (towards_camera - towards_camera.dot(up) * up).normalized();
  const Eigen::Vector2d uv = v.frame.observation.intrinsics.Project(axis_in_cam + radius * outward);
  return {static_cast<int>(std::lround(uv.x())), static_cast<int>(std::lround(uv.y()))};
}

TEST(RenderPartlyTransparent, LabelIsSeenAndMeasuredGlassAboveItIsNot) {
  const BottleView v = Render();
  const cv::Mat& rgb = v.frame.observation.rgb;
  const cv::Mat& depth = v.frame.observation.depth;
  const cv::Mat& ideal = v.frame.ground_truth.depth_ideal;
  int label_measured = 0, label_pixels = 0, glass_measured_on_surface = 0, glass_pixels = 0;
  double label_red_minus_blue = 0.0, glass_red_minus_blue = 0.0;
  for (double h = 0.06; h <= 0.12; h += 0.01) {
    for (double dx : {-3.0, 0.0, 3.0}) {
      cv::Point p = SurfacePixel(v, h, 0.033);
      p.x += static_cast<int>(dx);
      ++label_pixels;
      const cv::Vec3b c = rgb.at<cv::Vec3b>(p);
      label_red_minus_blue += c[2] - c[0];  // the paper label is yellowish: red > blue (BGR)
      const float z = depth.at<float>(p), z_true = ideal.at<float>(p);
      if (z > 0.0f && std::abs(z - z_true) < 0.01f) ++label_measured;
    }
  }
  for (double h = 0.15; h <= 0.18; h += 0.01) {
    const cv::Point p = SurfacePixel(v, h, 0.025);
    ++glass_pixels;
    const cv::Vec3b c = rgb.at<cv::Vec3b>(p);
    glass_red_minus_blue += c[2] - c[0];  // the grey table and wall seen through the glass
    const float z = depth.at<float>(p), z_true = ideal.at<float>(p);
    if (z > 0.0f && std::abs(z - z_true) < 0.01f) ++glass_measured_on_surface;
  }
  // The label (albedo 0.80, 0.72, 0.45) is clearly yellower than the grey scene seen through the
  // glass above it (the table 0.30, 0.30, 0.32).
  EXPECT_GT(label_red_minus_blue / label_pixels, glass_red_minus_blue / glass_pixels + 10.0);
  EXPECT_GT(label_red_minus_blue / label_pixels, 10.0);
  // The label is an opaque diffuse surface: the sensor measures nearly all of it, on the surface.
  EXPECT_GE(label_measured, label_pixels * 8 / 10) << label_measured << " of " << label_pixels;
  // Through the glass shoulder the depth is missing or lies behind the surface.
  EXPECT_LE(glass_measured_on_surface, glass_pixels / 4)
      << glass_measured_on_surface << " of " << glass_pixels;
  // The label pixels are the object's (the mask covers them).
  const cv::Mat& mask = v.frame.ground_truth.instances.at(0).mask_visib;
  EXPECT_EQ(mask.at<std::uint8_t>(SurfacePixel(v, 0.09, 0.033)), 255);
}

TEST(RenderPartlyTransparent, MetalCapIsOpaqueToTheSensor) {
  const BottleView v = Render();
  const cv::Point p = SurfacePixel(v, 0.21, 0.015);
  const float z = v.frame.observation.depth.at<float>(p);
  const float z_true = v.frame.ground_truth.depth_ideal.at<float>(p);
  ASSERT_GT(z_true, 0.0f);
  // Either measured on the cap or lost (a specular surface can fail the sensor), never the
  // background behind it.
  EXPECT_TRUE(z == 0.0f || std::abs(z - z_true) < 0.02f) << z << " vs " << z_true;
}

}  // namespace
}  // namespace glassbench::sim
