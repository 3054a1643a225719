#include "glassbench/simulator/scene.h"

#include <cmath>
#include <sstream>
#include <string>

#include "glassbench/datasets/error.h"

namespace glassbench::sim {

std::string_view ToString(TextureKind k) {
  switch (k) {
    case TextureKind::kUniform:
      return "uniform";
    case TextureKind::kWood:
      return "wood";
    case TextureKind::kPainting:
      return "painting";
    case TextureKind::kDesk:
      return "desk";
  }
  return "uniform";
}

TextureKind ParseTextureKind(std::string_view text) {
  for (TextureKind k :
       {TextureKind::kUniform, TextureKind::kWood, TextureKind::kPainting, TextureKind::kDesk}) {
    if (ToString(k) == text) return k;
  }
  throw Error("texture", "unknown texture \"" + std::string(text) +
                             "\" (known: uniform, wood, painting, desk)");
}

namespace {

// The calibrated realistic presets (docs/realism.md, "Sensor realism"): each value below is set
// from a statistic of the real frames of ../shared/data/real, measured by
// tests/unit/sim_realism_calibration_test.cc beside the simulated one, or from SENSORS.md where the
// frames cannot tell (said so); knobs no real frame here can measure stay off.
SensorRig MakeKinectV1RealPreset() {
  SensorRig rig = MakeSensorPreset("kinect_v1");
  rig.name = "kinect_v1_real";
  // The registered RGB camera of the real WG frame (camera.yml: fx = fy = 525, cx 320.5, cy 240.5).
  rig.camera = CameraIntrinsics{525.0, 525.0, 320.5, 240.5, 640, 480};
  // The IR camera, from the four band widths of registrationMask.png (left 19, right 69, top 58,
  // bottom 15 px): the bands' sums give the IR field's scale, 525 / fx = (639 - 19 - 69) / 639 and
  // 525 / fy = (479 - 58 - 15) / 479, so fx 609, fy 619; their differences the principal point,
  // with the 2.5 cm IR-RGB offset's parallax at the desk's 0.87 m (15 px): cx 332.8, cy 215.4.
  rig.ir.intrinsics = CameraIntrinsics{609.0, 619.0, 332.8, 215.4, 640, 480};
  rig.registration.enabled = true;
  // The calibration error stays 0: the WG frame has no ground truth to measure one against (the
  // knob is there for studies: sensor.registration.rotation_error_deg / translation_error).
  // The near limit: the real frame holds depth down to 0.670 m (its 0.1 % quantile 0.672 m); the
  // plain preset's nominal 0.8 m would drop it.
  rig.depth.z_min = 0.67;
  RgbRealismOptions& rgb = rig.rgb_realism;
  // Set since session 18 on scenarios/scenes/kinect_wg_desk.yaml, the real frame's own view
  // (frames 0-1; statistics by `glassbench inspect --frame-statistics` on the render and on the
  // imported real frame, the same functions): before, on kinect_glasses_room.yaml's random views,
  // whose flattest tiles were a bright wall and screen.
  // The exposure: the real camera's auto-exposure brightens the dim room. 16 x 16 tiles at matched
  // places of the real view, grey mean real against this preset: desk 64 / 62 DN against 68 / 80,
  // the wall 135 against 144 at exposure 3 (37 / 45 and 86 at 1, 55 / 65 and 119 at 2); the pad
  // stays darker (49 at 1, 86 at 3, real 128: its albedo, a guess).
  rgb.exposure = 3.0;
  // The PSF from the shape of image.png's step edges (801 profiles): 10-90 % rise 4.40 px, 25-75 %
  // rise 1.83 px, largest one-pixel step 0.372 of the step. One Gaussian cannot give all three
  // (sigma 1.5: 25-75 % 2.48, largest step 0.23, and thin lines such as glass rims washed out): a
  // sharp core in a halo. A grid over core 0.3-0.45 px, halo 2.5-3.25 px, weight 0.2-0.33 at the
  // exposure above: core 0.38, halo 3.0, weight 0.29 gives 4.46-4.48 / 1.66-1.69 / 0.361-0.364
  // (the smallest largest deviation in units of the asserted tolerances; a weight of 0.2 sharpens
  // the Canny density to 0.040 but drops the 10-90 % rise to 3.5 px, 0.33 gives 4.6-4.9 / 1.77 /
  // 0.35). Then the shot gain the flat-patch noise, 0.72 DN: 12 e-/DN gives 0.72-0.73 (8: 0.79,
  // 16: 0.69, 24: 0.65). The noise is added in linear DN before the sRGB curve, so the exposure
  // and the gain are set together: at exposure 1 the dark desk's noise was 1.2-1.7 DN. The read
  // noise, 1 DN, is not separable from the shot noise on one frame (assumed). The Kinect v1's
  // colour stream is a Bayer mosaic demosaiced by the driver (the demosaicing's own blur is in the
  // figures above); image.png is lossless (no JPEG). On kinect_glasses_room.yaml the same values
  // stay inside the real ranges (docs/realism.md).
  rgb.shot_gain_e_per_dn = 12.0;
  rgb.read_noise_dn = 1.0;
  rgb.blur_sigma_px = 0.38;
  rgb.blur_halo_sigma_px = 3.0;
  rgb.blur_halo_weight = 0.29;
  rgb.bayer = true;
  // Exposure and white-balance jitter need a sequence of frames of one scene: off.
  // Depth, set on kinect_wg_desk.yaml since session 18 (kinect_glasses_room.yaml before: its
  // random views mixed the scene's content into the whole-frame statistics the knobs were set on).
  // The holes beside depth jumps (datasets::MeasureDepthEdgeRuns, `inspect --edge-baselines
  // 0.05,0.025`): the real frame's are as wide as the geometry makes them, the projector's shadow
  // (f 5 cm (1/z_near - 1/z_far) in the registered image) on the left of a foreground and the
  // registration's disocclusion (f 2.5 cm (...)) on its right, their median excess -0.95 and -0.99
  // px (277 and 180 runs: the foreground fattened by a pixel, not modelled); half a 9 px window
  // lost beside every jump, and the 1 px edge holes, gave +3.2 and +6.6 px, and the invalid
  // fraction 0.072 against the real 0.051. So no band and no edge holes: -0.2 and +0.2 px.
  rig.depth.occlusion_band_px = 0;
  DepthRealismOptions& d = rig.depth_realism;
  // SENSORS.md's lateral noise (Nguyen et al. 2012) as published, its displacements correlated
  // over 4 px: drawn per pixel they fray every hole's rim into one- to four-pixel holes; with the
  // bands gone the rims of the shadows are what remains to fray: over 2 px 121-131 holes on the
  // real view (real 98), over 4 px 98-111, over 8 px the same within the frames' spread.
  d.lateral_noise_scale = 1.0;
  d.lateral_noise_correlation_px = 4.0;
  // Holes: with the shadows' rims and the things the real view holds, the hole count (98-111) and
  // the small-hole shares are the real frame's without speckles (0.00008 adds 10-20 holes, most of
  // one pixel, against the real 98): the speckle and edge-hole stages are off.
  d.edge_hole_px = 0.0;
  d.speckle_density = 0.0;
  // Glass: the real frame's depth inside the glasses (the simulated glasses' masks and ideal depth
  // at the authors' estimated poses): none of the tall glass's or the cup's valid pixels lies
  // within 1 cm of the glass surface (all behind it: the desk seen through), against 55-60 % and 36
  // % under the scattering spots set on the D435 frames (depth model A's step 4b). The Kinect's
  // frame shows no surface returns: the spots off (the tall glass then loses 0.80-0.81 of its
  // pixels, real 0.86; the highlight lobe changes nothing on this frame and stays).
  rig.depth.scatter_coverage = 0.0;
  // Window-correlated noise and low-albedo dropouts: the desk frame has no flat patch with known
  // depth or albedo to measure them on: off.
  return rig;
}

SensorRig MakeRealsenseD435RealPreset() {
  SensorRig rig = MakeSensorPreset("realsense_d435");
  rig.name = "realsense_d435_real";
  RgbRealismOptions& rgb = rig.rgb_realism;
  // The four ClearGrasp frames at 848x480: flat-patch noise 0.54-0.68 DN, edge width 3.10-4.62 px
  // (10-90 %), 1.27-1.87 px (25-75 %), largest one-pixel step 0.400-0.462 of the step; the JPEG
  // quality 95 read from their quantisation tables (IJG scaling of the luminance table). The PSF
  // as the Kinect's (session 16): one Gaussian of sigma 1.4 gave 4.33 / 2.27-2.29 / 0.24, outside
  // the last two; a halo of 4 px and weight 0.25 about the render's and the demosaicing's own
  // sharpness (no further core blur) gives 3.44-3.50 / 1.38-1.41 / 0.411-0.417 on
  // d435_bottles.yaml frames 0-1 (core 0-0.4, halo 2.5-4.5, weight 0.25-0.35 tried; with weight
  // 0.3 the largest step stays under 0.40).
  rgb.shot_gain_e_per_dn = 4.5;
  rgb.read_noise_dn = 1.0;
  rgb.blur_sigma_px = 0.0;
  rgb.blur_halo_sigma_px = 4.0;
  rgb.blur_halo_weight = 0.25;
  rgb.bayer = true;
  rgb.jpeg_quality = 95;
  DepthRealismOptions& d = rig.depth_realism;
  d.lateral_noise_scale = 1.0;
  // The count (366-542) and size shares of the holes outside the transparent objects' masks.
  d.edge_hole_px = 1.5;
  d.speckle_density = 0.001;
  d.speckle_exponent = 1.4;
  d.speckle_max_px = 1000;
  return rig;
}

}  // namespace

bool IrCameraOptions::IsValid(std::string* error) const {
  std::ostringstream what;
  std::string why;
  if (!intrinsics.IsValid(&why)) {
    what << "intrinsics: " << why;
  } else if (!(projector_x != 0.0 && std::abs(projector_x) <= 1.0)) {
    what << "projector_x must be nonzero and within 1 m (got " << projector_x << ")";
  } else if (pattern.dot_count < 0) {
    what << "pattern.dot_count must be >= 0 (got " << pattern.dot_count << ")";
  } else if (!(pattern.contrast >= 0.0 && pattern.contrast <= 1.0)) {
    what << "pattern.contrast must lie in [0, 1] (got " << pattern.contrast << ")";
  } else if (!(pattern.dot_radius_px > 0.0)) {
    what << "pattern.dot_radius_px must be > 0 (got " << pattern.dot_radius_px << ")";
  } else if (!(pattern.dot_edge_px >= 0.0)) {
    what << "pattern.dot_edge_px must be >= 0 (got " << pattern.dot_edge_px << ")";
  } else if (!(pattern.jitter >= 0.0 && pattern.jitter <= 1.0)) {
    what << "pattern.jitter must lie in [0, 1] (got " << pattern.jitter << ")";
  } else if (!(ambient >= 0.0)) {
    what << "ambient must be >= 0 (got " << ambient << ")";
  } else if (!(electrons_per_unit > 0.0)) {
    what << "electrons_per_unit must be > 0 (got " << electrons_per_unit << ")";
  } else if (!(full_well_electrons > 0.0)) {
    what << "full_well_electrons must be > 0 (got " << full_well_electrons << ")";
  } else if (!(read_noise_electrons >= 0.0)) {
    what << "read_noise_electrons must be >= 0 (got " << read_noise_electrons << ")";
  } else if (bits < 8 || bits > 16) {
    what << "bits must lie in [8, 16] (got " << bits << ")";
  } else {
    return true;
  }
  if (error != nullptr) *error = what.str();
  return false;
}

SensorRig MakeSensorPreset(const std::string& name) {
  if (name == "kinect_v1_real") return MakeKinectV1RealPreset();
  if (name == "realsense_d435_real") return MakeRealsenseD435RealPreset();
  SensorRig rig;
  rig.name = name;
  if (name == "kinect_v1") {
    // SENSORS.md, Kinect v1: 640x480 IR camera, fx about 571-594 px (ROS calibration page: 580);
    // projector 7.5 cm along +x; 1/8 px disparity steps; 0.8-4.0 m default range; 9x9 window.
    rig.camera = CameraIntrinsics{580.0, 580.0, 319.5, 239.5, 640, 480};
    rig.depth.kind = DepthSensorKind::kStructuredLight;
    rig.depth.baseline = 0.075;
    rig.depth.subpixel = 1.0 / 8.0;
    rig.depth.z_min = 0.8;
    rig.depth.z_max = 4.0;
    rig.depth.window_px = 9;
    rig.ir.intrinsics = rig.camera;
    rig.ir.rgb_from_ir = Rigid3d(Eigen::Matrix3d::Identity(), Eigen::Vector3d(-0.025, 0.0, 0.0));
    rig.ir.projector_x = rig.depth.baseline;
    return rig;
  }
  if (name == "realsense_d435") {
    // SENSORS.md, D435: 848x480 optimal mode with fx about 425 px, baseline 50 mm (approx.),
    // 1/32 px subpixel, 9x9 census window, MinZ about f*B/126 = 0.17 m, sigma_sub about 0.08 px.
    // The far limit (10 m) is Intel's nominal maximum; the noise model makes far depth useless
    // long before that.
    rig.camera = CameraIntrinsics{425.0, 425.0, 423.5, 239.5, 848, 480};
    rig.depth.kind = DepthSensorKind::kActiveStereo;
    rig.depth.baseline = 0.050;
    rig.depth.subpixel = 1.0 / 32.0;
    rig.depth.z_min = 425.0 * 0.050 / 126.0;
    rig.depth.z_max = 10.0;
    rig.depth.window_px = 9;
    rig.depth.noise_subpixel_rms = 0.08;
    rig.ir.intrinsics = rig.camera;
    rig.ir.rgb_from_ir = Rigid3d(Eigen::Matrix3d::Identity(), Eigen::Vector3d(-0.015, 0.0, 0.0));
    rig.ir.projector_x = 0.025;
    rig.ir.pattern.dot_count = 5000;
    rig.ir.bits = 8;
    rig.ir.electrons_per_unit = 1000.0;
    rig.ir.full_well_electrons = 2550.0;
    rig.ir.read_noise_electrons = 20.0;
    return rig;
  }
  throw Error("sensor preset",
              "unknown preset \"" + name +
                  "\" (known: kinect_v1, realsense_d435, kinect_v1_real, realsense_d435_real)");
}

}  // namespace glassbench::sim
