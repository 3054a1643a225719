// papers/003's analytic table (unmeasurable_area/analytic-table) against the simulator: the run of
// pixels without depth left of a box's edge is the projector shadow f b R2 / (R1 (R1 + R2)) plus
// the half-window occlusion band, the mu per window row the method predicts, within 1 px over a
// grid of R1 and R2. (Lives with the simulator tests: it renders.)
#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "glassbench/datasets/frame.h"
#include "glassbench/simulator/depth_model.h"
#include "glassbench/simulator/ray_scene.h"
#include "methods/unmeasurable_area/unmeasurable_area.h"
#include "sim_meshes.h"
#include "test_support.h"

namespace glassbench::sim {
namespace {

using datasets::Material;
using datasets::ObjectModel;

// The camera `height` metres above the table looking straight down (camera x = world x: the
// projector toward +x), a cropped image centred on the optical axis.
Scene TopDown(double height, int width, int rows) {
  Scene scene;
  scene.sensor = MakeSensorPreset("kinect_v1");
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

TEST(UnmeasurableAnalyticTable, PredictsTheSimulatedShadowWithinOnePixel) {
  engine::UnmeasurableOptions options;
  options.analytic_table = true;
  for (double r1 : {0.9, 1.2, 1.5, 1.8}) {
    for (double r2 : {0.05, 0.1, 0.2, 0.4, 0.6}) {
      const double height = r1 + r2;
      Material grey;
      const std::vector<ObjectModel> models = {testing::Model(
          1, testing::BoxMesh(Eigen::Vector3d(-0.02, -0.2, 0.0), Eigen::Vector3d(0.05, 0.2, r2)),
          grey)};
      RayScene rays(models);
      Scene scene = TopDown(height, 240, 5);
      scene.objects = {PlacedObject{1, Rigid3d::Identity()}};
      rays.SetScene(scene);
      const SensorDepthImages images = RenderSensorDepth(rays, 0);
      const CameraIntrinsics& k = scene.sensor.camera;
      // The invalid run that ends at the box's left edge, on the middle row.
      const int row = 2;
      int edge = -1;
      for (int x = 0; x < k.width && edge < 0; ++x) {
        if (std::abs(images.depth.at<float>(row, x) - r1) < 0.02) edge = x;
      }
      ASSERT_GT(edge, 0) << "R1 " << r1 << " R2 " << r2;
      int run = 0;
      for (int x = edge - 1; x >= 0 && images.depth.at<float>(row, x) == 0.0f; --x) ++run;
      const double w =
          engine::AnalyticShadowWidthPx(k.fx, scene.sensor.depth.baseline, r1, r2, 0.0);
      const double predicted = w + (w > options.band_min_jump_px ? options.band_px : 0);
      EXPECT_NEAR(run, predicted, 1.0) << "R1 " << r1 << " R2 " << r2;
    }
  }
}

}  // namespace
}  // namespace glassbench::sim
