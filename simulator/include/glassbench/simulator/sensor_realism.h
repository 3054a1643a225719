#pragma once
// Sensor realism (issue 20 items 1 and 3, docs/realism.md "Sensor realism"): what a real camera
// does to an image after the light reaches it, as post-processing stages of the rendered RGB and
// sensor depth, each a small function with its own knob. Every knob defaults to off: the plain
// presets (kinect_v1, realsense_d435) keep their images byte for byte; the `_real` presets
// (MakeSensorPreset, scene.h) turn them on with values calibrated on the real frames of
// ../shared/data/real (tests/unit/sim_realism_test.cc measures both side by side).
//
// RGB (ApplyRgbRealism), in the order a camera applies them: the per-frame auto-exposure and
// white-balance gains, the optics' point-spread function (a Gaussian), the RGGB colour-filter
// mosaic, shot and read noise on the raw mosaic, demosaicing (cv::demosaicing), sRGB encoding and
// a JPEG round trip (cv::imencode). Gains, blur and noise act on linear values in 8-bit digital
// numbers (DN, 0..255 linear).
//
// Depth on opaque surfaces (ApplyDepthRealism), in disparity d = f b / z where the matcher works:
// lateral noise (SENSORS.md sigma_L = 0.8 + 0.035 theta / (pi/2 - theta) px: each pixel reads the
// depth of a neighbour displaced by a Gaussian of that sigma), window-correlated disparity noise
// (white noise box-filtered over the correlation window, so neighbours err together), edge holes
// at depth discontinuities, scattered speckle holes with a power-law size distribution, and
// low-albedo dropouts (the probability of losing a pixel rises as its IR signal falls).
//
// Every random draw is a pure function of (seed, pixel, purpose), the seed hashed from the scene
// seed and frame index by the Renderer: the same images with any thread count.

#include <algorithm>
#include <array>
#include <cstdint>
#include <string>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "glassbench/datasets/camera.h"
#include "glassbench/datasets/rigid.h"

namespace glassbench::sim {

// RGB realism knobs (sensor.rgb_realism in scene YAML). All off by default.
// True when every Brown-Conrady coefficient is 0 (no lens distortion).
inline bool IsZeroDistortion(const std::array<double, 5>& distortion) {
  return std::all_of(distortion.begin(), distortion.end(), [](double c) { return c == 0.0; });
}

struct RgbRealismOptions {
  // Shot noise: the sensor collects this many electrons per linear DN (8-bit full scale); the
  // noise variance of a raw value v DN is v / gain + read_noise_dn^2. 0 = no shot noise.
  double shot_gain_e_per_dn = 0.0;
  double read_noise_dn = 0.0;  // Gaussian read noise, linear DN RMS; 0 = none
  // The optics' point-spread function, a Gaussian of this sigma (px); the 10-90 % rise of a step
  // edge is 2 x 1.2816 sigma = 2.563 sigma. 0 = none. With a halo (blur_halo_weight > 0) the PSF
  // is (1 - w) G(blur_sigma_px) + w G(blur_halo_sigma_px): a sharp core in a wide halo, as a
  // cheap plastic lens's veiling glare; a step then rises steeply in its middle (the core: the
  // 25-75 % rise and the largest one-pixel step) and slowly at its ends (the halo: the 10-90 %
  // rise), and thin lines keep more of their contrast than under one Gaussian of the same 10-90 %
  // rise.
  double blur_sigma_px = 0.0;
  double blur_halo_sigma_px = 0.0;
  double blur_halo_weight = 0.0;  // in [0, 1); 0 = no halo
  bool bayer =
      false;  // RGGB mosaic of the linear image and demosaicing (cv::demosaicing, bilinear)
  // Exposure: the camera's gain on the rendered linear image before its noise, relative to the
  // renderer's light (a longer exposure or an auto-exposure that brightens a dim room: more
  // electrons, so relatively less shot noise, and whatever exceeds full scale saturates at 255).
  // 1 = the rendered radiance as is.
  double exposure = 1.0;
  // Auto-exposure jitter: the frame's gain is exposure x exp(N(0, exposure_jitter)), one draw per
  // frame.
  double exposure_jitter = 0.0;
  // White-balance jitter: the red and blue gains relative to green are exp(N(0, this)) each, one
  // draw per frame and channel.
  double white_balance_jitter = 0.0;
  int jpeg_quality = 0;  // 1..100: a JPEG round trip at this quality; 0 = none
  // Residual lens distortion, Brown-Conrady coefficients in OpenCV's order (k1, k2, p1, p2, k3):
  // the delivered image is the pinhole image seen through a lens the dataset's camera (pinhole K,
  // camera.json) does not describe, as an uncorrected calibration leaves it. All 0 = none.
  std::array<double, 5> distortion = {0.0, 0.0, 0.0, 0.0, 0.0};

