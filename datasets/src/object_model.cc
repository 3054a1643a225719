#include "glassbench/datasets/object_model.h"

#include <array>
#include <cmath>
#include <numbers>

#include "glassbench/datasets/error.h"
#include "glassbench/datasets/frame.h"

namespace glassbench::datasets {
namespace {

template <typename Enum, std::size_t N>
Enum ParseEnum(std::string_view text, const std::array<Enum, N>& values, std::string_view what) {
  std::string known;
  for (Enum v : values) {
    if (ToString(v) == text) return v;
    known += (known.empty() ? "" : ", ") + std::string(ToString(v));
  }
  throw Error(std::string(what),
              "unknown value '" + std::string(text) + "' (expected one of " + known + ")");
}

}  // namespace

std::string_view ToString(MaterialClass c) {
  switch (c) {
    case MaterialClass::kOpaque:
      return "opaque";
    case MaterialClass::kTransparent:
      return "transparent";
    case MaterialClass::kPartlyTransparent:
      return "partly_transparent";
  }
  return "?";
}

MaterialClass ParseMaterialClass(std::string_view text) {
  return ParseEnum(text,
                   std::array{MaterialClass::kOpaque, MaterialClass::kTransparent,
                              MaterialClass::kPartlyTransparent},
                   "material class");
}

std::string_view ToString(SurfaceKind k) {
  switch (k) {
    case SurfaceKind::kDiffuse:
      return "diffuse";
    case SurfaceKind::kSpecular:
      return "specular";
    case SurfaceKind::kDielectric:
      return "dielectric";
  }
  return "?";
}

SurfaceKind ParseSurfaceKind(std::string_view text) {
  return ParseEnum(
      text, std::array{SurfaceKind::kDiffuse, SurfaceKind::kSpecular, SurfaceKind::kDielectric},
      "surface kind");
}

std::vector<Rigid3d> SymmetryTransforms(const Symmetry& symmetry, double max_angle_step) {
  GB_CHECK(max_angle_step > 0.0);
  std::vector<Rigid3d> discrete = {Rigid3d::Identity()};
  discrete.insert(discrete.end(), symmetry.discrete.begin(), symmetry.discrete.end());

  std::vector<Rigid3d> continuous = {Rigid3d::Identity()};
  for (const ContinuousSymmetry& c : symmetry.continuous) {
    const int n = static_cast<int>(std::ceil(std::numbers::pi / max_angle_step));
    for (int i = 1; i < n; ++i) {
      const Eigen::Matrix3d r = AxisAngle(c.axis, 2.0 * std::numbers::pi * i / n);
      continuous.emplace_back(r, -(r * c.offset) + c.offset);
    }
  }

  std::vector<Rigid3d> all;
  all.reserve(discrete.size() * continuous.size());
  for (const Rigid3d& c : continuous) {
    for (const Rigid3d& d : discrete) all.push_back(c * d);
  }
  return all;
}

MaterialClass ClassifyMaterials(const ObjectModel& model) {
  bool any_transparent = false;
  bool any_opaque = false;
  auto visit = [&](int material_index) {
    GB_CHECK_MSG(material_index >= 0 && material_index < static_cast<int>(model.materials.size()),
                 model.name << ": face material " << material_index << " out of range");
    (model.materials[material_index].IsTransparent() ? any_transparent : any_opaque) = true;
  };
  if (model.mesh.faces.empty() || model.mesh.face_materials.empty()) {
    visit(0);
  } else {
    for (std::int32_t m : model.mesh.face_materials) visit(m);
  }
  if (any_transparent && any_opaque) return MaterialClass::kPartlyTransparent;
  return any_transparent ? MaterialClass::kTransparent : MaterialClass::kOpaque;
}

}  // namespace glassbench::datasets
