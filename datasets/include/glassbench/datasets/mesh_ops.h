#pragma once
// Geometry on meshes: the quantities an ObjectModel carries (diameter, surface samples) and the
// checks that prove a procedural model is a closed solid (watertight, consistently oriented,
// positive volume).

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "glassbench/datasets/mesh.h"
#include "glassbench/datasets/object_model.h"

namespace glassbench::datasets {

// Largest distance between two vertices, metres (BOP's diameter). Exact, and faster than the O(n^2)
// loop for the usual shapes (pairs that cannot beat the best so far are pruned).
double ComputeDiameter(const std::vector<Eigen::Vector3d>& points);

// `count` points uniformly distributed over the surface (area-weighted triangle choice, uniform
// barycentric sample), a pure function of (mesh, count, seed). A point cloud returns its own points
// (all of them when it has no more than `count`, else a seeded subset). `faces`, when given, gets
// each sample's face index (-1 for a point cloud's points).
std::vector<Eigen::Vector3d> SampleSurface(const TriangleMesh& mesh, int count, std::uint64_t seed,
                                           std::vector<int>* faces = nullptr);

// Triangles over `points` (points on or near the surface of `mesh`, such as SampleSurface's) that
// follow the mesh: each point is inserted into its nearest face (that face is split at the point's
// projection), then every vertex of the mesh is merged into the point nearest to it along the
// edges of the split mesh (a multi-source Dijkstra) and faces that collapse are dropped. The
// vertices of the result are `points`, unchanged and in their order (BOP's models_eval/ mesh, all
// of whose vertices are the point set M of the pose errors); the surface moves by at most about the
// spacing of the points at the mesh's vertices. Empty for a point cloud or no points.
// Deterministic; cost O(points * faces) for the point location.
std::vector<Eigen::Vector3i> MakeEvalFaces(const TriangleMesh& mesh,
                                           const std::vector<Eigen::Vector3d>& points);

struct MeshTopologyReport {
  bool watertight = false;             // every (welded) edge shared by exactly two faces
  bool consistently_oriented = false;  // each such edge is used once in each direction
  int boundary_edges = 0;              // edges used by one face
  int non_manifold_edges = 0;          // edges used by more than two faces
  int degenerate_faces = 0;            // faces with repeated (welded) vertices or zero area
  double volume = 0.0;  // signed volume from the divergence theorem, m^3 (> 0: outward normals)
  double area = 0.0;    // m^2
};

// Vertices closer than `weld_tolerance` metres are merged first (seams where uv or normals differ).
MeshTopologyReport AnalyzeTopology(const TriangleMesh& mesh, double weld_tolerance = 1e-7);

// Fills in what follows from the mesh: diameter, eval points (count, seed) and material_class;
// keeps everything else.
void FinalizeModel(ObjectModel& model, int eval_point_count = 4096, std::uint64_t seed = 0);

// The model's largest distance from its up axis (through base_point_in_obj along up_axis_in_obj)
// in each bin of `bin_m` metres of height above the base point: its vertices and points along its
// edges every half bin (a straight glass's outer wall has vertices at its ends only); -1 for a bin
// without surface. papers/001's r_m (the method's trained profiles and the report's true ones).
std::vector<double> ModelRadiusProfile(const ObjectModel& model, double bin_m);

// The largest |coordinate| of a model vertex, metres: models are table-top objects, and a vertex
// farther out (a unit slip, a corrupt file) would put the scene's bounds and the renderer's ray
// arithmetic out of range. Documented in docs/simulator.md (limits).
inline constexpr double kMaxModelCoordinateM = 1000.0;
// Throws Error(where, ...) naming the first vertex of `mesh` with a coordinate beyond
// kMaxModelCoordinateM (or not finite) and the limit.
void CheckVertexRange(const TriangleMesh& mesh, const std::string& where);

// Per-vertex normals as the area-weighted average of the adjacent face normals.
void ComputeVertexNormals(TriangleMesh& mesh);

// A closed sphere of `radius` about the origin: an octahedron subdivided `levels` times, vertices
// projected on the sphere (8 * 4^levels outward faces), with the radial unit normals. For tests and
// simple scenes with analytic answers.
TriangleMesh MakeGeodesicSphere(double radius, int levels);

// Axis-aligned bounds of the vertices.
struct Aabb {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
  Eigen::Vector3d size() const { return max - min; }
};
Aabb ComputeBounds(const std::vector<Eigen::Vector3d>& points);

}  // namespace glassbench::datasets
