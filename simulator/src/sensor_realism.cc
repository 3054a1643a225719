#include "glassbench/simulator/sensor_realism.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>
#include <numbers>
#include <sstream>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "glassbench/datasets/error.h"
#include "glassbench/datasets/parallel.h"
#include "glassbench/simulator/optics.h"
#include "glassbench/simulator/random.h"

namespace glassbench::sim {
namespace {

constexpr std::uint64_t kExposure = HashTag("realism.exposure");
constexpr std::uint64_t kWhiteBalance = HashTag("realism.white_balance");
constexpr std::uint64_t kRgbNoise = HashTag("realism.rgb_noise");
constexpr std::uint64_t kLateral = HashTag("realism.lateral");
constexpr std::uint64_t kCorrelated = HashTag("realism.correlated");
constexpr std::uint64_t kEdgeWidth = HashTag("realism.edge_width");
constexpr std::uint64_t kSpeckle = HashTag("realism.speckle");
constexpr std::uint64_t kDark = HashTag("realism.dark");

void Mark(cv::Mat* lost, int y, int x) {
  if (lost != nullptr) lost->at<std::uint8_t>(y, x) = 255;
}

void InitLost(const cv::Mat& depth, cv::Mat* lost) {
  if (lost != nullptr && (lost->size() != depth.size() || lost->type() != CV_8UC1)) {
    *lost = cv::Mat::zeros(depth.size(), CV_8UC1);
  }
}

// A standard-normal field of the image's size, keyed by (seed, pixel, purpose).
cv::Mat GaussianField(cv::Size size, std::uint64_t seed, std::uint64_t purpose) {
  cv::Mat field(size, CV_32FC1);
  datasets::ParallelForRanges(0, size.height, [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y) {
      for (int x = 0; x < size.width; ++x) {
        const std::uint64_t pixel = static_cast<std::uint64_t>(y) * size.width + x;
        field.at<float>(y, x) = static_cast<float>(HashGaussian(seed, pixel, 0, 0, purpose));
      }
    }
  });
  return field;
}

// A standard-normal field smoothed over `scale` px (a Gaussian of that sigma) and renormalised to
// unit variance: a unit white field blurred by a Gaussian of sigma s has variance 1 / (4 pi s^2).
cv::Mat SmoothUnitField(cv::Size size, std::uint64_t seed, std::uint64_t purpose, double scale) {
  cv::Mat field = GaussianField(size, seed, purpose), smooth;
  cv::GaussianBlur(field, smooth, cv::Size(0, 0), scale, scale, cv::BORDER_REFLECT);
  smooth *= 2.0 * std::sqrt(std::numbers::pi) * scale;
  return smooth;
}

}  // namespace

bool RgbRealismOptions::IsValid(std::string* error) const {
  std::ostringstream what;
  if (!(shot_gain_e_per_dn >= 0.0)) {
    what << "shot_gain_e_per_dn must be >= 0 (got " << shot_gain_e_per_dn << ")";
  } else if (!(read_noise_dn >= 0.0)) {
    what << "read_noise_dn must be >= 0 (got " << read_noise_dn << ")";
  } else if (!(blur_sigma_px >= 0.0 && blur_sigma_px <= 50.0)) {
    what << "blur_sigma_px must lie in [0, 50] (got " << blur_sigma_px << ")";
  } else if (!(blur_halo_sigma_px >= 0.0 && blur_halo_sigma_px <= 50.0)) {
    what << "blur_halo_sigma_px must lie in [0, 50] (got " << blur_halo_sigma_px << ")";
  } else if (!(blur_halo_weight >= 0.0 && blur_halo_weight < 1.0)) {
    what << "blur_halo_weight must lie in [0, 1) (got " << blur_halo_weight << ")";
  } else if (blur_halo_weight > 0.0 && !(blur_halo_sigma_px > blur_sigma_px)) {
    what << "blur_halo_sigma_px (" << blur_halo_sigma_px << ") must exceed blur_sigma_px ("
         << blur_sigma_px << ") when blur_halo_weight > 0";
  } else if (!(exposure > 0.0 && exposure <= 100.0)) {
    what << "exposure must lie in (0, 100] (got " << exposure << ")";
  } else if (!(exposure_jitter >= 0.0 && exposure_jitter <= 2.0)) {
    what << "exposure_jitter must lie in [0, 2] (got " << exposure_jitter << ")";
  } else if (!(white_balance_jitter >= 0.0 && white_balance_jitter <= 2.0)) {
    what << "white_balance_jitter must lie in [0, 2] (got " << white_balance_jitter << ")";
  } else if (jpeg_quality < 0 || jpeg_quality > 100) {
    what << "jpeg_quality must lie in [0, 100] (got " << jpeg_quality << ")";
  } else if (std::any_of(distortion.begin(), distortion.end(),
                         [](double c) { return !(c >= -1.0 && c <= 1.0); })) {
    what << "distortion coefficients must lie in [-1, 1] (got " << distortion[0] << ", "
         << distortion[1] << ", " << distortion[2] << ", " << distortion[3] << ", " << distortion[4]
         << ")";
  } else {
    return true;
  }
  if (error != nullptr) *error = what.str();
  return false;
}

