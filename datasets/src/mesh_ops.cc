#include "glassbench/datasets/mesh_ops.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <numeric>
#include <queue>
#include <random>
#include <sstream>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "glassbench/datasets/error.h"
#include "glassbench/datasets/kd_tree.h"
#include "glassbench/datasets/random.h"

namespace glassbench::datasets {
namespace {

// A double in [0, 1) from the top 53 bits (ToUnit); std::uniform_real_distribution is not specified
// bit-exactly across standard libraries, and samples must not change with the toolchain.
double UnitDouble(std::mt19937_64& rng) { return ToUnit(rng()); }

// Points bucketed into the cells of a coarse grid, with the bounding box of each occupied cell. The
// diameter search compares whole cells first: a pair of cells whose boxes cannot be farther apart
// than the best pair found so far is skipped without looking at its points.
struct CellBuckets {
  std::vector<std::vector<int>> members;
  std::vector<Eigen::Vector3d> box_min;
  std::vector<Eigen::Vector3d> box_max;
};

CellBuckets BucketPoints(const std::vector<Eigen::Vector3d>& points) {
  const Aabb bounds = ComputeBounds(points);
  const Eigen::Vector3d extent = bounds.size();
  // About 16 points per occupied cell on a surface-like set; the cell count per axis scales with
  // the extent so that elongated sets get long thin grids rather than a few fat cells.
  const double target_cells = std::max(1.0, static_cast<double>(points.size()) / 16.0);
  const double longest = std::max(extent.maxCoeff(), std::numeric_limits<double>::min());
  const int per_axis_max = std::clamp(static_cast<int>(std::cbrt(target_cells) * 2.0), 1, 64);
  std::array<int, 3> dims{};
  for (int a = 0; a < 3; ++a) {
    dims[a] = std::clamp(static_cast<int>(std::ceil(per_axis_max * extent[a] / longest)), 1, 64);
  }
  std::unordered_map<std::int64_t, int> cell_of_key;
  CellBuckets buckets;
  for (int i = 0; i < static_cast<int>(points.size()); ++i) {
    std::array<std::int64_t, 3> c{};
    for (int a = 0; a < 3; ++a) {
      const double t = extent[a] > 0.0 ? (points[i][a] - bounds.min[a]) / extent[a] : 0.0;
      c[a] = std::clamp<std::int64_t>(static_cast<std::int64_t>(t * dims[a]), 0, dims[a] - 1);
    }
    const std::int64_t key = (c[0] * 64 + c[1]) * 64 + c[2];
    auto [it, inserted] = cell_of_key.emplace(key, static_cast<int>(buckets.members.size()));
    if (inserted) {
      buckets.members.emplace_back();
      buckets.box_min.push_back(points[i]);
      buckets.box_max.push_back(points[i]);
    }
    const int cell = it->second;
    buckets.members[cell].push_back(i);
    buckets.box_min[cell] = buckets.box_min[cell].cwiseMin(points[i]);
    buckets.box_max[cell] = buckets.box_max[cell].cwiseMax(points[i]);
  }
  return buckets;
}

// Upper bound on the squared distance between any point of box a and any point of box b. Computed
// with the same subtractions as the point distances, so rounding cannot make it smaller than any of
// them.
double MaxSquaredDistance(const Eigen::Vector3d& a_min, const Eigen::Vector3d& a_max,
                          const Eigen::Vector3d& b_min, const Eigen::Vector3d& b_max) {
  double sum = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double d = std::max(a_max[k] - b_min[k], b_max[k] - a_min[k]);
    sum += d * d;
  }
  return sum;
}

// Vertex welding with a hash grid of cell size `tolerance`: each vertex maps to the first earlier
// representative within `tolerance`, looked up in the 27 cells around it.
std::vector<int> WeldVertices(const std::vector<Eigen::Vector3d>& vertices, double tolerance) {
  struct KeyHash {
    std::size_t operator()(const std::array<std::int64_t, 3>& k) const {
      std::uint64_t h = Mix64(static_cast<std::uint64_t>(k[0]));
      h = Mix64(h ^ static_cast<std::uint64_t>(k[1]));
      return static_cast<std::size_t>(Mix64(h ^ static_cast<std::uint64_t>(k[2])));
    }
  };
  std::vector<int> representative(vertices.size());
  if (tolerance <= 0.0) {
    // Exact equality only.
    std::unordered_map<std::array<std::int64_t, 3>, int, KeyHash> exact;
    for (std::size_t i = 0; i < vertices.size(); ++i) {
      std::array<std::int64_t, 3> key{};
      for (int a = 0; a < 3; ++a) {
        const double c = vertices[i][a] == 0.0 ? 0.0 : vertices[i][a];  // -0 == +0
        std::memcpy(&key[a], &c, sizeof(double));
      }
      representative[i] = exact.emplace(key, static_cast<int>(i)).first->second;
    }
    return representative;
  }
  std::unordered_map<std::array<std::int64_t, 3>, std::vector<int>, KeyHash> grid;
  const double tolerance2 = tolerance * tolerance;
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const Eigen::Vector3d& v = vertices[i];
    std::array<std::int64_t, 3> cell{};
    for (int a = 0; a < 3; ++a) cell[a] = static_cast<std::int64_t>(std::floor(v[a] / tolerance));
    int found = -1;
    for (int dx = -1; dx <= 1 && found < 0; ++dx) {
      for (int dy = -1; dy <= 1 && found < 0; ++dy) {
        for (int dz = -1; dz <= 1 && found < 0; ++dz) {
          auto it = grid.find({cell[0] + dx, cell[1] + dy, cell[2] + dz});
          if (it == grid.end()) continue;
          for (int j : it->second) {
            if ((vertices[j] - v).squaredNorm() <= tolerance2) {
              found = j;
              break;
            }
          }
        }
      }
    }
    if (found < 0) {
      found = static_cast<int>(i);
      grid[cell].push_back(found);
    }
    representative[i] = found;
  }
  return representative;
}

}  // namespace

