#pragma once
// `glassbench scene export-gltf SCENE OUT`: one frame of a scene file as a glTF 2.0 scene that
// Blender imports and Cycles renders (sim::SceneToGltf, docs/pathtrace.md).

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <optional>

namespace glassbench::scenarios {

struct SceneExportOptions {
  std::filesystem::path scene_file;   // a scene file (YAML, docs/simulator.md)
  std::filesystem::path out;          // .gltf or .glb
  int frame = 0;                      // which frame of the scene (its sampled poses and camera)
  std::optional<std::uint64_t> seed;  // replaces the scene file's `seed`
  double texels_per_m = 1000.0;       // sim::GltfExportOptions
  double exposure = 1.0;              // sim::GltfExportOptions
};

// Writes the file and prints one line naming what it holds. Returns 0; bad input (the scene file,
// a frame outside the scene's, options out of range, an unwritable path) throws Error.
int SceneExportGltfCommand(const SceneExportOptions& options, std::ostream& out);

}  // namespace glassbench::scenarios
