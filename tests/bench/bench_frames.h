#pragma once
// The simulated frames the engine benchmarks share: one library object on a uniform table, seen
// by a Kinect v1 from 0.95 m (seed 2015, frame 0, 2 samples per pixel), so that every method is
// timed on the same images; and for the methods that learn from views, the scene's train split
// (the baselines suite's grid: 3 rings of 24 views, each object alone).

#include <string>
#include <vector>

#include "glassbench/datasets/object_library.h"
#include "glassbench/simulator/renderer.h"
#include "glassbench/simulator/sampler.h"
#include "rendered_views.h"

namespace glassbench::bench {

// The scene of the frame (train unset).
inline sim::SceneDescription KinectFrameScene(const std::string& object) {
  sim::SceneDescription d;
  d.objects = {object};
  d.seed = 2015;
  d.table.texture.kind = sim::TextureKind::kUniform;
  d.table.texture.color = Eigen::Vector3d(0.62, 0.60, 0.56);
  d.camera.distance = Eigen::Vector2d(0.95, 0.95);
  d.sensor = sim::MakeSensorPreset("kinect_v1");
  return d;
}

// The frame's render options: 2 samples per pixel.
inline sim::RenderOptions KinectFrameRender() {
  sim::RenderOptions options;
  options.samples_per_pixel = 2;
  return options;
}

inline datasets::Observation RenderKinectFrame(const std::string& object) {
  const std::vector<datasets::ObjectModel> models = {datasets::MakeLibraryObject(object)};
  const sim::SceneDescription d = KinectFrameScene(object);
  return sim::Renderer(models, KinectFrameRender())
      .Render(sim::SceneSampler(models, d).Sample(0), 1, 0, 7)
      .observation;
}

// The training views of `object` in the frame's scene: elevations 30, 45, 60 deg, 24 azimuths, at
// the frame's 0.95 m, rendered as the frame.
inline std::vector<engine::TrainingView> RenderKinectTrainingViews(const std::string& object) {
  const std::vector<datasets::ObjectModel> models = {datasets::MakeLibraryObject(object)};
  sim::SceneDescription d = KinectFrameScene(object);
  sim::TrainingViewGrid grid;
  grid.elevations_deg = {30.0, 45.0, 60.0};
  grid.azimuths = 24;
  grid.distance = 0.95;
  d.train = grid;
  return testing::RenderTrainingViews(d, models, KinectFrameRender(), 7);
}

}  // namespace glassbench::bench
