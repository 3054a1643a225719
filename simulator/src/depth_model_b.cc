#include "glassbench/simulator/depth_model_b.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "glassbench/datasets/error.h"
#include "glassbench/datasets/ground_truth.h"
#include "glassbench/datasets/parallel.h"
#include "glassbench/simulator/ir_camera.h"
#include "glassbench/simulator/random.h"

namespace glassbench::sim {
namespace {

using datasets::DepthFailReason;

constexpr std::uint64_t kLeftImage = HashTag("matched_depth.left");
constexpr std::uint64_t kRightImage = HashTag("matched_depth.right");

// The memorised reference's only surface: a white Lambertian plane z = distance of the world, in
// front of a camera at the origin looking along +z.
class ReferencePlaneTracer final : public RayTracer {
 public:
  explicit ReferencePlaneTracer(double distance) : distance_(distance) {
    material_.name = "reference_plane";
    material_.kind = datasets::SurfaceKind::kDiffuse;
    material_.ir_albedo = 1.0;
  }
  SurfaceHit Intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                       double t_min, double t_max) const override {
    SurfaceHit hit;
    if (!(direction.z() > 0.0)) return hit;
    const double t = (distance_ - origin.z()) / direction.z();
    if (!(t > t_min && t < t_max)) return hit;
    hit.kind = HitKind::kWall;
    hit.t = t;
    hit.point = origin + t * direction;
    hit.normal = -Eigen::Vector3d::UnitZ();
    hit.shading_normal = hit.normal;
    hit.front_face = true;
    hit.material = &material_;
    return hit;
  }
  bool Occluded(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_min,
                double t_max) const override {
    return Intersect(origin, direction, t_min, t_max).hit();
  }
  double IrAlbedo(const SurfaceHit& /*hit*/) const override { return 1.0; }

 private:
  double distance_;
  datasets::Material material_;
};

// The IR camera options of an imager at `cam_from_imager_x` along +x of the depth camera, with the
// projector at `projector_x` along +x of the depth camera: scene.sensor.ir's pattern and
// radiometry, the depth camera's intrinsics.
Scene ImagerScene(const Scene& scene, double imager_x, double projector_x) {
  Scene out = scene;
  IrCameraOptions& ir = out.sensor.ir;
  ir.intrinsics = scene.sensor.camera;
  ir.rgb_from_ir = Rigid3d(Eigen::Matrix3d::Identity(), Eigen::Vector3d(imager_x, 0.0, 0.0));
  ir.projector_x = projector_x - imager_x;
  return out;
}

// The read noise of the IR stream in digital numbers (0 with the noise off: then only a flat
// window is low texture).
double ReadNoiseDn(const IrCameraOptions& ir) {
  if (!ir.noise) return 0.0;
  return ir.read_noise_electrons / ir.full_well_electrons * ((1 << ir.bits) - 1);
}

// The mean relative intensity of the pattern over the camera's field (sampled at every other
// pixel centre): what the window mean of the signal is divided by for the pattern-free `ir`.
double MeanPatternIntensity(const DotPattern& pattern, const CameraIntrinsics& k) {
  double sum = 0.0;
  int count = 0;
  for (int v = 0; v < k.height; v += 2) {
    for (int u = 0; u < k.width; u += 2) {
      sum += pattern.Intensity((u - k.cx) / k.fx, (v - k.cy) / k.fy);
      ++count;
    }
  }
  return count > 0 ? sum / count : 1.0;
}

// MeanPatternIntensity of the scene's pattern over its depth camera, once per configuration.
double CachedMeanPatternIntensity(const Scene& scene) {
  static std::mutex mutex;
  static std::map<std::string, double> cache;
  const CameraIntrinsics& k = scene.sensor.camera;
  const DotPatternOptions& p = scene.sensor.ir.pattern;
  std::ostringstream key;
  key << std::hexfloat << k.fx << ' ' << k.fy << ' ' << k.cx << ' ' << k.cy << ' ' << k.width << ' '
      << k.height << ' ' << p.dot_count << ' ' << p.contrast << ' ' << p.dot_radius_px << ' '
      << p.dot_edge_px << ' ' << p.jitter << ' ' << p.seed;
  {
    const std::lock_guard<std::mutex> lock(mutex);
    const auto found = cache.find(key.str());
    if (found != cache.end()) return found->second;
  }
  const double mean = MeanPatternIntensity(DotPattern(p, k), k);
  const std::lock_guard<std::mutex> lock(mutex);
  if (cache.size() >= 16) cache.clear();
  cache[key.str()] = mean;
  return mean;
}

// Window sums of a digital-number image over clipped windows, from integral images (doubles hold
// these integer sums exactly: below 2^53).
struct WindowSums {
  cv::Mat sum, square, saturated;  // (rows + 1) x (cols + 1): CV_64F, CV_64F, CV_32S