bool DepthRealismOptions::IsValid(std::string* error) const {
  std::ostringstream what;
  if (!(lateral_noise_scale >= 0.0 && lateral_noise_scale <= 20.0)) {
    what << "lateral_noise_scale must lie in [0, 20] (got " << lateral_noise_scale << ")";
  } else if (!(lateral_noise_correlation_px >= 0.0 && lateral_noise_correlation_px <= 50.0)) {
    what << "lateral_noise_correlation_px must lie in [0, 50] (got " << lateral_noise_correlation_px
         << ")";
  } else if (!(correlated_noise_px >= 0.0 && correlated_noise_px <= 20.0)) {
    what << "correlated_noise_px must lie in [0, 20] (got " << correlated_noise_px << ")";
  } else if (!(edge_hole_px >= 0.0 && edge_hole_px <= 100.0)) {
    what << "edge_hole_px must lie in [0, 100] (got " << edge_hole_px << ")";
  } else if (!(edge_jump_px > 0.0)) {
    what << "edge_jump_px must be > 0 (got " << edge_jump_px << ")";
  } else if (!(edge_hole_scale_px >= 1.0 && edge_hole_scale_px <= 1000.0)) {
    what << "edge_hole_scale_px must lie in [1, 1000] (got " << edge_hole_scale_px << ")";
  } else if (!(speckle_density >= 0.0 && speckle_density <= 1.0)) {
    what << "speckle_density must lie in [0, 1] (got " << speckle_density << ")";
  } else if (!(speckle_exponent > 1.0 && speckle_exponent <= 10.0)) {
    what << "speckle_exponent must lie in (1, 10] (got " << speckle_exponent << ")";
  } else if (speckle_max_px < 1 || speckle_max_px > 100000) {
    what << "speckle_max_px must lie in [1, 100000] (got " << speckle_max_px << ")";
  } else if (!(dropout_ir_signal >= 0.0)) {
    what << "dropout_ir_signal must be >= 0 (got " << dropout_ir_signal << ")";
  } else {
    return true;
  }
  if (error != nullptr) *error = what.str();
  return false;
}

bool RegistrationOptions::IsValid(std::string* error) const {
  std::ostringstream what;
  if (!(rotation_error.norm() <= 0.2)) {
    what << "rotation_error must be within 0.2 rad (got " << rotation_error.norm() << ")";
  } else if (!(translation_error.norm() <= 0.1)) {
    what << "translation_error must be within 0.1 m (got " << translation_error.norm() << ")";
  } else {
    return true;
  }
  if (error != nullptr) *error = what.str();
  return false;
}

// ---------------------------------------------------------------------------------------------
// RGB

cv::Mat SrgbToLinearDn(const cv::Mat& bgr8) {
  GB_CHECK(bgr8.type() == CV_8UC3);
  cv::Mat lut(1, 256, CV_32FC1);
  for (int i = 0; i < 256; ++i)
    lut.at<float>(i) = static_cast<float>(255.0 * SrgbToLinear(i / 255.0));
  cv::Mat linear;
  bgr8.convertTo(linear, CV_32FC3);
  linear.forEach<cv::Vec3f>([&](cv::Vec3f& v, const int*) {
    for (int c = 0; c < 3; ++c) v[c] = lut.at<float>(static_cast<int>(v[c]));
  });
  return linear;
}

cv::Mat LinearDnToSrgb(const cv::Mat& linear) {
  GB_CHECK(linear.type() == CV_32FC3);
  cv::Mat out(linear.size(), CV_8UC3);
  for (int y = 0; y < linear.rows; ++y) {
    for (int x = 0; x < linear.cols; ++x) {
      const cv::Vec3f v = linear.at<cv::Vec3f>(y, x);
      cv::Vec3b& o = out.at<cv::Vec3b>(y, x);
      for (int c = 0; c < 3; ++c) {
        const double l = std::clamp(static_cast<double>(v[c]) / 255.0, 0.0, 1.0);
        o[c] = static_cast<std::uint8_t>(std::lround(255.0 * LinearToSrgb(l)));
      }
    }
  }
  return out;
}

