#include "glassbench/engine/point_cloud.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <Eigen/Geometry>

#include "glassbench/datasets/error.h"
#include "glassbench/datasets/random.h"

namespace glassbench::engine {
namespace {

// Grid position -> cloud index (-1 where the cloud has no point): the neighbour structure of a
// cloud made by DepthToPointCloud.
struct GridIndex {
  int cols = 0, rows = 0;
  std::vector<int> index;
  int At(int gx, int gy) const {
    if (gx < 0 || gy < 0 || gx >= cols || gy >= rows) return -1;
    return index[static_cast<std::size_t>(gy) * cols + gx];
  }
};

GridIndex MakeGridIndex(const PointCloud& cloud, int width, int height, int stride_px,
                        const std::vector<int>* subset) {
  GridIndex g;
  g.cols = (width + stride_px - 1) / stride_px;
  g.rows = (height + stride_px - 1) / stride_px;
  g.index.assign(static_cast<std::size_t>(g.cols) * g.rows, -1);
  auto put = [&](int i) {
    const cv::Point& p = cloud.pixels[static_cast<std::size_t>(i)];
    const int gx = p.x / stride_px, gy = p.y / stride_px;
    if (gx >= 0 && gy >= 0 && gx < g.cols && gy < g.rows)
      g.index[static_cast<std::size_t>(gy) * g.cols + gx] = i;
  };
  if (subset != nullptr) {
    for (int i : *subset) put(i);
  } else {
    for (int i = 0; i < static_cast<int>(cloud.size()); ++i) put(i);
  }
  return g;
}

int Find(std::vector<int>& parent, int i) {
  while (parent[static_cast<std::size_t>(i)] != i) {
    parent[static_cast<std::size_t>(i)] =
        parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(i)])];
    i = parent[static_cast<std::size_t>(i)];
  }
  return i;
}

}  // namespace

PointCloud SelectPoints(const PointCloud& cloud, const std::vector<int>& indices) {
  PointCloud out;
  out.points.reserve(indices.size());
  for (int i : indices) {
    const auto k = static_cast<std::size_t>(i);
    out.points.push_back(cloud.points[k]);
    if (cloud.HasNormals()) out.normals.push_back(cloud.normals[k]);
    if (!cloud.pixels.empty()) out.pixels.push_back(cloud.pixels[k]);
  }
  return out;
}

PointCloud SubsampleEvenly(const PointCloud& cloud, int max_points) {
  if (max_points < 1 || static_cast<int>(cloud.size()) <= max_points) return cloud;
  const int n = static_cast<int>(cloud.size());
  const int step = (n + max_points - 1) / max_points;
  std::vector<int> indices;
  for (int i = 0; i < n; i += step) indices.push_back(i);
  return SelectPoints(cloud, indices);
}

PointCloud DepthToPointCloud(const cv::Mat& depth, const datasets::CameraIntrinsics& camera,
                             int stride_px, const cv::Mat& mask, bool with_normals) {
  if (depth.empty() || depth.type() != CV_32FC1) {
    throw Error("DepthToPointCloud", "depth must be a non-empty CV_32FC1 image (got type " +
                                         std::to_string(depth.type()) + ")");
  }
  if (depth.cols != camera.width || depth.rows != camera.height) {
    throw Error("DepthToPointCloud",
                "depth size must be the camera's " + std::to_string(camera.width) + "x" +
                    std::to_string(camera.height) + " (got " + std::to_string(depth.cols) + "x" +
                    std::to_string(depth.rows) + ")");
  }
  if (stride_px < 1)
    throw Error("DepthToPointCloud",
                "stride_px must be >= 1 (got " + std::to_string(stride_px) + ")");
  if (!mask.empty() && (mask.type() != CV_8UC1 || mask.size() != depth.size()))
    throw Error("DepthToPointCloud", "mask must be CV_8UC1 of the depth's size");
  PointCloud cloud;
  for (int y = 0; y < depth.rows; y += stride_px) {
    const float* row = depth.ptr<float>(y);
    const std::uint8_t* m = mask.empty() ? nullptr : mask.ptr<std::uint8_t>(y);
    for (int x = 0; x < depth.cols; x += stride_px) {
      const float z = row[x];
      if (!(z > 0.0f) || !std::isfinite(z)) continue;
      if (m != nullptr && m[x] == 0) continue;
      cloud.points.push_back(camera.Unproject(x, y, z));
      cloud.pixels.emplace_back(x, y);
    }
  }
  if (with_normals) cloud.normals = EstimateGridNormals(cloud, depth, camera, stride_px);
  return cloud;
}

