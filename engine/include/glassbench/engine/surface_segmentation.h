#pragma once
// Smooth-surface segmentation of a depth image by region growing over depth and normal
// continuity: the shared block of papers/004 (Teng & Xiao, "continuity of depth and surface
// normal", spec 004 S1) and papers/003 (region growing of V-B, spec 003 §2 steps 1-2).
//
// The steps (SegmentSurfaces):
//  1. Optional edge-preserving smoothing of the depth (cv::bilateralFilter on CV_32F metres);
//     invalid pixels (0, NaN, negative, infinite, or outside `valid_mask`) stay invalid.
//  2. Camera-frame points (cv::rgbd::depthTo3d) and unit normals facing the camera, by FALS
//     (cv::rgbd::RgbdNormals, papers/004) or by central differences over +-k px (papers/003);
//     a pixel without a usable neighbourhood has an undefined (NaN) normal.
//  3. Region growing (breadth first, seeds in raster order) over valid pixels: a 4- or
//     8-neighbour q joins p when |z_p - z_q| <= max(depth_jump_min_m, depth_jump_relative z_p,
//     depth_jump_per_m2 z_p^2) and the angle between n_p and the normal of the pixel
//     `normal_offset_px` steps from p towards q is at most max_normal_angle_deg. A pixel whose
//     normal is undefined joins on depth alone but grows nothing further and seeds no segment (so
//     segments keep their edge pixels, yet cannot leak through them across a crease); with
//     crease_angle_deg < 180 the same holds for a pixel whose normal turns by more than that
//     within normal_offset_px in any axis direction; with fringe_steps > 0 a fringe pixel adds
//     the rest of the fringe (pixels without a normal within fringe_steps + 1 px of a growing
//     pixel).
//  4. Segments with fewer than min_segment_px pixels are dropped (their pixels get label 0).
//
// Frames and units: the camera frame of OpenCV (x right, y down, z forward), metres; pixels.

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "glassbench/datasets/camera.h"

namespace glassbench::engine {

enum class SurfaceNormalMethod {
  kFals,               // cv::rgbd::RgbdNormals, RGBD_NORMALS_METHOD_FALS (window normal_window_px)
  kCentralDifference,  // (P(u+k) - P(u-k)) x (P(v+k) - P(v-k)), k = difference_step_px
};

struct SurfaceSegmentationOptions {
  // Bilateral smoothing of the depth before points and normals; diameter 0 = none.
  int bilateral_diameter_px = 5;
  double bilateral_sigma_depth_m = 0.01;
  double bilateral_sigma_space_px = 3.0;

  SurfaceNormalMethod normal_method = SurfaceNormalMethod::kFals;
  // FALS window: 1, 3, 5 or 7 (OpenCV's limit); 7, the largest, smooths Kinect quantisation most.
  int normal_window_px = 7;
  // Central differences: the step k, px. A difference whose two ends differ in depth by more than
  // the depth-jump threshold (below) at the centre leaves the normal undefined.
  int difference_step_px = 2;

  // Depth continuity: the largest |z_p - z_q| of a joining pair is the largest of these three
  // terms (a floor, a fraction of the depth, and a multiple of z^2, the shape of a structured-light
  // sensor's quantisation step z^2 / (8 f b) per disparity eighth).
  double depth_jump_min_m = 0.0;
  double depth_jump_relative = 0.02;
  double depth_jump_per_m2 = 0.0;

  // Normal continuity: the largest angle, deg, between n_p and the normal normal_offset_px steps
  // from p towards q (2 for papers/004: a box edge turns the normals ~18 deg over two pixels, a
  // 48 mm cylinder at 1 m ~4 deg). 180 = depth alone.
  double max_normal_angle_deg = 10.0;
  int normal_offset_px = 2;
  // Crease pixels grow nothing: a pixel whose normal differs by more than crease_angle_deg from
  // the normal normal_offset_px away in any of the four axis directions (+-u, +-v; undefined ones
  // skipped) joins a segment like a pixel without a normal but neither grows it nor seeds one.
  // Without it growth runs along a crease that lies oblique in the image: the normals of a central
  // difference blend over the crease's 2k px across it, so along an image axis nearly parallel to
  // it they turn by only ~11 deg per 2 px (a box standing at 23 deg on the table joins it;
  // tests/unit/engine_unmeasurable_area_test.cc). 180 = off (papers/004: its measured numbers were
  // taken without it).
  double crease_angle_deg = 180.0;
  // The fringe: with central differences the k px beside an invalid pixel or a depth jump have no
  // normal, and a pixel without a normal grows nothing, so a segment reaches only the innermost
  // ring of its fringe and loses the outer k - 1 (an opaque cube 1.75 m from a Kinect, 12 x 16
  // valid px, keeps 129 px: under papers/003's 150). A pixel without a normal adds its
  // neighbours without a normal (on depth alone) that lie within fringe_steps + 1 px (L1) of a
  // growing pixel, never one with a normal: 1 = k - 1 for k = 2 (the Unmeasurable preset);
  // 0 = none.
  int fringe_steps = 0;