double ComputeDiameter(const std::vector<Eigen::Vector3d>& points) {
  const int n = static_cast<int>(points.size());
  if (n < 2) return 0.0;

  // A good lower bound first (repeated farthest-point sweeps, Hershberger-Suri style): it is the
  // diameter itself for most shapes, which lets the cell test below prune almost every pair.
  double best2 = 0.0;
  int from = 0;
  for (int sweep = 0; sweep < 4; ++sweep) {
    int farthest = from;
    double far2 = -1.0;
    for (int i = 0; i < n; ++i) {
      const double d2 = (points[i] - points[from]).squaredNorm();
      if (d2 > far2) {
        far2 = d2;
        farthest = i;
      }
    }
    best2 = std::max(best2, far2);
    from = farthest;
  }

  const CellBuckets buckets = BucketPoints(points);
  const int cells = static_cast<int>(buckets.members.size());
  for (int a = 0; a < cells; ++a) {
    for (int b = a; b < cells; ++b) {
      if (MaxSquaredDistance(buckets.box_min[a], buckets.box_max[a], buckets.box_min[b],
                             buckets.box_max[b]) <= best2) {
        continue;  // no pair of these two cells can beat the best pair
      }
      for (int i : buckets.members[a]) {
        for (int j : buckets.members[b]) {
          best2 = std::max(best2, (points[i] - points[j]).squaredNorm());
        }
      }
    }
  }
  return std::sqrt(best2);
}