  WindowSums(const cv::Mat& dn, int max_dn) {
    cv::integral(dn, sum, square, CV_64F, CV_64F);
    cv::Mat full = dn >= max_dn;
    full /= 255;
    cv::integral(full, saturated, CV_32S);
  }
  static double Rect(const cv::Mat& m, int y0, int y1, int x0, int x1) {  // inclusive bounds
    return m.at<double>(y1 + 1, x1 + 1) - m.at<double>(y0, x1 + 1) - m.at<double>(y1 + 1, x0) +
           m.at<double>(y0, x0);
  }
  int Saturated(int y0, int y1, int x0, int x1) const {
    return saturated.at<int>(y1 + 1, x1 + 1) - saturated.at<int>(y0, x1 + 1) -
           saturated.at<int>(y1 + 1, x0) + saturated.at<int>(y0, x0);
  }
};

// The cached reference of one structured-light configuration.
struct Reference {
  int pad = 0;          // the image holds the camera's columns [-pad, width + pad)
  cv::Mat image;        // CV_16UC1, noise-free digital numbers
  cv::Mat sum, square;  // integral images of `image`, CV_64F
  double mean_pattern = 1.0;
};

std::string ReferenceKey(const Scene& scene, double z0, int pad) {
  const CameraIntrinsics& k = scene.sensor.camera;
  const IrCameraOptions& ir = scene.sensor.ir;
  const DotPatternOptions& p = ir.pattern;
  std::ostringstream key;
  key << std::hexfloat << k.fx << ' ' << k.fy << ' ' << k.cx << ' ' << k.cy << ' ' << k.width << ' '
      << k.height << ' ' << scene.sensor.depth.baseline << ' ' << z0 << ' ' << pad << ' '
      << p.dot_count << ' ' << p.contrast << ' ' << p.dot_radius_px << ' ' << p.dot_edge_px << ' '
      << p.jitter << ' ' << p.seed << ' ' << ir.electrons_per_unit << ' ' << ir.full_well_electrons
      << ' ' << ir.bits;
  return key.str();
}

// The reference image of the pattern on a white plane at z0 (the same IR camera model, noise and
// ambient light off), rendered in tiles of the camera's own size (the pattern's cell depends on
// it) shifted by whole image widths through cx, cached per configuration.
std::shared_ptr<const Reference> ReferenceOf(const Scene& scene, double z0, int pad,
                                             const DepthModelOptions& options) {
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const Reference>> cache;
  const std::string key = ReferenceKey(scene, z0, pad);
  {
    const std::lock_guard<std::mutex> lock(mutex);
    const auto found = cache.find(key);
    if (found != cache.end()) return found->second;
  }
  const CameraIntrinsics& k = scene.sensor.camera;
  const int width = k.width;
  const int tiles = (pad + width - 1) / width;  // on each side
  Scene plane;
  plane.sensor = scene.sensor;
  plane.objects.clear();
  plane.world_from_cam = Rigid3d();
  IrCameraOptions& ir = plane.sensor.ir;
  ir.rgb_from_ir = Rigid3d();
  ir.projector_x = scene.sensor.depth.baseline;
  ir.noise = false;
  ir.ambient = 0.0;
  const ReferencePlaneTracer tracer(z0);
  std::vector<cv::Mat> parts;
  for (int t = -tiles; t <= tiles; ++t) {
    ir.intrinsics = k;
    ir.intrinsics.cx = k.cx - static_cast<double>(t) * width;  // column u shows u + t * width
    parts.push_back(RenderIrCameraImage(tracer, plane, 0, options).pattern);
  }
  cv::Mat all;
  cv::hconcat(parts, all);
  auto reference = std::make_shared<Reference>();
  reference->pad = pad;
  reference->image = all.colRange(tiles * width - pad, tiles * width + width + pad).clone();
  cv::integral(reference->image, reference->sum, reference->square, CV_64F, CV_64F);
  reference->mean_pattern = MeanPatternIntensity(DotPattern(scene.sensor.ir.pattern, k), k);
  const std::lock_guard<std::mutex> lock(mutex);
  if (cache.size() >= 16) cache.clear();  // a few configurations per process; bounded anyway
  return cache.emplace(key, std::move(reference)).first->second;
}

// The pattern-free IR of model A's units: the window mean of the noise-free signal over the
// pattern's mean intensity.
cv::Mat PatternFreeIr(const cv::Mat& signal, int window_px, double mean_pattern) {
  cv::Mat ir;
  cv::boxFilter(signal, ir, CV_32F, cv::Size(window_px, window_px), cv::Point(-1, -1), true,
                cv::BORDER_REPLICATE);
  ir *= 1.0 / mean_pattern;
  return ir;
}

// Structured light: NCC block matching against the reference (depth_model_b.h, steps 1-4).
SensorDepthImages MatchStructuredLight(const RayTracer& tracer, const Scene& scene,
                                       std::uint64_t seed, const DepthModelOptions& options,
                                       const MatchedDepthOptions& matched) {
  const DepthSensorOptions& sensor = scene.sensor.depth;
  const CameraIntrinsics& k = scene.sensor.camera;
  const int width = k.width, height = k.height, half = sensor.window_px / 2;
  const double fb = k.fx * sensor.baseline, z0 = matched.reference_distance;
  const int positions = matched.search_positions;
  // Relative disparities d = fb (1 / z - 1 / z0): from two below the far limit's upward.
  const int d_low = static_cast<int>(std::floor(fb * (1.0 / sensor.z_max - 1.0 / z0))) - 2;
  const int d_high = d_low + positions - 1;
  const int pad = std::max(std::abs(d_low), std::abs(d_high)) + half + 1;
  const std::shared_ptr<const Reference> reference = ReferenceOf(scene, z0, pad, options);

  const IrCameraImages ir = RenderIrCameraImage(tracer, ImagerScene(scene, 0.0, sensor.baseline),
                                                HashValues({seed, kLeftImage}), options, true);
  const int max_dn = (1 << scene.sensor.ir.bits) - 1;
  const WindowSums sums(ir.pattern, max_dn);
  const double min_std = matched.min_texture_noise * ReadNoiseDn(scene.sensor.ir);

  SensorDepthImages images;
  images.depth = cv::Mat(height, width, CV_32FC1, cv::Scalar(0.0));
  images.fail_reason = cv::Mat(height, width, CV_8UC1, cv::Scalar(0));
  images.disparity = cv::Mat(height, width, CV_32FC1, cv::Scalar(0.0));
  images.ir = PatternFreeIr(ir.signal, sensor.window_px, reference->mean_pattern);

  const cv::Mat& image = ir.pattern;
  const cv::Mat& ref = reference->image;
  // Bands of rows, each carrying its column sums from row to row (a band's first row pays for its
  // whole window).
  constexpr int kBandRows = 16;
  datasets::ParallelFor(0, (height + kBandRows - 1) / kBandRows, [&](int band) {
    const int rows_begin = band * kBandRows, rows_end = std::min(height, rows_begin + kBandRows);
    // Column sums of I * R over the window's rows, one row of them per position: carried from row
    // to row (integers: exact, so the band split changes nothing).
    std::vector<std::int64_t> columns(static_cast<std::size_t>(positions) * width, 0);
    std::vector<std::int64_t> prefix(static_cast<std::size_t>(width) + 1, 0);
    std::vector<double> ncc(static_cast<std::size_t>(positions) * width, 0.0);
    auto add_row = [&](int row, int sign) {
      const auto* in = image.ptr<std::uint16_t>(row);
      const auto* r = ref.ptr<std::uint16_t>(row);
      for (int p = 0; p < positions; ++p) {
        std::int64_t* c = &columns[static_cast<std::size_t>(p) * width];
        const std::uint16_t* shifted = r + pad - (d_low + p);  // reference column u - d
        for (int x = 0; x < width; ++x) c[x] += sign * std::int64_t{in[x]} * shifted[x];
      }
    };
    for (int y = rows_begin; y < rows_end; ++y) {
      const int y0 = std::max(0, y - half), y1 = std::min(height - 1, y + half);
      if (y == rows_begin) {
        std::fill(columns.begin(), columns.end(), 0);
        for (int row = y0; row <= y1; ++row) add_row(row, 1);
      } else {
        if (y + half <= height - 1) add_row(y + half, 1);
        if (y - half - 1 >= 0) add_row(y - half - 1, -1);
      }
      for (int p = 0; p < positions; ++p) {
        const std::int64_t* c = &columns[static_cast<std::size_t>(p) * width];
        for (int x = 0; x < width; ++x) prefix[x + 1] = prefix[x] + c[x];
        const int d = d_low + p;
        for (int x = 0; x < width; ++x) {
          const int x0 = std::max(0, x - half), x1 = std::min(width - 1, x + half);
          const double n = static_cast<double>((y1 - y0 + 1) * (x1 - x0 + 1));
          const double si = WindowSums::Rect(sums.sum, y0, y1, x0, x1);
          const double sii = WindowSums::Rect(sums.square, y0, y1, x0, x1);
          const int r0 = x0 - d + pad, r1 = x1 - d + pad;
          const double sr = WindowSums::Rect(reference->sum, y0, y1, r0, r1);
          const double srr = WindowSums::Rect(reference->square, y0, y1, r0, r1);
          const double sir = static_cast<double>(prefix[x1 + 1] - prefix[x0]);
          const double var = (n * sii - si * si) * (n * srr - sr * sr);
          ncc[static_cast<std::size_t>(x) * positions + p] =
              var > 0.0 ? (n * sir - si * sr) / std::sqrt(var) : 0.0;
        }
      }
      for (int x = 0; x < width; ++x) {
        const int x0 = std::max(0, x - half), x1 = std::min(width - 1, x + half);
        const int n = (y1 - y0 + 1) * (x1 - x0 + 1);
        const double si = WindowSums::Rect(sums.sum, y0, y1, x0, x1);
        const double sii = WindowSums::Rect(sums.square, y0, y1, x0, x1);
        const double std_dn = std::sqrt(std::max(sii / n - (si / n) * (si / n), 0.0));
        const double* c = &ncc[static_cast<std::size_t>(x) * positions];
        int best = 0;
        for (int p = 1; p < positions; ++p) {
          if (c[p] > c[best]) best = p;
        }
        double second = -1.0;
        for (int p = 0; p < positions; ++p) {
          if (std::abs(p - best) >= 2) second = std::max(second, c[p]);
        }
        DepthFailReason reason = DepthFailReason::kValid;
        double z = 0.0, disparity = 0.0;
        if (sums.Saturated(y0, y1, x0, x1) >= matched.saturated_fraction * n) {
          reason = DepthFailReason::kSpecularGlint;
        } else if (std_dn <= min_std) {
          reason = DepthFailReason::kWeakSignal;
        } else if (best == 0 || best == positions - 1) {
          reason = DepthFailReason::kOutOfRange;
        } else if (c[best] < matched.min_ncc) {
          reason = DepthFailReason::kDecorrelation;
        } else if (second > c[best] * (1.0 - matched.uniqueness)) {
          reason = DepthFailReason::kDecorrelation;
        } else {
          const double denominator = c[best - 1] - 2.0 * c[best] + c[best + 1];
          const double offset =
              denominator < 0.0
                  ? std::clamp(0.5 * (c[best - 1] - c[best + 1]) / denominator, -0.5, 0.5)
                  : 0.0;
          const double d = std::round((d_low + best + offset) / sensor.subpixel) * sensor.subpixel;
          const double inverse = 1.0 / z0 + d / fb;
          z = inverse > 0.0 ? 1.0 / inverse : 0.0;
          disparity = fb * inverse;
          if (!(z >= sensor.z_min && z <= sensor.z_max)) {
            reason = DepthFailReason::kOutOfRange;
            z = 0.0;
          }
        }
        images.fail_reason.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(reason);
        images.depth.at<float>(y, x) = static_cast<float>(z);
        if (disparity > 0.0) images.disparity.at<float>(y, x) = static_cast<float>(disparity);
      }
    }
  });
  return images;
}

// An 8-bit copy of a digital-number image of `bits` bits (the matcher's input).
cv::Mat EightBit(const cv::Mat& dn, int bits) {
  cv::Mat out;
  dn.convertTo(out, CV_8U, 1.0 / static_cast<double>(1 << (bits - 8)));
  return out;
}

// Active stereo: OpenCV's semi-global matching on the two imagers' images (depth_model_b.h).
SensorDepthImages MatchActiveStereo(const RayTracer& tracer, const Scene& scene, std::uint64_t seed,
                                    const DepthModelOptions& options,
                                    const MatchedDepthOptions& matched) {
  const DepthSensorOptions& sensor = scene.sensor.depth;
  const CameraIntrinsics& k = scene.sensor.camera;
  const int width = k.width, height = k.height, half = sensor.window_px / 2;
  const double fb = k.fx * sensor.baseline;
  const double projector_x = scene.sensor.ir.projector_x;
  if (std::abs(projector_x - sensor.baseline) < 1e-6) {
    throw Error("sensor.ir_camera.projector_x",
                "depth model b (active stereo) needs the projector away from the right imager, "
                "at the baseline (got " +
                    std::to_string(projector_x) + " m)");
  }
  IrCameraImages left, right;
  datasets::ParallelInvoke(
      [&] {
        left = RenderIrCameraImage(tracer, ImagerScene(scene, 0.0, projector_x),
                                   HashValues({seed, kLeftImage}), options, true);
      },
      [&] {
        right = RenderIrCameraImage(tracer, ImagerScene(scene, sensor.baseline, projector_x),
                                    HashValues({seed, kRightImage}), options, true);
      });
  const int bits = scene.sensor.ir.bits, max_dn = (1 << bits) - 1;
  const cv::Mat left8 = EightBit(left.pattern, bits), right8 = EightBit(right.pattern, bits);
  const int count = matched.num_disparities, block = matched.sgbm_block_size;
  auto matcher = [&] {
    return cv::StereoSGBM::create(0, count, block, 8 * block * block, 32 * block * block, -1,
                                  matched.sgbm_prefilter_cap, matched.sgbm_uniqueness_percent, 0, 0,
                                  cv::StereoSGBM::MODE_SGBM);
  };
  // Dark columns where the other imager sees nothing: on the left for the left matcher, on the
  // right (the left after mirroring) for the right matcher. The two matchers run side by side,
  // each its own SGBM object.
  cv::Mat disparity_left, disparity_right;
  datasets::ParallelInvoke(
      [&] {
        cv::Mat padded_left, padded_right;
        cv::copyMakeBorder(left8, padded_left, 0, 0, count, 0, cv::BORDER_CONSTANT, cv::Scalar(0));
        cv::copyMakeBorder(right8, padded_right, 0, 0, count, 0, cv::BORDER_CONSTANT,
                           cv::Scalar(0));
        matcher()->compute(padded_left, padded_right, disparity_left);
        disparity_left = disparity_left.colRange(count, count + width).clone();
      },
      [&] {
        cv::Mat padded_left, padded_right, mirrored_left, mirrored_right;
        cv::copyMakeBorder(left8, padded_left, 0, 0, 0, count, cv::BORDER_CONSTANT, cv::Scalar(0));
        cv::copyMakeBorder(right8, padded_right, 0, 0, 0, count, cv::BORDER_CONSTANT,
                           cv::Scalar(0));
        cv::flip(padded_left, mirrored_left, 1);
        cv::flip(padded_right, mirrored_right, 1);
        matcher()->compute(mirrored_right, mirrored_left, disparity_right);
        cv::flip(disparity_right, disparity_right, 1);
        disparity_right = disparity_right.colRange(0, width).clone();
      });

  const WindowSums sums(left.pattern, max_dn);
  const double min_std = matched.min_texture_noise * ReadNoiseDn(scene.sensor.ir);
  SensorDepthImages images;
  images.depth = cv::Mat(height, width, CV_32FC1, cv::Scalar(0.0));
  images.fail_reason = cv::Mat(height, width, CV_8UC1, cv::Scalar(0));
  images.disparity = cv::Mat(height, width, CV_32FC1, cv::Scalar(0.0));
  images.ir = PatternFreeIr(left.signal, sensor.window_px, CachedMeanPatternIntensity(scene));
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const int x0 = std::max(0, x - half), x1 = std::min(width - 1, x + half);
      const int y0 = std::max(0, y - half), y1 = std::min(height - 1, y + half);
      const int n = (y1 - y0 + 1) * (x1 - x0 + 1);
      const double si = WindowSums::Rect(sums.sum, y0, y1, x0, x1);
      const double sii = WindowSums::Rect(sums.square, y0, y1, x0, x1);
      const double std_dn = std::sqrt(std::max(sii / n - (si / n) * (si / n), 0.0));
      const std::int16_t raw = disparity_left.at<std::int16_t>(y, x);
      const double d = raw / 16.0;
      DepthFailReason reason = DepthFailReason::kValid;
      if (sums.Saturated(y0, y1, x0, x1) >= matched.saturated_fraction * n) {
        reason = DepthFailReason::kSpecularGlint;
      } else if (std_dn <= min_std) {
        reason = DepthFailReason::kWeakSignal;
      } else if (raw < 0) {
        reason = DepthFailReason::kDecorrelation;
      } else {
        const int xr = static_cast<int>(std::lround(x - d));
        const std::int16_t back =
            xr >= 0 && xr < width ? disparity_right.at<std::int16_t>(y, xr) : std::int16_t{-1};
        if (back < 0 || std::abs(back / 16.0 - d) > matched.max_left_right_px) {
          reason = DepthFailReason::kOcclusionBand;
        } else if (!(d > 0.0) || !(fb / d >= sensor.z_min && fb / d <= sensor.z_max)) {
          reason = DepthFailReason::kOutOfRange;
        }
      }
      if (raw > 0) images.disparity.at<float>(y, x) = static_cast<float>(d);
      if (reason == DepthFailReason::kValid)
        images.depth.at<float>(y, x) = static_cast<float>(fb / d);
      images.fail_reason.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(reason);
    }
  }
  return images;
}

}  // namespace