  bool HasDistortion() const { return !IsZeroDistortion(distortion); }
  bool Enabled() const {
    return shot_gain_e_per_dn > 0.0 || read_noise_dn > 0.0 || blur_sigma_px > 0.0 ||
           blur_halo_weight > 0.0 || bayer || exposure != 1.0 || exposure_jitter > 0.0 ||
           white_balance_jitter > 0.0 || jpeg_quality > 0 || HasDistortion();
  }
  bool IsValid(std::string* error) const;
};

// Depth realism knobs on opaque surfaces (sensor.depth_realism). All off by default.
struct DepthRealismOptions {
  // Lateral noise: 0 = off; 1 = SENSORS.md's Nguyen et al. 2012 sigma_L (0.8 px at normal
  // incidence, growing with the incidence angle theta estimated from the depth's own normals);
  // other values scale it.
  double lateral_noise_scale = 0.0;
  // The displacements' correlation length, px (LateralNoise): 0 = independent per pixel, which
  // frays a depth edge pixel by pixel and cuts a hole's rim into many one- to four-pixel holes; a
  // block matcher's edges wander along the edge over about its window instead.
  double lateral_noise_correlation_px = 0.0;
  // Window-correlated disparity noise, RMS px after smoothing over window_px x window_px (the
  // correlation window, DepthSensorOptions::window_px): neighbouring pixels err together (their
  // correlation at one pixel's lag is (n - 1) / n). 0 = off.
  double correlated_noise_px = 0.0;
  // Edge holes: pixels within w px of a depth discontinuity (neighbours whose disparity differs by
  // more than edge_jump_px) are lost, w varying along the edge between 0.5 and 1.5 times
  // edge_hole_px (a random field smoothed over edge_hole_scale_px). 0 = off.
  double edge_hole_px = 0.0;
  double edge_jump_px = 1.0;
  double edge_hole_scale_px = 8.0;
  // Scattered speckle holes: a hole starts at each pixel with probability speckle_density; its
  // area A (px) follows the discrete power law P(A) ~ A^-speckle_exponent on [1, speckle_max_px]
  // and it is drawn as the A pixels nearest the seed (a disc of exactly that area). 0 = off.
  double speckle_density = 0.0;
  double speckle_exponent = 2.0;
  int speckle_max_px = 400;
  // Low-albedo dropouts: a pixel of IR signal s (the pattern-free IR image, 1 = a white card at 1
  // m) is lost with probability clamp(1 - s / dropout_ir_signal, 0, 1): dark surfaces lose depth
  // the darker they are. 0 = off.
  double dropout_ir_signal = 0.0;

