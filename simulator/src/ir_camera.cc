#include "glassbench/simulator/ir_camera.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <opencv2/core.hpp>

#include "glassbench/datasets/error.h"
#include "glassbench/datasets/parallel.h"
#include "glassbench/simulator/random.h"
#include "threading.h"

namespace glassbench::sim {
namespace {

using datasets::SurfaceKind;

constexpr std::uint64_t kSensorNoise = HashTag("ir_camera.shot_and_read_noise");

// The depth model's glint: the projector's mirror reflection on a first glass or specular surface
// reaches the camera within glint_cos of its ray (and the projector sees that point).
bool Glint(const RayTracer& tracer, const SurfaceHit& first, const Eigen::Vector3d& direction,
           const Eigen::Vector3d& projector, double glint_cos, double epsilon) {
  if (!first.hit() || first.material == nullptr) return false;
  const SurfaceKind kind = first.material->kind;
  if (kind != SurfaceKind::kDielectric && kind != SurfaceKind::kSpecular) return false;
  const Eigen::Vector3d n = FacingNormal(first, direction);
  Eigen::Vector3d l = projector - first.point;
  const double distance = l.norm();
  l /= distance;
  if (n.dot(l) <= 0.0) return false;
  if (Reflect(-l, n).dot(-direction) <= glint_cos) return false;
  return !tracer.Occluded(OffsetRayOrigin(first.point, first.normal, l, epsilon), l, 0.0, distance);
}

// The signal the first glass surface mirrors into the camera (RenderIrCameraImage's
// first_reflection): Fresnel reflectance of the IR band times what its mirror ray's dominant path
// ends on, lit by the projector and the ambient light.
double ReflectedLayer(const RayTracer& tracer, const CameraIntrinsics& k,
                      const Rigid3d& world_from_ir, const Rigid3d& world_from_projector,
                      const SurfaceHit& first, const Eigen::Vector3d& direction,
                      const DotPattern& pattern, double ambient, const DepthSensorOptions& sensor,
                      const DepthModelOptions& options) {
  const Eigen::Vector3d n = FacingNormal(first, direction);
  const double cos_i = std::clamp(-n.dot(direction), 0.0, 1.0);
  const double reflectance = FresnelDielectric(cos_i, 1.0, first.material->ior_ir);
  const Eigen::Vector3d mirror = Reflect(direction, n);
  const DominantPath path = TraceDominantPath(
      tracer, OffsetRayOrigin(first.point, first.normal, mirror, options.ray_epsilon), mirror,
      sensor.max_glass_interfaces, options.ray_epsilon);
  if (!path.reached_surface) return 0.0;
  double lit = ambient;
  const SecondViewOfPath projector =
      SolveSecondViewOfPath(tracer, k, world_from_ir, world_from_projector, path, sensor, options);
  if (projector.sees) {
    const double a = (projector.uv.x() - k.cx) / k.fx;
    const double b = (projector.uv.y() - k.cy) / k.fy;
    lit += projector.transmittance * projector.cos_incidence /
           (projector.length * projector.length) * pattern.Intensity(a, b);
  }
  return reflectance * tracer.IrAlbedo(path.end) * path.transmittance * lit;
}

}  // namespace

DotPattern::DotPattern(const DotPatternOptions& options, const CameraIntrinsics& ir_camera)
    : options_(options) {
  GB_CHECK(ir_camera.fx > 0.0 && ir_camera.fy > 0.0);
  const double c = std::clamp(options.contrast, 0.0, 1.0);
  floor_ = (1.0 - c) / (1.0 + c);
  core_ = options.dot_radius_px / ir_camera.fx;
  edge_ = options.dot_edge_px / ir_camera.fx;
  if (options.dot_count > 0) {
    const double field = (ir_camera.width / ir_camera.fx) * (ir_camera.height / ir_camera.fy);
    cell_ = std::sqrt(field / options.dot_count);
  }
  key_ = HashValues({HashTag("dot_pattern"), options.seed});
  if (cell_ <= 0.0) return;
  // The table: every cell a ray of the field (and a few cells beyond) can reach; Intensity looks
  // up (2 span + 1)^2 dots per call, which hashing each time made a sixth of depth model B.
  const auto margin =
      static_cast<std::int64_t>(std::ceil((core_ + edge_) / cell_ + 0.5 * options_.jitter) + 2);
  const auto cell_of = [&](double t) { return static_cast<std::int64_t>(std::floor(t / cell_)); };
  table_i0_ = cell_of(-ir_camera.cx / ir_camera.fx) - margin;
  table_j0_ = cell_of(-ir_camera.cy / ir_camera.fy) - margin;
  table_columns_ =
      cell_of((ir_camera.width - ir_camera.cx) / ir_camera.fx) + margin - table_i0_ + 1;
  table_rows_ = cell_of((ir_camera.height - ir_camera.cy) / ir_camera.fy) + margin - table_j0_ + 1;
  table_.reserve(static_cast<std::size_t>(table_columns_ * table_rows_));
  for (std::int64_t j = 0; j < table_rows_; ++j) {
    for (std::int64_t i = 0; i < table_columns_; ++i)
      table_.push_back(HashedDotOfCell(table_i0_ + i, table_j0_ + j));
  }
}

Eigen::Vector2d DotPattern::DotOfCell(std::int64_t i, std::int64_t j) const {
  const std::int64_t ti = i - table_i0_, tj = j - table_j0_;
  if (ti >= 0 && ti < table_columns_ && tj >= 0 && tj < table_rows_)
    return table_[static_cast<std::size_t>(tj * table_columns_ + ti)];
  return HashedDotOfCell(i, j);
}

Eigen::Vector2d DotPattern::HashedDotOfCell(std::int64_t i, std::int64_t j) const {
  const std::uint64_t h =
      HashValues({key_, static_cast<std::uint64_t>(i), static_cast<std::uint64_t>(j)});
  const double du = options_.jitter * (ToUnit(HashValues({h, 1})) - 0.5);
  const double dv = options_.jitter * (ToUnit(HashValues({h, 2})) - 0.5);
  return {(static_cast<double>(i) + 0.5 + du) * cell_, (static_cast<double>(j) + 0.5 + dv) * cell_};
}

double DotPattern::Intensity(double a, double b) const {
  if (cell_ <= 0.0) return 1.0;  // no dots: a flood illuminator
  const double reach = core_ + edge_;
  // A dot lies within jitter / 2 of its cell's centre: the cells whose dots can reach (a, b).
  const auto span = static_cast<std::int64_t>(std::ceil(reach / cell_ + 0.5 * options_.jitter));
  const auto i0 = static_cast<std::int64_t>(std::floor(a / cell_));
  const auto j0 = static_cast<std::int64_t>(std::floor(b / cell_));
  // Dots farther than `reach` add nothing: the squared distance rules them out before hypot (the
  // margin keeps every dot hypot would place inside).
  const double outside = reach * reach * (1.0 + 1e-9);
  double brightest = 0.0;
  for (std::int64_t j = j0 - span; j <= j0 + span; ++j) {
    for (std::int64_t i = i0 - span; i <= i0 + span; ++i) {
      const Eigen::Vector2d centre = DotOfCell(i, j);
      const double da = a - centre.x(), db = b - centre.y();
      if (da * da + db * db >= outside) continue;
      const double d = std::hypot(da, db);
      double p = 0.0;
      if (d <= core_) {
        p = 1.0;
      } else if (d < reach && edge_ > 0.0) {
        p = 1.0 - (d - core_) / edge_;
      }
      brightest = std::max(brightest, p);
    }
  }
  return floor_ + (1.0 - floor_) * brightest;
}

std::vector<Eigen::Vector2d> DotPattern::Dots(double a0, double b0, double a1, double b1) const {
  std::vector<Eigen::Vector2d> dots;
  if (cell_ <= 0.0) return dots;
  const auto i0 = static_cast<std::int64_t>(std::floor(a0 / cell_)) - 1;
  const auto i1 = static_cast<std::int64_t>(std::floor(a1 / cell_)) + 1;
  const auto j0 = static_cast<std::int64_t>(std::floor(b0 / cell_)) - 1;
  const auto j1 = static_cast<std::int64_t>(std::floor(b1 / cell_)) + 1;
  for (std::int64_t j = j0; j <= j1; ++j) {
    for (std::int64_t i = i0; i <= i1; ++i) {
      const Eigen::Vector2d c = DotOfCell(i, j);
      if (c.x() >= a0 && c.x() < a1 && c.y() >= b0 && c.y() < b1) dots.push_back(c);
    }
  }
  return dots;
}

IrCameraImages RenderIrCameraImage(const RayTracer& tracer, const Scene& scene, std::uint64_t seed,
                                   const DepthModelOptions& options, bool first_reflection) {
  const IrCameraOptions& ir = scene.sensor.ir;
  const DepthSensorOptions& sensor = scene.sensor.depth;
  std::string error;
  if (!ir.IsValid(&error)) throw Error("IrCameraOptions", error);
  if (!options.IsValid(&error)) throw Error("DepthModelOptions", error);
  const CameraIntrinsics& k = ir.intrinsics;
  const Rigid3d world_from_ir = scene.world_from_cam * ir.rgb_from_ir;
  Rigid3d world_from_projector = world_from_ir;
  world_from_projector.translation += ir.projector_x * world_from_ir.rotation.col(0);
  const DotPattern pattern(ir.pattern, k);
  const double max_dn = static_cast<double>((1 << ir.bits) - 1);
  const double saturation = ir.full_well_electrons / ir.electrons_per_unit;  // IR units
  const int width = k.width, height = k.height;

  IrCameraImages images;
  images.pattern = cv::Mat(height, width, CV_16UC1, cv::Scalar(0));
  images.signal = cv::Mat(height, width, CV_32FC1, cv::Scalar(0.0));
  datasets::ParallelForRanges(0, height, [&](int rows_begin, int rows_end) {
    internal::ScopedFlushToZero ftz;
    for (int y = rows_begin; y < rows_end; ++y) {
      for (int x = 0; x < width; ++x) {
        const Eigen::Vector3d direction = CameraRayDirection(k, world_from_ir, x, y);
        const DominantPath path =
            TraceDominantPath(tracer, world_from_ir.translation, direction,
                              sensor.max_glass_interfaces, options.ray_epsilon);
        double s = 0.0;
        if (Glint(tracer, path.first, direction, world_from_projector.translation, sensor.glint_cos,
                  options.ray_epsilon)) {
          s = saturation;
        } else if (path.reached_surface) {
          double lit = ir.ambient;
          const SecondViewOfPath projector = SolveSecondViewOfPath(
              tracer, k, world_from_ir, world_from_projector, path, sensor, options);
          if (projector.sees) {
            // The projector's angles of the ray that reaches P: its first segment's (the pattern
            // is etched in the projector's angular field).
            const double a = (projector.uv.x() - k.cx) / k.fx;
            const double b = (projector.uv.y() - k.cy) / k.fy;
            lit += projector.transmittance * projector.cos_incidence /
                   (projector.length * projector.length) * pattern.Intensity(a, b);
          }
          s = tracer.IrAlbedo(path.end) * path.transmittance * lit;
        }
        if (first_reflection && s < saturation && path.first.hit() &&
            path.first.material != nullptr &&
            path.first.material->kind == SurfaceKind::kDielectric) {
          s += ReflectedLayer(tracer, k, world_from_ir, world_from_projector, path.first, direction,
                              pattern, ir.ambient, sensor, options);
        }
        images.signal.at<float>(y, x) = static_cast<float>(s);
        double electrons = s * ir.electrons_per_unit;
        if (ir.noise) {
          // Shot noise (variance = electrons) plus read noise: independent Gaussians, so one
          // Gaussian of the summed variance (one draw per pixel instead of two).
          const std::uint64_t pixel = static_cast<std::uint64_t>(y) * width + x;
          const double variance =
              std::max(electrons, 0.0) + ir.read_noise_electrons * ir.read_noise_electrons;
          electrons += std::sqrt(variance) * HashGaussian(seed, pixel, 0, 0, kSensorNoise);
        }
        electrons = std::clamp(electrons, 0.0, ir.full_well_electrons);
        images.pattern.at<std::uint16_t>(y, x) =
            static_cast<std::uint16_t>(std::lround(electrons / ir.full_well_electrons * max_dn));
      }
    }
  });
  return images;
}

}  // namespace glassbench::sim
