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

Material Diffuse(const std::string& name, const Eigen::Vector3d& albedo, double ir_albedo,
                 double specular = 0.05) {
  Material m;
  m.name = name;
  m.kind = datasets::SurfaceKind::kDiffuse;
  m.albedo = albedo;
  m.ir_albedo = ir_albedo;
  m.specular = specular;
  return m;
}

Material Diffuse(const std::string& name, double albedo, double ir_albedo, double specular = 0.05) {
  return Diffuse(name, Eigen::Vector3d::Constant(albedo), ir_albedo, specular);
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

// A prism of outward faces: the convex polygon `outline` (counter-clockwise from above, table
// plane) from z0 to z1.
void AddPrism(TriangleMesh& mesh, const std::vector<Eigen::Vector2d>& outline, double z0, double z1,
              int material) {
  const int n = static_cast<int>(outline.size());
  auto at = [&](int i, double z) {
    return Eigen::Vector3d(outline[static_cast<std::size_t>(i % n)].x(),
                           outline[static_cast<std::size_t>(i % n)].y(), z);
  };
  // The caps as fans of their own vertices (flat normals), then the sides as quads.
  const int bottom = static_cast<int>(mesh.vertices.size());
  for (int i = 0; i < n; ++i) mesh.vertices.push_back(at(i, z0));
  const int top = static_cast<int>(mesh.vertices.size());
  for (int i = 0; i < n; ++i) mesh.vertices.push_back(at(i, z1));
  for (int i = 1; i + 1 < n; ++i) {
    mesh.faces.emplace_back(bottom, bottom + i + 1, bottom + i);
    mesh.faces.emplace_back(top, top + i, top + i + 1);
    mesh.face_materials.insert(mesh.face_materials.end(), {material, material});
  }
  for (int i = 0; i < n; ++i)
    AddQuad(mesh, at(i, z0), at(i + 1, z0), at(i + 1, z1), at(i, z1), material);
}

// A closed truncated cone about +z from z = 0 (radius `bottom`) to `height` (radius `top`),
// outward faces. The caps have vertices of their own: shared with the wall, the vertex normals
// there would average the wall's and the cap's and tilt the wall's smooth normals by up to 45 deg
// (its IR return and shadows then as of a barrel).
TriangleMesh Frustum(double bottom, double top, double height, int segments) {
  TriangleMesh mesh;
  // Rings: the wall's bottom and top (0, 1), then the caps' own (2, 3).
  for (int ring = 0; ring < 4; ++ring) {
    const double radius = ring % 2 == 0 ? bottom : top;
    for (int i = 0; i < segments; ++i) {
      const double a = 2.0 * std::numbers::pi * i / segments;
      mesh.vertices.emplace_back(radius * std::cos(a), radius * std::sin(a), (ring % 2) * height);
    }
  }
  const int centre = static_cast<int>(mesh.vertices.size());
  mesh.vertices.emplace_back(0, 0, 0);
  mesh.vertices.emplace_back(0, 0, height);
  const int n = segments;
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    mesh.faces.emplace_back(i, j, n + j);
    mesh.faces.emplace_back(i, n + j, n + i);
    mesh.faces.emplace_back(centre, 2 * n + j, 2 * n + i);
    mesh.faces.emplace_back(centre + 1, 3 * n + i, 3 * n + j);
  }
  return mesh;
}

// `part` raised by `z`, appended to `mesh` with every face of material `material`.
void AddPart(TriangleMesh& mesh, const TriangleMesh& part, double z, int material) {
  const int offset = static_cast<int>(mesh.vertices.size());
  for (const Eigen::Vector3d& v : part.vertices)
    mesh.vertices.push_back(v + z * Eigen::Vector3d::UnitZ());
  for (const Eigen::Vector3i& f : part.faces) {
    mesh.faces.push_back(f + Eigen::Vector3i::Constant(offset));
    mesh.face_materials.push_back(material);
  }
}

ObjectModel Finish(ObjectModel model) {
  datasets::ComputeVertexNormals(model.mesh);
  datasets::FinalizeModel(model, 256, 1);
  return model;
}

