#pragma once
// glTF 2.0 (.gltf with external or embedded buffers, and binary .glb) through tinygltf.
//
// Reading flattens the default scene (or scene 0, or every root node when there is none) into one
// ObjectModel: each mesh primitive of mode TRIANGLES is transformed by its node's world matrix
// (translation/rotation/scale or matrix), its material becomes one Material: base colour factor
// (and the base colour texture when it is embedded or beside the file) as albedo,
// KHR_materials_transmission (transmissionFactor > 0.5 gives a dielectric), KHR_materials_ior
// (ior), KHR_materials_volume (attenuationDistance / attenuationColor give the Beer absorption),
// metallic/roughness a specular weight. Units: glTF is in metres.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "glassbench/datasets/camera.h"
#include "glassbench/datasets/object_model.h"
#include "glassbench/datasets/rigid.h"

namespace glassbench::datasets {

// Throws Error naming the file (and the mesh/primitive/accessor) for unreadable files, missing
// POSITION, non-triangle primitives, indices out of range, or non-finite values. The returned model
// has its mesh, materials and material_class set; id, name (the file stem), diameter, symmetry and
// eval points are left for the caller (see FinalizeModel in mesh_ops.h).
ObjectModel ReadGltf(const std::filesystem::path& path);

// Writes one mesh with its materials (base colour, transmission, ior, volume attenuation) as a
// .gltf (JSON with an embedded base64 buffer) or .glb, by extension. Atomic (temporary file +
// rename).
void WriteGltf(const std::filesystem::path& path, const ObjectModel& model);

// ---- Whole scenes (docs/pathtrace.md): meshes, a camera, lights, the environment ----
//
// What a path tracer (Blender Cycles, through its glTF importer) needs to render the scene
// glassbench renders. Frames: the scene is given in a z-up world (glassbench's: metres, the table
// top z = 0); the file is y-up as glTF demands, through one root node whose rotation is
// GltfFromZUp() (Blender's importer turns it back into its own z-up frame). ReadGltfScene returns
// everything in the file's y-up frame: GltfFromZUp().Inverse() * x maps it back.

// The rotation of the file's root node: (x, y, z) of the z-up world -> (x, z, -y), -90 deg about x.
Rigid3d GltfFromZUp();

struct GltfSceneMesh {
  std::string name;
  ObjectModel model;       // mesh and materials in the object's frame
  Rigid3d world_from_obj;  // the node's placement
  // Emitted radiance, linear RGB (an area light: emissiveFactor times
  // KHR_materials_emissive_strength on every material of the mesh); zero for other meshes.
  Eigen::Vector3d emission = Eigen::Vector3d::Zero();
};

// A pinhole camera. glTF's perspective camera has a vertical field of view and an aspect ratio
// only, so the exact intrinsics (focal lengths and principal point, px, and the image size) travel
// in the camera's extras ("glassbench": fx, fy, cx, cy, width, height) beside yfov = 2 atan(h / (2
// fy)) and aspectRatio = w / h.
struct GltfCamera {
  CameraIntrinsics intrinsics;
  Rigid3d world_from_cam;  // OpenCV axes (x right, y down, z forward); the file's node looks
                           // along -z with +y up (glTF), i.e. world_from_cam * diag(1, -1, -1)
  double yfov = 0.0;       // radians, as written
  double aspect_ratio = 0.0;
};

// A KHR_lights_punctual point light. glTF's intensity is luminous intensity, candela; glassbench's
// radiant intensity is I W/sr per linear RGB channel. The file holds intensity = kLumensPerWatt *
// max(I) and color = I / max(I), so that Blender's importer (P = intensity / 683 * 4 pi W) makes a
// point light of power 4 pi max(I) W, whose radiant intensity in Cycles is P / (4 pi) = max(I).
struct GltfPointLight {
  std::string name;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d intensity = Eigen::Vector3d::Zero();  // W/sr, linear RGB
};
constexpr double kLumensPerWatt = 683.0;  // the photometric constant, as Blender's importer uses

struct GltfScene {
  std::vector<GltfSceneMesh> meshes;
  std::optional<GltfCamera> camera;
  std::vector<GltfPointLight> point_lights;
  // The environment, in the scene's extras ("glassbench"): radiance of rays leaving the scene
  // (linear RGB) and the constant fill term of diffuse surfaces (glassbench's Environment).
  Eigen::Vector3d sky_color = Eigen::Vector3d::Zero();
  Eigen::Vector3d ambient = Eigen::Vector3d::Zero();
  double exposure = 1.0;  // RgbOptions::exposure: linear radiance that maps to white
};

// Writes `scene` (z-up world, see above) as .gltf or .glb, embedded buffers and PNG textures,
// atomically. Throws Error for an unknown extension or a mesh without faces.
void WriteGltfScene(const std::filesystem::path& path, const GltfScene& scene);

// Reads a scene: every mesh node with its world placement (in the file's frame) and its materials
// as ReadGltf converts them, the first camera node, the point lights and the glassbench extras.
// Throws Error as ReadGltf does, and for a camera or light index out of range.
GltfScene ReadGltfScene(const std::filesystem::path& path);

}  // namespace glassbench::datasets
