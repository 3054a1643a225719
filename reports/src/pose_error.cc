#include "glassbench/reports/pose_error.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <mutex>
#include <numbers>
#include <numeric>
#include <string>
#include <utility>

#include <Eigen/LU>

#include "glassbench/datasets/error.h"
#include "glassbench/datasets/kd_tree.h"

namespace glassbench::reports {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// ADD-S searches in the model frame only when R^ is orthonormal to this (max |R^T R - I| entry):
// the distances then agree with the toolkit's camera-frame ones to ~1e-12 relative.
constexpr double kOrthonormalTolerance = 1e-12;

// nanoflann reads the points through this adaptor; the points live in ErrorModel::Index, whose
// address never changes (it is heap-allocated), so the tree stays valid when the ErrorModel is
// moved.
using PointsAdaptor = datasets::PointsAdaptor<3>;
using KdTree = datasets::KdTree<3>;

// Points evaluated first by MSSD / MSPD (farthest-point samples): their maximum is a lower bound of
// the maximum over M, which orders the symmetries and skips most of them without changing the
// result.
constexpr int kNumProbes = 32;
// MSSD / MSPD check the early exit once per block (the loop inside a block has no branch).
constexpr int kBlock = 128;
// A grid cell whose candidate list would be longer than this answers through the k-d tree instead.
constexpr int kMaxCellCandidates = 96;
// How many of the points nearest a cell's centre are tried as dominators of the others.
constexpr std::size_t kNumDominators = 8;
// ADD-S of an estimate whose rotation R^ is not orthonormal (every rotation read from a file: ~8
// digits) measures |R^ (y - q)|, a distance whose ratio to |y - q| lies in [s_min, s_max], the
// singular values of R^. The grid's second set of lists (Index::skew_*) holds, per cell, every
// point that can be the nearest in such a distance for a q in the cell when s_max / s_min <=
// kSkewBuild; an estimate uses them when its bound on s_max / s_min is at most kSkewQuery, a hair
// below, so that a point left out is farther than the nearest by a relative 1e-6 at least (far
// beyond rounding: the minimum over the list is the minimum over M, bit for bit). LM-O's
// annotations (|R^T R - I|_F up to 0.016: a ratio bound of 1.016) stay inside.
constexpr double kSkewBuild = 1.025;
constexpr double kSkewQuery = kSkewBuild / (1.0 + 1e-6);
// A cell whose skew list would be longer than this answers through the k-d tree (the reference
// path) instead.
constexpr int kMaxSkewCandidates = 256;

// Squared distance in nanoflann's L2_Simple order ((dx^2 + dy^2) + dz^2), so both paths give the
// same bits.
inline double SquaredDistance(double qx, double qy, double qz, const Eigen::Vector3d& p) {
  const double dx = qx - p.x();
  const double dy = qy - p.y();
  const double dz = qz - p.z();
  return dx * dx + dy * dy + dz * dz;
}

// Interleaves the bits of three cell indices below 1024 (x lowest).
std::uint64_t MortonKey(int ix, int iy, int iz) {
  auto spread = [](std::uint64_t v) {
    std::uint64_t r = 0;
    for (int bit = 0; bit < 10; ++bit) r |= ((v >> bit) & 1u) << (3 * bit);
    return r;
  };
  return spread(static_cast<std::uint64_t>(ix)) | (spread(static_cast<std::uint64_t>(iy)) << 1) |
         (spread(static_cast<std::uint64_t>(iz)) << 2);
}

// The camera-frame squared distance |R^ y + t^ - p|^2 that ADD-S minimises over y when R^ is not
// orthonormal; one expression for both ways of finding the minimum, so they give the same bits.
inline double CameraSquared(const Rigid3d& est, const Eigen::Vector3d& y,
                            const Eigen::Vector3d& p) {
  return (est * y - p).squaredNorm();
}

}  // namespace

// The exact nearest-neighbour structure of M (METRICS.md: one k-d tree over M in the model frame,
// exact 1-NN) plus a uniform grid in front of it. ADD-S queries lie within a few millimetres of M
// for the estimates that matter, and a k-d tree query costs ~350 ns there (LIBRARIES.md), several
// times the budget. The grid stores, per cell C, every point that can be the nearest neighbour of
// some location in C: with U = min over y of the largest distance from y to C, a point z whose
// distance to C exceeds U is never the nearest neighbour of a q in C (y is closer), and neither is
// a z that one y beats everywhere in C (a linear test over the box). A query inside such a cell
// scans its list (~7 points on the benchmark's cylinder) and is exact; a query outside the grid, or
// in a cell far from M, asks the tree.
//
// A cell's lists are built when a query first lands in it (EnsureBuilt, before each scan): an
// evaluation touches the cells near the poses it scores, a small part of the grid, and building
// every cell was most of an evaluation's time (LM-O: ~0.1 s per model). A cell's lists are a pure
// function of the cell, so the values never depend on the order or the thread that built them.
struct ErrorModel::Index {
  std::vector<Eigen::Vector3d> points;  // M in grid-cell order (the tree and the grid index these)
  PointsAdaptor adaptor;
  std::unique_ptr<KdTree> tree;