  bool Enabled() const {
    return lateral_noise_scale > 0.0 || correlated_noise_px > 0.0 || edge_hole_px > 0.0 ||
           speckle_density > 0.0 || dropout_ir_signal > 0.0;
  }
  bool IsValid(std::string* error) const;
};

// Registration (sensor.registration): the Kinect's depth computed in its IR camera
// (IrCameraOptions::intrinsics and rgb_from_ir) and reprojected into the RGB camera, which believes
// the IR camera sits at rgb_from_ir composed with a calibration error. Off by default (the depth
// is then computed in the RGB camera itself, registration perfect).
struct RegistrationOptions {
  bool enabled = false;
  // The calibration error: the pose of the believed IR camera in the true IR camera's frame
  // (radians as a rotation vector, metres).
  Eigen::Vector3d rotation_error = Eigen::Vector3d::Zero();
  Eigen::Vector3d translation_error = Eigen::Vector3d::Zero();
  bool IsValid(std::string* error) const;
};

// --- RGB stages (each its own function, each with an analytic test in sim_sensor_realism_test) ---

// 8-bit sRGB BGR -> linear DN (CV_32FC3, 0..255) and back (rounded, clamped).
cv::Mat SrgbToLinearDn(const cv::Mat& bgr8);
cv::Mat LinearDnToSrgb(const cv::Mat& linear);
// The frame's exposure times white-balance gains, B G R (green gain = exposure).
Eigen::Vector3d ExposureWhiteBalanceGains(const RgbRealismOptions& options, std::uint64_t seed);
// Gaussian PSF (cv::GaussianBlur, reflected border); sigma 0 returns a copy. With halo_weight w >
// 0: (1 - w) G(sigma_px) * image + w G(halo_sigma_px) * image.
cv::Mat BlurOptics(const cv::Mat& image, double sigma_px, double halo_sigma_px = 0.0,
                   double halo_weight = 0.0);
// Linear CV_32FC3 BGR -> CV_32FC1 RGGB mosaic (R at even rows and even columns).
cv::Mat BayerMosaicRggb(const cv::Mat& linear_bgr);
// Shot + read noise on a single- or multi-channel linear image, in place: each value v gets
// sqrt(v / gain + read^2) N(0, 1), keyed by (seed, pixel, channel); then clamped to [0, 255].
void AddShotReadNoise(cv::Mat& linear, double shot_gain_e_per_dn, double read_noise_dn,
                      std::uint64_t seed);
// CV_32FC1 RGGB mosaic -> linear CV_32FC3 BGR (cv::demosaicing on a 16-bit raw, bilinear).
cv::Mat DemosaicRggb(const cv::Mat& mosaic);
// JPEG encode + decode at `quality` (1..100).
cv::Mat JpegRoundTrip(const cv::Mat& bgr8, int quality);
// Residual lens distortion (RgbRealismOptions::distortion) of an image of camera `k`: output pixel
// u shows the input (pinhole) image at K undistort(K^-1 u) (cv::undistortPoints, iterative),
// bilinear, black outside it; so a point the pinhole camera shows at x appears at
// K distort(K^-1 x) (cv::projectPoints with the coefficients). All-zero coefficients copy. The
// remap tables of the last camera and lens are kept (thread-safe) for the next frame.
cv::Mat ApplyLensDistortion(const cv::Mat& image, const datasets::CameraIntrinsics& k,
                            const std::array<double, 5>& distortion);
// The whole RGB chain on a rendered CV_8UC3 BGR image of camera `k` (the lens distortion first,
// on the linear image); returns `bgr8` itself when nothing is on.
cv::Mat ApplyRgbRealism(const cv::Mat& bgr8, const datasets::CameraIntrinsics& k,
                        const RgbRealismOptions& options, std::uint64_t seed);

// --- Depth stages (depth CV_32FC1 metres, 0 = none; `lost` CV_8UC1 gets 255 where a stage drops a
// pixel that had depth) ---

// SENSORS.md's lateral noise sigma_L (px) at incidence theta (radians), Nguyen et al. 2012.
double LateralNoiseSigmaPx(double theta);
// Each pixel takes the depth of the pixel at round(u + sigma dx), round(v + sigma dy), the
// displacement standard-normal per pixel (correlation_px 0) or standard-normal fields smoothed over
// correlation_px (a Gaussian of that sigma, renormalised: each pixel's displacement keeps its
// sigma, neighbours move together), sigma = scale * LateralNoiseSigmaPx(theta), theta from the
// depth's normals (intrinsics `k`). `source` (optional) gets, per pixel, the index y * width + x of
// the pixel whose depth it took (so that a caller can carry other per-pixel data along).
cv::Mat LateralNoise(const cv::Mat& depth, const datasets::CameraIntrinsics& k, double scale,
                     std::uint64_t seed, cv::Mat* source = nullptr, double correlation_px = 0.0);
// Disparity f b / z plus white noise box-filtered over window_px and scaled to `sigma_px` RMS, then
// quantised to `subpixel` (0: not quantised) and back to depth; a disparity pushed below one step
// keeps one step (noise never removes a measurement).
cv::Mat CorrelatedDisparityNoise(const cv::Mat& depth, double focal_baseline, double sigma_px,
                                 int window_px, double subpixel, std::uint64_t seed);
// Edge holes (DepthRealismOptions::edge_hole_px and friends), marking what it drops in `lost`.
cv::Mat EdgeHoles(const cv::Mat& depth, double focal_baseline, const DepthRealismOptions& options,
                  std::uint64_t seed, cv::Mat* lost);
// Speckle holes (speckle_density, speckle_exponent, speckle_max_px).
cv::Mat SpeckleHoles(const cv::Mat& depth, const DepthRealismOptions& options, std::uint64_t seed,
                     cv::Mat* lost);
// Low-albedo dropouts from the pattern-free IR image `ir` (CV_32FC1).
cv::Mat LowAlbedoDropouts(const cv::Mat& depth, const cv::Mat& ir, double dropout_ir_signal,
                          std::uint64_t seed, cv::Mat* lost);
// The whole depth chain; `lost_edge`, `lost_speckle`, `lost_dark` (optional) get the dropped pixels
// of each hole kind. Returns `depth` itself when nothing is on.
struct DepthRealismResult {
  cv::Mat depth;
  cv::Mat lost_edge, lost_speckle, lost_dark;  // CV_8UC1 255 where that stage dropped depth
  cv::Mat lateral_source;  // CV_32SC1, LateralNoise's source pixel index (empty when off)
};
DepthRealismResult ApplyDepthRealism(const cv::Mat& depth, const cv::Mat& ir,
                                     const datasets::CameraIntrinsics& k, double focal_baseline,
                                     int window_px, double subpixel,
                                     const DepthRealismOptions& options, std::uint64_t seed);

// --- Registration ---

// Reprojects `depth_ir` (CV_32FC1, the IR camera's, intrinsics `ir`) into the RGB camera `rgb`
// through rgb_from_ir (the believed extrinsics): each IR pixel with depth is splatted onto its
// nearest RGB pixel, the nearest depth kept (a z-buffer); `fail_ir` (CV_8UC1) and `ir_ir`
// (CV_32FC1), either optional, follow the kept IR pixel. `outside` gets 255 on the RGB pixels
// outside the IR camera's field (the polygon of the IR image's border reprojected at its depth:
// the registration border of a real Kinect's registrationMask.png), `shadow` on the pixels inside
// it that no IR pixel reaches (occlusion shadows and stretch gaps of the reprojection); a gap of
// one pixel between neighbours within 2 % of each other is filled from them (as a continuous
// surface seen slightly stretched).
struct RegisteredDepth {
  cv::Mat depth, fail_reason, ir, outside, shadow;
};
RegisteredDepth RegisterDepth(const cv::Mat& depth_ir, const cv::Mat& fail_ir, const cv::Mat& ir_ir,
                              const datasets::CameraIntrinsics& ir,
                              const datasets::CameraIntrinsics& rgb,
                              const datasets::Rigid3d& rgb_from_ir);

}  // namespace glassbench::sim
