#pragma once
// Sensor depth, model A: refraction-aware triangulation of an active depth sensor (Kinect v1
// structured light or RealSense D4xx active stereo) with the failure rules of real sensors on glass
// (SENSORS.md; papers/002 Fig. 2-3: missing depth and background depth; papers/003: the
// unmeasurable area beside edges).
//
// Per pixel (u, v) of the depth camera (scene.sensor.camera at scene.world_from_cam):
//  1. The camera ray follows its dominant path through glass (refracted at each dielectric
//  interface, or
//     reflected under total internal reflection; Fresnel and Beer losses of the IR band, ior_ir) to
//     the first diffuse or specular surface point P.
//  2. The second viewpoint (the projector, or the right imager) sits at C2 = C + baseline * x_cam
//  with the
//     camera's orientation (rectified). If the straight segment P -> C2 is free, P projects to u2 =
//     pi2(P); if it crosses glass, u2 is solved by Newton iterations on the 2-D image coordinate of
//     the second view such that the refracted path from C2 through u2 ends at P; no solution, or an
//     opaque blocker: projector shadow.
//  3. The disparity d = u - u2 gives Z = f b / d, as for a pinhole without glass: background seen
//  through
//     glass reads refraction-displaced ("background depth"); a slab of thickness t at normal
//     incidence reads closer by t (1 - 1/n).
//  4. Validity rules, recorded in DepthFailReason order of precedence: kNoSurface, kSpecularGlint
//  (the
//     projector's mirror reflection on the first glass or specular surface reaches the camera
//     within glint_cos: saturation), kDecorrelation (more than max_glass_interfaces),
//     kProjectorShadow, kGrazingAngle (camera incidence at P beyond max_incidence_deg),
//     kDecorrelation where either view's path crosses glass: the second view's match leaves the
//     row by more than max_vertical_disparity_px; a probe ray probe_px away changes the path's
//     topology (the window straddles a glass edge) or the camera's footprint is stretched beyond
//     `max_pattern_stretch`; the left-right check: the correspondence map between the two views'
//     windows, from probe rays of both, differs from a glass-free pinhole pair's by more than
//     max_window_warp_px at the window's border; the two-layer rule: the background lies more
//     than max_layer_gap_px of disparity behind the image the first (curved) glass surface makes
//     of its surroundings, half its radius of curvature behind it (scene.h). The glass's optical
//     power thus acts through the distortion it causes, a thin shell's little, a ball lens's much.
//     kWeakSignal (ir_albedo * transmittance * cos(projector incidence) / r^2 below
//     min_ir_signal, r in metres from the projector along its path, so 1.0 = white card at 1 m),
//     kOcclusionBand (OcclusionBandPx(), by default half a window, lost on the far side of a
//     disparity jump larger than `jump_px`: horizontally on the side away from the projector (-x),
//     also across a projector-shadow run; vertically on the farther surface), kOutOfRange (the
//     measured Z outside [z_min, z_max]).
//  4b. Surface returns on glass (docs/realism.md), where the first hit is a dielectric surface that
//     the second view sees straight: inside the highlight lobe (the projector's mirror reflection
//     within surface_return_cos of the camera ray, outside glint_cos) the surface is measured
//     whatever lies behind; on a scattering spot (scatter_coverage, scatter_albedo,
//     scatter_spot_size) it is measured where the background's match is lost or weaker than the
//     spot's scatter_albedo * cos / r^2 (and that passes min_ir_signal).
//  4c. Moulded relief (active stereo only): where at least relief_min_fraction of the correlation
//     window lies on the first glass of the pixel's object and its normals there scatter by more
//     than relief_min_normal_scatter around the fit of a constant-curvature wall (threads, rings,
//     rounded rims), the first glass surface is measured (straight line of sight to the second
//     view, facing it, not grazing), whatever lies behind.
//  5. Noise in disparity space from a Gaussian hashed on (seed, pixel): Kinect, Nguyen, Izadi,
//  Lovell 2012
//     axial sigma_z = 0.0012 + 0.0019 (z - 0.4)^2 m plus (0.0001 / sqrt(z)) theta^2 / (pi/2 -
//     theta)^2 beyond 60 deg, converted by sigma_d = sigma_z f b / z^2; active stereo, the Intel
//     RMS model sigma_d = noise_subpixel_rms px. Then quantisation of d to `subpixel` (1/8 px
//     Kinect: depth steps of z^2 / (8 f b); 1/32 px D435).
//
// The IR image is pattern-free: ir_albedo * transmittance * cos / r^2 from the projector (0 in
// projector shadow and where no surface is hit; `glint_ir` at glints).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "glassbench/datasets/ground_truth.h"
#include "glassbench/simulator/optics.h"
#include "glassbench/simulator/ray_scene.h"
#include "glassbench/simulator/scene.h"

