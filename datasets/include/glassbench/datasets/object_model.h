#pragma once
// An object that glassbench renders, estimates and scores: its mesh, materials, symmetry, the axis
// it stands upright on and the point set pose errors are computed on. Frames: the object's own
// ("obj"), metres.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "glassbench/datasets/mesh.h"
#include "glassbench/datasets/rigid.h"

namespace glassbench::datasets {

// What a depth sensor and a segmentation method see: all surfaces opaque, all dielectric, or a mix
// (a transparent body with an opaque label or cap).
enum class MaterialClass { kOpaque, kTransparent, kPartlyTransparent };
std::string_view ToString(MaterialClass c);  // "opaque", "transparent", "partly_transparent"
MaterialClass ParseMaterialClass(std::string_view text);  // throws Error on an unknown name
constexpr int kNumMaterialClasses = 3;

// How light interacts with a surface.
enum class SurfaceKind { kDiffuse, kSpecular, kDielectric };
std::string_view ToString(SurfaceKind k);             // "diffuse", "specular", "dielectric"
SurfaceKind ParseSurfaceKind(std::string_view text);  // throws Error on an unknown name

// Optical parameters of one surface. The defaults describe grey card; see ObjectLibrary for glass
// values (SENSORS.md: BK7-like glass has n = 1.5168 at 587.6 nm and 1.510 at 830-850 nm).
struct Material {
  std::string name = "default";
  SurfaceKind kind = SurfaceKind::kDiffuse;
  // Diffuse reflectance, linear RGB in [0, 1] (diffuse and specular kinds; multiplied by the
  // texture).
  Eigen::Vector3d albedo = Eigen::Vector3d::Constant(0.6);
  // Diffuse reflectance in the sensor's near-infrared band (830 nm); what the depth camera sees.
  double ir_albedo = 0.6;
  // Weight and Phong exponent of the specular highlight (diffuse and specular kinds).
  double specular = 0.05;
  double shininess = 30.0;
  // Dielectric only: indices of refraction for visible and near-infrared light.
  double ior_visible = 1.5168;
  double ior_ir = 1.510;
  // Dielectric only: Beer absorption coefficient inside the medium, 1/m, per RGB channel and for
  // IR.
  Eigen::Vector3d absorption_per_m = Eigen::Vector3d::Zero();
  double ir_absorption_per_m = 0.0;
  // Optional 8-bit BGR texture addressed by the mesh's uv coordinates (u right, v down from the top
  // row).
  cv::Mat texture;

  bool IsTransparent() const { return kind == SurfaceKind::kDielectric; }
};

// A continuous rotational symmetry in the BOP convention: rotation about `axis` through `offset`
// (obj frame).
struct ContinuousSymmetry {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();   // unit
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // metres
};

struct Symmetry {
  std::vector<Rigid3d> discrete;  // identity not listed (BOP models_info.json)
  std::vector<ContinuousSymmetry> continuous;
  bool empty() const { return discrete.empty() && continuous.empty(); }
};

// The full symmetry set S of METRICS.md, as bop_toolkit misc.get_symmetry_transformations: D = {I}
// plus the discrete symmetries; each continuous symmetry gives n = ceil(pi / max_angle_step)
// rotations by 2 pi i / n about its axis through its offset; S = {(Rc Rd, Rc td + tc)}. The
// identity comes first.
std::vector<Rigid3d> SymmetryTransforms(const Symmetry& symmetry, double max_angle_step = 0.01);

struct ObjectModel {
  int id = 0;         // BOP obj_id (>= 1)
  std::string name;   // library or file name, e.g. "wine_glass"
  TriangleMesh mesh;  // metres, obj frame; a point cloud when it has no faces
  std::vector<Material> materials = {Material{}};  // indexed by mesh.face_materials
  MaterialClass material_class = MaterialClass::kOpaque;
  double diameter = 0.0;  // largest vertex-to-vertex distance, metres
  Symmetry symmetry;
  Eigen::Vector3d up_axis_in_obj =
      Eigen::Vector3d::UnitZ();  // unit; points up when the object stands
  Eigen::Vector3d base_point_in_obj = Eigen::Vector3d::Zero();  // the point it stands on, metres
  std::vector<Eigen::Vector3d>
      eval_points_in_obj;  // pose errors are computed on these (METRICS.md's M)
  // Triangles over eval_points_in_obj: the surface of the eval model (BOP's models_eval/ mesh,
  // which VSD renders). Empty when unknown (a point cloud, or an older models_eval/ without faces):
  // MakeEvalFaces builds them from the mesh.
  std::vector<Eigen::Vector3i> eval_faces;
};

// The material class implied by the materials the faces use (a point cloud takes materials[0]).
MaterialClass ClassifyMaterials(const ObjectModel& model);

}  // namespace glassbench::datasets