  int connectivity = 4;  // 4 or 8
  int min_segment_px = 300;

  // papers/004 spec S1 (the defaults above).
  static SurfaceSegmentationOptions Teng2014();
  // papers/003 spec §2: no smoothing, central differences k = 2, depth threshold
  // max(15 mm, 3 z^2 / (8 f b)) for a sensor of focal length `f_px` and baseline `baseline_m`,
  // 20 deg, clusters of at least 150 px. Three departures from the spec, measured on the analytic
  // scenes of tests/unit/engine_surface_segmentation_test.cc and engine_unmeasurable_area_test.cc:
  // the normals compared are two pixels apart (the spec: neighbours; k = 2 normals blend over a
  // crease, so neighbours differ by under 20 deg all the way round a cup's foot and the cup joins
  // the table), 4-neighbours (the spec: 8; diagonal steps still leak there), and crease pixels grow
  // nothing (crease_angle_deg 40: a box's oblique base line leaks otherwise). 40 deg, twice the
  // joining angle, measured: 20 splits the simulated Kinect's front faces at 1.3 m into fragments
  // under 150 px (its k = 2 normals scatter by more than 20 deg there), 50 lets the box of
  // UnmeasurableArea.RegionGrowingWithTheMethodsOptionsSeparatesTwoBoxesOnATable leak again with
  // the method's 5 px bilateral smoothing.
  static SurfaceSegmentationOptions Unmeasurable(double f_px, double baseline_m);

  // Ceres-style validator: false with "field must ... (got value)" in *error when unusable.
  bool IsValid(std::string* error) const;
};

struct SurfaceSegment {
  int label = 0;            // the segment's value in SurfaceSegmentation::labels (index + 1)
  int area_px = 0;          // pixels
  cv::Rect box;             // bounding box, px
  cv::Point2d centroid_px;  // mean pixel coordinate
};

struct SurfaceSegmentation {
  cv::Mat depth;    // CV_32FC1, the (smoothed) depth the segments were grown on; 0 = invalid
  cv::Mat points;   // CV_32FC3, camera frame, metres; NaN where the depth is invalid
  cv::Mat normals;  // CV_32FC3, unit, facing the camera (n . p < 0); NaN where undefined
  cv::Mat labels;   // CV_32SC1, segments[i] has label i + 1; 0 = invalid or in a dropped segment
  std::vector<SurfaceSegment> segments;  // in the raster order of their first pixel

  // CV_8UC1, 255 on segments[index]. Throws glassbench::Error for an index out of range.
  cv::Mat Mask(int index) const;
};

// The whole block. `depth`: CV_32FC1 metres (0 or NaN = invalid); `camera`: its intrinsics (the
// depth's size); `valid_mask`: empty, or CV_8UC1 of the depth's size, 0 = treat as invalid.
// Deterministic. Throws glassbench::Error on wrong types or sizes or invalid options.
SurfaceSegmentation SegmentSurfaces(const cv::Mat& depth, const datasets::CameraIntrinsics& camera,
                                    const SurfaceSegmentationOptions& options,
                                    const cv::Mat& valid_mask = {});

// Steps 1-2 alone: the smoothed depth, points and normals of SegmentSurfaces (labels and segments
// empty). For methods that need normals from depth without the segments (papers/003 step 1).
SurfaceSegmentation DepthPointsAndNormals(const cv::Mat& depth,
                                          const datasets::CameraIntrinsics& camera,
                                          const SurfaceSegmentationOptions& options,
                                          const cv::Mat& valid_mask = {});

}  // namespace glassbench::engine
