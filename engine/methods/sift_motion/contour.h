#pragma once
// The contour steps of papers/001 section 4.1 and the silhouette profile of 4.2 (specs/001.md
// S6-S8): Gaussian smoothing of a closed contour (eq. 6), the merge of the RGB and IR contours
// ("the maximum of the contours" after aligning their central moments), and the half-width profile
// of a silhouette about its fitted axis. Everything in image pixels.

#include <optional>
#include <vector>

#include <opencv2/core.hpp>

namespace glassbench::engine {

// A closed polygon resampled to points `step_px` apart along its perimeter (linear interpolation
// between the given vertices; the first point is kept). Fewer than 2 points are returned as given.
std::vector<cv::Point2d> ResampleClosedContour(const std::vector<cv::Point2d>& contour,
                                               double step_px = 1.0);

// Eq. 6: circular convolution of x(n) and y(n) of a closed contour (resampled to 1 px) with
// G(t, sigma) = k sigma^2 exp(-t^2 / (2 sigma^2)), k chosen so that the taps sum to 1
// (cv::getGaussianKernel), over a window of window_sigmas x sigma taps (made odd; the paper: 6-8
// sigma). A circle of radius R shrinks to about R exp(-sigma^2 / (2 R^2)) (the Gaussian average
// of a rotating vector), i.e. by sigma^2 / (2 R) for R >> sigma. sigma_px <= 0 returns the
// contour unchanged.
std::vector<cv::Point2d> SmoothClosedContour(const std::vector<cv::Point2d>& contour,
                                             double sigma_px, double window_sigmas = 7.0);

// The outer contour (largest by area, CHAIN_APPROX_NONE) of a CV_8UC1 mask; empty when none.
std::vector<cv::Point2d> OuterContour(const cv::Mat& mask);

// The mask (CV_8UC1 of `size`, 255 inside) of a closed contour drawn filled.
cv::Mat FilledContour(const std::vector<cv::Point2d>& contour, cv::Size size);

// S7: the merge of the RGB and IR silhouettes. The IR contour is moved so that its centroid
// (m10/m00, m01/m00) lies on the RGB one's, by at most max_shift_px, then the union of the two
// filled contours is returned (CV_8UC1 of `size`). Either contour may be empty (the other is
// returned filled).
cv::Mat MergeContours(const std::vector<cv::Point2d>& rgb, const std::vector<cv::Point2d>& ir,
                      cv::Size size, double max_shift_px);

// The occlusion band of an active stereo sensor (SENSORS.md): left of a foreground edge at depth
// z_object the background at depth z_bg (> z_object) is seen by one viewpoint only and has no
// depth over w = f_x b (1 / z_object - 1 / z_bg) px, b the baseline (the second viewpoint at +x).
// In a side view the wall lies far behind the object, so the band is wide (18 px for a D435 at 0.6
// m with the wall 0.6 m behind) and the invalid mask of a glass would be that much too wide on its
// left. In each row of `roi`, when the left neighbour pixels (up to 10 px) of the leftmost run of
// `mask` (CV_8UC1; a filled silhouette: depth seen through a glass is the wall's as well) have
// valid depth z_bg, clears the first w px of the run (all of it when shorter). Returns the cleared
// pixels (CV_8UC1, 255). baseline_m <= 0 clears nothing.
cv::Mat TrimOcclusionBand(cv::Mat* mask, const cv::Mat& depth, const cv::Rect& roi, double fx_px,
                          double baseline_m, double z_object_m);

// The silhouette profile of a surface of revolution seen from the side (S8).
struct SilhouetteProfile {
  cv::Point2d axis_point_px;  // a point of the fitted axis line
  cv::Point2d axis_dir_px;    // its unit direction, pointing down the image (dir.y >= 0)
  // Per row of the silhouette after rotating the axis to vertical: the row's coordinate along
  // the axis (px from axis_point_px, positive downwards) and the half-width (u_r - u_l) / 2, px.
  std::vector<double> along_px;
  std::vector<double> half_width_px;
  // The homogeneous image line of the axis: l . (u, v, 1) = 0, (l0, l1) unit.
  cv::Vec3d Line() const;
};

// Row midpoints of the mask (CV_8UC1), the axis by cv::fitLine (DIST_HUBER) through them, the mask
// rotated so that the axis is vertical, then per rotated row the half-width. With `known_dir_px`
// (the image direction of the table normal, known from the camera's pose) the axis takes that
// direction and only its position is fitted: the median offset of the midpoints across it (a
// free fit tilts by tens of degrees on ragged GrabCut rows). nullopt when the mask has fewer than
// `min_rows` rows.
std::optional<SilhouetteProfile> ProfileFromMask(
    const cv::Mat& mask, int min_rows = 5,
    const std::optional<cv::Point2d>& known_dir_px = std::nullopt);

}  // namespace glassbench::engine
