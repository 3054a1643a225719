#pragma once
// A concrete scene: everything the renderer needs for one frame, in the world frame (metres). The
// world: the table top is the plane z = 0 with its centre at the origin, +z up; the back wall
// (optional) is the plane y = wall.distance facing -y. A SceneSampler (sampler.h) makes these from
// a scene description and a seed; YAML is parsed into the description in scenarios/ only.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "glassbench/datasets/camera.h"
#include "glassbench/datasets/object_model.h"
#include "glassbench/datasets/rigid.h"
#include "glassbench/simulator/sensor_realism.h"

namespace glassbench::sim {

using datasets::CameraIntrinsics;
using datasets::Rigid3d;

// painting: a seeded cluttered colour field; desk: an office desk's printed and dark things (sheets
// of printed paper, keyboards) on a plain top (texture.h)
enum class TextureKind { kUniform, kWood, kPainting, kDesk };
std::string_view ToString(TextureKind k);
TextureKind ParseTextureKind(std::string_view text);  // throws Error on an unknown name

struct SurfaceTexture {
  TextureKind kind = TextureKind::kUniform;
  Eigen::Vector3d color =
      Eigen::Vector3d(0.55, 0.55, 0.50);  // linear RGB albedo (the mean for textures)
  double ir_albedo = 0.6;                 // near-infrared albedo seen by the sensor
  double feature_size = 0.05;             // metres: wood grain spacing, painting blob size
  std::uint64_t seed = 0;                 // for the procedural patterns
};

struct Table {
  Eigen::Vector2d size = Eigen::Vector2d(1.2, 0.8);  // metres along x and y, centred at the origin
  SurfaceTexture texture;
};

struct Wall {
  bool enabled = false;
  double distance = 0.6;  // metres from the table centre along +y
  double height = 1.0;    // metres above the table
  double width = 2.0;     // metres along x
  SurfaceTexture texture;
};

struct PlacedObject {
  int obj_id = 0;
  Rigid3d world_from_obj;
};

struct PointLight {
  Eigen::Vector3d position = Eigen::Vector3d(0.5, -0.5, 1.5);  // world, metres
  Eigen::Vector3d intensity =
      Eigen::Vector3d::Constant(1.5);  // radiant intensity, linear RGB (W/sr)
};

struct AreaLight {
  Eigen::Vector3d corner = Eigen::Vector3d(-0.3, -0.3, 1.8);  // world, metres
  Eigen::Vector3d edge_u = Eigen::Vector3d(0.6, 0.0, 0.0);
  Eigen::Vector3d edge_v = Eigen::Vector3d(0.0, 0.6, 0.0);
  Eigen::Vector3d radiance = Eigen::Vector3d::Constant(4.0);  // emitted radiance, linear RGB
  int samples = 4;  // shadow rays per shading point (stratified)
};

struct Environment {
  Eigen::Vector3d sky_color =
      Eigen::Vector3d(0.7, 0.75, 0.8);  // radiance of rays that leave the scene
  Eigen::Vector3d ambient =
      Eigen::Vector3d::Constant(0.08);  // constant fill term on diffuse surfaces
};

// Which kind of active depth sensor, with its geometry.
enum class DepthSensorKind {
  kStructuredLight,  // Kinect v1: IR camera + speckle projector offset by baseline along +x
  kActiveStereo,     // RealSense D4xx: left (reference) IR imager + right imager offset by baseline
                     // along +x
};

// Which depth model turns the scene into the sensor's depth: model A (depth_model.h), refraction-
// aware triangulation with failure rules, or model B (depth_model_b.h), the projected pattern
// matched as the sensor matches it. Names "a" / "b" (also "analytic" / "matched").
enum class DepthModelKind { kAnalytic, kMatched };
std::string_view ToString(DepthModelKind k);                // "analytic" or "matched"
DepthModelKind ParseDepthModelKind(std::string_view text);  // throws Error on an unknown name

// The depth sensor and its failure model (model A). Defaults of the presets come from SENSORS.md.
struct DepthSensorOptions {
  DepthSensorKind kind = DepthSensorKind::kStructuredLight;
  DepthModelKind model = DepthModelKind::kAnalytic;  // model A unless a scene asks for B
  double baseline = 0.075;          // metres, projector (or second imager) along +x of the camera
  double subpixel = 1.0 / 8.0;      // disparity quantisation step, px
  double z_min = 0.8, z_max = 4.0;  // metres, valid range
  int window_px = 9;                // correlation window
  // Pixels lost beside a disparity jump (depth_model.h step 4, kOcclusionBand; model A), px of the
  // depth camera; negative: half the window, window_px / 2 (the plain presets). The real WG Kinect
  // frame loses none beyond the geometry (docs/realism.md): kinect_v1_real sets 0.
  int occlusion_band_px = -1;
  int OcclusionBandPx() const { return occlusion_band_px < 0 ? window_px / 2 : occlusion_band_px; }
  // Noise: Nguyen et al. 2012 (Kinect) or the Intel RMS model (D435), in disparity space.
  double noise_subpixel_rms = 0.08;  // px (D435 sigma_sub; Kinect uses the Nguyen model below)
  bool noise = true;
  double min_ir_signal =
      0.02;  // below: weak signal (IR albedo * cos(incidence) / z^2, normalised at 1 m)
  double max_incidence_deg = 80.0;  // above: grazing angle
  double glint_cos =
      0.995;  // projector mirror reflection within this cosine of the camera ray: glint
  // Pattern seen through glass (depth_model.h step 4, docs/realism.md). What decorrelates it is
  // the distortion the glass's optical power actually causes, measured on the traced paths, not
  // the curvature of its surfaces: a 0.5 mm PET shell of 32 mm radius has a power of about
  // (n - 1) t / (n R^2) = 0.2 dioptres per wall and lets the pattern through nearly undistorted,
  // a solid ball lens of the same radius about 20.
  // Left-right consistency: each view's correlation window lands on P's surface through its own
  // path; where glass bends the two paths differently, the second view's window is warped against
  // the camera's. The rule compares the correspondence map between the two views with the one of
  // a glass-free pinhole pair looking at the same plane and loses the pattern when the difference
  // moves the border of the window (window_px / 2 from its centre) by more than this, px. 2.25 px
  // is the tolerance the single-view stretch rule (DepthModelOptions::max_pattern_stretch, 1.5)
  // grants over half the 9 px window: 0.5 x 4.5 px. A flat pane warps both views alike (< 0.05 px
  // for a 2 cm slab).
  double max_window_warp_px = 2.25;
  // Two layers: a curved glass surface shows its own image (its Fresnel reflections, 4 % per
  // interface at normal incidence and tens of per cent toward the silhouette, of the lit
  // surroundings and of the projector's dots, and its highlights) within half its radius of
  // curvature of the surface (a curved mirror's focal length), so at about the glass's own
  // disparity, on top of the pattern seen through it at the background's. The matcher's cost then
  // has two minima; while they are less than half a correlation window apart they merge into the
  // background's, beyond it the pixel is lost (the D435 preset's second-peak and left-right
  // tests). This is that distance, px of disparity between the glass's image and the background:
  // half the 9 px window of both presets, as the occlusion band. On the four real D435 frames
  // (SENSORS.md) the background seen through the objects lies at most 4.2-5.0 px behind their
  // surface on three (at the preset's f b), 99 % within 8.7 px on the fourth. A flat pane's mirror
  // image lies as far behind it as what it mirrors: the rule never fires on flat glass.
  double max_layer_gap_px = 4.5;
  int max_glass_interfaces = 8;  // refracted paths with more interfaces than this: no depth
  // Surface returns on glass (depth_model.h step 4b, docs/realism.md): real sensors measure some
  // glass surfaces themselves, where the pattern on the surface outshines the one seen through it.
  // Highlight lobe: where the projector's mirror reflection on the first glass surface reaches the
  // camera within this cosine of the camera ray but outside glint_cos, the (rough-surface)
  // highlight is bright but not saturated and anchored on the surface: the surface is measured. Set
  // it to glint_cos to switch the lobe off. 0.98 (11.5 deg) is a lobe twice the saturated core's
  // width.
  double surface_return_cos = 0.98;
  // Scattering spots (dust, fingerprints, scratches, mould marks, frosted parts): balls of diameter
  // scatter_spot_size fixed in the object frame, one in each cubic cell of that size with
  // probability scatter_coverage, scatter the pattern diffusely from the glass surface with IR
  // albedo scatter_albedo. Where the pattern seen through the glass is lost (or weaker), a spot
  // whose signal passes min_ir_signal is measured on the surface. A spot must fill about a
  // correlation window to be matched: 15 mm is 9-13 px at 0.5-0.7 m for the D435. The coverage is
  // calibrated on the ClearGrasp D435 frames (docs/realism.md: 5-8 % of the transparent pixels
  // read within 1 cm on frames 80, 130, 153; 0.5 gives 3-9 %, mean 5.7 %, on the four frames of
  // scenarios/scenes/d435_bottles.yaml); 0 switches the spots off.
  double scatter_coverage = 0.5;
  double scatter_albedo = 0.1;
  double scatter_spot_size = 0.015;  // metres
  // An explicit oracle for ablations, off in both presets: the sensor reads the true depth of the
  // first surface at every pixel (glass included) up to z_max, exactly, with no other failure,
  // noise or quantisation; the IR image is the model's. What a method would do with a sensor that
  // saw glass perfectly.
  bool ideal_depth = false;
};

// The projector's dot pattern as the IR camera sees it (ir_pattern/): a fixed pseudo-random pattern
// in projector angles (the diffractive element's, the same for every frame and scene), one dot per
// cell of a square grid in the projector's tangent plane (a = x / z, b = y / z of the projector
// frame), jittered within its cell. The cell is sized so that dot_count dots fall in a field of the
// IR camera's size (width / fx by height / fy in tangent units): on a fronto-parallel plane, whose
// projector tangent plane maps onto the IR image with unit scale (same focal, shifted by the
// disparity), dot_count / (width * height) dots per pixel.
struct DotPatternOptions {
  // Dots over the IR camera's field. Kinect v1: a few tens of thousands (30000: about one dot per
  // 10 px, 8 in a 9x9 correlation window; assumed, SENSORS.md gives no count); D435: 5000
  // (assumed; Intel's D4xx projector casts a semi-random pattern of some thousands of dots).
  int dot_count = 30000;
  // Michelson contrast (I_dot - I_between) / (I_dot + I_between) of the projected pattern between a
  // dot's core and the light between dots (the projector's zero order and scatter); 0 = a flood
  // illuminator. 0.8: the light between dots is 1/9 of a dot's (assumed).
  double contrast = 0.8;
  // Radius of a dot's flat core, px at the IR camera's focal (the projector's angle is
  // radius / fx); 0.75 puts a pixel centre in every core (the nearest one is at most 0.71 px
  // away), so the brightest pixel of a dot has its full intensity. The edge falls linearly to the
  // between-dot level over another dot_edge_px.
  double dot_radius_px = 0.75;
  double dot_edge_px = 0.5;
  // How far a dot may move from its cell centre, as a fraction of the cell (0 = a regular grid,
  // 1 = anywhere in the cell); 0.5 keeps neighbouring dots at least half a cell apart.
  double jitter = 0.5;
  std::uint64_t seed = 0;  // the pattern's own seed (a device constant, not the scene's)
};

// The IR camera as a camera of its own (papers/001 matches RGB and IR contours by stereo): its
// intrinsics, its pose relative to the RGB camera, the projector beside it and the IR stream's
// radiometry. The depth image and the pattern-free ir/ image stay registered to the RGB camera
// (SensorRig::camera), as before; the IR camera's image with the dot pattern, ambient IR and
// sensor noise (RenderIrCameraImage, depth_model.h) is rendered from this camera's own pose.
struct IrCameraOptions {
  bool render = false;  // render the IR camera's image (ir_pattern/); off by default
  // The IR camera's intrinsics (by default the preset's camera, the registered one: the presets'
  // IR and RGB cameras have the same size and focal).
  CameraIntrinsics intrinsics;
  // The IR camera's pose in the RGB camera's frame (OpenCV axes, metres). Kinect v1: the IR camera
  // 2.5 cm from the RGB camera along -x (the projector, 7.5 cm along +x of the IR camera, lies on
  // the RGB camera's other side); D435: the left (reference) imager 15 mm along -x of the RGB
  // camera. Both distances assumed (the usual figures for the two devices; SENSORS.md gives
  // neither), and so is their sign.
  Rigid3d rgb_from_ir = Rigid3d(Eigen::Matrix3d::Identity(), Eigen::Vector3d(-0.025, 0.0, 0.0));
  // The projector's offset along +x of the IR camera, metres, with the IR camera's orientation.
  // Kinect v1: the depth baseline, 7.5 cm (SENSORS.md); D435: 25 mm, midway between the imagers
  // (assumed).
  double projector_x = 0.075;
  DotPatternOptions pattern;
  // Ambient near-infrared irradiance (sunlight, incandescent lamps), in the IR units of the depth
  // model: 1 = what a dot's core casts on a surface 1 m from the projector facing it. It lights
  // every surface alike (no shadow). About 0 in a room lit by LEDs or fluorescent tubes, 0.01-0.05
  // under incandescent light, tens in direct sunlight (which saturates the sensor: structured light
  // fails outdoors). Assumed orders of magnitude.
  double ambient = 0.0;
  // Radiometry and noise: a white card 1 m from the projector, lit by a dot's core, collects
  // electrons_per_unit electrons; shot noise (Poisson, drawn as a Gaussian of variance equal to the
  // mean) and read noise (Gaussian, read_noise_electrons RMS) are added, the sum clipped to
  // [0, full_well_electrons] and mapped linearly onto 0 .. 2^bits - 1. Kinect v1: 10-bit stream,
  // 10 electrons per DN and 104 e- read noise (the additive N(-0.126, 10.4) DN of Landau et al.
  // 2016, SENSORS.md), a white card at 1 m at 400 DN (assumed); D435: 8-bit (Y8) stream, 10 e- per
  // DN, 20 e- read noise, a white card at 1 m at 100 DN (assumed). Glints saturate.
  bool noise = true;
  double electrons_per_unit = 4000.0;
  double full_well_electrons = 10230.0;
  double read_noise_electrons = 104.0;
  int bits = 10;  // 8..16; written in a 16-bit PNG

