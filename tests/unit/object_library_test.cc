#include "glassbench/datasets/object_library.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numbers>
#include <random>
#include <set>
#include <string>
#include <unordered_map>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "glassbench/datasets/error.h"
#include "glassbench/datasets/mesh_ops.h"
#include "test_support.h"

namespace glassbench::datasets {
namespace {

constexpr double kSymmetryTolerance = 0.1e-3;  // metres

// Every library model, built once for the whole test program.
const std::vector<ObjectModel>& AllModels() {
  static const std::vector<ObjectModel> models = [] {
    std::vector<ObjectModel> list;
    for (const ObjectLibraryEntry& entry : ListLibraryObjects())
      list.push_back(MakeLibraryObject(entry.name));
    return list;
  }();
  return models;
}

const ObjectModel& Model(const std::string& name) {
  for (const ObjectModel& m : AllModels()) {
    if (m.name == name) return m;
  }
  ADD_FAILURE() << "no model " << name;
  return AllModels().front();
}

const std::set<std::string> kSolidModels = {"perfume_bottle", "perfume_box", "wooden_cube",
                                            "cereal_box",     "cup_noodle",  "milk_box_1",
                                            "milk_box_2",     "chrome_can"};
// papers/001's depth-less opaque objects.
const std::set<std::string> kDepthlessOpaqueModels = {"black_mug", "chrome_can",
                                                      "glossy_dark_bowl"};
const std::set<std::string> kTexturedModels = {"cereal_box", "cup_noodle", "milk_box_1",
                                               "milk_box_2"};

// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5).
Eigen::Vector3d ClosestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

// Exact point-to-mesh distance for points near the surface: triangles are binned into a grid by
// their bounding boxes grown by `reach`; a query looks at its own cell only, so any distance up to
// `reach` is exact and anything farther reads as infinity.
class NearSurfaceIndex {
 public:
  NearSurfaceIndex(const TriangleMesh& mesh, double reach) : mesh_(mesh), cell_(2e-3) {
    for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
      Eigen::Vector3d lo = mesh.vertices[mesh.faces[f][0]], hi = lo;
      for (int k = 1; k < 3; ++k) {
        lo = lo.cwiseMin(mesh.vertices[mesh.faces[f][k]]);
        hi = hi.cwiseMax(mesh.vertices[mesh.faces[f][k]]);
      }
      const auto l = Cell(lo - Eigen::Vector3d::Constant(reach));
      const auto h = Cell(hi + Eigen::Vector3d::Constant(reach));
      for (long x = l[0]; x <= h[0]; ++x)
        for (long y = l[1]; y <= h[1]; ++y)
          for (long z = l[2]; z <= h[2]; ++z) grid_[Key({x, y, z})].push_back(f);
    }
  }

  double Distance(const Eigen::Vector3d& p) const {
    const auto it = grid_.find(Key(Cell(p)));
    double best = std::numeric_limits<double>::infinity();
    if (it == grid_.end()) return best;
    for (int f : it->second) {
      const Eigen::Vector3i& t = mesh_.faces[f];
      const Eigen::Vector3d q = ClosestPointOnTriangle(p, mesh_.vertices[t[0]],
                                                       mesh_.vertices[t[1]], mesh_.vertices[t[2]]);
      best = std::min(best, (q - p).norm());
    }
    return best;
  }

 private:
  std::array<long, 3> Cell(const Eigen::Vector3d& p) const {
    return {static_cast<long>(std::floor(p.x() / cell_)),
            static_cast<long>(std::floor(p.y() / cell_)),
            static_cast<long>(std::floor(p.z() / cell_))};
  }
  static long Key(const std::array<long, 3>& c) {
    return ((c[0] + 4096) * 8192 + (c[1] + 4096)) * 8192 + c[2] + 4096;
  }