  Eigen::Vector3d grid_origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d grid_size = Eigen::Vector3d::Zero();
  double cell = 1.0, inv_cell = 1.0;
  int nx = 0, ny = 0, nz = 0;
  // Per cell (x fastest) its lists, final once built[c] is set (release / acquire): `cells` the
  // candidates by value (one dependent load less per query), padded to an even count with a copy
  // of the last one (which changes no minimum) so that the scan runs two independent minima;
  // `skew_cells` the indices (into points) of every point that can be the nearest to a q in the
  // cell in a distance |A (y - q)| with s_max(A) / s_min(A) <= kSkewBuild (see kSkewBuild). An
  // empty list: ask the tree. The tables stay 8 bytes per cell (the queries' cache misses are on
  // them), the lists in arenas in the order they were built.
  struct CellRange {
    std::uint32_t begin = 0, count = 0;  // begin: an Arena index
  };
  std::vector<CellRange> cells, skew_cells;
  std::unique_ptr<std::atomic<std::uint8_t>[]> built;

  // Storage that never moves (a cell's lists are read while others are built): fixed chunks, a
  // list never straddles two; an index i is element i % kChunk of chunk i / kChunk.
  template <typename T>
  struct Arena {
    static constexpr std::uint32_t kChunkBits = 16, kChunk = 1u << kChunkBits;
    static constexpr std::size_t kMaxChunks = 4096;
    std::unique_ptr<std::unique_ptr<T[]>[]> chunks =
        std::make_unique<std::unique_ptr<T[]>[]>(kMaxChunks);
    std::size_t num_chunks = 0;
    std::uint32_t used = kChunk;  // in the last chunk
    // Room for n <= kChunk elements; false when the arena is full (the cell then asks the tree).
    bool Allocate(std::uint32_t n, std::uint32_t* index, T** first) {
      if (kChunk - used < n) {
        if (num_chunks == kMaxChunks) return false;
        chunks[num_chunks++] = std::make_unique<T[]>(kChunk);
        used = 0;
      }
      *index = static_cast<std::uint32_t>((num_chunks - 1) << kChunkBits) + used;
      *first = chunks[num_chunks - 1].get() + used;
      used += n;
      return true;
    }
    const T* At(std::uint32_t index) const {
      return chunks[index >> kChunkBits].get() + (index & (kChunk - 1));
    }
  };
  std::mutex build_mutex;
  Arena<Eigen::Vector3d> candidate_arena;
  Arena<std::uint32_t> skew_arena;
  std::vector<std::pair<std::uint32_t, double>> found;  // BuildCell's scratch
  std::vector<std::uint32_t> kept, undominated;
  double slack = 0.0, half = 0.0, half_diagonal = 0.0, far = 0.0, dominance_slack = 0.0;

  // M in probe-first order as separate coordinate arrays, for the MSSD / MSPD loops.
  std::vector<double> xs, ys, zs;
  int num_probes = 0;

  double TreeNearestSquared(const Eigen::Vector3d& q) const {
    std::uint32_t index = 0;
    double d2 = kInf;
    nanoflann::KNNResultSet<double, std::uint32_t> result(1);
    result.init(&index, &d2);
    tree->findNeighbors(result, q.data(), nanoflann::SearchParams());
    return d2;
  }

  static constexpr std::uint32_t kNoCell = 0xffffffffu;

  // The grid cell of q, or kNoCell outside the grid.
  std::uint32_t CellOf(const Eigen::Vector3d& q) const {
    const double fx = (q.x() - grid_origin.x()) * inv_cell;
    const double fy = (q.y() - grid_origin.y()) * inv_cell;
    const double fz = (q.z() - grid_origin.z()) * inv_cell;
    if (!(fx >= 0.0 && fy >= 0.0 && fz >= 0.0 && fx < nx && fy < ny && fz < nz)) return kNoCell;
    return (static_cast<std::uint32_t>(fz) * static_cast<std::uint32_t>(ny) +
            static_cast<std::uint32_t>(fy)) *
               static_cast<std::uint32_t>(nx) +
           static_cast<std::uint32_t>(fx);
  }

  // Squared distance from q to M; `c` is CellOf(q).
  double NearestSquaredIn(const Eigen::Vector3d& q, std::uint32_t c) const {
    if (c != kNoCell) {
      const std::uint32_t end = cells[c].count;
      if (end != 0) {
        double best0 = kInf, best1 = kInf;
        const Eigen::Vector3d* candidates = candidate_arena.At(cells[c].begin);
        for (std::uint32_t k = 0; k < end; k += 2) {
          const double d0 = SquaredDistance(q.x(), q.y(), q.z(), candidates[k]);
          const double d1 = SquaredDistance(q.x(), q.y(), q.z(), candidates[k + 1]);
          best0 = d0 < best0 ? d0 : best0;
          best1 = d1 < best1 ? d1 : best1;
        }
        return best0 < best1 ? best0 : best1;
      }
    }
    return TreeNearestSquared(q);
  }

  // Builds the lists of the cells among query_cells[0 .. n) that have none yet.
  void EnsureBuilt(const std::uint32_t* query_cells, std::size_t n) {
    std::size_t i = 0;
    while (i < n &&
           (query_cells[i] == kNoCell || built[query_cells[i]].load(std::memory_order_acquire)))
      ++i;
    if (i == n) return;
    const std::lock_guard<std::mutex> lock(build_mutex);
    for (; i < n; ++i) {
      const std::uint32_t c = query_cells[i];
      if (c == kNoCell || built[c].load(std::memory_order_relaxed)) continue;
      BuildCell(c);
      built[c].store(1, std::memory_order_release);
    }
  }