// The procedural kinds, each a mesh and its materials in its own frame (footprint about the
// origin, standing on z = 0). Dimensions and albedos: props.h; IR albedos of the dark plastics
// as black ABS in the near infrared (a few tenths: carbon-black-free dyes reflect there), the
// glazes and the mug as IR absorbers.
ObjectModel DarkMug() {
  ObjectModel m;
  m.mesh = Frustum(0.04, 0.04, 0.095, 48);
  m.materials = {Diffuse("black glaze", 0.03, 0.03, 0.3)};
  return m;
}

ObjectModel MetalCan() {
  ObjectModel m;
  m.mesh = Frustum(0.033, 0.033, 0.122, 48);
  Material metal = Diffuse("polished metal", 0.6, 0.5, 0.9);
  metal.kind = datasets::SurfaceKind::kSpecular;
  metal.shininess = 300.0;
  m.materials = {metal};
  return m;
}

// A box of one material standing on z = 0.
ObjectModel OneBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const Material& material) {
  ObjectModel m;
  AddBox(m.mesh, lo, hi, 0);
  m.materials = {material};
  return m;
}

ObjectModel BlackBox() {
  return OneBox(Eigen::Vector3d(-0.08, -0.04, 0.0), Eigen::Vector3d(0.08, 0.04, 0.025),
                Diffuse("black plastic", 0.02, 0.04, 0.3));
}

// 440 x 150 x 18 mm of black plastic; six rows of 22 keys (15.5 mm square, 19 mm pitch, 6 mm
// proud), each with a light 5 x 4 mm legend at its upper left as a printed letter.
ObjectModel Keyboard() {
  ObjectModel m;
  m.materials = {Diffuse("keyboard case", 0.03, 0.25, 0.1), Diffuse("keys", 0.05, 0.25, 0.2),
                 Diffuse("legends", 0.6, 0.6, 0.1)};
  AddBox(m.mesh, Eigen::Vector3d(-0.22, -0.075, 0.0), Eigen::Vector3d(0.22, 0.075, 0.018), 0);
  for (int row = 0; row < 6; ++row) {
    for (int col = 0; col < 22; ++col) {
      const double x = -0.22 + 0.011 + 0.019 * col, y = -0.075 + 0.015 + 0.019 * row;
      AddBox(m.mesh, Eigen::Vector3d(x, y, 0.018), Eigen::Vector3d(x + 0.0155, y + 0.0155, 0.024),
             1);
      AddBox(m.mesh, Eigen::Vector3d(x + 0.003, y + 0.0085, 0.024),
             Eigen::Vector3d(x + 0.008, y + 0.0125, 0.0242), 2);
    }
  }
  return m;
}

// A 24" flat screen on a stand, the screen facing -y: a silver foot (260 x 200 mm), a neck, a
// black panel 550 x 50 x 340 mm from 100 mm over the desk, its screen (520 x 300 mm) white.
ObjectModel Monitor() {
  ObjectModel m;
  m.materials = {Diffuse("silver plastic", 0.7, 0.7, 0.4), Diffuse("black bezel", 0.03, 0.2, 0.2),
                 Diffuse("screen", 0.95, 0.3, 0.05)};
  AddBox(m.mesh, Eigen::Vector3d(-0.13, -0.10, 0.0), Eigen::Vector3d(0.13, 0.10, 0.012), 0);
  AddBox(m.mesh, Eigen::Vector3d(-0.035, 0.03, 0.012), Eigen::Vector3d(0.035, 0.07, 0.25), 0);
  AddBox(m.mesh, Eigen::Vector3d(-0.275, -0.02, 0.10), Eigen::Vector3d(0.275, 0.03, 0.44), 1);
  AddBox(m.mesh, Eigen::Vector3d(-0.26, -0.022, 0.12), Eigen::Vector3d(0.26, -0.02, 0.42), 2);
  return m;
}