Eigen::Vector3d ExposureWhiteBalanceGains(const RgbRealismOptions& options, std::uint64_t seed) {
  const double exposure =
      options.exposure * std::exp(options.exposure_jitter * HashGaussian(seed, 0, 0, 0, kExposure));
  const double blue =
      std::exp(options.white_balance_jitter * HashGaussian(seed, 0, 0, 0, kWhiteBalance));
  const double red =
      std::exp(options.white_balance_jitter * HashGaussian(seed, 1, 0, 0, kWhiteBalance));
  return Eigen::Vector3d(exposure * blue, exposure, exposure * red);
}

cv::Mat BlurOptics(const cv::Mat& image, double sigma_px, double halo_sigma_px,
                   double halo_weight) {
  const auto gaussian = [&](double sigma) {
    if (!(sigma > 0.0)) return image.clone();
    cv::Mat out;
    cv::GaussianBlur(image, out, cv::Size(0, 0), sigma, sigma, cv::BORDER_REFLECT);
    return out;
  };
  cv::Mat core = gaussian(sigma_px);
  if (!(halo_weight > 0.0)) return core;
  cv::Mat out;
  cv::addWeighted(core, 1.0 - halo_weight, gaussian(halo_sigma_px), halo_weight, 0.0, out);
  return out;
}

cv::Mat BayerMosaicRggb(const cv::Mat& linear_bgr) {
  GB_CHECK(linear_bgr.type() == CV_32FC3);
  cv::Mat mosaic(linear_bgr.size(), CV_32FC1);
  for (int y = 0; y < linear_bgr.rows; ++y) {
    for (int x = 0; x < linear_bgr.cols; ++x) {
      // RGGB: R G on even rows, G B on odd rows (BGR channel indices 2, 1, 0).
      const int channel = (y % 2 == 0) ? (x % 2 == 0 ? 2 : 1) : (x % 2 == 0 ? 1 : 0);
      mosaic.at<float>(y, x) = linear_bgr.at<cv::Vec3f>(y, x)[channel];
    }
  }
  return mosaic;
}

void AddShotReadNoise(cv::Mat& linear, double shot_gain_e_per_dn, double read_noise_dn,
                      std::uint64_t seed) {
  GB_CHECK(linear.depth() == CV_32F);
  const int channels = linear.channels();
  const int width = linear.cols;
  const double read2 = read_noise_dn * read_noise_dn;
  datasets::ParallelForRanges(0, linear.rows, [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y) {
      float* row = linear.ptr<float>(y);
      for (int x = 0; x < width; ++x) {
        const std::uint64_t pixel = static_cast<std::uint64_t>(y) * width + x;
        for (int c = 0; c < channels; ++c) {
          float& v = row[x * channels + c];
          const double shot =
              shot_gain_e_per_dn > 0.0 ? std::max(0.0, double{v}) / shot_gain_e_per_dn : 0.0;
          const double sigma = std::sqrt(shot + read2);
          v = static_cast<float>(std::clamp(
              v + sigma * HashGaussian(seed, pixel, static_cast<std::uint64_t>(c), 0, kRgbNoise),
              0.0, 255.0));
        }
      }
    }
  });
}

cv::Mat DemosaicRggb(const cv::Mat& mosaic) {
  GB_CHECK(mosaic.type() == CV_32FC1);
  // 16-bit raw (x 256) keeps the noise below one 8-bit level. OpenCV names a Bayer pattern by the
  // second row's second and third pixels: an RGGB sensor is COLOR_BayerBG2BGR (the colour test of
  // sim_sensor_realism_test checks it).
  cv::Mat raw, bgr16, out;
  mosaic.convertTo(raw, CV_16UC1, 256.0);
  cv::demosaicing(raw, bgr16, cv::COLOR_BayerBG2BGR);
  bgr16.convertTo(out, CV_32FC3, 1.0 / 256.0);
  return out;
}

cv::Mat JpegRoundTrip(const cv::Mat& bgr8, int quality) {
  std::vector<std::uint8_t> buffer;
  GB_CHECK(cv::imencode(".jpg", bgr8, buffer, {cv::IMWRITE_JPEG_QUALITY, quality}));
  return cv::imdecode(buffer, cv::IMREAD_COLOR);
}