  // Issues the loads a later NearestSquaredIn(., c) needs (the cell table and the candidate lists
  // do not fit in L2; waiting for them was 60 % of ADD-S).
  void PrefetchCell(std::uint32_t c) const {
    if (c != kNoCell) __builtin_prefetch(&cells[c]);
  }
  void PrefetchCandidates(std::uint32_t c) const {
    if (c == kNoCell || cells[c].count == 0) return;
    const Eigen::Vector3d* first = candidate_arena.At(cells[c].begin);
    __builtin_prefetch(first);
    __builtin_prefetch(reinterpret_cast<const char*>(first) + 64);
    __builtin_prefetch(reinterpret_cast<const char*>(first) + 128);
  }

  // M in grid-cell order, the probes, and with `with_nearest` the tree and the empty lists
  // (ADD-S's).
  void Build(const std::vector<Eigen::Vector3d>& model_points, bool with_nearest);
  void BuildNearest();
  void BuildProbes();
  // Cell c's lists (under build_mutex).
  void BuildCell(std::uint32_t c);

  // Cell c's skew list from `found` (the points near it, nearest the centre first) and U.
  template <typename MinDistance>
  void BuildSkewList(std::uint32_t c, double u, const Eigen::Vector3d& centre,
                     const MinDistance& min_distance);
};

template <typename MinDistance>
void ErrorModel::Index::BuildSkewList(std::uint32_t c, double u, const Eigen::Vector3d& centre,
                                      const MinDistance& min_distance) {
  // With k = kSkewBuild: the nearest y* to q in |A (y - q)| has |y* - q| <= (s_max / s_min) |y0 -
  // q| <= k U (y0 the Euclidean nearest), so min_distance(y*) <= k U.
  kept.clear();
  const double bound = kSkewBuild * u * (1.0 + 1e-12) + slack;
  for (const auto& [index, unused] : found) {
    if (min_distance(points[index]) <= bound) kept.push_back(index);
  }
  // z is never the nearest when some y has |q - z| > k |q - y| for every q in the cell: then
  // |A (z - q)| >= s_min |z - q| > s_min k |q - y| >= |A (y - q)|. g(q) = |q - z|^2 - k^2 |q - y|^2
  // is concave (k > 1), so its minimum over the box is at a corner.
  const double k2 = kSkewBuild * kSkewBuild;
  const std::size_t num_dominators = std::min<std::size_t>(kNumDominators, kept.size());
  undominated.clear();
  for (std::size_t a = 0; a < kept.size(); ++a) {
    const Eigen::Vector3d& z = points[kept[a]];
    bool dominated = false;
    for (std::size_t b = 0; b < num_dominators && !dominated; ++b) {
      if (b == a) continue;
      const Eigen::Vector3d& y = points[kept[b]];
      dominated = true;
      for (int corner = 0; corner < 8 && dominated; ++corner) {
        const Eigen::Vector3d q =
            centre + half * Eigen::Vector3d(corner & 1 ? 1.0 : -1.0, corner & 2 ? 1.0 : -1.0,
                                            corner & 4 ? 1.0 : -1.0);
        dominated = (q - z).squaredNorm() - k2 * (q - y).squaredNorm() > dominance_slack;
      }
    }
    if (!dominated) undominated.push_back(kept[a]);
  }
  if (undominated.empty() || undominated.size() > static_cast<std::size_t>(kMaxSkewCandidates)) {
    return;
  }
  std::sort(undominated.begin(), undominated.end());
  std::uint32_t* skew = nullptr;
  const auto count = static_cast<std::uint32_t>(undominated.size());
  if (!skew_arena.Allocate(count, &skew_cells[c].begin, &skew)) return;
  std::copy(undominated.begin(), undominated.end(), skew);
  skew_cells[c].count = count;
}