std::vector<Eigen::Vector3d> SampleSurface(const TriangleMesh& mesh, int count, std::uint64_t seed,
                                           std::vector<int>* faces) {
  if (count < 0)
    throw Error("SampleSurface", "count must be >= 0 (got " + std::to_string(count) + ")");
  // Mix64 spreads a small user seed over all 64 bits, so that seeds 0, 1, 2 give unrelated streams.
  std::mt19937_64 rng(Mix64(seed));

  if (faces != nullptr) faces->clear();
  if (mesh.IsPointCloud()) {
    const int n = static_cast<int>(mesh.vertices.size());
    if (faces != nullptr) faces->assign(std::min(n, count), -1);
    if (n <= count) return mesh.vertices;
    // Partial Fisher-Yates shuffle picks `count` distinct indices; sorted so that the subset keeps
    // the cloud's order.
    std::vector<int> index(n);
    std::iota(index.begin(), index.end(), 0);
    for (int i = 0; i < count; ++i) {
      const int j = i + static_cast<int>(UnitDouble(rng) * (n - i));
      std::swap(index[i], index[std::min(j, n - 1)]);
    }
    index.resize(count);
    std::sort(index.begin(), index.end());
    std::vector<Eigen::Vector3d> subset;
    subset.reserve(count);
    for (int i : index) subset.push_back(mesh.vertices[i]);
    return subset;
  }

  std::vector<double> cumulative_area(mesh.faces.size());
  double total = 0.0;
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const Eigen::Vector3i& t = mesh.faces[f];
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    total += 0.5 * (mesh.vertices[t[1]] - a).cross(mesh.vertices[t[2]] - a).norm();
    cumulative_area[f] = total;
  }
  if (!(total > 0.0)) throw Error("SampleSurface", "the mesh has zero surface area");

  std::vector<Eigen::Vector3d> samples;
  samples.reserve(count);
  for (int i = 0; i < count; ++i) {
    const double pick = UnitDouble(rng) * total;
    const std::size_t f = std::min<std::size_t>(
        std::upper_bound(cumulative_area.begin(), cumulative_area.end(), pick) -
            cumulative_area.begin(),
        mesh.faces.size() - 1);
    const Eigen::Vector3i& t = mesh.faces[f];
    if (faces != nullptr) faces->push_back(static_cast<int>(f));
    // Uniform on the triangle (Osada et al. 2002, eq. 1): sqrt of the first variate undoes the
    // crowding towards vertex a.
    const double s = std::sqrt(UnitDouble(rng));
    const double r = UnitDouble(rng);
    samples.push_back((1.0 - s) * mesh.vertices[t[0]] + s * (1.0 - r) * mesh.vertices[t[1]] +
                      s * r * mesh.vertices[t[2]]);
  }
  return samples;
}

namespace {

// The point of triangle (a, b, c) closest to p as barycentric weights (Ericson, Real-Time Collision
// Detection, 5.1.5).
Eigen::Vector3d ClosestBarycentric(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                   const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return {1.0, 0.0, 0.0};
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return {0.0, 1.0, 0.0};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double v = d1 / (d1 - d3);
    return {1.0 - v, v, 0.0};
  }
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return {0.0, 0.0, 1.0};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double w = d2 / (d2 - d6);
    return {1.0 - w, 0.0, w};
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {0.0, 1.0 - w, w};
  }
  const double denom = va + vb + vc;
  if (!(denom > 0.0)) return {1.0, 0.0, 0.0};  // a degenerate triangle: its first corner
  const double v = vb / denom, w = vc / denom;
  return {1.0 - v - w, v, w};
}

Eigen::Vector3d FromBarycentric(const Eigen::Vector3d& bary, const Eigen::Vector3d& a,
                                const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  return bary[0] * a + bary[1] * b + bary[2] * c;
}

}  // namespace

