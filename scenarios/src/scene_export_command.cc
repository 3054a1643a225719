#include <ostream>
#include <string>
#include <vector>

#include "glassbench/datasets/error.h"
#include "glassbench/datasets/gltf.h"
#include "glassbench/scenarios/scene_export.h"
#include "glassbench/scenarios/scene_yaml.h"
#include "glassbench/simulator/gltf_export.h"
#include "glassbench/simulator/sampler.h"

namespace glassbench::scenarios {

int SceneExportGltfCommand(const SceneExportOptions& options, std::ostream& out) {
  const SceneFile scene_file = LoadScene(options.scene_file);
  sim::SceneDescription description = scene_file.description;
  if (options.seed) description.seed = *options.seed;
  const int frames =
      description.camera_path.Length() > 0 ? description.camera_path.Length() : description.frames;
  if (options.frame < 0 || options.frame >= frames) {
    throw Error("--frame", "must lie in [0, " + std::to_string(frames) + ") for " +
                               options.scene_file.string() + " (got " +
                               std::to_string(options.frame) + ")");
  }
  if (!(options.exposure > 0.0))
    throw Error("--exposure", "must be > 0 (got " + std::to_string(options.exposure) + ")");
  const std::vector<datasets::ObjectModel> models =
      SceneModels(description.ModelNames(), &scene_file.models);
  const sim::Scene scene = sim::SceneSampler(models, description).Sample(options.frame);
  sim::GltfExportOptions export_options;
  export_options.texels_per_m = options.texels_per_m;
  export_options.exposure = options.exposure;
  const datasets::GltfScene gltf = sim::SceneToGltf(scene, models, export_options);
  datasets::WriteGltfScene(options.out, gltf);
  out << "wrote " << options.out.string() << ": frame " << options.frame << " of "
      << options.scene_file.string() << ", " << gltf.meshes.size() << " meshes, "
      << gltf.point_lights.size() << " point lights, camera " << scene.sensor.camera.width << "x"
      << scene.sensor.camera.height << "\n";
  return 0;
}

}  // namespace glassbench::scenarios