void ErrorModel::Index::Build(const std::vector<Eigen::Vector3d>& model_points, bool with_nearest) {
  const std::size_t n = model_points.size();
  Eigen::Vector3d lo = model_points[0], hi = model_points[0];
  for (const Eigen::Vector3d& p : model_points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  // The grid covers M's box plus 5 % of its size on every side (the estimates that can match, MSSD
  // below 0.5 d, mostly lie much closer); about 8 cells per point, which leaves ~7 candidates per
  // query on a surface sample (measured on the benchmark's cylinder).
  const double extent = (hi - lo).maxCoeff();
  const double margin = std::max(0.05 * extent, 1e-6);
  grid_origin = lo - Eigen::Vector3d::Constant(margin);
  const Eigen::Vector3d size = (hi - lo) + Eigen::Vector3d::Constant(2.0 * margin);
  grid_size = size;
  const double target_cells = std::clamp(8.0 * static_cast<double>(n), 64.0, 1.6e7);
  cell = std::cbrt(size.prod() / target_cells);
  inv_cell = 1.0 / cell;
  auto cells_along = [&](double s) {
    return std::clamp(static_cast<int>(std::ceil(s * inv_cell)), 1, 512);
  };
  nx = cells_along(size.x());
  ny = cells_along(size.y());
  nz = cells_along(size.z());

  // Points in the Morton order of their cells: the queries of neighbouring model points then visit
  // neighbouring cells.
  auto morton_of = [&](const Eigen::Vector3d& p) {
    auto clamp_index = [](double f, int count) {
      return std::clamp(static_cast<int>(std::floor(f)), 0, count - 1);
    };
    const Eigen::Vector3d f = (p - grid_origin) * inv_cell;
    return MortonKey(clamp_index(f.x(), nx), clamp_index(f.y(), ny), clamp_index(f.z(), nz));
  };
  std::vector<std::pair<std::uint64_t, std::size_t>> keyed(n);
  for (std::size_t i = 0; i < n; ++i) keyed[i] = {morton_of(model_points[i]), i};
  std::sort(keyed.begin(), keyed.end());
  points.resize(n);
  for (std::size_t i = 0; i < n; ++i) points[i] = model_points[keyed[i].second];

  if (with_nearest) BuildNearest();
  BuildProbes();
}

void ErrorModel::Index::BuildNearest() {
  adaptor.points = &points;
  tree = std::make_unique<KdTree>(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  const std::size_t num_cells = static_cast<std::size_t>(nx) * ny * nz;
  cells.assign(num_cells, CellRange{});
  skew_cells.assign(num_cells, CellRange{});
  built = std::make_unique<std::atomic<std::uint8_t>[]>(num_cells);  // value-initialised: 0
  slack = 1e-9 * cell;  // covers rounding of the cell lookup
  half = 0.5 * cell + slack;
  half_diagonal = half * std::sqrt(3.0);
  // A cell farther than a few cells from M would list a large part of M: those answer through the
  // tree (queries there are rare: the estimate is far off).
  far = 3.0 * cell;
  // Rounding of the dominance test is ~1e-16 of |centre|^2; this keeps a point whenever in doubt.
  dominance_slack = 1e-9 * (cell * cell + (grid_size + grid_origin.cwiseAbs()).squaredNorm());
}

void ErrorModel::Index::BuildCell(std::uint32_t c) {
  const int ix = static_cast<int>(c % nx);
  const int iy = static_cast<int>((c / nx) % ny);
  const int iz = static_cast<int>(c / (static_cast<std::size_t>(nx) * ny));
  const Eigen::Vector3d centre = grid_origin + cell * Eigen::Vector3d(ix + 0.5, iy + 0.5, iz + 0.5);
  const Eigen::Vector3d box_lo = centre - Eigen::Vector3d::Constant(half);
  const Eigen::Vector3d box_hi = centre + Eigen::Vector3d::Constant(half);
  auto max_distance = [&](const Eigen::Vector3d& y) {
    return (y - box_lo).cwiseAbs().cwiseMax((y - box_hi).cwiseAbs()).norm();
  };
  auto min_distance = [&](const Eigen::Vector3d& y) {
    return (box_lo - y).cwiseMax(y - box_hi).cwiseMax(0.0).norm();
  };
  const double d0 = std::sqrt(TreeNearestSquared(centre));
  if (d0 > far) return;
  // Every possible nearest neighbour z has |z - centre| <= U + half_diagonal, U <= d0 +
  // half_diagonal.
  // The skew lists need every z with min_distance(z) <= kSkewBuild U, |z - centre| <=
  // kSkewBuild U + half_diagonal; the points added by the larger radius change neither U (its
  // minimiser lies within d0 + half_diagonal) nor the exact lists (their bound is U).
  const double radius = kSkewBuild * (d0 + half_diagonal) + half_diagonal + slack;
  tree->radiusSearch(centre.data(), radius * radius * (1.0 + 1e-12), found,
                     nanoflann::SearchParams(32, 0.0f, true));
  double u = kInf;
  for (const auto& [index, unused] : found) u = std::min(u, max_distance(points[index]));
  BuildSkewList(c, u, centre, min_distance);
  kept.clear();
  const double bound = u * (1.0 + 1e-12) + slack;
  for (const auto& [index, unused] : found) {
    if (min_distance(points[index]) <= bound) kept.push_back(index);
  }
  // z is never the nearest neighbour in C either when some y is closer than z everywhere in C:
  // |q - z|^2 - |q - y|^2 = 2 q.(y - z) + |z|^2 - |y|^2 is linear in q, so its minimum over the
  // box is 2 centre.(y - z) + |z|^2 - |y|^2 - cell * sum |y_i - z_i|. The points nearest the
  // centre (found is sorted by distance) are the likely dominators.
  const std::size_t num_dominators = std::min<std::size_t>(kNumDominators, kept.size());
  undominated.clear();
  for (std::size_t a = 0; a < kept.size(); ++a) {
    const Eigen::Vector3d& z = points[kept[a]];
    bool dominated = false;
    for (std::size_t b = 0; b < num_dominators && !dominated; ++b) {
      if (b == a) continue;
      const Eigen::Vector3d& y = points[kept[b]];
      const double f = 2.0 * centre.dot(y - z) + z.squaredNorm() - y.squaredNorm() -
                       2.0 * half * (y - z).cwiseAbs().sum();
      dominated = f > dominance_slack;
    }
    if (!dominated) undominated.push_back(kept[a]);
  }
  if (undominated.empty() || undominated.size() > static_cast<std::size_t>(kMaxCellCandidates)) {
    return;
  }
  std::sort(undominated.begin(), undominated.end());
  const auto count = static_cast<std::uint32_t>(undominated.size() + undominated.size() % 2);
  Eigen::Vector3d* candidates = nullptr;
  if (!candidate_arena.Allocate(count, &cells[c].begin, &candidates)) return;
  for (std::size_t k = 0; k < undominated.size(); ++k) candidates[k] = points[undominated[k]];
  if (count != undominated.size()) candidates[count - 1] = points[undominated.back()];
  cells[c].count = count;
}

void ErrorModel::Index::BuildProbes() {
  const std::size_t n = points.size();
  // Probe-first order for MSSD / MSPD: farthest-point samples spread over M, so their maximum is
  // close to the maximum over M.
  std::vector<std::size_t> order;
  order.reserve(n);
  std::vector<char> taken(n, 0);
  std::vector<double> gap(n, kInf);
  std::size_t next = 0;
  num_probes = static_cast<int>(std::min<std::size_t>(kNumProbes, n));
  for (int k = 0; k < num_probes; ++k) {
    order.push_back(next);
    taken[next] = 1;
    std::size_t farthest = 0;
    double farthest_gap = -1.0;
    for (std::size_t i = 0; i < n; ++i) {
      gap[i] = std::min(gap[i], (points[i] - points[next]).squaredNorm());
      if (!taken[i] && gap[i] > farthest_gap) {
        farthest_gap = gap[i];
        farthest = i;
      }
    }
    next = farthest;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!taken[i]) order.push_back(i);
  }
  xs.resize(n);
  ys.resize(n);
  zs.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    xs[i] = points[order[i]].x();
    ys[i] = points[order[i]].y();
    zs[i] = points[order[i]].z();
  }
}