std::vector<Eigen::Vector3i> MakeEvalFaces(const TriangleMesh& mesh,
                                           const std::vector<Eigen::Vector3d>& points) {
  if (mesh.faces.empty() || points.empty()) return {};
  const int nv = static_cast<int>(mesh.vertices.size());
  const int np = static_cast<int>(points.size());
  // Split-mesh vertices: the mesh's (0..nv-1), then the points (nv..nv+np-1), at their projections.
  std::vector<Eigen::Vector3d> position = mesh.vertices;
  position.resize(static_cast<std::size_t>(nv + np));

  // Nearest face of each point, the lowest-index one among equally near faces (what a scan of every
  // face keeping the first strict minimum picks). Faces are found through a k-d tree of proxies:
  // each face cut into n x n barycentric sub-triangles (n from its size against the median face's),
  // a proxy per sub-triangle at its centroid with its bounding radius. A face nearer to p than
  // `bound` (the exact distance to a face found first) has a sub-triangle within bound, so a proxy
  // within bound + (the largest proxy radius).
  const std::size_t nf = mesh.faces.size();
  std::vector<double> radius(nf);
  const auto corners = [&](std::size_t f) {
    const Eigen::Vector3i& t = mesh.faces[f];
    return std::array<Eigen::Vector3d, 3>{mesh.vertices[t[0]], mesh.vertices[t[1]],
                                          mesh.vertices[t[2]]};
  };
  const auto bounding_radius = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                  const Eigen::Vector3d& c, const Eigen::Vector3d& centre) {
    return std::max({(a - centre).norm(), (b - centre).norm(), (c - centre).norm()});
  };
  for (std::size_t f = 0; f < nf; ++f) {
    const auto [a, b, c] = corners(f);
    radius[f] = bounding_radius(a, b, c, (a + b + c) / 3.0);
  }
  std::vector<double> sorted_radius = radius;
  std::nth_element(sorted_radius.begin(), sorted_radius.begin() + nf / 2, sorted_radius.end());
  // Sub-triangles about the median face's size, coarser where that would make more than 4 proxies a
  // face on average (a mesh of a few large faces among many small ones).
  double typical = sorted_radius[nf / 2];
  const auto cuts = [&](std::size_t f) {
    return typical > 0.0 ? std::clamp(static_cast<int>(std::ceil(radius[f] / typical)), 1, 64) : 1;
  };
  for (;;) {
    std::size_t count = 0;
    for (std::size_t f = 0; f < nf; ++f) count += static_cast<std::size_t>(cuts(f) * cuts(f));
    if (count <= 4 * nf || !(typical > 0.0)) break;
    typical *= 1.5;
  }
  std::vector<Eigen::Vector3d> proxy;
  std::vector<std::uint32_t> proxy_face;
  double proxy_radius = 0.0;
  for (std::size_t f = 0; f < nf; ++f) {
    // Not a structured binding: clang 14 cannot capture one in a lambda.
    const std::array<Eigen::Vector3d, 3> abc = corners(f);
    const int n = cuts(f);
    const auto at = [&](double i, double j) {  // barycentric grid point (i, j) of n
      return abc[0] + (abc[1] - abc[0]) * (i / n) + (abc[2] - abc[0]) * (j / n);
    };
    for (int i = 0; i < n; ++i) {
      for (int j = 0; i + j < n; ++j) {
        // The upright sub-triangle (i, j) and, but for the last row, the inverted one beside it.
        for (int flip = 0; flip < (i + j + 1 < n ? 2 : 1); ++flip) {
          const Eigen::Vector3d p0 = flip ? at(i + 1, j + 1) : at(i, j);
          const Eigen::Vector3d p1 = at(i + 1, j), p2 = at(i, j + 1);
          const Eigen::Vector3d centre = (p0 + p1 + p2) / 3.0;
          proxy.push_back(centre);
          proxy_face.push_back(static_cast<std::uint32_t>(f));
          proxy_radius = std::max(proxy_radius, bounding_radius(p0, p1, p2, centre));
        }
      }
    }
  }
  PointsAdaptor<3> adaptor{&proxy};
  KdTree<3> tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  tree.buildIndex();
  const auto distance_to_face = [&](int i, std::size_t f) {
    const auto [a, b, c] = corners(f);
    return (FromBarycentric(ClosestBarycentric(points[i], a, b, c), a, b, c) - points[i]).norm();
  };
  std::vector<std::pair<std::uint32_t, double>> near;
  std::vector<int> seen(nf, -1);
  std::vector<std::vector<int>> points_of_face(nf);
  for (int i = 0; i < np; ++i) {
    std::uint32_t first = 0;
    double first_d2 = 0.0;
    tree.knnSearch(points[i].data(), 1, &first, &first_d2);
    double best = distance_to_face(i, proxy_face[first]);
    std::size_t best_face = proxy_face[first];
    seen[best_face] = i;
    // A margin over the reach: rounding must not drop a face a scan would have found.
    const double reach = (best + proxy_radius) * (1.0 + 1e-9) + 1e-12;
    near.clear();
    tree.radiusSearch(points[i].data(), reach * reach, near,
                      nanoflann::SearchParams(32, 0.0f, false));
    for (const auto& item : near) {
      const std::size_t f = proxy_face[item.first];
      if (seen[f] == i) continue;
      seen[f] = i;
      const double d = distance_to_face(i, f);
      if (d < best || (d == best && f < best_face)) {
        best = d;
        best_face = f;
      }
    }
    points_of_face[best_face].push_back(i);
  }

  // Insert the points face by face; a point on a corner of its sub-triangle takes that corner over.
  std::vector<int> label(static_cast<std::size_t>(nv + np), -1);  // the point a vertex merges into
  std::vector<double> dist(static_cast<std::size_t>(nv + np),
                           std::numeric_limits<double>::infinity());
  std::vector<Eigen::Vector3i> split;
  for (std::size_t f = 0; f < nf; ++f) {
    std::vector<Eigen::Vector3i> sub = {mesh.faces[f]};
    for (int i : points_of_face[f]) {
      const int vi = nv + i;
      std::size_t best_sub = 0;
      double best = std::numeric_limits<double>::infinity();
      Eigen::Vector3d best_bary = Eigen::Vector3d::UnitX();
      for (std::size_t s = 0; s < sub.size(); ++s) {
        const Eigen::Vector3d& a = position[sub[s][0]];
        const Eigen::Vector3d& b = position[sub[s][1]];
        const Eigen::Vector3d& c = position[sub[s][2]];
        const Eigen::Vector3d bary = ClosestBarycentric(points[i], a, b, c);
        const double d = (FromBarycentric(bary, a, b, c) - points[i]).norm();
        if (d < best) {
          best = d;
          best_sub = s;
          best_bary = bary;
        }
      }
      const Eigen::Vector3i t = sub[best_sub];
      position[vi] = FromBarycentric(best_bary, position[t[0]], position[t[1]], position[t[2]]);
      int corner = -1;
      for (int k = 0; k < 3; ++k) {
        if (best_bary[k] == 1.0 || (position[t[k]] - position[vi]).norm() == 0.0) corner = k;
      }
      if (corner >= 0) {
        const int v = t[corner];
        if (v < nv && label[v] < 0) {
          label[v] = i;
          dist[v] = 0.0;
        }
        continue;  // a point on a point already inserted stays a vertex without faces
      }
      sub[best_sub] = Eigen::Vector3i(t[0], t[1], vi);
      sub.emplace_back(t[1], t[2], vi);
      sub.emplace_back(t[2], t[0], vi);
    }
    split.insert(split.end(), sub.begin(), sub.end());
  }

  // Every mesh vertex merges into the point nearest along the split mesh's edges.
  std::vector<std::vector<int>> neighbours(static_cast<std::size_t>(nv + np));
  for (const Eigen::Vector3i& t : split) {
    for (int k = 0; k < 3; ++k) {
      neighbours[t[k]].push_back(t[(k + 1) % 3]);
      neighbours[t[(k + 1) % 3]].push_back(t[k]);
    }
  }
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  for (int v = 0; v < nv + np; ++v) {
    if (v >= nv) {
      label[v] = v - nv;
      dist[v] = 0.0;
    }
    if (label[v] >= 0) queue.emplace(0.0, v);
  }
  while (!queue.empty()) {
    const auto [d, v] = queue.top();
    queue.pop();
    if (d > dist[v]) continue;
    for (int w : neighbours[v]) {
      const double dw = d + (position[v] - position[w]).norm();
      // Ties go to the smaller point index, whatever the order of the queue.
      if (dw < dist[w] || (dw == dist[w] && label[v] < label[w] && w < nv)) {
        if (w >= nv) continue;  // points keep themselves
        dist[w] = dw;
        label[w] = label[v];
        queue.emplace(dw, w);
      }
    }
  }

  std::vector<Eigen::Vector3i> faces;
  faces.reserve(split.size());
  for (const Eigen::Vector3i& t : split) {
    const Eigen::Vector3i m(label[t[0]], label[t[1]], label[t[2]]);
    if (m[0] < 0 || m[1] < 0 || m[2] < 0) continue;  // a part of the mesh without points
    if (m[0] == m[1] || m[1] == m[2] || m[0] == m[2]) continue;
    faces.push_back(m);
  }
  return faces;
}

