#include "glassbench/scenarios/vsd_renderer.h"

#include <map>

#include "glassbench/datasets/error.h"
#include "glassbench/datasets/mesh_ops.h"
#include "glassbench/simulator/model_depth.h"
#include "glassbench/simulator/ray_scene.h"

namespace glassbench::scenarios {
namespace {

class EmbreeDepthRenderer final : public reports::ModelDepthRenderer {
 public:
  explicit EmbreeDepthRenderer(const std::vector<datasets::ObjectModel>& models) {
    eval_models_.reserve(models.size());
    for (const datasets::ObjectModel& model : models) {
      datasets::ObjectModel eval;
      eval.id = model.id;
      eval.name = model.name;
      if (model.eval_points_in_obj.empty()) {
        eval.mesh.vertices = model.mesh.vertices;
        eval.mesh.faces = model.mesh.faces;
      } else {
        eval.mesh.vertices = model.eval_points_in_obj;
        eval.mesh.faces = model.eval_faces.empty()
                              ? datasets::MakeEvalFaces(model.mesh, model.eval_points_in_obj)
                              : model.eval_faces;
      }
      if (eval.mesh.faces.empty()) continue;  // a point cloud: CanRender is false
      boxes_[model.id] = datasets::ComputeBounds(eval.mesh.vertices);
      eval_models_.push_back(std::move(eval));
    }
    rays_ = std::make_unique<sim::RayScene>(eval_models_);
  }

  bool CanRender(int obj_id) const override { return boxes_.count(obj_id) > 0; }

  cv::Mat RenderDepth(int obj_id, const datasets::Rigid3d& cam_from_obj,
                      const datasets::CameraIntrinsics& k) const override {
    const auto box = boxes_.find(obj_id);
    if (box == boxes_.end()) throw Error("VSD", "no model has obj_id " + std::to_string(obj_id));
    return sim::RenderModelDepth(*rays_, obj_id, cam_from_obj, k, &box->second);
  }

 private:
  std::vector<datasets::ObjectModel> eval_models_;  // outlives rays_ (declared first)
  std::map<int, datasets::Aabb> boxes_;
  std::unique_ptr<sim::RayScene> rays_;
};

}  // namespace

std::unique_ptr<reports::ModelDepthRenderer> MakeEmbreeDepthRenderer(
    const std::vector<datasets::ObjectModel>& models) {
  return std::make_unique<EmbreeDepthRenderer>(models);
}

reports::DepthRendererFactory EmbreeDepthRendererFactory() {
  return [](const std::vector<datasets::ObjectModel>& models) {
    return MakeEmbreeDepthRenderer(models);
  };
}

}  // namespace glassbench::scenarios
