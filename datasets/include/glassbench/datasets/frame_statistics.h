#pragma once
// Image statistics of real and simulated frames for calibrating the simulator's sensor realism
// (issue 20, docs/realism.md "Sensor realism"): the same function measures a real capture and a
// render, so a knob is set from the real value and checked against the simulated one.
//
//  - RGB: flat-patch noise (Immerkaer 1996's Laplacian-difference estimator, sigma = sqrt(pi / 2)
//    / (6 N) sum |I * L|, on the grey image, per 16x16 tile; the 25th percentile of the tiles
//    whose mean lies in [16, 240], so that flat tiles decide), edge width (the median 10-90 % rise,
//    px, of the grey profile across strong step edges: Canny pixels whose gradient is within
//    22.5 deg of an image axis, the profile over +-6 px along it, a step of at least 40 levels,
//    monotone within 4 levels), the edge's shape on the same profiles (the median 25-75 % rise,
//    and the median of the largest one-pixel step as a fraction of the whole step: for one
//    Gaussian PSF of sigma s the 25-75 % rise is 0.526 of the 10-90 % rise and the largest step
//    about 1 / (s sqrt(2 pi)); a sharp core in a wide halo rises faster in the middle), and Canny
//    edge density (cv::Canny 50 / 150 on the grey image, the fraction of pixels).
//  - Depth: the invalid fraction (no depth, of the pixels not ignored) and the hole-size histogram
//    (8-connected components of invalid pixels, share of holes per area bin 1, 2-4, 5-16, 17-64,
//    65-256, > 256 px).
//  - Depth edges: the holes beside depth jumps against the geometry that makes them. Along each
//    row, a run of invalid pixels between two valid ones whose depths differ by more than 2 cm (and
//    shorter than 40 px, touching no ignored pixel) is the projector's shadow when the far side is
//    on the left (the projector lies along +x): its width minus the shadow's, f b_s (1/z_near -
//    1/z_far), is what the sensor loses beyond the geometry; with the far side on the right it is
//    the disocclusion of the registration (the image's camera sees past the depth camera's
//    foreground), its width minus f b_p (1/z_near - 1/z_far). b_s: the projector's offset from the
//    image's camera along x (a Kinect v1's registered depth: 7.5 - 2.5 = 5 cm; its IR image: 7.5),
//    b_p: the depth camera's (2.5 cm; its IR image: 0). A matcher that loses half a correlation
//    window beside each jump shows about that; the geometry alone, 0; filled pixels (a foreground
//    fattened into the hole), less than 0.
//  - A registration mask (a Kinect's registrationMask.png): its fraction of the frame and the
//    median band width along each image border, with the spread (max - min) of each band's width
//    (a band whose edge follows the scene's depth is wavy).

#include <array>
#include <string>

#include <opencv2/core/mat.hpp>

namespace glassbench::datasets {

struct RgbFrameStatistics {
  double flat_noise_dn = 0.0;       // grey levels (8-bit) RMS
  double edge_width_px = 0.0;       // 10-90 % rise; 0 when no edge qualifies
  double edge_core_width_px = 0.0;  // 25-75 % rise
  double edge_peak_step = 0.0;      // largest one-pixel step / the step
  int edges = 0;                    // profiles measured
  double canny_density = 0.0;
};
// bgr8: CV_8UC3.
RgbFrameStatistics MeasureRgbFrame(const cv::Mat& bgr8);

constexpr int kHoleSizeBins = 6;
// "1", "2-4", "5-16", "17-64", "65-256", ">256".
const char* HoleSizeBinName(int bin);

struct DepthHoleStatistics {
  int pixels = 0;                                  // pixels counted (not ignored)
  double invalid_fraction = 0.0;                   // of them, without depth
  int holes = 0;                                   // connected components of invalid pixels
  std::array<double, kHoleSizeBins> hole_share{};  // share of the holes per size bin
};
// depth: CV_32FC1 metres (0 or NaN = none); ignore: optional CV_8UC1, non-zero = left out (holes
// are cut where they meet ignored pixels).
DepthHoleStatistics MeasureDepthHoles(const cv::Mat& depth, const cv::Mat& ignore = cv::Mat());

struct DepthEdgeRunStatistics {
  int shadow_runs = 0;              // far side on the left
  double shadow_excess_px = 0.0;    // their median width minus the geometric shadow
  int parallax_runs = 0;            // far side on the right
  double parallax_excess_px = 0.0;  // their median width minus the disocclusion
};
// depth: CV_32FC1 metres (0 or NaN = none); fx px; shadow_baseline_m, parallax_baseline_m: b_s,
// b_p above; ignore as MeasureDepthHoles'.
DepthEdgeRunStatistics MeasureDepthEdgeRuns(const cv::Mat& depth, double fx,
                                            double shadow_baseline_m, double parallax_baseline_m,
                                            const cv::Mat& ignore = cv::Mat());

struct RegistrationMaskStatistics {
  double fraction = 0.0;
  // Median width, px, of the band along each border (over the rows or columns of the middle half
  // of that border), and its spread (max - min) there.
  double left = 0.0, right = 0.0, top = 0.0, bottom = 0.0;
  double left_spread = 0.0, right_spread = 0.0, top_spread = 0.0, bottom_spread = 0.0;
};
RegistrationMaskStatistics MeasureRegistrationMask(const cv::Mat& mask);

}  // namespace glassbench::datasets