MeshTopologyReport AnalyzeTopology(const TriangleMesh& mesh, double weld_tolerance) {
  MeshTopologyReport report;
  const std::vector<int> weld = WeldVertices(mesh.vertices, weld_tolerance);

  // Per undirected edge (lo, hi): how often it is used as lo->hi and as hi->lo.
  std::unordered_map<std::uint64_t, std::pair<int, int>> edge_uses;
  edge_uses.reserve(mesh.faces.size() * 2);
  for (const Eigen::Vector3i& face : mesh.faces) {
    const Eigen::Vector3d& a = mesh.vertices[face[0]];
    const Eigen::Vector3d& b = mesh.vertices[face[1]];
    const Eigen::Vector3d& c = mesh.vertices[face[2]];
    const Eigen::Vector3d cross = (b - a).cross(c - a);
    report.area += 0.5 * cross.norm();
    report.volume += a.dot(b.cross(c)) / 6.0;

    const std::array<int, 3> w = {weld[face[0]], weld[face[1]], weld[face[2]]};
    const double longest2 =
        std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
    if (w[0] == w[1] || w[1] == w[2] || w[2] == w[0]) {
      ++report.degenerate_faces;
      continue;  // its edges would be loops or doubled; they say nothing about the surface
    }
    // Zero area relative to the triangle's size, so that small models are judged like large ones.
    if (cross.norm() <= 1e-12 * longest2) ++report.degenerate_faces;
    for (int k = 0; k < 3; ++k) {
      const int from = w[k];
      const int to = w[(k + 1) % 3];
      const auto lo = static_cast<std::uint64_t>(std::min(from, to));
      const auto hi = static_cast<std::uint64_t>(std::max(from, to));
      auto& uses = edge_uses[(lo << 32) | hi];
      (from < to ? uses.first : uses.second) += 1;
    }
  }

  bool oriented = true;
  for (const auto& [key, uses] : edge_uses) {
    const int total = uses.first + uses.second;
    if (total == 1) ++report.boundary_edges;
    if (total > 2) ++report.non_manifold_edges;
    if (uses.first > 1 || uses.second > 1) oriented = false;
  }
  const bool has_faces = !edge_uses.empty();
  report.watertight = has_faces && report.boundary_edges == 0 && report.non_manifold_edges == 0;
  report.consistently_oriented = has_faces && oriented;
  return report;
}