std::vector<Eigen::Vector3d> EstimateGridNormals(const PointCloud& cloud, const cv::Mat& depth,
                                                 const datasets::CameraIntrinsics& camera,
                                                 int stride_px, double max_neighbour_distance_m) {
  GB_CHECK(cloud.pixels.size() == cloud.points.size());
  const GridIndex grid = MakeGridIndex(cloud, depth.cols, depth.rows, stride_px, nullptr);
  const double max_d2 = max_neighbour_distance_m * max_neighbour_distance_m;
  std::vector<Eigen::Vector3d> normals(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d& p = cloud.points[i];
    const int gx = cloud.pixels[i].x / stride_px, gy = cloud.pixels[i].y / stride_px;
    // A usable neighbour is on the grid and on the same surface (closer than the threshold).
    auto neighbour = [&](int dx, int dy) -> const Eigen::Vector3d* {
      const int j = grid.At(gx + dx, gy + dy);
      if (j < 0) return nullptr;
      const Eigen::Vector3d& q = cloud.points[static_cast<std::size_t>(j)];
      return (q - p).squaredNorm() <= max_d2 ? &q : nullptr;
    };
    // The difference along one grid axis: central where both sides are usable, else one-sided.
    auto difference = [&](int dx, int dy, Eigen::Vector3d* d) {
      const Eigen::Vector3d* plus = neighbour(dx, dy);
      const Eigen::Vector3d* minus = neighbour(-dx, -dy);
      if (plus != nullptr && minus != nullptr) {
        *d = *plus - *minus;
      } else if (plus != nullptr) {
        *d = *plus - p;
      } else if (minus != nullptr) {
        *d = p - *minus;
      } else {
        return false;
      }
      return true;
    };
    Eigen::Vector3d du, dv;
    Eigen::Vector3d n = -p.normalized();
    if (difference(1, 0, &du) && difference(0, 1, &dv)) {
      const Eigen::Vector3d c = du.cross(dv);
      if (c.norm() > 1e-12) n = c.normalized();
    }
    if (n.dot(p) > 0.0) n = -n;
    normals[i] = n;
  }
  (void)camera;
  return normals;
}

PointCloud SampleModelSurface(const datasets::TriangleMesh& mesh, int count, std::uint64_t seed) {
  if (mesh.vertices.empty()) throw Error("SampleModelSurface", "the mesh has no vertices");
  if (count < 1)
    throw Error("SampleModelSurface", "count must be >= 1 (got " + std::to_string(count) + ")");
  PointCloud out;
  const datasets::RandomStream random(seed, "model_surface_samples");
  if (mesh.IsPointCloud()) {
    const int n = static_cast<int>(mesh.vertices.size());
    std::vector<int> order(static_cast<std::size_t>(n));
    std::iota(order.begin(), order.end(), 0);
    if (n > count) {
      // A seeded partial Fisher-Yates shuffle, then the chosen ones in their original order.
      for (int i = 0; i < count; ++i) {
        const int j = i + static_cast<int>(random.Bits(static_cast<std::uint64_t>(i)) %
                                           static_cast<std::uint64_t>(n - i));
        std::swap(order[static_cast<std::size_t>(i)], order[static_cast<std::size_t>(j)]);
      }
      order.resize(static_cast<std::size_t>(count));
      std::sort(order.begin(), order.end());
    }
    for (int i : order) {
      out.points.push_back(mesh.vertices[static_cast<std::size_t>(i)]);
      if (mesh.normals.size() == mesh.vertices.size())
        out.normals.push_back(mesh.normals[static_cast<std::size_t>(i)].normalized());
    }
    return out;
  }
  // Cumulative face areas for the area-weighted choice; degenerate faces get no samples.
  std::vector<double> cumulative(mesh.faces.size());
  std::vector<Eigen::Vector3d> face_normals(mesh.faces.size());
  double total = 0.0;
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const Eigen::Vector3i& face = mesh.faces[f];
    const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(face[0])];
    const Eigen::Vector3d& b = mesh.vertices[static_cast<std::size_t>(face[1])];
    const Eigen::Vector3d& c = mesh.vertices[static_cast<std::size_t>(face[2])];
    const Eigen::Vector3d cross = (b - a).cross(c - a);
    const double norm = cross.norm();
    total += 0.5 * norm;
    cumulative[f] = total;
    face_normals[f] = norm > 0.0 ? Eigen::Vector3d(cross / norm) : Eigen::Vector3d::UnitZ();
  }
  if (!(total > 0.0)) throw Error("SampleModelSurface", "the mesh has zero area");
  out.points.reserve(static_cast<std::size_t>(count));
  out.normals.reserve(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) {
    const auto k = static_cast<std::uint64_t>(i) * 3;
    const double pick = random.Uniform(k) * total;
    const std::size_t f = std::min<std::size_t>(
        static_cast<std::size_t>(std::upper_bound(cumulative.begin(), cumulative.end(), pick) -
                                 cumulative.begin()),
        mesh.faces.size() - 1);
    double u = random.Uniform(k + 1), v = random.Uniform(k + 2);
    if (u + v > 1.0) {
      u = 1.0 - u;
      v = 1.0 - v;
    }
    const Eigen::Vector3i& face = mesh.faces[f];
    const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(face[0])];
    const Eigen::Vector3d& b = mesh.vertices[static_cast<std::size_t>(face[1])];
    const Eigen::Vector3d& c = mesh.vertices[static_cast<std::size_t>(face[2])];
    out.points.push_back(a + u * (b - a) + v * (c - a));
    out.normals.push_back(face_normals[f]);
  }
  return out;
}

