#include "glassbench/datasets/ground_truth.h"
#include "glassbench/datasets/parallel.h"
#include "glassbench/simulator/ground_truth.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "threading.h"

namespace glassbench::sim {
namespace {

constexpr int kTile = 16;  // primary-pass tile edge, a multiple of the 4x4 packet

struct BoxAccumulator {
  long long count = 0;
  int x0 = std::numeric_limits<int>::max(), y0 = std::numeric_limits<int>::max();
  int x1 = std::numeric_limits<int>::min(), y1 = std::numeric_limits<int>::min();
  void Add(int x, int y) {
    ++count;
    x0 = std::min(x0, x);
    y0 = std::min(y0, y);
    x1 = std::max(x1, x);
    y1 = std::max(y1, y);
  }
  void Merge(const BoxAccumulator& o) {
    count += o.count;
    x0 = std::min(x0, o.x0);
    y0 = std::min(y0, o.y0);
    x1 = std::max(x1, o.x1);
    y1 = std::max(y1, o.y1);
  }
  datasets::PixelBox Box() const {
    if (count == 0) return {};
    return {x0, y0, x1 - x0 + 1, y1 - y0 + 1};
  }
};

// Camera-frame ray directions are computed per pixel from the intrinsics, then rotated: the same
// arithmetic for every pixel regardless of which tile or thread traces it.
struct Camera {
  Eigen::Matrix3d world_from_cam_r;
  Eigen::Vector3d centre;
  datasets::CameraIntrinsics k;
  Eigen::Vector3d Direction(double u, double v) const {
    return world_from_cam_r *
           Eigen::Vector3d((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0).normalized();
  }
};

Camera MakeCamera(const Scene& scene) {
  return Camera{scene.world_from_cam.rotation, scene.world_from_cam.translation,
                scene.sensor.camera};
}

// The silhouette of one instance over canvas rectangle [x0, x1) x [y0, y1) (pixel coordinates of
// the image; negative or past the image on the enlarged canvas). Writes the in-image part into
// `mask`.
BoxAccumulator Silhouette(const RayScene& rays, const Camera& cam, int instance, int x0, int y0,
                          int x1, int y1, cv::Mat* mask) {
  const int bands = (y1 - y0 + 3) / 4;
  std::vector<BoxAccumulator> band_boxes(static_cast<std::size_t>(std::max(bands, 0)));
  const int width = cam.k.width, height = cam.k.height;
  datasets::ParallelForRanges(0, bands, [&](int band_begin, int band_end) {
    internal::ScopedFlushToZero ftz;
    Eigen::Vector3d origins[16], dirs[16];
    bool valid[16], hit[16];
    for (int i = 0; i < 16; ++i) origins[i] = cam.centre;
    for (int b = band_begin; b < band_end; ++b) {
      BoxAccumulator& acc = band_boxes[static_cast<std::size_t>(b)];
      const int py = y0 + 4 * b;
      for (int px = x0; px < x1; px += 4) {
        for (int i = 0; i < 16; ++i) {
          const int x = px + i % 4, y = py + i / 4;
          valid[i] = x < x1 && y < y1;
          if (valid[i]) dirs[i] = cam.Direction(x, y);
        }
        rays.OccludedInstance16(instance, origins, dirs, valid, hit, 0.0, 1e30);
        for (int i = 0; i < 16; ++i) {
          if (!hit[i]) continue;
          const int x = px + i % 4, y = py + i / 4;
          acc.Add(x, y);
          if (x >= 0 && y >= 0 && x < width && y < height) mask->at<std::uint8_t>(y, x) = 255;
        }
      }
    }
  });
  BoxAccumulator total;
  for (const BoxAccumulator& b : band_boxes) total.Merge(b);
  return total;
}

}  // namespace

void PrimaryRay(const Scene& scene, double u, double v, Eigen::Vector3d* origin,
                Eigen::Vector3d* direction) {
  const Camera cam = MakeCamera(scene);
  *origin = cam.centre;
  *direction = cam.Direction(u, v);
}

datasets::GroundTruth ComputeGroundTruth(const RayScene& rays, int scene_id, int im_id,
                                         const GroundTruthOptions& options) {
  const Scene& scene = rays.scene();
  const Camera cam = MakeCamera(scene);
  const int width = cam.k.width, height = cam.k.height;
  const Rigid3d cam_from_world = scene.world_from_cam.Inverse();
  datasets::GroundTruth gt;
  gt.scene_id = scene_id;
  gt.im_id = im_id;

  // Primary pass: first hit per pixel centre. The pass writes every pixel of these images (the
  // tiles cover the image), so they are not cleared first: a serial pass over 7 MB less.
  cv::Mat instance_map(height, width, CV_32SC1);
  if (options.per_pixel) {
    gt.depth_ideal = cv::Mat(height, width, CV_32FC1);
    gt.normals = cv::Mat(height, width, CV_32FC3);
    gt.material_class = cv::Mat(height, width, CV_8UC1);
  }
  const int tiles_x = (width + kTile - 1) / kTile, tiles_y = (height + kTile - 1) / kTile;
  datasets::ParallelForRanges(0, tiles_x * tiles_y, [&](int tile_begin, int tile_end) {
    internal::ScopedFlushToZero ftz;
    Eigen::Vector3d origins[16], dirs[16];
    bool valid[16];
    SurfaceHit hits[16];
    for (int i = 0; i < 16; ++i) origins[i] = cam.centre;
    for (int tile = tile_begin; tile < tile_end; ++tile) {
      const int tx = (tile % tiles_x) * kTile, ty = (tile / tiles_x) * kTile;
      for (int py = ty; py < ty + kTile; py += 4) {
        for (int px = tx; px < tx + kTile; px += 4) {
          for (int i = 0; i < 16; ++i) {
            const int x = px + i % 4, y = py + i / 4;
            valid[i] = x < width && y < height;
            if (valid[i]) dirs[i] = cam.Direction(x, y);
          }
          rays.Intersect16(origins, dirs, valid, hits);
          for (int i = 0; i < 16; ++i) {
            if (!valid[i]) continue;
            const int x = px + i % 4, y = py + i / 4;
            const SurfaceHit& h = hits[i];
            instance_map.at<std::int32_t>(y, x) = h.kind == HitKind::kObject ? h.instance : -1;
            if (!options.per_pixel) continue;
            if (!h.hit()) {
              gt.depth_ideal.at<float>(y, x) = 0.0f;
              gt.normals.at<cv::Vec3f>(y, x) = cv::Vec3f(0.0f, 0.0f, 0.0f);
              gt.material_class.at<std::uint8_t>(y, x) = kMaterialBackground;
              continue;
            }
            const Eigen::Vector3d p_in_cam = cam_from_world * h.point;
            gt.depth_ideal.at<float>(y, x) = static_cast<float>(p_in_cam.z());
            const Eigen::Vector3d n_in_cam = cam_from_world.rotation * h.shading_normal;
            gt.normals.at<cv::Vec3f>(y, x) =
                cv::Vec3f(static_cast<float>(n_in_cam.x()), static_cast<float>(n_in_cam.y()),
                          static_cast<float>(n_in_cam.z()));
            gt.material_class.at<std::uint8_t>(y, x) =
                h.kind != HitKind::kObject ? kMaterialBackground
                : h.material->IsTransparent()
                    ? static_cast<std::uint8_t>(datasets::MaterialClass::kTransparent)
                    : static_cast<std::uint8_t>(datasets::MaterialClass::kOpaque);
          }
        }
      }
    }
  });

  if (!options.instances) return gt;
  const int mx = static_cast<int>(std::lround(options.canvas_margin * width));
  const int my = static_cast<int>(std::lround(options.canvas_margin * height));
  for (int i = 0; i < rays.NumInstances(); ++i) {
    const PlacedObject& placed = scene.objects[static_cast<std::size_t>(i)];
    datasets::GtInstance inst;
    inst.obj_id = placed.obj_id;
    inst.cam_from_obj = cam_from_world * placed.world_from_obj;
    inst.mask = cv::Mat(height, width, CV_8UC1, cv::Scalar(0));
    // Trace only the projected box of the vertices (when all lie in front of the camera).
    int x0 = -mx, y0 = -my, x1 = width + mx, y1 = height + my;
    const datasets::ObjectModel& model = rays.ModelOfInstance(i);
    bool all_in_front = !model.mesh.vertices.empty();
    double u0 = 1e300, v0 = 1e300, u1 = -1e300, v1 = -1e300;
    for (const Eigen::Vector3d& v : model.mesh.vertices) {
      const Eigen::Vector3d p = inst.cam_from_obj * v;
      if (p.z() <= 1e-6) {
        all_in_front = false;
        break;
      }
      const Eigen::Vector2d uv = cam.k.Project(p);
      u0 = std::min(u0, uv.x());
      v0 = std::min(v0, uv.y());
      u1 = std::max(u1, uv.x());
      v1 = std::max(v1, uv.y());
    }
    if (all_in_front) {
      x0 = std::max(x0, static_cast<int>(std::floor(std::max(u0, -1e9))) - 1);
      y0 = std::max(y0, static_cast<int>(std::floor(std::max(v0, -1e9))) - 1);
      x1 = std::min(x1, static_cast<int>(std::ceil(std::min(u1, 1e9))) + 2);
      y1 = std::min(y1, static_cast<int>(std::ceil(std::min(v1, 1e9))) + 2);
    }
    BoxAccumulator all;
    if (x0 < x1 && y0 < y1) all = Silhouette(rays, cam, i, x0, y0, x1, y1, &inst.mask);
    inst.px_count_all = static_cast<int>(all.count);
    inst.bbox_obj = all.Box();
    inst.mask_visib = cv::Mat(height, width, CV_8UC1);  // every pixel written below
    BoxAccumulator visib;
    for (int y = 0; y < height; ++y) {
      const auto* row = instance_map.ptr<std::int32_t>(y);
      auto* out = inst.mask_visib.ptr<std::uint8_t>(y);
      const auto* silhouette = inst.mask.ptr<std::uint8_t>(y);
      for (int x = 0; x < width; ++x) {
        out[x] = 0;
        // Visible pixels lie in the silhouette: the instance map's ray (the whole scene) and the
        // silhouette's (this instance alone) can disagree at a grazing edge, which gave
        // px_count_visib > px_count_all (visib_fract 1.00016, rejected by the BOP reader).
        if (row[x] == i && silhouette[x] != 0) {
          out[x] = 255;
          visib.Add(x, y);
        }
      }
    }
    inst.px_count_visib = static_cast<int>(visib.count);
    inst.bbox_visib = visib.Box();
    inst.visib_fract =
        inst.px_count_all > 0 ? static_cast<double>(inst.px_count_visib) / inst.px_count_all : 0.0;
    gt.instances.push_back(std::move(inst));
  }
  return gt;
}

void CountValidDepth(const cv::Mat& sensor_depth, datasets::GroundTruth* gt) {
  for (datasets::GtInstance& inst : gt->instances) {
    inst.px_count_valid = 0;
    if (inst.mask.empty() || sensor_depth.empty()) continue;
    for (int y = 0; y < inst.mask.rows; ++y) {
      const auto* m = inst.mask.ptr<std::uint8_t>(y);
      const auto* d = sensor_depth.ptr<float>(y);
      for (int x = 0; x < inst.mask.cols; ++x) {
        if (m[x] && d[x] > 0.0f) ++inst.px_count_valid;
      }
    }
  }
}

}  // namespace glassbench::sim