// The real frame's ThinkPad keyboard with its palm rest (305 x 225 x 15 mm of black plastic): at
// the back a row of 16 small function keys and six rows of 15 satin keys (15 mm square, 18.5 mm
// pitch, 3 mm proud), each with a light 5 x 4 mm legend at its upper left as a printed letter, a
// red pointing stick between them; in front two buttons with red stripes and a touchpad.
ObjectModel KeyboardPalmRest() {
  ObjectModel m;
  m.materials = {Diffuse("keyboard case", 0.025, 0.25, 0.05), Diffuse("keys", 0.08, 0.25, 0.15),
                 Diffuse("legends", 0.6, 0.6, 0.1),
                 Diffuse("red", Eigen::Vector3d(0.6, 0.05, 0.05), 0.5, 0.2),
                 Diffuse("touchpad", 0.05, 0.25, 0.3)};
  AddBox(m.mesh, Eigen::Vector3d(-0.1525, -0.1125, 0.0), Eigen::Vector3d(0.1525, 0.1125, 0.015), 0);
  auto key = [&](double x, double y, double w, double h, bool legend) {
    AddBox(m.mesh, Eigen::Vector3d(x, y, 0.015), Eigen::Vector3d(x + w, y + h, 0.018), 1);
    if (legend) {
      AddBox(m.mesh, Eigen::Vector3d(x + 0.003, y + h - 0.007, 0.018),
             Eigen::Vector3d(x + 0.008, y + h - 0.003, 0.0182), 2);
    }
  };
  for (int col = 0; col < 16; ++col) key(-0.145 + 0.0181 * col, 0.094, 0.015, 0.009, false);
  for (int row = 0; row < 6; ++row) {
    for (int col = 0; col < 15; ++col)
      key(-0.139 + 0.0185 * col, 0.0755 - 0.0185 * row, 0.015, 0.015, true);
  }
  AddBox(m.mesh, Eigen::Vector3d(-0.003, 0.0195, 0.018), Eigen::Vector3d(0.003, 0.0255, 0.022), 3);
  for (const double x : {-0.035, 0.005}) {
    AddBox(m.mesh, Eigen::Vector3d(x, -0.038, 0.015), Eigen::Vector3d(x + 0.03, -0.028, 0.017), 4);
    AddBox(m.mesh, Eigen::Vector3d(x + 0.004, -0.034, 0.017),
           Eigen::Vector3d(x + 0.026, -0.032, 0.0172), 3);
  }
  AddBox(m.mesh, Eigen::Vector3d(-0.035, -0.095, 0.015), Eigen::Vector3d(0.035, -0.045, 0.0155), 4);
  return m;
}

// A 24" flat screen on a stand, the screen facing -y: a silver V-shaped foot (two prongs from the
// neck forward, 260 mm apart at their tips), a neck, a black panel 560 x 50 x 370 mm from 90 mm
// over the desk, its screen (520 x 320 mm) white with a grey taskbar of small dark icons along its
// foot.
ObjectModel MonitorVFoot() {
  ObjectModel m;
  m.materials = {Diffuse("silver plastic", 0.7, 0.7, 0.4), Diffuse("black bezel", 0.03, 0.2, 0.2),
                 Diffuse("screen", 0.95, 0.3, 0.05), Diffuse("taskbar", 0.55, 0.3, 0.05),
                 Diffuse("icons", 0.08, 0.3, 0.05)};
  for (const double side : {-1.0, 1.0}) {
    const Eigen::Vector2d root(0.0, 0.05), tip(side * 0.13, -0.10);
    const Eigen::Vector2d along = (tip - root).normalized();
    const Eigen::Vector2d across(-along.y(), along.x());  // to the left of root -> tip
    std::vector<Eigen::Vector2d> prong = {root - 0.03 * across, tip - 0.03 * across,
                                          tip + 0.03 * across, root + 0.03 * across};
    AddPrism(m.mesh, prong, 0.0, 0.012, 0);
  }
  AddBox(m.mesh, Eigen::Vector3d(-0.035, 0.03, 0.012), Eigen::Vector3d(0.035, 0.07, 0.25), 0);
  AddBox(m.mesh, Eigen::Vector3d(-0.28, -0.02, 0.09), Eigen::Vector3d(0.28, 0.03, 0.46), 1);
  AddBox(m.mesh, Eigen::Vector3d(-0.26, -0.022, 0.135), Eigen::Vector3d(0.26, -0.02, 0.455), 2);
  AddBox(m.mesh, Eigen::Vector3d(-0.26, -0.0222, 0.135), Eigen::Vector3d(0.26, -0.0221, 0.147), 3);
  for (int k = 0; k < 14; ++k) {
    const double x = -0.25 + 0.012 * k + (k >= 4 ? 0.02 : 0.0) + (k >= 10 ? 0.25 : 0.0);
    AddBox(m.mesh, Eigen::Vector3d(x, -0.0224, 0.137), Eigen::Vector3d(x + 0.008, -0.0223, 0.145),
           4);
  }
  return m;
}

