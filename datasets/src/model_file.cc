#include "glassbench/datasets/model_file.h"

#include <algorithm>
#include <limits>

#include "glassbench/datasets/error.h"
#include "glassbench/datasets/gltf.h"
#include "glassbench/datasets/mesh_ops.h"
#include "glassbench/datasets/ply.h"

namespace glassbench::datasets {

ObjectModel LoadModelFile(const std::filesystem::path& path, const ModelFileOptions& options) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  ObjectModel model;
  if (ext == ".ply") {
    model.mesh = ReadPly(path, PlyReadOptions{.scale = options.scale});
    model.materials = {options.material.value_or(Material{})};
    model.mesh.face_materials.clear();  // one material for the whole file
  } else if (ext == ".gltf" || ext == ".glb") {
    model = ReadGltf(path);
    if (options.scale != 1.0) {
      for (Eigen::Vector3d& v : model.mesh.vertices) v *= options.scale;
    }
    if (options.material) {
      model.materials = {*options.material};
      model.mesh.face_materials.clear();
    }
  } else {
    throw Error(path.string(),
                "unknown model file type '" + ext + "' (expected .ply, .gltf or .glb)");
  }
  CheckVertexRange(model.mesh, path.string());
  if (model.mesh.vertices.size() < 2)
    throw Error(path.string(), "a model needs at least 2 vertices");
  model.id = options.id;
  model.name = options.name.empty() ? path.stem().string() : options.name;
  model.symmetry = options.symmetry;
  GB_CHECK(options.up_axis_in_obj.norm() > 0.0);
  model.up_axis_in_obj = options.up_axis_in_obj.normalized();

  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  double lowest = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& v : model.mesh.vertices) {
    centroid += v;
    lowest = std::min(lowest, v.dot(model.up_axis_in_obj));
  }
  centroid /= static_cast<double>(model.mesh.vertices.size());
  model.base_point_in_obj =
      centroid + (lowest - centroid.dot(model.up_axis_in_obj)) * model.up_axis_in_obj;
  FinalizeModel(model, options.eval_point_count, options.seed);
  return model;
}

}  // namespace glassbench::datasets