ErrorModel::ErrorModel(const datasets::ObjectModel& model, const ErrorModelOptions& options)
    : obj_id_(model.id), diameter_(model.diameter) {
  if (!(options.symmetry_step > 0.0) || !std::isfinite(options.symmetry_step)) {
    throw Error("ErrorModelOptions.symmetry_step", "must be a positive angle in radians (got " +
                                                       std::to_string(options.symmetry_step) + ")");
  }
  // METRICS.md: M is the vertex set of the eval model; models without eval points use their mesh.
  points_ = model.eval_points_in_obj.empty() ? model.mesh.vertices : model.eval_points_in_obj;
  if (points_.empty()) {
    throw Error("object " + std::to_string(model.id) + " (" + model.name + ")",
                "the model has no eval points and no vertices to compute pose errors on");
  }
  for (const Eigen::Vector3d& p : points_) {
    if (!p.allFinite()) {
      throw Error("object " + std::to_string(model.id) + " (" + model.name + ")",
                  "a model point is not finite");
    }
  }
  symmetries_ = datasets::SymmetryTransforms(model.symmetry, options.symmetry_step);
  GB_CHECK(!symmetries_.empty());
  if (model.up_axis_in_obj.norm() > 0.0) up_axis_ = model.up_axis_in_obj.normalized();
  index_ = std::make_unique<Index>();
  index_->Build(points_, options.nearest_neighbours);
}

ErrorModel::~ErrorModel() = default;
ErrorModel::ErrorModel(ErrorModel&&) noexcept = default;
ErrorModel& ErrorModel::operator=(ErrorModel&&) noexcept = default;

double ErrorModel::NearestDistance(const Eigen::Vector3d& p_in_obj) const {
  RequireNearest();
  const std::uint32_t c = index_->CellOf(p_in_obj);
  index_->EnsureBuilt(&c, 1);
  return std::sqrt(index_->NearestSquaredIn(p_in_obj, c));
}

double Add(const ErrorModel& model, const Rigid3d& est, const Rigid3d& gt) {
  // (R^ x + t^) - (R- x + t-) = (R^ - R-) x + (t^ - t-): one matrix per pair.
  const Eigen::Matrix3d a = est.rotation - gt.rotation;
  const Eigen::Vector3d b = est.translation - gt.translation;
  double sum = 0.0;
  for (const Eigen::Vector3d& x : model.points()) sum += (a * x + b).norm();
  return sum / static_cast<double>(model.points().size());
}

namespace {

// max |R^T R - I| entry and |R^T R - I|_F of an estimate's rotation.
struct Orthonormality {
  double max_entry = 0.0, frobenius = 0.0;
};
Orthonormality MeasureOrthonormality(const Eigen::Matrix3d& r) {
  const Eigen::Matrix3d e = r.transpose() * r - Eigen::Matrix3d::Identity();
  return {e.cwiseAbs().maxCoeff(), e.norm()};
}

}  // namespace

// ADD-S when R^ is orthonormal: the model-frame grid (exact while R^ preserves lengths).
double ErrorModel::AddSOrthonormal(const Rigid3d& est, const Rigid3d& gt) const {
  Index& index = *index_;
  const Eigen::Matrix3d& r = est.rotation;
  // METRICS.md: for each x, the nearest y of the estimate to R- x + t-, found in the model frame
  // at R^T ((R- x + t-) - t^) = (R^T R-) x + R^T (t- - t^). Exact while R^ preserves lengths.
  const Eigen::Matrix3d a = r.transpose() * gt.rotation;
  const Eigen::Vector3d b = r.transpose() * (gt.translation - est.translation);
  // Queries and cells first, then the scan with the cell table read kFar queries ahead and the
  // candidates kNear ahead (memory latency, not arithmetic, bounds this loop).
  constexpr std::size_t kFar = 32, kNear = 12;
  const std::size_t n = index.points.size();
  std::vector<Eigen::Vector3d> queries(n);
  std::vector<std::uint32_t> cells(n + kFar, Index::kNoCell);
  for (std::size_t i = 0; i < n; ++i) {
    queries[i] = a * index.points[i] + b;
    cells[i] = index.CellOf(queries[i]);
  }
  index.EnsureBuilt(cells.data(), n);
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    index.PrefetchCell(cells[i + kFar]);
    index.PrefetchCandidates(cells[i + kNear]);
    sum += std::sqrt(index.NearestSquaredIn(queries[i], cells[i]));
  }
  return sum / static_cast<double>(n);
}