// A grey strip of six black sockets along x, 400 x 55 x 40 mm.
ObjectModel PowerStrip() {
  ObjectModel m;
  m.materials = {Diffuse("grey plastic", 0.75, 0.7, 0.1), Diffuse("sockets", 0.03, 0.1, 0.1)};
  AddBox(m.mesh, Eigen::Vector3d(-0.2, -0.0275, 0.0), Eigen::Vector3d(0.2, 0.0275, 0.04), 0);
  for (int k = 0; k < 6; ++k) {
    const double x = -0.17 + 0.055 * k;
    AddBox(m.mesh, Eigen::Vector3d(x, -0.015, 0.04), Eigen::Vector3d(x + 0.035, 0.015, 0.0405), 1);
  }
  return m;
}

// A mouse's 62 x 110 x 36 mm box of `plastic`.
ObjectModel MouseOf(const Material& plastic) {
  return OneBox(Eigen::Vector3d(-0.031, -0.055, 0.0), Eigen::Vector3d(0.031, 0.055, 0.036),
                plastic);
}

ObjectModel Mouse() { return MouseOf(Diffuse("black plastic", 0.03, 0.25, 0.3)); }

// Glossy black: the real frame's mouse returns depth on 8 % of its pixels.
ObjectModel GlossyMouse() { return MouseOf(Diffuse("glossy black plastic", 0.03, 0.02, 0.5)); }

// A yellow pad (216 x 297 x 6 mm), its red binding band along the far short side.
ObjectModel LegalPad() {
  ObjectModel m;
  m.materials = {Diffuse("yellow paper", Eigen::Vector3d(0.85, 0.78, 0.30), 0.8),
                 Diffuse("binding", Eigen::Vector3d(0.55, 0.08, 0.06), 0.6)};
  AddBox(m.mesh, Eigen::Vector3d(-0.108, -0.1485, 0.0), Eigen::Vector3d(0.108, 0.1485, 0.006), 0);
  AddBox(m.mesh, Eigen::Vector3d(-0.108, 0.1235, 0.006), Eigen::Vector3d(0.108, 0.1485, 0.007), 1);
  return m;
}

// A red plastic party cup, 60 mm base, 90 mm rim, 120 mm tall (closed: only its outside is seen
// at a desk's viewing angles).
ObjectModel PlasticCup() {
  ObjectModel m;
  m.mesh = Frustum(0.03, 0.045, 0.12, 48);
  m.materials = {Diffuse("red plastic", Eigen::Vector3d(0.62, 0.04, 0.04), 0.5, 0.3)};
  return m;
}

// A bowl upside down on the desk, 160 mm across its rim and 65 mm tall: a pink band, a white top.
ObjectModel Bowl() {
  ObjectModel m;
  m.materials = {Diffuse("pink glaze", Eigen::Vector3d(0.85, 0.32, 0.36), 0.7, 0.3),
                 Diffuse("white glaze", 0.85, 0.8, 0.3)};
  AddPart(m.mesh, Frustum(0.08, 0.07, 0.03, 48), 0.0, 0);
  AddPart(m.mesh, Frustum(0.07, 0.04, 0.035, 48), 0.03, 1);
  return m;
}

// A dark grey phone, 60 x 115 x 11 mm (long side along y), its black glass screen on top.
ObjectModel Phone() {
  ObjectModel m;
  m.materials = {Diffuse("grey case", 0.1, 0.3, 0.2), Diffuse("screen", 0.02, 0.1, 0.6)};
  AddBox(m.mesh, Eigen::Vector3d(-0.03, -0.0575, 0.0), Eigen::Vector3d(0.03, 0.0575, 0.011), 0);
  AddBox(m.mesh, Eigen::Vector3d(-0.026, -0.043, 0.011), Eigen::Vector3d(0.026, 0.043, 0.0112), 1);
  return m;
}

// A black foam cube, 100 mm (the real frame's returns depth on all of its pixels: IR albedo 0.3).
ObjectModel FoamCube() {
  return OneBox(Eigen::Vector3d(-0.05, -0.05, 0.0), Eigen::Vector3d(0.05, 0.05, 0.1),
                Diffuse("black foam", 0.04, 0.3, 0.02));
}