std::string_view ToString(DepthModelKind k) {
  return k == DepthModelKind::kMatched ? "matched" : "analytic";
}

DepthModelKind ParseDepthModelKind(std::string_view text) {
  if (text == "a" || text == "analytic") return DepthModelKind::kAnalytic;
  if (text == "b" || text == "matched") return DepthModelKind::kMatched;
  throw Error("depth_model", "unknown depth model \"" + std::string(text) +
                                 "\" (known: a or analytic, b or matched)");
}

bool MatchedDepthOptions::IsValid(std::string* error) const {
  std::ostringstream message;
  if (!(reference_distance > 0.0)) {
    message << "reference_distance must be > 0 m (got " << reference_distance << ")";
  } else if (search_positions < 3) {
    message << "search_positions must be >= 3 (got " << search_positions << ")";
  } else if (!(min_ncc > -1.0 && min_ncc < 1.0)) {
    message << "min_ncc must lie in (-1, 1) (got " << min_ncc << ")";
  } else if (!(uniqueness >= 0.0 && uniqueness < 1.0)) {
    message << "uniqueness must lie in [0, 1) (got " << uniqueness << ")";
  } else if (!(min_texture_noise >= 0.0)) {
    message << "min_texture_noise must be >= 0 (got " << min_texture_noise << ")";
  } else if (!(saturated_fraction > 0.0 && saturated_fraction <= 1.0)) {
    message << "saturated_fraction must lie in (0, 1] (got " << saturated_fraction << ")";
  } else if (num_disparities < 16 || num_disparities % 16 != 0) {
    message << "num_disparities must be a positive multiple of 16 (got " << num_disparities << ")";
  } else if (sgbm_block_size < 1 || sgbm_block_size % 2 == 0) {
    message << "sgbm_block_size must be odd and >= 1 (got " << sgbm_block_size << ")";
  } else if (sgbm_prefilter_cap < 1 || sgbm_prefilter_cap > 63) {
    message << "sgbm_prefilter_cap must lie in [1, 63] (got " << sgbm_prefilter_cap << ")";
  } else if (sgbm_uniqueness_percent < 0 || sgbm_uniqueness_percent > 100) {
    message << "sgbm_uniqueness_percent must lie in [0, 100] (got " << sgbm_uniqueness_percent
            << ")";
  } else if (!(max_left_right_px >= 0.0)) {
    message << "max_left_right_px must be >= 0 px (got " << max_left_right_px << ")";
  } else {
    return true;
  }
  if (error != nullptr) *error = message.str();
  return false;
}

