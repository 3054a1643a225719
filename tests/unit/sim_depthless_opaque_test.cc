// papers/001's depth-less opaque objects (object library: black_mug, chrome_can, glossy_dark_bowl)
// lose their depth by the sensor's physics, the weak diffuse return of the projector's light (and
// glints), at 0.7-1.0 m from a Kinect v1, while the same shape in a diffuse material keeps it.

#include <iostream>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "glassbench/datasets/ground_truth.h"
#include "glassbench/datasets/object_library.h"
#include "glassbench/simulator/renderer.h"
#include "glassbench/simulator/sampler.h"

namespace glassbench::sim {
namespace {

// The share of the object's visible pixels with sensor depth, seen by `preset` from `distance`
// metres at 40 deg elevation (an object of obj_id 1 standing at the origin on a grey table).
double ValidFraction(const datasets::ObjectModel& model, const std::string& preset,
                     double distance) {
  datasets::ObjectModel m = model;
  m.id = 1;
  const std::vector<datasets::ObjectModel> models = {m};
  RenderOptions options;
  options.render_rgb = false;
  const Renderer renderer(models, options);
  Scene scene;
  scene.sensor = MakeSensorPreset(preset);
  scene.objects = {PlacedObject{1, Rigid3d::Identity()}};
  const Eigen::Vector3d target(0, 0, 0.05);
  const double elevation = 40.0 * std::numbers::pi / 180.0;
  scene.world_from_cam = LookAt(
      target + distance * Eigen::Vector3d(0, -std::cos(elevation), std::sin(elevation)), target);
  const RenderedFrame frame = renderer.Render(scene, 1, 0, 3);
  const cv::Mat& visible = frame.ground_truth.instances.at(0).mask_visib;
  const int pixels = cv::countNonZero(visible);
  EXPECT_GT(pixels, 1000) << model.name;
  const int valid = cv::countNonZero((frame.observation.depth > 0.0f) & visible);
  return static_cast<double>(valid) / pixels;
}

// The same mesh in a plain diffuse material (grey card in the visible and the IR).
datasets::ObjectModel DiffuseTwin(datasets::ObjectModel model) {
  for (datasets::Material& material : model.materials) material = datasets::Material{};
  return model;
}

TEST(DepthlessOpaqueObjects, LoseMostDepthWhileADiffuseTwinKeepsIt) {
  for (const std::string name : {"black_mug", "chrome_can", "glossy_dark_bowl"}) {
    const datasets::ObjectModel model = datasets::MakeLibraryObject(name);
    EXPECT_EQ(model.material_class, datasets::MaterialClass::kOpaque) << name;
    // The Kinect from 0.9 and 1.0 m (its range starts at 0.8 m), the D435 from 0.7 m.
    for (const auto& [preset, distance] : std::vector<std::pair<std::string, double>>{
             {"kinect_v1", 0.9}, {"kinect_v1", 1.0}, {"realsense_d435", 0.7}}) {
      const double lost = ValidFraction(model, preset, distance);
      const double twin = ValidFraction(DiffuseTwin(model), preset, distance);
      EXPECT_LT(lost, 0.05) << name << ", " << preset << " at " << distance << " m";
      EXPECT_GT(twin, 0.75) << name << " (diffuse), " << preset << " at " << distance << " m";
      std::cout << name << ", " << preset << " at " << distance << " m: valid " << lost
                << " (diffuse twin " << twin << ")\n";
    }
  }
}

// The weak-signal rule is what removes the mug's depth: with the rule's threshold below its
// signal (ir_albedo 0.005 at 0.9 m facing: about 0.006) the same sensor measures it.
TEST(DepthlessOpaqueObjects, BlackMugIsLostByTheWeakSignalRule) {
  const datasets::ObjectModel mug = datasets::MakeLibraryObject("black_mug");
  const std::vector<datasets::ObjectModel> models = {[&] {
    datasets::ObjectModel m = mug;
    m.id = 1;
    return m;
  }()};
  RenderOptions options;
  options.render_rgb = false;
  const Renderer renderer(models, options);
  Scene scene;
  scene.sensor = MakeSensorPreset("kinect_v1");
  scene.objects = {PlacedObject{1, Rigid3d::Identity()}};
  scene.world_from_cam = LookAt(Eigen::Vector3d(0, -0.85, 0.3), Eigen::Vector3d(0, 0, 0.05));
  const RenderedFrame lost = renderer.Render(scene, 1, 0, 3);
  const cv::Mat visible = lost.ground_truth.instances.at(0).mask_visib;
  const cv::Mat weak =
      lost.ground_truth.fail_reason == static_cast<int>(datasets::DepthFailReason::kWeakSignal);
  EXPECT_GT(cv::countNonZero(weak & visible), 0.8 * cv::countNonZero(visible));
  scene.sensor.depth.min_ir_signal = 0.001;
  const RenderedFrame measured = renderer.Render(scene, 1, 0, 3);
  EXPECT_GT(cv::countNonZero((measured.observation.depth > 0.0f) & visible),
            0.75 * cv::countNonZero(visible));
}

}  // namespace
}  // namespace glassbench::sim