// The squared camera-frame distance from p = R- x + t- to the nearest R^ y + t^ by the k-d tree
// (the reference path of a rotation that is not orthonormal). A rotation that is not orthonormal
// (files carry ~8 digits; LM-O's annotations are off by up to 1 %) does not preserve lengths, so
// the toolkit's camera-frame distances differ from model-frame ones. Still exact: with q = R^-1 (p
// - t^), |R^ y + t^ - p| = |R^ (y - q)| >= s_min |y - q|, so every y closer in the camera frame
// than the model-frame nearest neighbour y0 lies within |R^ y0 + t^ - p| / s_min of q.
double ErrorModel::SkewNearestSquaredByTree(
    const Rigid3d& est, const Eigen::Vector3d& p, const Eigen::Matrix3d& r_inverse, double s_min,
    std::vector<std::pair<std::uint32_t, double>>* found) const {
  const Index& index = *index_;
  double best2 = kInf;
  if (s_min > 1e-6 && r_inverse.allFinite()) {
    const Eigen::Vector3d q = r_inverse * (p - est.translation);
    std::uint32_t nearest = 0;
    double unused = 0.0;
    index.tree->knnSearch(q.data(), 1, &nearest, &unused);
    best2 = CameraSquared(est, index.points[nearest], p);
    const double radius = std::sqrt(best2) / s_min * (1.0 + 1e-9) + 1e-12;
    index.tree->radiusSearch(q.data(), radius * radius, *found,
                             nanoflann::SearchParams(32, 0.0f, false));
    for (const auto& [i, unused_d2] : *found)
      best2 = std::min(best2, CameraSquared(est, index.points[i], p));
  } else {  // degenerate: brute force
    for (const Eigen::Vector3d& y : index.points) best2 = std::min(best2, CameraSquared(est, y, p));
  }
  return best2;
}

void ErrorModel::RequireNearest() const {
  GB_CHECK_MSG(index_->tree != nullptr,
               "ADD-S of an ErrorModel built without ErrorModelOptions::nearest_neighbours");
}

double AddSReference(const ErrorModel& model, const Rigid3d& est, const Rigid3d& gt) {
  model.RequireNearest();
  const Eigen::Matrix3d& r = est.rotation;
  if (MeasureOrthonormality(r).max_entry <= kOrthonormalTolerance)
    return model.AddSOrthonormal(est, gt);
  // s_min^2 = min eigenvalue of R^T R = I + E is at least 1 - |E|_F (Weyl).
  const double s_min =
      std::sqrt(std::max(0.0, 1.0 - (r.transpose() * r - Eigen::Matrix3d::Identity()).norm()));
  const Eigen::Matrix3d r_inverse = r.inverse();
  std::vector<std::pair<std::uint32_t, double>> found;
  double sum = 0.0;
  for (const Eigen::Vector3d& x : model.index_->points) {
    sum += std::sqrt(model.SkewNearestSquaredByTree(est, gt * x, r_inverse, s_min, &found));
  }
  return sum / static_cast<double>(model.index_->points.size());
}

double AddS(const ErrorModel& model, const Rigid3d& est, const Rigid3d& gt) {
  model.RequireNearest();
  ErrorModel::Index& index = *model.index_;
  const Eigen::Matrix3d& r = est.rotation;
  const Orthonormality o = MeasureOrthonormality(r);
  if (o.max_entry <= kOrthonormalTolerance) return model.AddSOrthonormal(est, gt);
  const double s_min =
      std::sqrt(std::max(0.0, 1.0 - (r.transpose() * r - Eigen::Matrix3d::Identity()).norm()));
  const Eigen::Matrix3d r_inverse = r.inverse();
  // s_max^2 <= 1 + |E|_F, s_min^2 >= 1 - |E|_F (Weyl): the skew lists apply when the ratio of the
  // bounds is at most kSkewQuery.
  const bool skew_lists = o.frobenius < 0.5 && r_inverse.allFinite() &&
                          (1.0 + o.frobenius) <= kSkewQuery * kSkewQuery * (1.0 - o.frobenius);
  if (!skew_lists) return AddSReference(model, est, gt);
  // The estimate's points R^ y + t^ once (the same expression CameraSquared evaluates, so the
  // same bits); then per x: p = R- x + t-, its cell at q = R^-1 (p - t^), and the minimum over the
  // cell's skew list. The cells first, so that the lists can be read ahead.
  const std::size_t n = index.points.size();
  std::vector<Eigen::Vector3d> est_points(n), ps(n);
  constexpr std::size_t kAhead = 8;
  std::vector<std::uint32_t> cells(n + kAhead, ErrorModel::Index::kNoCell);
  for (std::size_t i = 0; i < n; ++i) {
    est_points[i] = est * index.points[i];
    ps[i] = gt * index.points[i];
    cells[i] = index.CellOf(r_inverse * (ps[i] - est.translation));
  }
  index.EnsureBuilt(cells.data(), n);
  std::vector<std::pair<std::uint32_t, double>> found;
  const ErrorModel::Index::CellRange* skew_cells = index.skew_cells.data();
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (cells[i + kAhead] != ErrorModel::Index::kNoCell && skew_cells[cells[i + kAhead]].count)
      __builtin_prefetch(index.skew_arena.At(skew_cells[cells[i + kAhead]].begin));
    const Eigen::Vector3d& p = ps[i];
    const std::uint32_t c = cells[i];
    double best2 = kInf;
    if (c != ErrorModel::Index::kNoCell && skew_cells[c].count != 0) {
      const std::uint32_t* skew = index.skew_arena.At(skew_cells[c].begin);
      for (std::uint32_t k = 0; k < skew_cells[c].count; ++k)
        best2 = std::min(best2, (est_points[skew[k]] - p).squaredNorm());
    } else {
      best2 = model.SkewNearestSquaredByTree(est, p, r_inverse, s_min, &found);
    }
    sum += std::sqrt(best2);
  }
  return sum / static_cast<double>(n);
}