SensorDepthImages RenderMatchedDepth(const RayTracer& tracer, const Scene& scene,
                                     std::uint64_t seed, const DepthModelOptions& options,
                                     const MatchedDepthOptions& matched) {
  std::string error;
  if (!matched.IsValid(&error)) throw Error("MatchedDepthOptions", error);
  if (!options.IsValid(&error)) throw Error("DepthModelOptions", error);
  const CameraIntrinsics& camera = scene.sensor.camera;
  if (!camera.IsValid(&error)) throw Error("RenderMatchedDepth: scene.sensor.camera", error);
  const DepthSensorOptions& sensor = scene.sensor.depth;
  std::ostringstream what;
  if (!(sensor.baseline > 0.0)) {
    what << "baseline must be > 0 m (got " << sensor.baseline << ")";
  } else if (!(sensor.subpixel > 0.0)) {
    what << "subpixel must be > 0 px (got " << sensor.subpixel << ")";
  } else if (!(sensor.z_min > 0.0 && sensor.z_max > sensor.z_min)) {
    what << "z_min, z_max must satisfy 0 < z_min < z_max for depth model b (got " << sensor.z_min
         << ", " << sensor.z_max << ")";
  } else if (sensor.window_px < 1) {
    what << "window_px must be >= 1 (got " << sensor.window_px << ")";
  } else if (scene.sensor.ir.bits < 8) {
    what << "ir_camera.bits must be >= 8 for depth model b (got " << scene.sensor.ir.bits << ")";
  }
  if (!what.str().empty()) throw Error("DepthSensorOptions", what.str());
  return sensor.kind == DepthSensorKind::kStructuredLight
             ? MatchStructuredLight(tracer, scene, seed, options, matched)
             : MatchActiveStereo(tracer, scene, seed, options, matched);
}

SensorDepthImages RenderDepthOfModel(const RayTracer& tracer, const Scene& scene,
                                     std::uint64_t seed, const DepthModelOptions& options,
                                     DepthWorkspace* workspace) {
  if (scene.sensor.depth.model == DepthModelKind::kMatched) {
    return RenderMatchedDepth(tracer, scene, seed, options);
  }
  return RenderSensorDepth(tracer, scene, seed, options, workspace);
}

}  // namespace glassbench::sim
