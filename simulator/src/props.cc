#include "glassbench/simulator/props.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "glassbench/datasets/error.h"
#include "glassbench/datasets/mesh_ops.h"
#include "glassbench/datasets/object_library.h"
#include "glassbench/simulator/random.h"
#include "glassbench/simulator/sampler.h"

namespace glassbench::sim {
namespace {

using datasets::Material;
using datasets::ObjectModel;
using datasets::TriangleMesh;

Material Diffuse(const std::string& name, double albedo, double ir_albedo, double specular = 0.05) {
  Material m;
  m.name = name;
  m.kind = datasets::SurfaceKind::kDiffuse;
  m.albedo = Eigen::Vector3d::Constant(albedo);
  m.ir_albedo = ir_albedo;
  m.specular = specular;
  return m;
}

// A quad (a, b, c, d counter-clockwise seen from the side it faces) of material `material`.
void AddQuad(TriangleMesh& mesh, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
             const Eigen::Vector3d& c, const Eigen::Vector3d& d, int material) {
  const int i = static_cast<int>(mesh.vertices.size());
  mesh.vertices.insert(mesh.vertices.end(), {a, b, c, d});
  mesh.faces.emplace_back(i, i + 1, i + 2);
  mesh.faces.emplace_back(i, i + 2, i + 3);
  mesh.face_materials.insert(mesh.face_materials.end(), {material, material});
}

// An axis-aligned box with outward faces (separate vertices per face: flat normals).
void AddBox(TriangleMesh& mesh, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
            int material) {
  auto p = [&](int x, int y, int z) {
    return Eigen::Vector3d(x ? hi.x() : lo.x(), y ? hi.y() : lo.y(), z ? hi.z() : lo.z());
  };
  AddQuad(mesh, p(0, 0, 0), p(0, 1, 0), p(1, 1, 0), p(1, 0, 0), material);  // -z
  AddQuad(mesh, p(0, 0, 1), p(1, 0, 1), p(1, 1, 1), p(0, 1, 1), material);  // +z
  AddQuad(mesh, p(0, 0, 0), p(1, 0, 0), p(1, 0, 1), p(0, 0, 1), material);  // -y
  AddQuad(mesh, p(0, 1, 0), p(0, 1, 1), p(1, 1, 1), p(1, 1, 0), material);  // +y
  AddQuad(mesh, p(0, 0, 0), p(0, 0, 1), p(0, 1, 1), p(0, 1, 0), material);  // -x
  AddQuad(mesh, p(1, 0, 0), p(1, 1, 0), p(1, 1, 1), p(1, 0, 1), material);  // +x
}

// A closed cylinder about +z from z = 0 to `height`, outward faces.
TriangleMesh Cylinder(double radius, double height, int segments) {
  TriangleMesh mesh;
  for (int ring = 0; ring < 2; ++ring) {
    for (int i = 0; i < segments; ++i) {
      const double a = 2.0 * std::numbers::pi * i / segments;
      mesh.vertices.emplace_back(radius * std::cos(a), radius * std::sin(a), ring * height);
    }
  }
  const int centre = static_cast<int>(mesh.vertices.size());
  mesh.vertices.emplace_back(0, 0, 0);
  mesh.vertices.emplace_back(0, 0, height);
  for (int i = 0; i < segments; ++i) {
    const int j = (i + 1) % segments;
    mesh.faces.emplace_back(i, j, segments + j);
    mesh.faces.emplace_back(i, segments + j, segments + i);
    mesh.faces.emplace_back(centre, j, i);
    mesh.faces.emplace_back(centre + 1, segments + i, segments + j);
  }
  return mesh;
}

ObjectModel Finish(ObjectModel model) {
  datasets::ComputeVertexNormals(model.mesh);
  datasets::FinalizeModel(model, 256, 1);
  return model;
}

ObjectModel MakeClutterKind(const std::string& kind, int id) {
  ObjectModel m;
  m.id = id;
  m.name = "prop/" + kind;
  if (kind == "dark_mug") {
    m.mesh = Cylinder(0.04, 0.095, 48);
    m.materials = {Diffuse("black glaze", 0.03, 0.03, 0.3)};
  } else if (kind == "metal_can") {
    m.mesh = Cylinder(0.033, 0.122, 48);
    Material metal = Diffuse("polished metal", 0.6, 0.5, 0.9);
    metal.kind = datasets::SurfaceKind::kSpecular;
    metal.shininess = 300.0;
    m.materials = {metal};
  } else if (kind == "black_box") {
    AddBox(m.mesh, Eigen::Vector3d(-0.08, -0.04, 0.0), Eigen::Vector3d(0.08, 0.04, 0.025), 0);
    m.materials = {Diffuse("black plastic", 0.02, 0.04, 0.3)};
  } else {
    const std::vector<datasets::ObjectLibraryEntry>& library = datasets::ListLibraryObjects();
    if (std::none_of(library.begin(), library.end(),
                     [&](const datasets::ObjectLibraryEntry& e) { return e.name == kind; })) {
      std::string known;
      for (const std::string& k : ProceduralClutterKinds()) known += k + ", ";
      throw Error("clutter.kinds", "unknown kind \"" + kind + "\" (known: " + known +
                                       "or an opaque library object)");
    }
    ObjectModel library_model = datasets::MakeLibraryObject(kind);
    if (library_model.material_class != datasets::MaterialClass::kOpaque) {
      throw Error("clutter.kinds", "\"" + kind + "\" is not opaque (clutter is opaque)");
    }
    library_model.id = id;
    library_model.name = "prop/" + kind;
    return library_model;
  }
  return Finish(std::move(m));
}

}  // namespace

std::vector<std::string> ProceduralClutterKinds() { return {"dark_mug", "metal_can", "black_box"}; }

std::vector<datasets::ObjectModel> MakePropModels(const RoomOptions& room,
                                                  const ClutterOptions& clutter,
                                                  std::uint64_t seed) {
  std::vector<ObjectModel> models;
  if (room.enabled) {
    ObjectModel m;
    m.id = kFirstPropId;
    m.name = "prop/room";
    m.materials = {Diffuse("floor", room.floor_albedo, room.floor_albedo),
                   Diffuse("walls", room.wall_albedo, room.wall_albedo)};
    const double x0 = -room.wall_distance[0], x1 = room.wall_distance[1];
    const double y0 = -room.wall_distance[2], y1 = room.wall_distance[3];
    const double z0 = -room.table_height, z1 = z0 + room.height;
    TriangleMesh& mesh = m.mesh;
    AddQuad(mesh, {x0, y0, z0}, {x1, y0, z0}, {x1, y1, z0}, {x0, y1, z0}, 0);  // floor, up
    AddQuad(mesh, {x0, y1, z0}, {x1, y1, z0}, {x1, y1, z1}, {x0, y1, z1}, 1);  // +y wall
    AddQuad(mesh, {x0, y0, z0}, {x0, y0, z1}, {x1, y0, z1}, {x1, y0, z0}, 1);  // -y wall
    AddQuad(mesh, {x0, y0, z0}, {x0, y1, z0}, {x0, y1, z1}, {x0, y0, z1}, 1);  // -x wall
    AddQuad(mesh, {x1, y0, z0}, {x1, y0, z1}, {x1, y1, z1}, {x1, y1, z0}, 1);  // +x wall
    // Furniture against the -x, +x and +y walls in turn, each at a random place along its wall;
    // a box that would reach the table's top area (|x| < 0.8, |y| < 0.6 m) or another box moves
    // on (up to 50 draws, then it is left out).
    const RandomStream random(seed, "room-furniture");
    std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> boxes;
    for (int k = 0; k < room.furniture; ++k) {
      for (int attempt = 0; attempt < 50; ++attempt) {
        const std::uint64_t i = 16 * (static_cast<std::uint64_t>(k) * 50 + attempt);
        const double width = random.Uniform(i, 0.4, 1.0), depth = random.Uniform(i + 1, 0.35, 0.6);
        const double height = random.Uniform(i + 2, 0.45, 1.9);
        const double albedo = random.Uniform(i + 3, 0.15, 0.7);
        const int wall = k % 3;  // 0: -x, 1: +x, 2: +y
        Eigen::Vector3d lo, hi;
        if (wall < 2) {
          const double y = random.Uniform(i + 4, y0 + 0.5 * width, y1 - 0.5 * width);
          const double x = wall == 0 ? x0 + 0.01 : x1 - 0.01 - depth;
          lo = {x, y - 0.5 * width, z0};
          hi = {x + depth, y + 0.5 * width, z0 + height};
        } else {
          const double x = random.Uniform(i + 4, x0 + 0.5 * width, x1 - 0.5 * width);
          lo = {x - 0.5 * width, y1 - 0.01 - depth, z0};
          hi = {x + 0.5 * width, y1 - 0.01, z0 + height};
        }
        const bool hits_table = lo.x() < 0.8 && hi.x() > -0.8 && lo.y() < 0.6 && hi.y() > -0.6;
        const bool overlaps = std::any_of(boxes.begin(), boxes.end(), [&](const auto& b) {
          return lo.x() < b.second.x() && hi.x() > b.first.x() && lo.y() < b.second.y() &&
                 hi.y() > b.first.y();
        });
        if (hits_table || overlaps) continue;
        boxes.emplace_back(lo, hi);
        m.materials.push_back(Diffuse("furniture " + std::to_string(k), albedo, albedo));
        AddBox(mesh, lo, hi, static_cast<int>(m.materials.size()) - 1);
        break;
      }
    }
    models.push_back(Finish(std::move(m)));
  }
  if (clutter.enabled()) {
    for (std::size_t k = 0; k < clutter.kinds.size(); ++k)
      models.push_back(MakeClutterKind(clutter.kinds[k], kFirstPropId + 1 + static_cast<int>(k)));
  }
  return models;
}

std::vector<PlacedObject> PlaceClutter(const ClutterOptions& clutter,
                                       const std::vector<datasets::ObjectModel>& prop_models,
                                       const std::vector<Eigen::Vector3d>& taken,
                                       const Eigen::Vector2d& centre, const Table& table,
                                       const Wall& wall, std::uint64_t random_key) {
  std::vector<PlacedObject> placed;
  if (!clutter.enabled() || clutter.kinds.empty()) return placed;
  const RandomStream random(random_key);
  const int count =
      clutter.count_min +
      std::min(clutter.count_max - clutter.count_min,
               static_cast<int>(random.Uniform(0) * (clutter.count_max - clutter.count_min + 1)));
  std::vector<Eigen::Vector3d> circles = taken;
  for (int k = 0; k < count; ++k) {
    for (int attempt = 0; attempt < 200; ++attempt) {
      const std::uint64_t i = 1 + 8 * (static_cast<std::uint64_t>(k) * 200 + attempt);
      const std::size_t kind =
          std::min(clutter.kinds.size() - 1,
                   static_cast<std::size_t>(random.Uniform(i) * clutter.kinds.size()));
      const int obj_id = kFirstPropId + 1 + static_cast<int>(kind);
      const auto model =
          std::find_if(prop_models.begin(), prop_models.end(),
                       [&](const datasets::ObjectModel& m) { return m.id == obj_id; });
      GB_CHECK(model != prop_models.end());
      Rigid3d pose = StablePose(*model, false);
      const double yaw = random.Uniform(i + 1, 0.0, 2.0 * std::numbers::pi);
      const double r = random.Uniform(i + 2, clutter.radius[0], clutter.radius[1]);
      const double angle = random.Uniform(i + 3, 0.0, 2.0 * std::numbers::pi);
      const Rigid3d yawed(
          datasets::AxisAngle(Eigen::Vector3d::UnitZ(), yaw),
          Eigen::Vector3d(centre.x() + r * std::cos(angle), centre.y() + r * std::sin(angle), 0.0));
      pose = yawed * pose;
      const Footprint f = FootprintOf(*model, pose);
      const bool on_table = std::abs(f.centre.x()) + f.radius <= 0.5 * table.size.x() &&
                            std::abs(f.centre.y()) + f.radius <= 0.5 * table.size.y();
      const bool before_wall = !wall.enabled || f.centre.y() + f.radius <= wall.distance - 0.005;
      const bool clear = std::all_of(circles.begin(), circles.end(), [&](const Eigen::Vector3d& c) {
        return (f.centre - c.head<2>()).norm() >= f.radius + c.z() + clutter.min_gap;
      });
      if (!on_table || !before_wall || !clear) continue;
      placed.push_back({obj_id, pose});
      circles.emplace_back(f.centre.x(), f.centre.y(), f.radius);
      break;
    }
  }
  return placed;
}

}  // namespace glassbench::sim