namespace {

// The remap tables of one camera and lens: for each output pixel, where it samples the pinhole
// image.
struct DistortionMaps {
  datasets::CameraIntrinsics k;
  std::array<double, 5> distortion{};
  cv::Size size;
  cv::Mat map_x, map_y;
};

std::shared_ptr<const DistortionMaps> MakeDistortionMaps(const datasets::CameraIntrinsics& k,
                                                         const std::array<double, 5>& distortion,
                                                         cv::Size size) {
  auto maps = std::make_shared<DistortionMaps>();
  maps->k = k;
  maps->distortion = distortion;
  maps->size = size;
  const cv::Matx33d camera(k.fx, 0.0, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0);
  const cv::Mat coefficients(1, 5, CV_64FC1, const_cast<double*>(distortion.data()));
  // Every pixel of the output, undistorted into the pinhole image it samples.
  std::vector<cv::Point2f> pixels;
  pixels.reserve(static_cast<std::size_t>(size.area()));
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) pixels.emplace_back(static_cast<float>(x), y);
  std::vector<cv::Point2f> sources;
  // Iterated to convergence (the default 5 iterations leave tenths of a pixel at the corners).
  cv::undistortPoints(pixels, sources, camera, coefficients, cv::noArray(), camera,
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 50, 1e-10));
  maps->map_x.create(size, CV_32FC1);
  maps->map_y.create(size, CV_32FC1);
  for (int y = 0, i = 0; y < size.height; ++y) {
    for (int x = 0; x < size.width; ++x, ++i) {
      maps->map_x.at<float>(y, x) = sources[static_cast<std::size_t>(i)].x;
      maps->map_y.at<float>(y, x) = sources[static_cast<std::size_t>(i)].y;
    }
  }
  return maps;
}

// The maps of the last camera and lens asked for (a frame sequence asks for the same ones): the
// same values as a fresh computation, made once.
std::shared_ptr<const DistortionMaps> CachedDistortionMaps(const datasets::CameraIntrinsics& k,
                                                           const std::array<double, 5>& distortion,
                                                           cv::Size size) {
  static std::mutex mutex;
  static std::shared_ptr<const DistortionMaps> last;
  const std::lock_guard<std::mutex> lock(mutex);
  if (last == nullptr || last->size != size || last->distortion != distortion ||
      last->k.fx != k.fx || last->k.fy != k.fy || last->k.cx != k.cx || last->k.cy != k.cy) {
    last = MakeDistortionMaps(k, distortion, size);
  }
  return last;
}

}  // namespace

cv::Mat ApplyLensDistortion(const cv::Mat& image, const datasets::CameraIntrinsics& k,
                            const std::array<double, 5>& distortion) {
  if (IsZeroDistortion(distortion)) return image.clone();
  const std::shared_ptr<const DistortionMaps> maps =
      CachedDistortionMaps(k, distortion, image.size());
  cv::Mat out;
  cv::remap(image, out, maps->map_x, maps->map_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT,
            cv::Scalar::all(0));
  return out;
}

cv::Mat ApplyRgbRealism(const cv::Mat& bgr8, const datasets::CameraIntrinsics& k,
                        const RgbRealismOptions& options, std::uint64_t seed) {
  if (!options.Enabled() || bgr8.empty()) return bgr8;
  std::string error;
  if (!options.IsValid(&error)) throw Error("sensor.rgb_realism", error);
  cv::Mat linear = SrgbToLinearDn(bgr8);
  if (options.HasDistortion()) linear = ApplyLensDistortion(linear, k, options.distortion);
  const Eigen::Vector3d g = ExposureWhiteBalanceGains(options, seed);
  if (g != Eigen::Vector3d::Ones()) cv::multiply(linear, cv::Scalar(g[0], g[1], g[2]), linear);
  linear = BlurOptics(linear, options.blur_sigma_px, options.blur_halo_sigma_px,
                      options.blur_halo_weight);
  const bool noise = options.shot_gain_e_per_dn > 0.0 || options.read_noise_dn > 0.0;
  if (options.bayer) {
    cv::Mat mosaic = BayerMosaicRggb(linear);
    if (noise) AddShotReadNoise(mosaic, options.shot_gain_e_per_dn, options.read_noise_dn, seed);
    linear = DemosaicRggb(mosaic);
  } else if (noise) {
    AddShotReadNoise(linear, options.shot_gain_e_per_dn, options.read_noise_dn, seed);
  }
  cv::Mat out = LinearDnToSrgb(linear);
  if (options.jpeg_quality > 0) out = JpegRoundTrip(out, options.jpeg_quality);
  return out;
}

// ---------------------------------------------------------------------------------------------
// Depth

double LateralNoiseSigmaPx(double theta) {
  const double t = std::clamp(theta, 0.0, std::numbers::pi / 2 - 1e-3);
  return 0.8 + 0.035 * t / (std::numbers::pi / 2 - t);
}

