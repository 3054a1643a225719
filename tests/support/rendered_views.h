#pragma once
// Simulated training views and test frames for the tests and benchmarks of methods that learn from
// views (linemod): the train split a suite's `train:` block renders (sim::TrainingSceneOf: each
// object alone at the table centre, rings of views around it), rendered in memory and handed over
// as engine::TrainingView, the way LoadTrainingViews (scenarios/src/estimate_command.cc) reads a
// dataset's train split. Header-only; the includer links the simulator. The engine itself never
// sees the simulator: only these tests do.

#include <string>
#include <vector>

#include "glassbench/datasets/error.h"
#include "glassbench/datasets/ground_truth.h"
#include "glassbench/datasets/object_model.h"
#include "glassbench/engine/pose_estimator.h"
#include "glassbench/simulator/renderer.h"
#include "glassbench/simulator/sampler.h"

namespace glassbench::testing {

// The model of `name` among `models` (CHECKed).
inline const datasets::ObjectModel& ModelNamed(const std::vector<datasets::ObjectModel>& models,
                                               const std::string& name) {
  for (const datasets::ObjectModel& m : models) {
    if (m.name == name) return m;
  }
  GB_CHECK_MSG(false, "no model named " << name);
  return models.front();
}

// The training views of every object of `test` (test.train must be set), rendered with `options`
// from root `seed` as scene obj_id, image i of the grid: what `glassbench run` writes to train/.
inline std::vector<engine::TrainingView> RenderTrainingViews(
    const sim::SceneDescription& test, const std::vector<datasets::ObjectModel>& models,
    const sim::RenderOptions& options, std::uint64_t seed) {
  std::vector<engine::TrainingView> views;
  const sim::Renderer renderer(models, options);
  for (const std::string& name : test.ModelNames()) {
    const int obj_id = ModelNamed(models, name).id;
    const sim::SceneDescription d = sim::TrainingSceneOf(test, name);
    const sim::SceneSampler sampler(models, d);
    for (int frame = 0; frame < d.frames; ++frame) {
      const sim::RenderedFrame r = renderer.Render(sampler.Sample(frame), obj_id, frame, seed);
      for (const datasets::GtInstance& inst : r.ground_truth.instances) {
        if (inst.obj_id == obj_id)
          views.push_back({r.observation, inst.obj_id, inst.cam_from_obj, inst.mask_visib});
      }
    }
  }
  return views;
}

}  // namespace glassbench::testing