namespace glassbench::sim {

// Parameters of model A beyond DepthSensorOptions (scene.h), which holds the sensor's own.
struct DepthModelOptions {
  // A disparity difference between neighbouring pixels larger than this, in px, is a depth
  // discontinuity (the brief's "~1 px": smaller steps are slopes the correlation window follows).
  double jump_px = 1.0;
  // Newton iterations of the second view's image coordinate; 10 converge quadratically from the
  // straight projection for any smooth glass, failing ones are projector shadow.
  int max_solve_iterations = 10;
  // The solve has converged when the second view sees P within this many pixels (1e-3 px is 5e-5 m
  // of depth at 1.5 m for the Kinect, far below its quantisation step).
  double solve_tolerance_px = 1e-3;
  // Step of the finite-difference Jacobian of the solve, px.
  double solve_step_px = 0.01;
  // The end point of the solved path must be within this fraction of its distance of P (else the
  // solve converged onto another surface along the same line of sight).
  double match_tolerance = 1e-3;
  // Pixel offset of the two probe rays that measure how glass deforms the pattern.
  double probe_px = 0.5;
  // The pattern behind glass decorrelates when a pixel step moves the footprint on the surface by
  // more than this factor (or less than its inverse) compared with the same step without glass. A
  // flat pane gives 1.0; a 2 cm radius ball lens, several.
  double max_pattern_stretch = 1.5;
  // Rectified matching searches the row only: a refracted match more than this many pixels above or
  // below the row is lost (decorrelation).
  double max_vertical_disparity_px = 0.5;
  // Angle beyond which the Nguyen et al. angle term is added, deg (SENSORS.md: "beyond 60 deg").
  double nguyen_angle_deg = 60.0;
  // IR value at a glint pixel, in units of a white Lambertian card at 1 m facing the projector
  // (saturated).
  double glint_ir = 4.0;
  // Metres a secondary ray starts off its surface.
  double ray_epsilon = 1e-5;
  // Moulded relief (step 4c; active stereo only): the window's first-hit glass normals scatter by
  // more than this, radians RMS, around the best affine fit n(p) = a + B p over the window (see
  // NormalScatter in depth_model.cc). Any wall of constant curvature fits exactly, however tightly
  // curved and however obliquely seen: a smooth wall mirrors the lit room as one smooth, stretched
  // image half its radius behind it (16 mm for a 32 mm bottle body), which moves with the viewpoint
  // (the two-layer rule's business). Relief at the window's own scale (a bottle's threads, tamper
  // bead, support ring and lip, a rounded rim, the kink where shoulder meets neck) turns its
  // facets' mirror directions over the window by twice this, so it holds facets that mirror the
  // lights and the projector's dots into the camera beside facets that mirror dark surroundings:
  // a high-contrast texture of glints fixed on the surface, each within its facet's radius
  // (tenths of a mm) of it. A stereo pair matches any texture both imagers see (the D4xx also
  // works without its projector), so it measures the surface there; a Kinect correlates against
  // its memorised projector pattern and does not (the rule does not apply to structured light).
  // Default 0.20 rad = acos(0.98), the half-width of the highlight lobe (surface_return_cos,
  // scene.h): the facets' mirror directions then spread over more than the whole lobe. Measured
  // on d435_bottles.yaml (docs/realism.md): above 0.2 rad lie 93-96 % of the bottles' neck-finish
  // pixels, 0-1 % of their body and base pixels (grip grooves included: 0.10-0.15) and 6 % of
  // the shoulder's (its joint with the neck). Real D435 frames: 80-90 % of the within-1 cm
  // pixels of upright bottles lie on their top fifth (docs/realism.md). 0 switches the rule off.
  double relief_min_normal_scatter = 0.20;
  // The scatter is measured where at least this fraction of the correlation window
  // (window_px x window_px around the pixel) lies on the first glass of the pixel's own object:
  // half the window, the share at which its texture, not what the rest shows, sets the cost
  // minimum (the same half-window scale as the occlusion band and the two-layer rule).
  double relief_min_fraction = 0.5;