cv::Mat LateralNoise(const cv::Mat& depth, const datasets::CameraIntrinsics& k, double scale,
                     std::uint64_t seed, cv::Mat* source, double correlation_px) {
  GB_CHECK(depth.type() == CV_32FC1);
  cv::Mat out = depth.clone();
  if (!(scale > 0.0)) return out;
  if (source != nullptr) *source = cv::Mat(depth.size(), CV_32SC1);
  const int w = depth.cols, h = depth.rows;
  // The displacements: per pixel, or standard-normal fields smoothed over correlation_px.
  cv::Mat field_x, field_y;
  if (correlation_px > 0.0) {
    field_x = SmoothUnitField(depth.size(), seed, kLateral, correlation_px);
    field_y = SmoothUnitField(depth.size(), HashValues({seed, 1}), kLateral, correlation_px);
  }
  const auto displacement = [&](const cv::Mat& field, int y, int x, std::uint64_t pixel,
                                std::uint64_t axis) {
    return field.empty() ? HashGaussian(seed, pixel, axis, 0, kLateral)
                         : static_cast<double>(field.at<float>(y, x));
  };
  datasets::ParallelForRanges(0, h, [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y) {
      for (int x = 0; x < w; ++x) {
        // Incidence from the depth's own normal (central differences of back-projected points);
        // 0 where a neighbour has no depth.
        double theta = 0.0;
        const float z = depth.at<float>(y, x);
        if (z > 0.0f && x > 0 && x + 1 < w && y > 0 && y + 1 < h) {
          const float zl = depth.at<float>(y, x - 1), zr = depth.at<float>(y, x + 1);
          const float zu = depth.at<float>(y - 1, x), zd = depth.at<float>(y + 1, x);
          if (zl > 0 && zr > 0 && zu > 0 && zd > 0) {
            const Eigen::Vector3d p = k.Unproject(x, y, z);
            const Eigen::Vector3d du = k.Unproject(x + 1, y, zr) - k.Unproject(x - 1, y, zl);
            const Eigen::Vector3d dv = k.Unproject(x, y + 1, zd) - k.Unproject(x, y - 1, zu);
            const Eigen::Vector3d n = du.cross(dv);
            if (n.norm() > 0.0)
              theta = std::acos(std::min(1.0, std::abs(n.normalized().dot(p.normalized()))));
          }
        }
        const double sigma = scale * LateralNoiseSigmaPx(theta);
        const std::uint64_t pixel = static_cast<std::uint64_t>(y) * w + x;
        const int sx = std::clamp(
            static_cast<int>(std::lround(x + sigma * displacement(field_x, y, x, pixel, 0))), 0,
            w - 1);
        const int sy = std::clamp(
            static_cast<int>(std::lround(y + sigma * displacement(field_y, y, x, pixel, 1))), 0,
            h - 1);
        out.at<float>(y, x) = depth.at<float>(sy, sx);
        if (source != nullptr) source->at<int>(y, x) = sy * w + sx;
      }
    }
  });
  return out;
}

cv::Mat CorrelatedDisparityNoise(const cv::Mat& depth, double focal_baseline, double sigma_px,
                                 int window_px, double subpixel, std::uint64_t seed) {
  GB_CHECK(depth.type() == CV_32FC1 && focal_baseline > 0.0);
  cv::Mat out = depth.clone();
  if (!(sigma_px > 0.0)) return out;
  const int n = std::max(1, window_px);
  cv::Mat field = GaussianField(depth.size(), seed, kCorrelated), smooth;
  // The mean of n x n unit normals has standard deviation 1 / n: times n is unit RMS again.
  cv::boxFilter(field, smooth, CV_32F, cv::Size(n, n), cv::Point(-1, -1), true, cv::BORDER_REFLECT);
  smooth *= static_cast<double>(n);
  for (int y = 0; y < depth.rows; ++y) {
    for (int x = 0; x < depth.cols; ++x) {
      const float z = depth.at<float>(y, x);
      if (!(z > 0.0f)) continue;
      double d = focal_baseline / z + sigma_px * smooth.at<float>(y, x);
      if (subpixel > 0.0) d = std::round(d / subpixel) * subpixel;
      // Noise never removes a measurement: the smallest disparity step stays (the far limit).
      d = std::max(d, subpixel > 0.0 ? subpixel : 1e-3);
      out.at<float>(y, x) = static_cast<float>(focal_baseline / d);
    }
  }
  return out;
}

