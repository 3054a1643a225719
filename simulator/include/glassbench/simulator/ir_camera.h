#pragma once
// The IR camera's own image (scene.sensor.ir, IrCameraOptions in scene.h): what a real Kinect v1 IR
// stream or a RealSense D4xx left-imager stream shows, the projector's dot pattern, ambient IR and
// sensor noise, seen from the IR camera's pose world_from_cam * rgb_from_ir (papers/001 matches
// RGB and IR contours by stereo). The depth model's depth and pattern-free IR stay registered to
// the RGB camera (depth_model.h).
//
// Per pixel (u, v) of the IR camera:
//  1. Its ray follows the dominant path through glass (depth_model.h step 1, ior_ir, Fresnel and
//     Beer losses of the IR band) to the first diffuse or specular surface point P.
//  2. The projector, at projector_x along +x of the IR camera with its orientation, lights P
//     through its own refracted path (the depth model's second-view solve, with the IR camera's
//     intrinsics as the projector's angular grid): no path (an opaque blocker, no solution) is
//     the projector's shadow, which keeps only the ambient light.
//  3. Signal, in the depth model's IR units (1 = a white card 1 m from the projector, facing it,
//     lit by a dot's core): S = ir_albedo * T_cam * (T_proj * cos(projector incidence) / r^2 *
//     pattern(a, b) + ambient), with pattern(a, b) the dot pattern at the projector angles of the
//     path's first segment, in [floor, 1], floor = (1 - contrast) / (1 + contrast).
//     The projector's mirror reflection on a first glass or specular surface within glint_cos of
//     the camera ray saturates the pixel (as the depth model's glint).
//  4. Electrons S * electrons_per_unit plus shot and read noise (one Gaussian of their summed
//     variance S * electrons_per_unit + read_noise^2, hashed on (seed, pixel)), clipped to [0,
//     full_well] and mapped onto 0 .. 2^bits - 1, rounded.
// Every number is a pure function of (seed, scene, pixel): the same with any thread count.

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "glassbench/simulator/depth_model.h"
#include "glassbench/simulator/optics.h"
#include "glassbench/simulator/ray_scene.h"
#include "glassbench/simulator/scene.h"

namespace glassbench::sim {

// The projector's fixed pseudo-random dot pattern (DotPatternOptions, scene.h) over its tangent
// plane (a, b) = (x / z, y / z) of the projector frame. `focal_x`, `focal_y`, `width` and `height`
// are the IR camera's: the cell is sqrt((width / fx) (height / fy) / dot_count) in tangent units.
class DotPattern {
 public:
  DotPattern(const DotPatternOptions& options, const CameraIntrinsics& ir_camera);

  // The relative radiant intensity toward (a, b), in [floor, 1]: 1 in a dot's core, floor between
  // dots, linear across a dot's edge; the brightest dot where edges overlap.
  double Intensity(double a, double b) const;
  // The centres (a, b) of the dots inside [a0, a1) x [b0, b1), in cell order.
  std::vector<Eigen::Vector2d> Dots(double a0, double b0, double a1, double b1) const;
  double floor() const { return floor_; }
  double cell() const { return cell_; }  // tangent units; 0 without dots

 private:
  // The dot of cell (i, j): from the table for the cells over the IR camera's field (and a margin),
  // hashed otherwise (the same values).
  Eigen::Vector2d DotOfCell(std::int64_t i, std::int64_t j) const;
  Eigen::Vector2d HashedDotOfCell(std::int64_t i, std::int64_t j) const;

  DotPatternOptions options_;
  std::int64_t table_i0_ = 0, table_j0_ = 0, table_columns_ = 0, table_rows_ = 0;
  std::vector<Eigen::Vector2d> table_;  // row-major, cells [i0, i0 + columns) x [j0, j0 + rows)
  double cell_ = 0.0;
  double floor_ = 1.0;
  double core_ = 0.0, edge_ = 0.0;  // tangent units
  std::uint64_t key_ = 0;
};

struct IrCameraImages {
  cv::Mat pattern;  // CV_16UC1, digital numbers 0 .. 2^bits - 1 (noise included when enabled)
  cv::Mat signal;   // CV_32FC1, the noise-free signal S of step 3 (IR units; 0 where no surface),
                    // the saturation level at glints
};

// The IR camera's image of `scene` (scene.sensor.ir; scene.sensor.depth for glint_cos and
// max_glass_interfaces). Throws Error for invalid IrCameraOptions.
// `first_reflection` (off for the ir_pattern/ image; depth model B turns it on) adds to step 3 the
// layer the first glass surface mirrors: where the camera ray's first hit is a dielectric, its
// mirror ray (Fresnel reflectance R of the IR band at that incidence) follows its own dominant path
// to a surface point P' lit by the projector as in step 2, adding R * ir_albedo(P') * T' *
// (T_proj' cos' / r'^2 * pattern + ambient): the projector's dots and the room as the glass
// reflects them, over the pattern seen through it.
IrCameraImages RenderIrCameraImage(const RayTracer& tracer, const Scene& scene, std::uint64_t seed,
                                   const DepthModelOptions& options = {},
                                   bool first_reflection = false);

inline IrCameraImages RenderIrCameraImage(const RayScene& rays, std::uint64_t seed,
                                          const DepthModelOptions& options = {},
                                          bool first_reflection = false) {
  return RenderIrCameraImage(RaySceneTracer(rays), rays.scene(), seed, options, first_reflection);
}

}  // namespace glassbench::sim
