#pragma once
// A concrete scene (scene.h) as a glTF 2.0 scene (datasets/gltf.h, WriteGltfScene) that a path
// tracer renders: the check of glassbench's light transport against Blender Cycles
// (docs/pathtrace.md, scripts/pathtrace_check.py).
//
// What goes into the file: the table and the wall as textured quads (their procedural textures
// baked into sRGB PNGs at `texels_per_m`), every placed object's mesh and materials at its pose
// (glass with KHR_materials_transmission, KHR_materials_ior, KHR_materials_volume for its Beer
// absorption), each area light as a two-sided emissive quad (emissiveFactor with
// KHR_materials_emissive_strength = its radiance), the point lights (KHR_lights_punctual), the RGB
// camera with its exact intrinsics, and the environment (sky colour, ambient term, exposure) in the
// scene's extras. glTF cannot express glassbench's constant ambient term, its Phong highlights or
// the missing indirect diffuse light of a Whitted tracer; scripts/pathtrace_check.py sets those up
// in Blender (docs/pathtrace.md lists what differs).

#include <vector>

#include "glassbench/datasets/gltf.h"
#include "glassbench/datasets/object_model.h"
#include "glassbench/simulator/scene.h"

namespace glassbench::sim {

struct GltfExportOptions {
  // Texels per metre of the baked table and wall textures: 1000 (1 mm) is finer than a pixel of
  // the presets' cameras on the table (about 1.5 mm at 0.85 m, fx 580).
  double texels_per_m = 1000.0;
  // RgbOptions::exposure of the images to compare with (written to the scene's extras).
  double exposure = 1.0;
};

// The glTF scene of `scene`; `models` must hold every obj_id the scene places. Throws Error for a
// missing model or texels_per_m outside (0, 10000].
datasets::GltfScene SceneToGltf(const Scene& scene,
                                const std::vector<datasets::ObjectModel>& models,
                                const GltfExportOptions& options = {});

}  // namespace glassbench::sim