cv::Mat EdgeHoles(const cv::Mat& depth, double focal_baseline, const DepthRealismOptions& options,
                  std::uint64_t seed, cv::Mat* lost) {
  GB_CHECK(depth.type() == CV_32FC1);
  InitLost(depth, lost);
  cv::Mat out = depth.clone();
  if (!(options.edge_hole_px > 0.0)) return out;
  const int w = depth.cols, h = depth.rows;
  // Discontinuity pixels: both sides of a disparity jump (missing depth does not count as a jump:
  // its own holes are the model's).
  cv::Mat edge(depth.size(), CV_8UC1, cv::Scalar(255));  // 0 on discontinuities (distance source)
  auto disparity = [&](int y, int x) {
    const float z = depth.at<float>(y, x);
    return z > 0.0f ? focal_baseline / z : -1.0;
  };
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double d = disparity(y, x);
      if (d < 0.0) continue;
      const int nx[2] = {x + 1, x}, ny[2] = {y, y + 1};
      for (int i = 0; i < 2; ++i) {
        if (nx[i] >= w || ny[i] >= h) continue;
        const double e = disparity(ny[i], nx[i]);
        if (e >= 0.0 && std::abs(e - d) > options.edge_jump_px) {
          edge.at<std::uint8_t>(y, x) = 0;
          edge.at<std::uint8_t>(ny[i], nx[i]) = 0;
        }
      }
    }
  }
  if (cv::countNonZero(edge) == w * h) return out;
  cv::Mat distance;
  cv::distanceTransform(edge, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  // The width along the edge: a uniform field in [0.5, 1.5] x edge_hole_px, smoothed over the
  // scale (Gaussian of the scale as sigma, renormalised to unit variance, mapped through the
  // normal CDF).
  const cv::Mat smooth =
      SmoothUnitField(depth.size(), seed, kEdgeWidth, options.edge_hole_scale_px);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (!(out.at<float>(y, x) > 0.0f)) continue;
      const double u = 0.5 * std::erfc(-smooth.at<float>(y, x) / std::numbers::sqrt2);
      const double width = options.edge_hole_px * (0.5 + u);
      if (distance.at<float>(y, x) < width) {
        out.at<float>(y, x) = 0.0f;
        Mark(lost, y, x);
      }
    }
  }
  return out;
}

cv::Mat SpeckleHoles(const cv::Mat& depth, const DepthRealismOptions& options, std::uint64_t seed,
                     cv::Mat* lost) {
  GB_CHECK(depth.type() == CV_32FC1);
  InitLost(depth, lost);
  cv::Mat out = depth.clone();
  if (!(options.speckle_density > 0.0)) return out;
  const int w = depth.cols, h = depth.rows;
  // The discrete power law on [1, max] by its cumulative table.
  std::vector<double> cdf(options.speckle_max_px);
  double total = 0.0;
  for (int a = 1; a <= options.speckle_max_px; ++a) {
    total += std::pow(static_cast<double>(a), -options.speckle_exponent);
    cdf[a - 1] = total;
  }
  const int reach =
      static_cast<int>(std::ceil(std::sqrt(options.speckle_max_px / std::numbers::pi))) + 1;
  std::vector<cv::Point> offsets;
  for (int dy = -reach; dy <= reach; ++dy)
    for (int dx = -reach; dx <= reach; ++dx) offsets.emplace_back(dx, dy);
  std::sort(offsets.begin(), offsets.end(), [](const cv::Point& a, const cv::Point& b) {
    const int da = a.x * a.x + a.y * a.y, db = b.x * b.x + b.y * b.y;
    if (da != db) return da < db;
    return std::atan2(a.y, a.x) < std::atan2(b.y, b.x);
  });
  GB_CHECK(static_cast<int>(offsets.size()) >= options.speckle_max_px);
  cv::Mat holes = cv::Mat::zeros(depth.size(), CV_8UC1);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::uint64_t pixel = static_cast<std::uint64_t>(y) * w + x;
      if (HashUniform(seed, pixel, 0, 0, kSpeckle) >= options.speckle_density) continue;
      const double u = HashUniform(seed, pixel, 1, 0, kSpeckle) * total;
      const int area =
          1 + static_cast<int>(std::lower_bound(cdf.begin(), cdf.end(), u) - cdf.begin());
      // The `area` pixels nearest the seed (offsets sorted by distance, ties by angle): a disc of
      // exactly that area where it does not leave the image.
      for (int i = 0; i < area; ++i) {
        const int xx = x + offsets[i].x, yy = y + offsets[i].y;
        if (xx >= 0 && xx < w && yy >= 0 && yy < h) holes.at<std::uint8_t>(yy, xx) = 255;
      }
    }
  }
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (holes.at<std::uint8_t>(y, x) != 0 && out.at<float>(y, x) > 0.0f) {
        out.at<float>(y, x) = 0.0f;
        Mark(lost, y, x);
      }
    }
  }
  return out;
}

cv::Mat LowAlbedoDropouts(const cv::Mat& depth, const cv::Mat& ir, double dropout_ir_signal,
                          std::uint64_t seed, cv::Mat* lost) {
  GB_CHECK(depth.type() == CV_32FC1);
  InitLost(depth, lost);
  cv::Mat out = depth.clone();
  if (!(dropout_ir_signal > 0.0) || ir.empty()) return out;
  GB_CHECK(ir.type() == CV_32FC1 && ir.size() == depth.size());
  const int w = depth.cols;
  for (int y = 0; y < depth.rows; ++y) {
    for (int x = 0; x < w; ++x) {
      if (!(out.at<float>(y, x) > 0.0f)) continue;
      const double p = std::clamp(1.0 - ir.at<float>(y, x) / dropout_ir_signal, 0.0, 1.0);
      const std::uint64_t pixel = static_cast<std::uint64_t>(y) * w + x;
      if (p > 0.0 && HashUniform(seed, pixel, 0, 0, kDark) < p) {
        out.at<float>(y, x) = 0.0f;
        Mark(lost, y, x);
      }
    }
  }
  return out;
}