namespace {

// min over s of max over x of f(s, x), with f the squared distance of a symmetry's pair of points.
// The probes give a lower bound per symmetry; symmetries are visited by increasing bound and a
// visit stops as soon as its running maximum reaches the best maximum so far. Both shortcuts only
// skip work whose result cannot be the minimum, so the value equals the plain double loop exactly
// (max and min do not round).
template <typename SquaredError>
double MinMaxOverSymmetries(std::size_t num_symmetries, std::size_t num_points, int num_probes,
                            const SquaredError& squared_error) {
  std::vector<double> bounds(num_symmetries);
  std::vector<std::uint32_t> order(num_symmetries);
  for (std::size_t s = 0; s < num_symmetries; ++s) {
    double m = 0.0;
    for (int j = 0; j < num_probes; ++j)
      m = std::max(m, squared_error(s, static_cast<std::size_t>(j)));
    bounds[s] = m;
    order[s] = static_cast<std::uint32_t>(s);
  }
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return bounds[a] < bounds[b] || (bounds[a] == bounds[b] && a < b);
  });
  double best = kInf;
  for (const std::uint32_t s : order) {
    const double bound = bounds[s];
    if (!(bound < best)) break;
    double running = bound;
    for (std::size_t begin = static_cast<std::size_t>(num_probes); begin < num_points;
         begin += kBlock) {
      const std::size_t end = std::min(num_points, begin + kBlock);
      double block = 0.0;
      for (std::size_t j = begin; j < end; ++j) {
        const double e = squared_error(s, j);
        block = e > block ? e : block;
      }
      running = std::max(running, block);
      if (!(running < best)) break;
    }
    if (running < best) best = running;
  }
  return best;
}

struct Affine {
  Eigen::Matrix3d m;
  Eigen::Vector3d v;
};

}  // namespace

double Mssd(const ErrorModel& model, const Rigid3d& est, const Rigid3d& gt) {
  // |(R^ x + t^) - (R- (Rs x + ts) + t-)| = |(R^ - R- Rs) x + (t^ - R- ts - t-)|: one matrix and
  // vector per symmetry, then a tight loop over M.
  const std::vector<Rigid3d>& symmetries = model.symmetries();
  std::vector<Affine> maps(symmetries.size());
  for (std::size_t s = 0; s < symmetries.size(); ++s) {
    maps[s].m = est.rotation - gt.rotation * symmetries[s].rotation;
    maps[s].v = est.translation - gt.rotation * symmetries[s].translation - gt.translation;
  }
  const ErrorModel::Index& index = *model.index_;
  const double* xs = index.xs.data();
  const double* ys = index.ys.data();
  const double* zs = index.zs.data();
  auto squared_error = [&](std::size_t s, std::size_t j) {
    const Eigen::Matrix3d& m = maps[s].m;
    const Eigen::Vector3d& v = maps[s].v;
    const double dx = m(0, 0) * xs[j] + m(0, 1) * ys[j] + m(0, 2) * zs[j] + v.x();
    const double dy = m(1, 0) * xs[j] + m(1, 1) * ys[j] + m(1, 2) * zs[j] + v.y();
    const double dz = m(2, 0) * xs[j] + m(2, 1) * ys[j] + m(2, 2) * zs[j] + v.z();
    return dx * dx + dy * dy + dz * dz;
  };
  return std::sqrt(
      MinMaxOverSymmetries(symmetries.size(), index.xs.size(), index.num_probes, squared_error));
}

double Mspd(const ErrorModel& model, const CameraIntrinsics& k, const Rigid3d& est,
            const Rigid3d& gt) {
  const ErrorModel::Index& index = *model.index_;
  const std::size_t n = index.xs.size();
  const double* xs = index.xs.data();
  const double* ys = index.ys.data();
  const double* zs = index.zs.data();
  // The estimate's projections do not depend on the symmetry: once per pair.
  std::vector<double> us(n), vs(n);
  {
    const Eigen::Matrix3d& r = est.rotation;
    const Eigen::Vector3d& t = est.translation;
    for (std::size_t j = 0; j < n; ++j) {
      const double px = r(0, 0) * xs[j] + r(0, 1) * ys[j] + r(0, 2) * zs[j] + t.x();
      const double py = r(1, 0) * xs[j] + r(1, 1) * ys[j] + r(1, 2) * zs[j] + t.y();
      const double pz = r(2, 0) * xs[j] + r(2, 1) * ys[j] + r(2, 2) * zs[j] + t.z();
      us[j] = k.fx * px / pz + k.cx;
      vs[j] = k.fy * py / pz + k.cy;
    }
  }
  // R- (Rs x + ts) + t- = (R- Rs) x + (R- ts + t-).
  const std::vector<Rigid3d>& symmetries = model.symmetries();
  std::vector<Affine> maps(symmetries.size());
  for (std::size_t s = 0; s < symmetries.size(); ++s) {
    maps[s].m = gt.rotation * symmetries[s].rotation;
    maps[s].v = gt.rotation * symmetries[s].translation + gt.translation;
  }
  auto squared_error = [&](std::size_t s, std::size_t j) {
    const Eigen::Matrix3d& m = maps[s].m;
    const Eigen::Vector3d& v = maps[s].v;
    const double px = m(0, 0) * xs[j] + m(0, 1) * ys[j] + m(0, 2) * zs[j] + v.x();
    const double py = m(1, 0) * xs[j] + m(1, 1) * ys[j] + m(1, 2) * zs[j] + v.y();
    const double pz = m(2, 0) * xs[j] + m(2, 1) * ys[j] + m(2, 2) * zs[j] + v.z();
    const double du = (k.fx * px / pz + k.cx) - us[j];
    const double dv = (k.fy * py / pz + k.cy) - vs[j];
    return du * du + dv * dv;
  };
  return std::sqrt(MinMaxOverSymmetries(symmetries.size(), n, index.num_probes, squared_error));
}