  // False with a message naming the field, its value and the rule when an option is unusable.
  bool IsValid(std::string* error) const;
};

// What the depth sensor returns for one frame; all images have the camera's size.
struct SensorDepthImages {
  cv::Mat depth;        // CV_32FC1, Z along the optical axis in metres, 0 = no measurement
  cv::Mat fail_reason;  // CV_8UC1, datasets::DepthFailReason codes (kValid where depth > 0)
  cv::Mat ir;  // CV_32FC1, pattern-free IR intensity (1.0 = white card at 1 m facing the projector)
  cv::Mat disparity;  // CV_32FC1, noise-free disparity u - u2 in px before the validity rules (0 =
                      // none)
};

// The dominant path of one ray through glass (step 1 above).
struct DominantPath {
  bool reached_surface = false;      // ended on a diffuse or specular surface
  bool too_many_interfaces = false;  // gave up after max_interfaces dielectric interfaces
  SurfaceHit first;  // the first hit, whatever its kind (kNone when the ray escapes)
  SurfaceHit end;    // the surface point P (valid when reached_surface)
  Eigen::Vector3d end_direction =
      Eigen::Vector3d::UnitZ();                    // direction of the segment arriving at P
  int interfaces = 0;                              // dielectric interfaces crossed or reflected on
  double transmittance = 1.0;                      // IR Fresnel and Beer factors along the path
  double length = 0.0;                             // metres, summed over the segments
  std::vector<Eigen::Vector3d> interface_points;   // world, in path order
  std::vector<Eigen::Vector3d> interface_normals;  // unit, facing the incident side
};
DominantPath TraceDominantPath(const RayTracer& tracer, const Eigen::Vector3d& origin,
                               const Eigen::Vector3d& direction, int max_interfaces,
                               double ray_epsilon = 1e-5);

// How a second viewpoint (a projector or an imager) with `camera`'s intrinsics and the
// orientation of world_from_second sees the end point P of `path`, a dominant path traced from
// world_from_cam (step 2): straight when the segment P -> C2 is free, else by solving the refracted
// path; `sees` false in its shadow (an opaque blocker, no solution, P facing away). What the IR
// camera's image (ir_camera.h) uses to light P by the projector.
struct SecondViewOfPath {
  bool sees = false;
  bool through_glass = false;                    // its path to P crosses glass
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();  // image coordinate in the second view, px
  double transmittance = 1.0;                    // IR Fresnel and Beer factors along its path
  double cos_incidence = 0.0;                    // at P, of its arriving ray
  double length = 0.0;                           // metres along its path
};
SecondViewOfPath SolveSecondViewOfPath(const RayTracer& tracer, const CameraIntrinsics& camera,
                                       const Rigid3d& world_from_cam,
                                       const Rigid3d& world_from_second, const DominantPath& path,
                                       const DepthSensorOptions& sensor,
                                       const DepthModelOptions& options = {});

// Nguyen, Izadi, Lovell 2012 axial noise of the Kinect, metres, at depth z (m) and angle theta
// (rad) between the surface normal and the viewing ray; the angle term only beyond
// `angle_threshold` (rad).
double KinectAxialSigma(double z, double theta, double angle_threshold);
// The depth step of one disparity quantum at depth z: z^2 * subpixel / (f b) (z^2 / (8 f b) for 1/8
// px).
double DepthQuantisationStep(double z, double focal_px, double baseline, double subpixel);
// f b / d rounded to the nearest multiple of `subpixel` in disparity (0 for d <= 0).
double QuantiseDepth(double z, double focal_px, double baseline, double subpixel);

// Scratch memory of RenderSensorDepth that a caller rendering many frames keeps between them (the
// Renderer does): its per-pixel records (32 bytes a pixel, 88 for active stereo) are then neither
// allocated nor paged in again every frame. The images never depend on it. One workspace per
// concurrent call.
class DepthWorkspace {
 public:
  DepthWorkspace();
  ~DepthWorkspace();
  DepthWorkspace(const DepthWorkspace&) = delete;
  DepthWorkspace& operator=(const DepthWorkspace&) = delete;

  struct Buffers;  // depth_model.cc
  Buffers& buffers() { return *buffers_; }

 private:
  std::unique_ptr<Buffers> buffers_;
};

// The sensor's depth, fail reasons and IR of `scene` (scene.sensor: camera and DepthSensorOptions).
// Throws Error for invalid options or intrinsics. `workspace` may be null (a temporary one).
SensorDepthImages RenderSensorDepth(const RayTracer& tracer, const Scene& scene, std::uint64_t seed,
                                    const DepthModelOptions& options = {},
                                    DepthWorkspace* workspace = nullptr);

// What the Renderer calls.
inline SensorDepthImages RenderSensorDepth(const RayScene& rays, std::uint64_t seed,
                                           const DepthModelOptions& options = {},
                                           DepthWorkspace* workspace = nullptr) {
  return RenderSensorDepth(RaySceneTracer(rays), rays.scene(), seed, options, workspace);
}

}  // namespace glassbench::sim