DepthRealismResult ApplyDepthRealism(const cv::Mat& depth, const cv::Mat& ir,
                                     const datasets::CameraIntrinsics& k, double focal_baseline,
                                     int window_px, double subpixel,
                                     const DepthRealismOptions& options, std::uint64_t seed) {
  DepthRealismResult r;
  r.depth = depth;
  if (!options.Enabled() || depth.empty()) return r;
  std::string error;
  if (!options.IsValid(&error)) throw Error("sensor.depth_realism", error);
  // Edge holes are placed on the sensor's own discontinuities before the noise moves them.
  cv::Mat d = EdgeHoles(depth, focal_baseline, options, HashValues({seed, 1}), &r.lost_edge);
  d = LateralNoise(d, k, options.lateral_noise_scale, HashValues({seed, 2}), &r.lateral_source,
                   options.lateral_noise_correlation_px);
  d = CorrelatedDisparityNoise(d, focal_baseline, options.correlated_noise_px, window_px, subpixel,
                               HashValues({seed, 3}));
  d = SpeckleHoles(d, options, HashValues({seed, 4}), &r.lost_speckle);
  d = LowAlbedoDropouts(d, ir, options.dropout_ir_signal, HashValues({seed, 5}), &r.lost_dark);
  r.depth = d;
  return r;
}

// ---------------------------------------------------------------------------------------------
// Registration