void CheckVertexRange(const TriangleMesh& mesh, const std::string& where) {
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3d& v = mesh.vertices[i];
    if (v.allFinite() && v.cwiseAbs().maxCoeff() <= kMaxModelCoordinateM) continue;
    std::ostringstream what;
    what << "vertex " << i << " at (" << v.x() << ", " << v.y() << ", " << v.z()
         << ") m lies beyond the limit of " << kMaxModelCoordinateM
         << " m from the model's origin (check the file's units and `scale`)";
    throw Error(where, what.str());
  }
}

void FinalizeModel(ObjectModel& model, int eval_point_count, std::uint64_t seed) {
  model.diameter = ComputeDiameter(model.mesh.vertices);
  model.eval_points_in_obj = SampleSurface(model.mesh, eval_point_count, seed);
  model.material_class = ClassifyMaterials(model);
}

void ComputeVertexNormals(TriangleMesh& mesh) {
  std::vector<Eigen::Vector3d> sum(mesh.vertices.size(), Eigen::Vector3d::Zero());
  for (const Eigen::Vector3i& face : mesh.faces) {
    const Eigen::Vector3d& a = mesh.vertices[face[0]];
    // The cross product's length is twice the area: the weighting comes for free.
    const Eigen::Vector3d n = (mesh.vertices[face[1]] - a).cross(mesh.vertices[face[2]] - a);
    for (int k = 0; k < 3; ++k) sum[face[k]] += n;
  }
  mesh.normals.resize(mesh.vertices.size());
  for (std::size_t i = 0; i < sum.size(); ++i) {
    const double length = sum[i].norm();
    // An unused or fully degenerate vertex gets +z rather than NaN.
    mesh.normals[i] = length > 0.0 ? Eigen::Vector3d(sum[i] / length) : Eigen::Vector3d::UnitZ();
  }
}

