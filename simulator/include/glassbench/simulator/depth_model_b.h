#pragma once
// Sensor depth, model B (`sensor.depth_model: b`, DepthModelKind::kMatched): the projected dot
// pattern is matched as the sensor matches it, so that depth failures on glass emerge from the
// matcher instead of from rules (model A, depth_model.h). Both read the same scene and write the
// same SensorDepthImages, in the same camera (scene.world_from_cam, scene.sensor.camera): the
// Renderer registers either into the RGB camera alike.
//
// The IR images are those of the IR camera model (ir_camera.h: dominant paths through glass, the
// projector's refracted path, Fresnel and Beer losses of the IR band, glints, shot and read
// noise of scene.sensor.ir) with the first glass surface's reflected layer (first_reflection),
// rendered from the depth camera's pose with its intrinsics.
//
// Structured light (Kinect v1; SENSORS.md, ROS kinect_calibration/technical):
//  1. The IR camera's image of the scene's pattern, the projector at `baseline` along +x.
//  2. The memorised reference: the same camera's noise-free image of the pattern on a white plane
//     facing it at reference_distance z0, rendered by the same model once per configuration and
//     cached (three tiles side by side, so that every disparity of the search has a reference).
//  3. Block matching along the row: normalised cross-correlation of the window_px x window_px
//     window (clipped at the image border) against the reference at `search_positions` integer
//     relative disparities d (reference column u - d) spanning [fb / z_max - fb / z0,
//     fb / z_min - fb / z0] plus a margin; the peak refined by a parabola through its neighbours
//     and rounded to `subpixel` (1/8 px): depth 1 / z = 1 / z0 + d / (f b), in steps of z^2
//     subpixel / (f b). Sums are integers (digital numbers): exact, so the same whatever the row
//     bands of the threads.
//  4. Outcome -> fail reason (DepthFailReason, first that applies):
//       saturated window (>= saturated_fraction of its pixels at full scale) -> kSpecularGlint;
//       low texture (window standard deviation below min_texture_noise x the read noise, in DN:
//         only noise, as in the projector's shadow, on black or where nothing is hit) ->
//         kWeakSignal;
//       peak at the end of the search (the true one may lie beyond) -> kOutOfRange;
//       no match (peak NCC below min_ncc) -> kDecorrelation;
//       ambiguous (a second peak, 2 or more positions away, within `uniqueness` of the peak's
//         NCC) -> kDecorrelation;
//       depth outside [z_min, z_max] -> kOutOfRange.
//
// Active stereo (RealSense D4xx):
//  1. Left image: the IR camera (the depth camera), the projector at scene.sensor.ir.projector_x
//     along its +x; right image: an imager at `baseline` along +x, the same projector.
//  2. OpenCV cv::StereoSGBM on the 8-bit pair (left padded by num_disparities dark columns, as
//     the right imager sees nothing there: the left band of f b / z px emerges), num_disparities
//     128 (the D4xx's), block sgbm_block_size, P1 = 8 b^2, P2 = 32 b^2 (OpenCV's usual, the
//     D4xx's 60 / 342 are in its census units), uniqueness sgbm_uniqueness_percent; OpenCV's own
//     left-right check and speckle filter off. The right disparity from the same matcher on the
//     mirrored pair. Subpixel: OpenCV's 1/16 px (the D4xx reports 1/32 px).
//  3. Outcome -> fail reason: saturated -> kSpecularGlint; low texture (left window) ->
//     kWeakSignal; SGBM invalid (no candidate passes the uniqueness test) -> kDecorrelation;
//     left-right inconsistent (|d_left(u) - d_right(u - d_left)| > max_left_right_px) ->
//     kOcclusionBand (its cause is a point the other imager does not see: the occlusion band
//     beside a foreground edge, model A's kProjectorShadow and kOcclusionBand alike); d <= 0 or
//     depth outside [z_min, z_max] -> kOutOfRange; z = f b / d.
//
// Not in model B: the Kinect's Nguyen noise model and the D4xx's Intel RMS model (noise comes from
// the IR images' shot and read noise through the matcher), model A's surface-return rules (spots,
// highlight lobe, relief) and DepthSensorOptions::ideal_depth (the Renderer's oracle either way).
// `ir` is the window mean of the noise-free IR signal over the pattern's mean intensity: about
// model A's pattern-free ir (1.0 = white card at 1 m facing the projector). `disparity` holds the
// matched disparity f b / z where one was found, 0 elsewhere.
// Every number is a pure function of (seed, scene, pixel): the same with any thread count.