  const TriangleMesh& mesh_;
  double cell_;
  std::unordered_map<long, std::vector<int>> grid_;
};

// Distances along the ray origin + t * direction (t > 0) at which it crosses the mesh
// (Moller-Trumbore).
std::vector<double> RayHits(const TriangleMesh& mesh, const Eigen::Vector3d& origin,
                            const Eigen::Vector3d& direction) {
  std::vector<double> hits;
  for (const Eigen::Vector3i& t : mesh.faces) {
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    const Eigen::Vector3d e1 = mesh.vertices[t[1]] - a, e2 = mesh.vertices[t[2]] - a;
    const Eigen::Vector3d pv = direction.cross(e2);
    const double det = e1.dot(pv);
    if (std::abs(det) < 1e-18) continue;
    const Eigen::Vector3d tv = origin - a;
    const double u = tv.dot(pv) / det;
    if (u < 0 || u > 1) continue;
    const Eigen::Vector3d qv = tv.cross(e1);
    const double v = direction.dot(qv) / det;
    if (v < 0 || u + v > 1) continue;
    const double s = e2.dot(qv) / det;
    if (s > 0) hits.push_back(s);
  }
  std::sort(hits.begin(), hits.end());
  return hits;
}

// Ray parity: inside when a ray crosses the surface an odd number of times. The ray direction is
// slightly skewed so that it does not run through the vertices on the axis or along seams.
bool Inside(const TriangleMesh& mesh, const Eigen::Vector3d& p) {
  return RayHits(mesh, p, Eigen::Vector3d(0.0123, 0.0071, 1.0).normalized()).size() % 2 == 1;
}

// Vertices spread over the whole model (every k-th), about `count` of them.
std::vector<Eigen::Vector3d> SomeVertices(const TriangleMesh& mesh, int count) {
  std::vector<Eigen::Vector3d> out;
  const std::size_t step = std::max<std::size_t>(1, mesh.vertices.size() / count);
  for (std::size_t i = 0; i < mesh.vertices.size(); i += step) out.push_back(mesh.vertices[i]);
  return out;
}

double MaxDistanceToMesh(const NearSurfaceIndex& index, const std::vector<Eigen::Vector3d>& points,
                         const Rigid3d& transform) {
  double worst = 0.0;
  for (const Eigen::Vector3d& p : points) worst = std::max(worst, index.Distance(transform * p));
  return worst;
}

TEST(ObjectLibrary, ListsTheObjectsOfThePapersInOrder) {
  const std::vector<ObjectLibraryEntry>& list = ListLibraryObjects();
  ASSERT_EQ(list.size(), 31u);
  const std::vector<std::string> expected = {"bank",
                                             "bottle",
                                             "bucket",
                                             "glass",
                                             "wine_glass",
                                             "tall_glass",
                                             "small_cup",
                                             "middle_cup",
                                             "yellow_cup",
                                             "perfume_bottle",
                                             "perfume_ball",
                                             "perfume_box",
                                             "cup",
                                             "flower",
                                             "heart",
                                             "square",
                                             "stemless",
                                             "goblet",
                                             "beaker",
                                             "test_tube",
                                             "graduated_cylinder",
                                             "wooden_cube",
                                             "plastic_bottle",
                                             "labelled_bottle",
                                             "cereal_box",
                                             "cup_noodle",
                                             "milk_box_1",
                                             "milk_box_2",
                                             "black_mug",
                                             "chrome_can",
                                             "glossy_dark_bowl"};
  for (std::size_t i = 0; i < list.size(); ++i) {
    EXPECT_EQ(list[i].name, expected[i]);
    EXPECT_NE(list[i].description.find("mm"), std::string::npos) << list[i].name;
    EXPECT_EQ(list[i].paper.rfind("papers/00", 0), 0u) << list[i].name;
  }
  EXPECT_EQ(list[0].paper, "papers/000");
  EXPECT_EQ(list[12].paper, "papers/002");
  EXPECT_EQ(list[17].paper, "papers/001");
  EXPECT_EQ(list[21].paper, "papers/003");
  EXPECT_EQ(list[24].paper, "papers/004");
  EXPECT_EQ(list[28].paper, "papers/001");
}

TEST(ObjectLibrary, IdsAndFramesFollowTheList) {
  for (std::size_t i = 0; i < AllModels().size(); ++i) {
    const ObjectModel& m = AllModels()[i];
    EXPECT_EQ(m.id, static_cast<int>(i) + 1);
    EXPECT_EQ(m.name, ListLibraryObjects()[i].name);
    EXPECT_EQ(m.up_axis_in_obj, Eigen::Vector3d::UnitZ());
    EXPECT_EQ(m.base_point_in_obj, Eigen::Vector3d::Zero());
  }
}

TEST(ObjectLibrary, UnknownNameThrowsListingKnownNames) {
  GB_EXPECT_ERROR(MakeLibraryObject("nope"), "nope", "wine_glass", "milk_box_2", "known");
}

TEST(ObjectLibrary, EveryModelIsAClosedOrientedSolid) {
  for (const ObjectModel& m : AllModels()) {
    const MeshTopologyReport report = AnalyzeTopology(m.mesh);
    EXPECT_TRUE(report.watertight) << m.name << ": " << report.boundary_edges << " boundary, "
                                   << report.non_manifold_edges << " non-manifold edges";
    EXPECT_TRUE(report.consistently_oriented) << m.name;
    EXPECT_EQ(report.degenerate_faces, 0) << m.name;
    EXPECT_GT(report.volume, 0.0) << m.name;
    EXPECT_LT(m.mesh.faces.size(), 40000u) << m.name;
    EXPECT_TRUE(m.mesh.face_materials.empty() ||
                m.mesh.face_materials.size() == m.mesh.faces.size());
  }
}

TEST(ObjectLibrary, HollowModelsHaveACavity) {
  for (const ObjectModel& m : AllModels()) {
    const Aabb box = ComputeBounds(m.mesh.vertices);
    // Three quarters up the axis every vessel is open air (its cavity) and every solid is material.
    const Eigen::Vector3d probe(1.3e-4, 0.7e-4, 0.75 * box.max.z());
    if (kSolidModels.count(m.name)) {
      EXPECT_TRUE(Inside(m.mesh, probe)) << m.name;
    } else {
      EXPECT_FALSE(Inside(m.mesh, probe)) << m.name;
      // The glass itself is a small part of the volume its outer surface encloses.
      const MeshTopologyReport report = AnalyzeTopology(m.mesh);
      const double hull = box.size().x() * box.size().y() * box.size().z();
      EXPECT_LT(report.volume, 0.5 * hull) << m.name;
    }
  }
}

TEST(ObjectLibrary, MaterialClassesAsListed) {
  for (const ObjectModel& m : AllModels()) {
    MaterialClass expected = MaterialClass::kTransparent;
    if (m.name == "perfume_bottle" || m.name == "labelled_bottle")
      expected = MaterialClass::kPartlyTransparent;
    if (m.name == "wooden_cube" || kTexturedModels.count(m.name) ||
        kDepthlessOpaqueModels.count(m.name))
      expected = MaterialClass::kOpaque;
    EXPECT_EQ(m.material_class, expected) << m.name << " is " << ToString(m.material_class);
    EXPECT_EQ(ClassifyMaterials(m), m.material_class) << m.name;
    for (const Material& material : m.materials) {
      if (!material.IsTransparent()) continue;
      EXPECT_GE(material.ior_visible, 1.49) << m.name;
      EXPECT_LE(material.ior_visible, 1.58) << m.name;
      EXPECT_LT(material.ior_ir, material.ior_visible) << m.name;  // normal dispersion
    }
  }
  const Material& yellow = Model("yellow_cup").materials[0];
  EXPECT_GT(yellow.absorption_per_m.z(),
            10 * yellow.absorption_per_m.x());  // blue absorbed: looks yellow
}

TEST(ObjectLibrary, DiameterMatchesBruteForce) {
  for (const ObjectModel& m : AllModels()) {
    const std::vector<Eigen::Vector3d>& v = m.mesh.vertices;
    double best2 = 0.0;
    for (std::size_t i = 0; i < v.size(); ++i) {
      for (std::size_t j = i + 1; j < v.size(); ++j)
        best2 = std::max(best2, (v[i] - v[j]).squaredNorm());
    }
    EXPECT_NEAR(m.diameter, std::sqrt(best2), 1e-12) << m.name;
    EXPECT_GT(m.diameter, 0.05) << m.name;
    EXPECT_LT(m.diameter, 0.4) << m.name;
  }
}

TEST(ObjectLibrary, StandsOnItsBaseCentredOnTheAxis) {
  for (const ObjectModel& m : AllModels()) {
    const Aabb box = ComputeBounds(m.mesh.vertices);
    EXPECT_NEAR(box.min.z(), 0.0, 1e-12) << m.name;
    EXPECT_LT(std::abs(box.min.x() + box.max.x()), 1e-3) << m.name;
    EXPECT_LT(std::abs(box.min.y() + box.max.y()), 1e-3) << m.name;
  }
}

TEST(ObjectLibrary, SymmetriesAsListed) {
  const std::map<std::string, int> discrete = {
      {"square", 3}, {"flower", 5}, {"wooden_cube", 23}, {"perfume_box", 3}, {"perfume_bottle", 1}};
  for (const ObjectModel& m : AllModels()) {
    const bool revolved =
        !discrete.count(m.name) && !kTexturedModels.count(m.name) && m.name != "heart";
    EXPECT_EQ(m.symmetry.continuous.size(), revolved ? 1u : 0u) << m.name;
    const auto it = discrete.find(m.name);
    EXPECT_EQ(static_cast<int>(m.symmetry.discrete.size()), it == discrete.end() ? 0 : it->second)
        << m.name;
    for (const ContinuousSymmetry& c : m.symmetry.continuous) {
      EXPECT_EQ(c.axis, Eigen::Vector3d::UnitZ());
      EXPECT_EQ(c.offset, Eigen::Vector3d::Zero());
    }
    for (const Rigid3d& s : m.symmetry.discrete) EXPECT_TRUE(IsRotation(s.rotation)) << m.name;
  }
}

TEST(ObjectLibrary, ContinuousSymmetryMapsTheMeshOntoItself) {
  for (const ObjectModel& m : AllModels()) {
    if (m.symmetry.continuous.empty()) continue;
    const NearSurfaceIndex index(m.mesh, 2 * kSymmetryTolerance);
    const std::vector<Eigen::Vector3d> points = SomeVertices(m.mesh, 400);
    for (double angle : {0.3, 1.1, 2.5}) {
      const Rigid3d rotation(AxisAngle(Eigen::Vector3d::UnitZ(), angle), Eigen::Vector3d::Zero());
      EXPECT_LE(MaxDistanceToMesh(index, points, rotation), kSymmetryTolerance)
          << m.name << " at " << angle;
    }
  }
}

TEST(ObjectLibrary, DiscreteSymmetriesMapTheMeshOntoItself) {
  for (const ObjectModel& m : AllModels()) {
    if (m.symmetry.discrete.empty()) continue;
    const NearSurfaceIndex index(m.mesh, 2 * kSymmetryTolerance);
    const std::vector<Eigen::Vector3d> points = SomeVertices(m.mesh, 400);
    for (const Rigid3d& s : m.symmetry.discrete) {
      EXPECT_LE(MaxDistanceToMesh(index, points, s), kSymmetryTolerance) << m.name;
    }
  }
}

TEST(ObjectLibrary, AsymmetricShapesAreNotInvariant) {
  // The check above must be able to fail: the heart, the flower turned by half a petal and the
  // square turned by 45 degrees do not map onto themselves.
  const std::vector<std::pair<std::string, double>> cases = {{"heart", 0.5 * std::numbers::pi},
                                                             {"heart", std::numbers::pi},
                                                             {"flower", std::numbers::pi / 6},
                                                             {"square", std::numbers::pi / 4},
                                                             {"perfume_box", std::numbers::pi / 2}};
  for (const auto& [name, angle] : cases) {
    const ObjectModel& m = Model(name);
    const NearSurfaceIndex index(m.mesh, 2 * kSymmetryTolerance);
    const Rigid3d rotation(AxisAngle(Eigen::Vector3d::UnitZ(), angle), Eigen::Vector3d::Zero());
    EXPECT_GT(MaxDistanceToMesh(index, SomeVertices(m.mesh, 400), rotation), kSymmetryTolerance)
        << name << " at " << angle;
  }
}

TEST(ObjectLibrary, EvalPointsLieOnTheSurface) {
  for (const ObjectModel& m : AllModels()) {
    ASSERT_EQ(m.eval_points_in_obj.size(), 4096u) << m.name;
    const NearSurfaceIndex index(m.mesh, 1e-6);
    double worst = 0.0;
    for (const Eigen::Vector3d& p : m.eval_points_in_obj)
      worst = std::max(worst, index.Distance(p));
    EXPECT_LT(worst, 1e-9) << m.name;
  }
  EXPECT_EQ(MakeLibraryObject("glass").eval_points_in_obj, Model("glass").eval_points_in_obj);
}

TEST(ObjectLibrary, NormalsAreUnitAndOutward) {
  for (const ObjectModel& m : AllModels()) {
    ASSERT_EQ(m.mesh.normals.size(), m.mesh.vertices.size()) << m.name;
    int inward = 0;
    for (const Eigen::Vector3i& t : m.mesh.faces) {
      const Eigen::Vector3d face_normal = (m.mesh.vertices[t[1]] - m.mesh.vertices[t[0]])
                                              .cross(m.mesh.vertices[t[2]] - m.mesh.vertices[t[0]]);
      const Eigen::Vector3d mean =
          m.mesh.normals[t[0]] + m.mesh.normals[t[1]] + m.mesh.normals[t[2]];
      inward += mean.dot(face_normal) <= 0.0;
    }
    EXPECT_EQ(inward, 0) << m.name;
    for (const Eigen::Vector3d& n : m.mesh.normals) ASSERT_NEAR(n.norm(), 1.0, 1e-9) << m.name;
  }
}

TEST(ObjectLibrary, TexturedModelsHavePrintsAndUvs) {
  for (const ObjectModel& m : AllModels()) {
    const bool textured = std::any_of(m.materials.begin(), m.materials.end(),
                                      [](const Material& mat) { return !mat.texture.empty(); });
    EXPECT_EQ(textured, kTexturedModels.count(m.name) == 1) << m.name;
    if (!textured) continue;
    ASSERT_EQ(m.mesh.uvs.size(), m.mesh.vertices.size()) << m.name;
    for (const Eigen::Vector2f& uv : m.mesh.uvs) {
      ASSERT_TRUE(uv.x() >= 0.0f && uv.x() <= 1.0f && uv.y() >= 0.0f && uv.y() <= 1.0f) << m.name;
    }
    for (const Material& mat : m.materials) {
      if (mat.texture.empty()) continue;
      EXPECT_EQ(mat.texture.type(), CV_8UC3) << m.name;
      // Enough corners for a key-point matcher.
      cv::Mat gray;
      cv::cvtColor(mat.texture, gray, cv::COLOR_BGR2GRAY);
      std::vector<cv::Point2f> corners;
      cv::goodFeaturesToTrack(gray, corners, 1000, 0.01, 5);
      EXPECT_GT(corners.size(), 200u) << m.name;
    }
  }
}

TEST(ObjectLibrary, LabelledBottleHasLabelAndCapFaces) {
  const ObjectModel& m = Model("labelled_bottle");
  ASSERT_EQ(m.mesh.face_materials.size(), m.mesh.faces.size());
  std::map<int, int> count;
  for (std::int32_t f : m.mesh.face_materials) ++count[f];
  EXPECT_EQ(count.size(), 3u);
  EXPECT_TRUE(m.materials[0].IsTransparent());
  EXPECT_FALSE(m.materials[1].IsTransparent());
  EXPECT_FALSE(m.materials[2].IsTransparent());
}

// Prints the table of docs/objects.md. Run with
//   unit_tests --gtest_also_run_disabled_tests --gtest_filter=ObjectLibrary.DISABLED_PrintTable
TEST(ObjectLibrary, DISABLED_PrintTable) {
  std::printf(
      "| id | name | paper | class | height mm | max width mm | wall mm | symmetry | triangles | "
      "diameter mm |\n");
  std::printf("|---:|---|---|---|---:|---:|---:|---|---:|---:|\n");
  for (const ObjectModel& m : AllModels()) {
    const Aabb box = ComputeBounds(m.mesh.vertices);
    double width = 0.0;
    for (const Eigen::Vector3d& v : m.mesh.vertices)
      width = std::max(width, 2.0 * v.head<2>().norm());
    const bool round_section =
        !m.symmetry.continuous.empty() || m.name == "flower" || m.name == "heart";
    if (!round_section)
      width = std::max(box.size().x(), box.size().y());  // flat-sided: the longer side
    // Wall: horizontal rays from the axis at heights where the axis lies in the cavity; the one
    // with the widest cavity (first crossing farthest out) gives the wall thickness between its
    // first two crossings.
    std::string wall = "solid";
    if (!kSolidModels.count(m.name)) {
      double widest = -1.0, thickness = 0.0;
      for (int i = 0; i <= 12; ++i) {
        const Eigen::Vector3d origin(0.0, 0.0, (0.3 + 0.05 * i) * box.max.z());
        if (Inside(m.mesh, origin + Eigen::Vector3d(1.3e-4, 0.7e-4, 0))) continue;
        const std::vector<double> hits =
            RayHits(m.mesh, origin, Eigen::Vector3d(1.0, 1e-7, 1e-7).normalized());
        if (hits.size() >= 2 && hits[0] > widest) {
          widest = hits[0];
          thickness = hits[1] - hits[0];
        }
      }
      char text[32];
      std::snprintf(text, sizeof text, "%.1f", thickness * 1e3);
      wall = text;
    }
    std::string symmetry = "none";
    if (!m.symmetry.continuous.empty()) symmetry = "continuous (z)";
    if (!m.symmetry.discrete.empty())
      symmetry = std::to_string(m.symmetry.discrete.size() + 1) + " discrete";
    std::printf("| %d | %s | %s | %s | %.1f | %.1f | %s | %s | %zu | %.1f |\n", m.id,
                m.name.c_str(), ListLibraryObjects()[m.id - 1].paper.c_str(),
                std::string(ToString(m.material_class)).c_str(), box.max.z() * 1e3, width * 1e3,
                wall.c_str(), symmetry.c_str(), m.mesh.faces.size(), m.diameter * 1e3);
  }
}

}  // namespace
}  // namespace glassbench::datasets