TriangleMesh MakeGeodesicSphere(double radius, int levels) {
  GB_CHECK(radius > 0.0 && levels >= 0 && levels <= 8);
  std::vector<Eigen::Vector3d> v = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                    {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
  std::vector<Eigen::Vector3i> f = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                                    {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;  // shared edge midpoints keep the mesh closed
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      return mid[key] = static_cast<int>(v.size()) - 1;
    };
    std::vector<Eigen::Vector3i> g;
    for (const Eigen::Vector3i& t : f) {
      const int ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]), ca = midpoint(t[2], t[0]);
      g.push_back({t[0], ab, ca});
      g.push_back({ab, t[1], bc});
      g.push_back({ca, bc, t[2]});
      g.push_back({ab, bc, ca});
    }
    f = std::move(g);
  }
  TriangleMesh mesh;
  for (const Eigen::Vector3d& p : v) {
    mesh.vertices.push_back(radius * p);
    mesh.normals.push_back(p);
  }
  mesh.faces = std::move(f);
  return mesh;
}

Aabb ComputeBounds(const std::vector<Eigen::Vector3d>& points) {
  Aabb box;
  if (points.empty()) return box;
  box.min = box.max = points.front();
  for (const Eigen::Vector3d& p : points) {
    box.min = box.min.cwiseMin(p);
    box.max = box.max.cwiseMax(p);
  }
  return box;
}

std::vector<double> ModelRadiusProfile(const ObjectModel& model, double bin_m) {
  const Eigen::Vector3d up = model.up_axis_in_obj.normalized();
  std::vector<double> radii;
  auto add = [&](const Eigen::Vector3d& v) {
    const Eigen::Vector3d rel = v - model.base_point_in_obj;
    const double h = rel.dot(up);
    if (h < 0.0) return;
    const auto bin = static_cast<std::size_t>(h / bin_m);
    if (bin >= radii.size()) radii.resize(bin + 1, -1.0);
    radii[bin] = std::max(radii[bin], (rel - h * up).norm());
  };
  for (const Eigen::Vector3d& v : model.mesh.vertices) add(v);
  for (const Eigen::Vector3i& f : model.mesh.faces) {
    for (int e = 0; e < 3; ++e) {
      const Eigen::Vector3d& a = model.mesh.vertices[static_cast<std::size_t>(f[e])];
      const Eigen::Vector3d& b = model.mesh.vertices[static_cast<std::size_t>(f[(e + 1) % 3])];
      const int steps = static_cast<int>(std::abs((b - a).dot(up)) / (0.5 * bin_m));
      for (int k = 1; k <= steps; ++k) add(a + (b - a) * (static_cast<double>(k) / (steps + 1)));
    }
  }
  return radii;
}

}  // namespace glassbench::datasets