#include <cstdint>
#include <string>
#include <string_view>

#include "glassbench/simulator/depth_model.h"
#include "glassbench/simulator/optics.h"
#include "glassbench/simulator/scene.h"

namespace glassbench::sim {

// The matcher's parameters beyond DepthSensorOptions (scene.h).
struct MatchedDepthOptions {
  // Structured light: the distance of the memorised reference plane, metres (SENSORS.md: "a known
  // reference depth Z0"; the value is not published, 1.5 m is assumed). With a noise-free reference
  // it moves the relative disparities only, not the depths.
  double reference_distance = 1.5;
  // Structured light: integer disparity positions searched (SENSORS.md: 64).
  int search_positions = 64;
  // Structured light: the lowest NCC accepted as a match. 0.4 (assumed): above the best of 64
  // positions of an unrelated 9x9 window (NCC standard deviation about 1/9, so about 0.27).
  double min_ncc = 0.4;
  // Structured light: a second NCC peak at least 2 positions from the best within this fraction
  // of the best's NCC makes the match ambiguous (the uniqueness ratio of block matchers, 10 %).
  double uniqueness = 0.1;
  // Both: a window whose standard deviation of digital numbers is at most this multiple of the
  // read noise (in DN; 0 with the IR noise off, then only a flat window) holds only noise: low
  // texture. 1.25 (assumed): a dark window's spread is the read noise.
  double min_texture_noise = 1.25;
  // Both: a window with at least this fraction of its pixels at full scale is saturated (a glint).
  double saturated_fraction = 0.25;
  // Active stereo: disparities searched (SENSORS.md: 128 for the D4xx; a multiple of 16).
  int num_disparities = 128;
  // Active stereo: SGBM's matching block, px (odd); 9 as the D4xx's census window.
  int sgbm_block_size = 9;
  // Active stereo: SGBM's clip of the horizontal derivative it matches beside the intensities
  // (OpenCV's preFilterCap; 63, its largest, keeps the dots' edges whole).
  int sgbm_prefilter_cap = 63;
  // Active stereo: SGBM's uniqueness ratio, per cent (OpenCV's usual range 5-15).
  int sgbm_uniqueness_percent = 10;
  // Active stereo: the left-right check's tolerance, px (OpenCV's disp12MaxDiff usual value 1).
  double max_left_right_px = 1.0;

  // False with a message naming the field, its value and the rule broken.
  bool IsValid(std::string* error) const;
};

// Model B's depth, fail reasons, IR and disparity of `scene` (scene.sensor: camera,
// DepthSensorOptions, IrCameraOptions for the projector's pattern, position and the IR streams'
// radiometry). Throws Error for invalid options or intrinsics.
SensorDepthImages RenderMatchedDepth(const RayTracer& tracer, const Scene& scene,
                                     std::uint64_t seed, const DepthModelOptions& options = {},
                                     const MatchedDepthOptions& matched = {});

// Either model, as scene.sensor.depth.model says (what the Renderer calls). `workspace` serves
// model A only.
SensorDepthImages RenderDepthOfModel(const RayTracer& tracer, const Scene& scene,
                                     std::uint64_t seed, const DepthModelOptions& options = {},
                                     DepthWorkspace* workspace = nullptr);

}  // namespace glassbench::sim