struct ProceduralKind {
  const char* name;
  ObjectModel (*make)();
};
// The one registration of a procedural kind.
constexpr ProceduralKind kProceduralKinds[] = {
    {"dark_mug", DarkMug},
    {"metal_can", MetalCan},
    {"black_box", BlackBox},
    {"keyboard", Keyboard},
    {"monitor", Monitor},
    {"power_strip", PowerStrip},
    {"mouse", Mouse},
    {"legal_pad", LegalPad},
    {"plastic_cup", PlasticCup},
    {"bowl", Bowl},
    {"phone", Phone},
    {"foam_cube", FoamCube},
    {"keyboard_palm_rest", KeyboardPalmRest},
    {"monitor_v_foot", MonitorVFoot},
    {"glossy_mouse", GlossyMouse},
};

ObjectModel MakeClutterKind(const std::string& kind, int id) {
  for (const ProceduralKind& k : kProceduralKinds) {
    if (kind != k.name) continue;
    ObjectModel m = k.make();
    m.id = id;
    m.name = "prop/" + kind;
    return Finish(std::move(m));
  }
  const std::vector<datasets::ObjectLibraryEntry>& library = datasets::ListLibraryObjects();
  if (std::none_of(library.begin(), library.end(),
                   [&](const datasets::ObjectLibraryEntry& e) { return e.name == kind; })) {
    std::string known;
    for (const std::string& k : ProceduralClutterKinds()) known += k + ", ";
    throw Error("clutter.kinds",
                "unknown kind \"" + kind + "\" (known: " + known + "or an opaque library object)");
  }
  ObjectModel library_model = datasets::MakeLibraryObject(kind);
  if (library_model.material_class != datasets::MaterialClass::kOpaque) {
    throw Error("clutter.kinds", "\"" + kind + "\" is not opaque (clutter is opaque)");
  }
  library_model.id = id;
  library_model.name = "prop/" + kind;
  return library_model;
}

}  // namespace

std::vector<std::string> ProceduralClutterKinds() {
  std::vector<std::string> names;
  for (const ProceduralKind& k : kProceduralKinds) names.emplace_back(k.name);
  return names;
}

std::vector<std::string> ClutterOptions::AllKinds() const {
  std::vector<std::string> all = kinds;
  for (const FixedProp& f : fixed)
    if (std::find(all.begin(), all.end(), f.kind) == all.end()) all.push_back(f.kind);
  return all;
}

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
    const std::vector<std::string> kinds = clutter.AllKinds();
    for (std::size_t k = 0; k < kinds.size(); ++k)
      models.push_back(MakeClutterKind(kinds[k], kFirstPropId + 1 + static_cast<int>(k)));
  }
  return models;
}

namespace {

// A placed fixed prop's footprint as a rectangle in its upright, unplaced frame (the x/y extent of
// its vertices there) and the pose that takes the table frame into that frame.
struct Rectangle {
  Eigen::Vector2d lo, hi;
  Rigid3d prop_from_world;
  // Whether a footprint circle keeps `gap` clear of the rectangle.
  bool ClearOf(const Eigen::Vector3d& circle, double gap) const {
    const Eigen::Vector3d c = prop_from_world * Eigen::Vector3d(circle.x(), circle.y(), 0.0);
    const Eigen::Vector2d nearest = c.head<2>().cwiseMax(lo).cwiseMin(hi);
    return (c.head<2>() - nearest).norm() >= circle.z() + gap;
  }
};

const datasets::ObjectModel& PropModel(const std::vector<datasets::ObjectModel>& prop_models,
                                       int obj_id) {
  const auto model = std::find_if(prop_models.begin(), prop_models.end(),
                                  [&](const datasets::ObjectModel& m) { return m.id == obj_id; });
  GB_CHECK(model != prop_models.end());
  return *model;
}

}  // namespace

