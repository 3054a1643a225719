#pragma once
// The simulated frames the engine benchmarks share: one library object on a uniform table, seen
// by a Kinect v1 from 0.95 m (seed 2015, frame 0, 2 samples per pixel), so that every method is
// timed on the same images.

#include <string>
#include <vector>

#include "glassbench/datasets/object_library.h"
#include "glassbench/simulator/renderer.h"
#include "glassbench/simulator/sampler.h"

namespace glassbench::bench {

inline datasets::Observation RenderKinectFrame(const std::string& object) {
  const std::vector<datasets::ObjectModel> models = {datasets::MakeLibraryObject(object)};
  sim::SceneDescription d;
  d.objects = {object};
  d.seed = 2015;
  d.table.texture.kind = sim::TextureKind::kUniform;
  d.table.texture.color = Eigen::Vector3d(0.62, 0.60, 0.56);
  d.camera.distance = Eigen::Vector2d(0.95, 0.95);
  d.sensor = sim::MakeSensorPreset("kinect_v1");
  sim::RenderOptions options;
  options.samples_per_pixel = 2;
  return sim::Renderer(models, options)
      .Render(sim::SceneSampler(models, d).Sample(0), 1, 0, 7)
      .observation;
}

}  // namespace glassbench::bench
