#include "glassbench/simulator/captured_model.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Geometry>

#include "glassbench/datasets/error.h"
#include "glassbench/datasets/mesh_ops.h"
#include "glassbench/datasets/parallel.h"
#include "glassbench/simulator/camera_path.h"
#include "glassbench/simulator/random.h"
#include "glassbench/simulator/renderer.h"

namespace glassbench::sim {

std::string_view ToString(CaptureBase base) {
  switch (base) {
    case CaptureBase::kOpen:
      return "open";
    case CaptureBase::kClosed:
      return "closed";
    case CaptureBase::kStand:
      return "stand";
  }
  return "open";
}

CaptureBase ParseCaptureBase(std::string_view text) {
  for (CaptureBase b : {CaptureBase::kOpen, CaptureBase::kClosed, CaptureBase::kStand}) {
    if (ToString(b) == text) return b;
  }
  throw Error("capture base",
              "unknown base \"" + std::string(text) + "\" (known: open, closed, stand)");
}

bool CaptureOptions::IsValid(std::string* error) const {
  std::ostringstream why;
  if (!(voxel_size >= 0.0002 && voxel_size <= 0.02)) {
    why << "voxel_size must be in [0.0002, 0.02] m (got " << voxel_size << ")";
  } else if (!(truncation_voxels >= 1.0 && truncation_voxels <= 20.0)) {
    why << "truncation_voxels must be in [1, 20] (got " << truncation_voxels << ")";
  } else if (views < 3 || views > 360) {
    why << "views must be in [3, 360] (got " << views << ")";
  } else if (!(elevation_deg >= 0.0 && elevation_deg <= 85.0)) {
    why << "elevation_deg must be in [0, 85] (got " << elevation_deg << ")";
  } else if (!(distance > 0.1 && distance <= 5.0)) {
    why << "distance must be in (0.1, 5] m (got " << distance << ")";
  } else if (!(scale_error > -0.5 && scale_error < 0.5)) {
    why << "scale_error must be in (-0.5, 0.5) (got " << scale_error << ")";
  } else if (!(stand_margin >= 0.0 && stand_margin <= 0.2)) {
    why << "stand_margin must be in [0, 0.2] m (got " << stand_margin << ")";
  } else if (!(stand_depth >= 0.0 && stand_depth <= 0.2)) {
    why << "stand_depth must be in [0, 0.2] m (got " << stand_depth << ")";
  } else if (points < 0 || points > 1000000) {
    why << "points must be in [0, 1000000] (got " << points << ")";
  } else if (threads < 0) {
    why << "threads must be >= 0 (got " << threads << ")";
  }
  if (why.str().empty()) return true;
  if (error != nullptr) *error = why.str();
  return false;
}

namespace {

// `count` evenly spaced points of `mesh`'s surface with normals (CaptureOptions::points):
// farthest-point sampling over 30 uniform samples per point (at least 30000), from the first; each
// point's normal is `mesh`'s vertex normals interpolated there (`mesh` has them).
datasets::TriangleMesh EvenPointCloud(const datasets::TriangleMesh& mesh, int count,
                                      std::uint64_t seed) {
  std::vector<int> faces;
  const std::vector<Eigen::Vector3d> candidates =
      datasets::SampleSurface(mesh, std::max(30 * count, 30000), seed, &faces);
  datasets::TriangleMesh cloud;
  const std::size_t n = candidates.size();
  std::vector<double> nearest(n, std::numeric_limits<double>::infinity());
  std::size_t next = 0;
  for (int k = 0; k < count && k < static_cast<int>(n); ++k) {
    const Eigen::Vector3d p = candidates[next];
    const Eigen::Vector3i& f = mesh.faces[static_cast<std::size_t>(faces[next])];
    cloud.vertices.push_back(p);
    // The vertex normals interpolated at p (barycentric by the sub-triangles' areas): a marching
    // tetrahedra face's own normal is noisy (slivers), its vertices' averaged ones are not.
    const Eigen::Vector3d &a = mesh.vertices[f[0]], &b = mesh.vertices[f[1]],
                          &c = mesh.vertices[f[2]];
    const double wa = (b - p).cross(c - p).norm(), wb = (c - p).cross(a - p).norm(),
                 wc = (a - p).cross(b - p).norm();
    Eigen::Vector3d normal =
        wa * mesh.normals[f[0]] + wb * mesh.normals[f[1]] + wc * mesh.normals[f[2]];
    if (!(normal.squaredNorm() > 0.0)) normal = (b - a).cross(c - a);
    cloud.normals.push_back(normal.normalized());
    double farthest = -1.0;
    for (std::size_t i = 0; i < n; ++i) {
      nearest[i] = std::min(nearest[i], (candidates[i] - p).squaredNorm());
      if (nearest[i] > farthest) {
        farthest = nearest[i];
        next = i;
      }
    }
  }
  return cloud;
}

// Kuhn's six tetrahedra of a cube around its diagonal 0-7 (corner bits: x 1, y 2, z 4); every
// cube uses the same diagonal, so the faces of neighbouring cubes' tetrahedra match and the
// extracted surface has no cracks.
constexpr std::array<std::array<int, 4>, 6> kTetrahedra = {{
    {0, 1, 3, 7},
    {0, 3, 2, 7},
    {0, 2, 6, 7},
    {0, 6, 4, 7},
    {0, 4, 5, 7},
    {0, 5, 1, 7},
}};

struct Grid {
  Eigen::Vector3d origin;  // world position of voxel (0, 0, 0)'s centre
  double voxel = 0.0;
  int nx = 0, ny = 0, nz = 0;
  std::vector<float> tsdf;  // mean truncated distance / truncation, in [-1, 1]
  std::vector<std::uint16_t> weight;
  std::size_t Index(int x, int y, int z) const {
    return (static_cast<std::size_t>(z) * ny + y) * nx + x;
  }
  Eigen::Vector3d Position(int x, int y, int z) const {
    return origin + voxel * Eigen::Vector3d(x, y, z);
  }
};

struct View {
  Rigid3d cam_from_world;
  cv::Mat depth;  // CV_32F metres, 0 invalid
};

// The projective TSDF of KinectFusion: the signed distance along the camera's z of each voxel in
// front of (or up to `truncation` behind) the measured surface, averaged over the views with unit
// weights. Voxels no view measured keep weight 0 (no surface is extracted next to them).
void Fuse(const std::vector<View>& views, const CameraIntrinsics& k, double truncation,
          Grid& grid) {
  grid.tsdf.assign(static_cast<std::size_t>(grid.nx) * grid.ny * grid.nz, 0.0f);
  grid.weight.assign(grid.tsdf.size(), 0);
  datasets::ParallelFor(0, grid.nz, [&](int z) {
    for (int y = 0; y < grid.ny; ++y) {
      for (int x = 0; x < grid.nx; ++x) {
        const Eigen::Vector3d p_in_world = grid.Position(x, y, z);
        double sum = 0.0;
        int count = 0;
        for (const View& view : views) {
          const Eigen::Vector3d p_in_cam = view.cam_from_world * p_in_world;
          if (p_in_cam.z() <= 0.0) continue;
          const int u = static_cast<int>(std::lround(k.fx * p_in_cam.x() / p_in_cam.z() + k.cx));
          const int v = static_cast<int>(std::lround(k.fy * p_in_cam.y() / p_in_cam.z() + k.cy));
          if (u < 0 || v < 0 || u >= view.depth.cols || v >= view.depth.rows) continue;
          const float d = view.depth.at<float>(v, u);
          if (!(d > 0.0f)) continue;
          const double sdf = d - p_in_cam.z();
          if (sdf < -truncation) continue;  // behind the surface: occluded, nothing known
          sum += std::min(1.0, sdf / truncation);
          ++count;
        }
        const std::size_t i = grid.Index(x, y, z);
        if (count > 0) {
          grid.tsdf[i] = static_cast<float>(sum / count);
          grid.weight[i] = static_cast<std::uint16_t>(std::min(count, 65535));
        }
      }
    }
  });
}

// The zero level set (negative inside) by marching tetrahedra over the cubes whose eight corners
// were all observed; vertices on grid edges are shared (one per edge), faces oriented outward
// (toward the positive corners).
datasets::TriangleMesh ExtractSurface(const Grid& grid) {
  datasets::TriangleMesh mesh;
  std::unordered_map<std::uint64_t, int> edge_vertex;
  const std::uint64_t n = grid.tsdf.size();
  auto vertex_on_edge = [&](std::size_t a, const Eigen::Vector3d& pa, std::size_t b,
                            const Eigen::Vector3d& pb) {
    const std::uint64_t lo = std::min(a, b), hi = std::max(a, b);
    const std::uint64_t key = lo * n + hi;
    const auto it = edge_vertex.find(key);
    if (it != edge_vertex.end()) return it->second;
    const double fa = grid.tsdf[a], fb = grid.tsdf[b];
    const double t = fa / (fa - fb);  // fa < 0 <= fb or the reverse: fa != fb
    // The same point whichever end comes first: interpolate from the lower index.
    const Eigen::Vector3d p = a == lo ? pa + t * (pb - pa) : pb + (1.0 - t) * (pa - pb);
    const int index = static_cast<int>(mesh.vertices.size());
    mesh.vertices.push_back(p);
    edge_vertex.emplace(key, index);
    return index;
  };
  auto add_face = [&](int a, int b, int c, const Eigen::Vector3d& outward) {
    const Eigen::Vector3d& pa = mesh.vertices[a];
    const Eigen::Vector3d normal = (mesh.vertices[b] - pa).cross(mesh.vertices[c] - pa);
    if (normal.dot(outward) < 0.0) std::swap(b, c);
    mesh.faces.emplace_back(a, b, c);
  };
  for (int z = 0; z + 1 < grid.nz; ++z) {
    for (int y = 0; y + 1 < grid.ny; ++y) {
      for (int x = 0; x + 1 < grid.nx; ++x) {
        std::array<std::size_t, 8> index;
        std::array<Eigen::Vector3d, 8> position;
        bool observed = true, any_in = false, any_out = false;
        for (int c = 0; c < 8; ++c) {
          const int cx = x + (c & 1), cy = y + ((c >> 1) & 1), cz = z + ((c >> 2) & 1);
          index[c] = grid.Index(cx, cy, cz);
          position[c] = grid.Position(cx, cy, cz);
          observed = observed && grid.weight[index[c]] > 0;
          (grid.tsdf[index[c]] < 0.0f ? any_in : any_out) = true;
        }
        if (!observed || !any_in || !any_out) continue;
        for (const std::array<int, 4>& tet : kTetrahedra) {
          std::array<int, 4> in{}, out{};
          int n_in = 0, n_out = 0;
          for (int c : tet) {
            if (grid.tsdf[index[c]] < 0.0f) {
              in[n_in++] = c;
            } else {
              out[n_out++] = c;
            }
          }
          if (n_in == 0 || n_out == 0) continue;
          Eigen::Vector3d in_centre = Eigen::Vector3d::Zero(), out_centre = Eigen::Vector3d::Zero();
          for (int i = 0; i < n_in; ++i) in_centre += position[in[i]] / n_in;
          for (int i = 0; i < n_out; ++i) out_centre += position[out[i]] / n_out;
          const Eigen::Vector3d outward = out_centre - in_centre;
          auto edge = [&](int a, int b) {
            return vertex_on_edge(index[a], position[a], index[b], position[b]);
          };
          if (n_in == 1 || n_out == 1) {
            const int lone = n_in == 1 ? in[0] : out[0];
            const std::array<int, 4>& others = n_in == 1 ? out : in;
            add_face(edge(lone, others[0]), edge(lone, others[1]), edge(lone, others[2]), outward);
          } else {
            const int q0 = edge(in[0], out[0]), q1 = edge(in[0], out[1]);
            const int q2 = edge(in[1], out[1]), q3 = edge(in[1], out[0]);
            add_face(q0, q1, q2, outward);
            add_face(q0, q2, q3, outward);
          }
        }
      }
    }
  }
  return mesh;
}

}  // namespace

datasets::ObjectModel CaptureModel(const datasets::ObjectModel& exact, const SensorRig& sensor,
                                   const CaptureOptions& options, CaptureReport* report) {
  std::string why;
  if (!options.IsValid(&why)) throw Error("capture", why);
  if (exact.mesh.IsPointCloud()) throw Error(exact.name, "a point cloud cannot be captured");

  // The object painted: every material diffuse with its albedo kept (a painted glass reflects the
  // projector's light like a grey card).
  datasets::ObjectModel painted = exact;
  for (datasets::Material& m : painted.materials) {
    m.kind = datasets::SurfaceKind::kDiffuse;
    m.albedo = Eigen::Vector3d::Constant(0.6);
    m.ir_albedo = 0.6;
    m.specular = 0.0;
    m.texture = cv::Mat();
  }
  painted.material_class = datasets::MaterialClass::kOpaque;

  // The object upright (its up axis along world +z), its base point at height `lift` over the
  // table centre: in the air for kOpen and kClosed (1 m up, the table far behind the truncation
  // band), on the table for kStand.
  const double lift = options.base == CaptureBase::kStand ? 0.0 : 1.0;
  const Eigen::Matrix3d world_from_obj_rotation =
      Eigen::Quaterniond::FromTwoVectors(exact.up_axis_in_obj.normalized(),
                                         Eigen::Vector3d::UnitZ())
          .toRotationMatrix();
  const Rigid3d world_from_obj(
      world_from_obj_rotation,
      Eigen::Vector3d(0, 0, lift) - world_from_obj_rotation * exact.base_point_in_obj);
  std::vector<Eigen::Vector3d> in_world;
  for (const Eigen::Vector3d& v : exact.mesh.vertices) in_world.push_back(world_from_obj * v);
  const datasets::Aabb bounds = datasets::ComputeBounds(in_world);
  const Eigen::Vector3d centre = 0.5 * (bounds.min + bounds.max);

  Scene scene;
  scene.sensor = sensor;
  scene.wall.enabled = false;
  scene.objects.push_back({exact.id, world_from_obj});
  RenderOptions render;
  render.render_rgb = false;
  render.render_ground_truth = false;
  render.threads = options.threads;
  const std::vector<datasets::ObjectModel> models = {painted};
  const Renderer renderer(models, render);

  std::vector<View> views;
  const int rings = options.base == CaptureBase::kClosed ? 2 : 1;
  const double elevation = options.elevation_deg * std::numbers::pi / 180.0;
  const std::uint64_t seed =
      HashValues({options.seed, HashTag("captured-model"), static_cast<std::uint64_t>(exact.id)});
  for (int ring = 0; ring < rings; ++ring) {
    const double e = ring == 0 ? elevation : -elevation;
    for (int i = 0; i < options.views; ++i) {
      // The second ring half a step round so that its views fill the first ring's gaps.
      const double azimuth = 2.0 * std::numbers::pi * (i + 0.5 * ring) / options.views;
      const Eigen::Vector3d eye =
          centre + options.distance * Eigen::Vector3d(std::cos(e) * std::cos(azimuth),
                                                      std::cos(e) * std::sin(azimuth), std::sin(e));
      scene.world_from_cam = LookAt(eye, centre);
      const int im_id = ring * options.views + i;
      const RenderedFrame frame = renderer.Render(scene, 0, im_id, seed);
      views.push_back({scene.world_from_cam.Inverse(), frame.observation.depth});
    }
  }

  // The grid: the object's box, out by the truncation band and two voxels; for kStand the table's
  // square under it (stand_margin beyond the footprint) down to stand_depth below its surface.
  const double truncation = options.truncation_voxels * options.voxel_size;
  const double margin = truncation + 2.0 * options.voxel_size;
  Eigen::Vector3d lo = bounds.min - Eigen::Vector3d::Constant(margin);
  Eigen::Vector3d hi = bounds.max + Eigen::Vector3d::Constant(margin);
  if (options.base == CaptureBase::kStand) {
    lo.head<2>() = bounds.min.head<2>() - Eigen::Vector2d::Constant(options.stand_margin);
    hi.head<2>() = bounds.max.head<2>() + Eigen::Vector2d::Constant(options.stand_margin);
    lo.z() = -options.stand_depth;
  }
  Grid grid;
  grid.voxel = options.voxel_size;
  grid.origin = lo;
  grid.nx = static_cast<int>(std::ceil((hi.x() - lo.x()) / grid.voxel)) + 1;
  grid.ny = static_cast<int>(std::ceil((hi.y() - lo.y()) / grid.voxel)) + 1;
  grid.nz = static_cast<int>(std::ceil((hi.z() - lo.z()) / grid.voxel)) + 1;
  if (static_cast<double>(grid.nx) * grid.ny * grid.nz > 2e8) {
    throw Error("capture", "the TSDF grid of " + exact.name + " would have more than 2e8 voxels " +
                               "(voxel_size too small for the object)");
  }
  Fuse(views, sensor.camera, truncation, grid);
  datasets::TriangleMesh mesh = ExtractSurface(grid);
  if (mesh.faces.empty()) {
    throw Error("capture", "the scan of " + exact.name + " extracted no surface (the sensor saw " +
                               "nothing of it: distance beyond the sensor's range?)");
  }

  // Back into the object frame, scaled about the base point.
  const Rigid3d obj_from_world = world_from_obj.Inverse();
  const double scale = 1.0 + options.scale_error;
  for (Eigen::Vector3d& v : mesh.vertices) {
    v = exact.base_point_in_obj + scale * (obj_from_world * v - exact.base_point_in_obj);
  }
  datasets::ComputeVertexNormals(mesh);

  datasets::ObjectModel captured;
  captured.id = exact.id;
  captured.name = exact.name;
  captured.symmetry = exact.symmetry;
  captured.up_axis_in_obj = exact.up_axis_in_obj;
  captured.base_point_in_obj = exact.base_point_in_obj;
  for (datasets::ContinuousSymmetry& s : captured.symmetry.continuous) {
    s.offset = exact.base_point_in_obj + scale * (s.offset - exact.base_point_in_obj);
  }
  // x -> R x + t conjugated by the scaling S(x) = b + s (x - b): t' = s t + (1 - s) (b - R b).
  for (Rigid3d& s : captured.symmetry.discrete) {
    const Eigen::Vector3d& b = exact.base_point_in_obj;
    s.translation = scale * s.translation + (1.0 - scale) * (b - s.rotation * b);
  }
  // One material for the whole scan (a scan has no material regions): the exact model's first
  // transparent one when it has any, else its first, so the class is the object's main one.
  std::size_t main = 0;
  for (std::size_t i = 0; i < exact.materials.size(); ++i) {
    if (exact.materials[i].IsTransparent()) {
      main = i;
      break;
    }
  }
  captured.materials = {exact.materials.empty() ? datasets::Material{} : exact.materials[main]};
  const int triangles = static_cast<int>(mesh.faces.size());
  captured.mesh = options.points > 0 ? EvenPointCloud(mesh, options.points,
                                                      HashValues({seed, HashTag("capture.points")}))
                                     : std::move(mesh);
  datasets::FinalizeModel(captured, 4096, seed);
  if (report != nullptr) {
    report->views = static_cast<int>(views.size());
    report->voxels = static_cast<int>(grid.tsdf.size());
    report->observed_voxels = static_cast<int>(std::count_if(
        grid.weight.begin(), grid.weight.end(), [](std::uint16_t w) { return w > 0; }));
    report->triangles = triangles;
    report->points = static_cast<int>(captured.mesh.vertices.size());
  }
  return captured;
}

}  // namespace glassbench::sim