double RotationErrorDeg(const Rigid3d& est, const Rigid3d& gt) {
  // The toolkit's re uses inv(R-), not R-^T: real annotations are not exactly orthonormal (LM-O's
  // |det R - 1| reaches 0.014), and the numbers must agree there too.
  const double cos_angle = 0.5 * ((est.rotation * gt.rotation.inverse()).trace() - 1.0);
  return std::acos(std::clamp(cos_angle, -1.0, 1.0)) * 180.0 / std::numbers::pi;
}

double TranslationError(const Rigid3d& est, const Rigid3d& gt) {
  return (gt.translation - est.translation).norm();
}

double UpAxisAngleDeg(const Eigen::Vector3d& up_axis_in_obj, const Rigid3d& est,
                      const Rigid3d& gt) {
  // atan2 of |a x b| and a . b is accurate at small angles, where acos of the dot product is not.
  const Eigen::Vector3d a = est.rotation * up_axis_in_obj;
  const Eigen::Vector3d b = gt.rotation * up_axis_in_obj;
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / std::numbers::pi;
}

ErrorMetrics ErrorMetricsFromList(std::string_view list) {
  ErrorMetrics m{false, false, false, false, false, false};
  bool any = false;
  std::size_t begin = 0;
  while (begin <= list.size()) {
    const std::size_t end = std::min(list.find(',', begin), list.size());
    const std::string_view name = list.substr(begin, end - begin);
    any = true;
    if (name == "all") {
      m = ErrorMetrics{};
    } else if (name == "bop19") {
      m.mssd = m.mspd = m.vsd = true;
    } else if (name == "add") {
      m.add = true;
    } else if (name == "adds") {
      m.adds = true;
    } else if (name == "adds_rotation") {
      m.adds_rotation = true;
    } else if (name == "mssd") {
      m.mssd = true;
    } else if (name == "mspd") {
      m.mspd = true;
    } else if (name == "vsd") {
      m.vsd = true;
    } else {
      throw Error("metrics",
                  "expected all, bop19 or a comma-separated list of add, adds, "
                  "adds_rotation, mssd, mspd, vsd (got '" +
                      std::string(name) + "' in '" + std::string(list) + "')");
    }
    begin = end + 1;
  }
  if (!any) throw Error("metrics", "give at least one metric (or all)");
  return m;
}

std::string ErrorMetricsList(const ErrorMetrics& m) {
  std::string out;
  const auto add = [&](bool on, const char* name) {
    if (!on) return;
    if (!out.empty()) out += ',';
    out += name;
  };
  add(m.add, "add");
  add(m.adds, "adds");
  add(m.adds_rotation, "adds_rotation");
  add(m.mssd, "mssd");
  add(m.mspd, "mspd");
  add(m.vsd, "vsd");
  return out;
}

PoseErrors ComputePoseErrors(const ErrorModel& model, const CameraIntrinsics& k, const Rigid3d& est,
                             const Rigid3d& gt, bool prefilter) {
  PoseErrorOptions options;
  options.prefilter = prefilter;
  return ComputePoseErrors(model, k, est, gt, options);
}

PoseErrors ComputePoseErrors(const ErrorModel& model, const CameraIntrinsics& k, const Rigid3d& est,
                             const Rigid3d& gt, const PoseErrorOptions& options) {
  constexpr double kNotComputed = std::numeric_limits<double>::quiet_NaN();
  const ErrorMetrics& m = options.metrics;
  const auto adds = options.reference_adds ? AddSReference : AddS;
  PoseErrors e;
  e.te = TranslationError(est, gt);
  e.re_deg = RotationErrorDeg(est, gt);
  e.up_angle_deg = UpAxisAngleDeg(model.up_axis(), est, gt);
  e.mspd_px = m.mspd ? Mspd(model, k, est, gt) : kNotComputed;
  // eval_calc_errors.py: the bounding spheres do not overlap (te >= d), so ADD, ADD-S and MSSD are
  // inf.
  if (options.prefilter && !(e.te < model.diameter())) {
    e.add = m.add ? kInfiniteError : kNotComputed;
    e.adds = m.adds ? kInfiniteError : kNotComputed;
    e.mssd = m.mssd ? kInfiniteError : kNotComputed;
  } else {
    e.add = m.add ? Add(model, est, gt) : kNotComputed;
    e.adds = m.adds ? adds(model, est, gt) : kNotComputed;
    e.mssd = m.mssd ? Mssd(model, est, gt) : kNotComputed;
  }
  if (m.adds_rotation) {
    Rigid3d rotated = est;
    rotated.translation = gt.translation;
    e.adds_rotation = adds(model, rotated, gt);
  } else {
    e.adds_rotation = kNotComputed;
  }
  return e;
}

}  // namespace glassbench::reports