  // False with a message naming the field, its value and the rule broken.
  bool IsValid(std::string* error) const;
};

struct SensorRig {
  std::string name = "kinect_v1";
  CameraIntrinsics camera;  // RGB and depth are registered to this camera
  DepthSensorOptions depth;
  // False: a depth-only sensor (no RGB camera; papers/003 needs only depth). The renderer then
  // makes no RGB image and the dataset has no rgb/ folder.
  bool rgb = true;
  IrCameraOptions ir;
  // Sensor realism (sensor_realism.h), all off in the plain presets, calibrated on real frames in
  // the `_real` ones: the RGB chain, the depth's failures on opaque surfaces, and depth computed in
  // the IR camera (ir) and registered into the RGB camera with a calibration error.
  RgbRealismOptions rgb_realism;
  DepthRealismOptions depth_realism;
  RegistrationOptions registration;
};

// "kinect_v1" (640x480, fx 580) or "realsense_d435" (848x480, fx 425, baseline 50 mm, 1/32 px),
// and their calibrated realistic versions "kinect_v1_real" and "realsense_d435_real" (the same
// depth sensor with the sensor-realism knobs on, values measured on the real frames of
// ../shared/data/real: docs/realism.md, "Sensor realism"). Throws Error listing the known presets
// for any other name.
SensorRig MakeSensorPreset(const std::string& name);

struct Scene {
  Table table;
  Wall wall;
  std::vector<PlacedObject> objects;
  std::vector<PointLight> point_lights = {PointLight{}};
  std::vector<AreaLight> area_lights;
  Environment environment;
  SensorRig sensor = MakeSensorPreset("kinect_v1");
  Rigid3d world_from_cam;  // OpenCV camera frame: x right, y down, z forward
};

}  // namespace glassbench::sim