std::vector<PlacedObject> PlaceClutter(const ClutterOptions& clutter,
                                       const std::vector<datasets::ObjectModel>& prop_models,
                                       const std::vector<Eigen::Vector3d>& taken,
                                       const Eigen::Vector2d& centre, const Table& table,
                                       const Wall& wall, std::uint64_t random_key) {
  std::vector<PlacedObject> placed;
  if (!clutter.enabled()) return placed;
  const std::vector<std::string> kinds = clutter.AllKinds();
  std::vector<Rectangle> rectangles;
  for (std::size_t k = 0; k < clutter.fixed.size(); ++k) {
    const FixedProp& fixed = clutter.fixed[k];
    const int kind =
        static_cast<int>(std::find(kinds.begin(), kinds.end(), fixed.kind) - kinds.begin());
    const int obj_id = kFirstPropId + 1 + kind;
    const datasets::ObjectModel& model = PropModel(prop_models, obj_id);
    // Upright, its own frame's origin (not its vertices' mean) over `at`.
    Rigid3d upright = StablePose(model, false);
    upright.translation.x() = upright.translation.y() = 0.0;
    const Rigid3d placed_from_upright(
        datasets::AxisAngle(Eigen::Vector3d::UnitZ(), fixed.yaw_deg * std::numbers::pi / 180),
        Eigen::Vector3d(fixed.at.x(), fixed.at.y(), fixed.height_m));
    const Rigid3d pose = placed_from_upright * upright;
    Rectangle r{Eigen::Vector2d::Constant(1e9), Eigen::Vector2d::Constant(-1e9),
                placed_from_upright.Inverse()};
    const bool origin_on_table = std::abs(fixed.at.x()) <= 0.5 * table.size.x() + 1e-9 &&
                                 std::abs(fixed.at.y()) <= 0.5 * table.size.y() + 1e-9;
    bool before_wall = true;
    for (const Eigen::Vector3d& v : model.mesh.vertices) {
      const Eigen::Vector3d own = upright * v;  // the rectangle's frame: upright, unplaced
      r.lo = r.lo.cwiseMin(own.head<2>());
      r.hi = r.hi.cwiseMax(own.head<2>());
      before_wall = before_wall && !(wall.enabled && (pose * v).y() > wall.distance - 0.001);
    }
    if (!origin_on_table || !before_wall) {
      throw Error("clutter.fixed[" + std::to_string(k) + "]",
                  "the " + fixed.kind + " at (" + std::to_string(fixed.at.x()) + ", " +
                      std::to_string(fixed.at.y()) + ") " +
                      (origin_on_table ? "reaches behind the wall (background.distance)"
                                       : "does not stand on the table (its origin must lie over "
                                         "the table; the rest may overhang its edges)"));
    }
    if (!std::all_of(taken.begin(), taken.end(),
                     [&](const Eigen::Vector3d& c) { return r.ClearOf(c, clutter.min_gap); }))
      continue;  // the layout yields to the objects
    placed.push_back({obj_id, pose});
    rectangles.push_back(r);
  }
  if (clutter.count_max == 0 || clutter.kinds.empty()) return placed;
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
      const datasets::ObjectModel& model = PropModel(prop_models, obj_id);
      Rigid3d pose = StablePose(model, false);
      const double yaw = random.Uniform(i + 1, 0.0, 2.0 * std::numbers::pi);
      const double r = random.Uniform(i + 2, clutter.radius[0], clutter.radius[1]);
      const double angle = random.Uniform(i + 3, 0.0, 2.0 * std::numbers::pi);
      const Rigid3d yawed(
          datasets::AxisAngle(Eigen::Vector3d::UnitZ(), yaw),
          Eigen::Vector3d(centre.x() + r * std::cos(angle), centre.y() + r * std::sin(angle), 0.0));
      pose = yawed * pose;
      const Footprint f = FootprintOf(model, pose);
      const bool on_table = std::abs(f.centre.x()) + f.radius <= 0.5 * table.size.x() &&
                            std::abs(f.centre.y()) + f.radius <= 0.5 * table.size.y();
      const bool before_wall = !wall.enabled || f.centre.y() + f.radius <= wall.distance - 0.005;
      const Eigen::Vector3d circle(f.centre.x(), f.centre.y(), f.radius);
      const bool clear = std::all_of(circles.begin(), circles.end(),
                                     [&](const Eigen::Vector3d& c) {
                                       return (f.centre - c.head<2>()).norm() >=
                                              f.radius + c.z() + clutter.min_gap;
                                     }) &&
                         std::all_of(rectangles.begin(), rectangles.end(), [&](const Rectangle& q) {
                           return q.ClearOf(circle, clutter.min_gap);
                         });
      if (!on_table || !before_wall || !clear) continue;
      placed.push_back({obj_id, pose});
      circles.push_back(circle);
      break;
    }
  }
  return placed;
}

}  // namespace glassbench::sim