PointCloud SampleModelForMatching(const datasets::ObjectModel& model, int count, double spacing_m) {
  const std::string where = "model " + std::to_string(model.id) + " (" + model.name + ")";
  if (model.mesh.vertices.empty()) throw Error(where, "has no points to train on");
  PointCloud samples = SampleModelSurface(
      model.mesh, count > 0 ? count : SampleCountForSpacing(model.mesh, spacing_m),
      static_cast<std::uint64_t>(model.id));
  if (!samples.HasNormals())
    throw Error(where, "has no faces or vertex normals (got a bare point cloud)");
  return samples;
}

int SampleCountForSpacing(const datasets::TriangleMesh& mesh, double spacing_m) {
  GB_CHECK(spacing_m > 0.0);
  double area = 0.0;
  for (const Eigen::Vector3i& f : mesh.faces) {
    const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(f[0])];
    area += 0.5 * (mesh.vertices[static_cast<std::size_t>(f[1])] - a)
                      .cross(mesh.vertices[static_cast<std::size_t>(f[2])] - a)
                      .norm();
  }
  if (mesh.faces.empty()) return std::max<int>(1, static_cast<int>(mesh.vertices.size()));
  return std::max(1, static_cast<int>(std::ceil(area / (spacing_m * spacing_m))));
}

std::vector<int> PointsAbovePlane(const PointCloud& cloud, const Plane3d& plane,
                                  double min_height_m, double max_height_m,
                                  const cv::Mat& hull_mask) {
  GB_CHECK(hull_mask.empty() || cloud.pixels.size() == cloud.points.size());
  std::vector<int> out;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const double h = plane.SignedDistance(cloud.points[i]);
    if (h < min_height_m || h > max_height_m) continue;
    if (!hull_mask.empty()) {
      const cv::Point& px = cloud.pixels[i];
      if (px.x < 0 || px.y < 0 || px.x >= hull_mask.cols || px.y >= hull_mask.rows ||
          hull_mask.at<std::uint8_t>(px) == 0) {
        continue;
      }
    }
    out.push_back(static_cast<int>(i));
  }
  return out;
}

std::vector<std::vector<int>> ClusterGridPoints(const PointCloud& cloud,
                                                const std::vector<int>& indices, int stride_px,
                                                double max_gap_m, int min_points) {
  GB_CHECK(cloud.pixels.size() == cloud.points.size());
  GB_CHECK(stride_px >= 1);
  if (indices.empty()) return {};
  int width = 1, height = 1;
  for (int i : indices) {
    width = std::max(width, cloud.pixels[static_cast<std::size_t>(i)].x + 1);
    height = std::max(height, cloud.pixels[static_cast<std::size_t>(i)].y + 1);
  }
  const GridIndex grid = MakeGridIndex(cloud, width, height, stride_px, &indices);
  std::vector<int> parent(cloud.size());
  std::iota(parent.begin(), parent.end(), 0);
  const double max_d2 = max_gap_m * max_gap_m;
  for (int i : indices) {
    const cv::Point& px = cloud.pixels[static_cast<std::size_t>(i)];
    const int gx = px.x / stride_px, gy = px.y / stride_px;
    // Half of the 8-neighbourhood suffices: the other half links back to this point.
    for (const auto& [dx, dy] :
         {std::pair{1, 0}, std::pair{-1, 1}, std::pair{0, 1}, std::pair{1, 1}}) {
      const int j = grid.At(gx + dx, gy + dy);
      if (j < 0) continue;
      if ((cloud.points[static_cast<std::size_t>(i)] - cloud.points[static_cast<std::size_t>(j)])
              .squaredNorm() > max_d2) {
        continue;
      }
      const int a = Find(parent, i), b = Find(parent, j);
      if (a != b) parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
    }
  }
  // Roots are the smallest index of their component (unions keep the smaller root), so sorting by
  // root orders the components by their first point.
  std::vector<int> sorted = indices;
  std::sort(sorted.begin(), sorted.end());
  std::vector<std::vector<int>> components;
  std::vector<int> slot(cloud.size(), -1);
  for (int i : sorted) {
    const int root = Find(parent, i);
    int& s = slot[static_cast<std::size_t>(root)];
    if (s < 0) {
      s = static_cast<int>(components.size());
      components.emplace_back();
    }
    components[static_cast<std::size_t>(s)].push_back(i);
  }
  std::vector<std::vector<int>> out;
  for (std::vector<int>& c : components) {
    if (static_cast<int>(c.size()) >= min_points) out.push_back(std::move(c));
  }
  return out;
}

}  // namespace glassbench::engine