RegisteredDepth RegisterDepth(const cv::Mat& depth_ir, const cv::Mat& fail_ir, const cv::Mat& ir_ir,
                              const datasets::CameraIntrinsics& ir,
                              const datasets::CameraIntrinsics& rgb,
                              const datasets::Rigid3d& rgb_from_ir) {
  GB_CHECK(depth_ir.type() == CV_32FC1 && depth_ir.cols == ir.width && depth_ir.rows == ir.height);
  RegisteredDepth r;
  r.depth = cv::Mat::zeros(rgb.height, rgb.width, CV_32FC1);
  cv::Mat source(rgb.height, rgb.width, CV_32SC1, cv::Scalar(-1));  // IR pixel index kept
  for (int y = 0; y < ir.height; ++y) {
    for (int x = 0; x < ir.width; ++x) {
      const float z = depth_ir.at<float>(y, x);
      if (!(z > 0.0f)) continue;
      const Eigen::Vector3d p = rgb_from_ir * ir.Unproject(x, y, z);
      if (!(p.z() > 0.0)) continue;
      const Eigen::Vector2d uv = rgb.Project(p);
      const int u = static_cast<int>(std::lround(uv.x())),
                v = static_cast<int>(std::lround(uv.y()));
      if (u < 0 || u >= rgb.width || v < 0 || v >= rgb.height) continue;
      float& kept = r.depth.at<float>(v, u);
      if (kept > 0.0f && kept <= p.z()) continue;
      kept = static_cast<float>(p.z());
      source.at<int>(v, u) = y * ir.width + x;
    }
  }
  // Single-pixel stretch gaps of a continuous surface: filled from their neighbours (the depth of
  // the nearer of two opposite neighbours within 2 % of each other).
  cv::Mat filled = r.depth.clone();
  for (int v = 1; v + 1 < rgb.height; ++v) {
    for (int u = 1; u + 1 < rgb.width; ++u) {
      if (r.depth.at<float>(v, u) > 0.0f) continue;
      const int pairs[4][4] = {{0, -1, 0, 1}, {-1, 0, 1, 0}, {-1, -1, 1, 1}, {-1, 1, 1, -1}};
      for (const auto& q : pairs) {
        const float a = r.depth.at<float>(v + q[0], u + q[1]);
        const float b = r.depth.at<float>(v + q[2], u + q[3]);
        if (a > 0.0f && b > 0.0f && std::abs(a - b) <= 0.02f * std::min(a, b)) {
          filled.at<float>(v, u) = std::min(a, b);
          source.at<int>(v, u) =
              a <= b ? source.at<int>(v + q[0], u + q[1]) : source.at<int>(v + q[2], u + q[3]);
          break;
        }
      }
    }
  }
  r.depth = filled;
  // The IR field in the RGB image: the IR border reprojected at its depth (where the border has
  // none, the nearest border depth along it; the median depth when it has none at all).
  std::vector<cv::Point> border_ir;
  for (int x = 0; x < ir.width; ++x) border_ir.emplace_back(x, 0);
  for (int y = 1; y < ir.height; ++y) border_ir.emplace_back(ir.width - 1, y);
  for (int x = ir.width - 2; x >= 0; --x) border_ir.emplace_back(x, ir.height - 1);
  for (int y = ir.height - 2; y > 0; --y) border_ir.emplace_back(0, y);
  std::vector<float> border_z(border_ir.size(), 0.0f);
  std::vector<float> valid;
  for (int y = 0; y < ir.height; y += 4)
    for (int x = 0; x < ir.width; x += 4)
      if (depth_ir.at<float>(y, x) > 0.0f) valid.push_back(depth_ir.at<float>(y, x));
  float fallback = 1.0f;
  if (!valid.empty()) {
    std::nth_element(valid.begin(), valid.begin() + valid.size() / 2, valid.end());
    fallback = valid[valid.size() / 2];
  }
  const int nb = static_cast<int>(border_ir.size());
  for (int i = 0; i < nb; ++i) border_z[i] = depth_ir.at<float>(border_ir[i].y, border_ir[i].x);
  std::vector<float> nearest = border_z;
  for (int i = 0; i < nb; ++i) {
    if (nearest[i] > 0.0f) continue;
    for (int step = 1; step < nb / 2; ++step) {
      const float a = border_z[(i + step) % nb], b = border_z[(i - step + nb) % nb];
      if (a > 0.0f || b > 0.0f) {
        nearest[i] = a > 0.0f ? a : b;
        break;
      }
    }
    if (nearest[i] <= 0.0f) nearest[i] = fallback;
  }
  std::vector<cv::Point> polygon;
  for (int i = 0; i < nb; ++i) {
    // The border pixel's centre at its depth: where its depth lands, the outermost RGB pixels the
    // splatting can reach. Through the outer edge, half a pixel further, the field took a column
    // or row of RGB pixels no IR pixel reaches, invalid along the mask in runs as long as the
    // border's steps: 48 % of the pixels along the mask invalid on kinect_glasses_room.yaml, the
    // real frame's 14 % (280 of 1,971), now 3-4 %.
    const Eigen::Vector3d p =
        rgb_from_ir * ir.Unproject(border_ir[i].x, border_ir[i].y, nearest[i]);
    if (!(p.z() > 0.0)) continue;
    const Eigen::Vector2d uv = rgb.Project(p);
    polygon.emplace_back(static_cast<int>(std::lround(uv.x())),
                         static_cast<int>(std::lround(uv.y())));
  }
  cv::Mat inside = cv::Mat::zeros(rgb.height, rgb.width, CV_8UC1);
  if (polygon.size() >= 3)
    cv::fillPoly(inside, std::vector<std::vector<cv::Point>>{polygon}, cv::Scalar(255));
  r.outside = 255 - inside;
  r.depth.setTo(0.0f, r.outside);
  r.shadow = (r.depth <= 0.0f) & inside;
  // Missing depth the IR camera had inside the field is the sensor's, not a registration hole:
  // only pixels no IR pixel with depth reached count as shadows, which is what `shadow` holds
  // (IR pixels without depth are never splatted, so their holes land here too; the caller carries
  // the fail reasons of the IR image to tell them apart).
  if (!fail_ir.empty() || !ir_ir.empty()) {
    if (!fail_ir.empty()) r.fail_reason = cv::Mat::zeros(rgb.height, rgb.width, CV_8UC1);
    if (!ir_ir.empty()) r.ir = cv::Mat::zeros(rgb.height, rgb.width, CV_32FC1);
    // Pixels without a kept IR pixel take the IR pixel their ray meets at the fallback depth of the
    // nearest valid neighbour: approximated by projecting the RGB pixel into the IR camera at the
    // frame's median depth.
    const datasets::Rigid3d ir_from_rgb = rgb_from_ir.Inverse();
    for (int v = 0; v < rgb.height; ++v) {
      for (int u = 0; u < rgb.width; ++u) {
        int index = source.at<int>(v, u);
        if (r.depth.at<float>(v, u) <= 0.0f) index = -1;
        int sx = -1, sy = -1;
        if (index >= 0) {
          sx = index % ir.width;
          sy = index / ir.width;
        } else {
          const Eigen::Vector3d p = ir_from_rgb * rgb.Unproject(u, v, fallback);
          if (p.z() > 0.0) {
            const Eigen::Vector2d uv = ir.Project(p);
            sx = static_cast<int>(std::lround(uv.x()));
            sy = static_cast<int>(std::lround(uv.y()));
          }
        }
        const bool in_ir = sx >= 0 && sx < ir.width && sy >= 0 && sy < ir.height;
        if (!fail_ir.empty() && in_ir)
          r.fail_reason.at<std::uint8_t>(v, u) = fail_ir.at<std::uint8_t>(sy, sx);
        if (!ir_ir.empty() && in_ir) r.ir.at<float>(v, u) = ir_ir.at<float>(sy, sx);
      }
    }
  }
  return r;
}

}  // namespace glassbench::sim
