#pragma once
// Segmentation of transparent objects from the invalid pixels of a Kinect-like depth map, refined
// by GrabCut on the colour image: papers/000 (Lysenkov, Eruhimov, Bradski 2012) section V-A, with
// the steps and defaults of the authors' implementation (github.com/wg-perception/
// transparent_objects, src/glassSegmentator.cpp, GlassSegmentatorParams).
//
// The pipeline (SegmentTransparentObjects):
//  1. InvalidDepthMask: pixels without depth (0 or NaN), minus the pixels a caller knows to be
//     invalid for other reasons (registration borders).
//  2. CleanInvalidMask: closing then opening (3x3, iterated) find the big invalid regions; small
//     ones are dropped; a closing of the raw mask with a large ellipse gives their final shape;
//     holes are filled.
//  3. RefineWithGrabCut: GrabCut (Rother et al. 2004) on a window around each region.
//  4. SegmentsFromMask: one Segment per connected component.
// Images are full frames in pixels; masks are CV_8UC1 with 255 = set, 0 = not set.

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace glassbench::engine {

struct SegmentationOptions {
  // Iterations of a 3x3 closing of the invalid mask, joining the speckles of a glass's invalid
  // region (a glass is only partly invalid: the sensor sees the background through it). 12 as the
  // authors (closingIterations).
  int closing_iterations = 12;
  // Iterations of a 3x3 opening after the closing, removing thin invalid structures (object
  // contours, shadow slivers). 6 as the authors (openingIterations). The wine glass of papers/000
  // section VI loses its thin leg here.
  int opening_iterations = 6;
  // Radius, px, of the ellipse (diameter 2 r + 1) of the final closing, applied to the raw invalid
  // mask to give each region found by closing + opening its shape. 15 (a 31x31 ellipse) as the
  // authors (finalClosingIterations).
  int final_closing_radius_px = 15;
  // Regions (after the morphology, and again after GrabCut) with fewer pixels are dropped. 250 px
  // is about a 6 cm x 10 cm glass seen by a 525 px focal length at 2.5 m, near the far end of a
  // Kinect v1's range; the 3x3 x 6 opening alone already removes regions narrower than 13 px.
  // (The authors drop contours under 40 px before GrabCut, minContourAreaBeforeGrabCut.)
  double min_area_px = 250.0;
  // Fill the holes of each region (its outer contour drawn filled): a glass seen through is one
  // silhouette, and valid depth seen through its middle must not cut it in two.
  bool fill_holes = true;

  // Refine the regions with GrabCut on the colour image (papers/000 V-A); off for the
  // `lysenkov2012/no-grabcut` ablation.
  bool use_grabcut = true;
  // GrabCut iterations (graph cut + GMM re-estimation). 2 as the authors (grabCutIterations).
  int grabcut_iterations = 2;
  // Iterations of a 3x3 erosion of a region giving its sure foreground. 6 as the authors
  // (grabCutErosionsIterations).
  int grabcut_erosion_iterations = 6;
  // Width, px, of the ring of probable background around each region (3x3 dilations). 12 as the
  // authors (grabCutDilationsIterations): GrabCut may grow a region by at most this much.
  int grabcut_ring_px = 12;
  // Margin, px, added on each side of a region's bounding box to make its GrabCut window; the part
  // of the window outside the region and its ring is sure background. 20 as the authors
  // (grabCutMargin). Must exceed grabcut_ring_px, so that the window holds sure background.
  int grabcut_margin_px = 20;

  // Ceres-style validator: false with "field must ... (got value)" in *error when unusable.
  bool IsValid(std::string* error) const;
};

// One segmented region, in full-frame pixels.
struct Segment {
  cv::Mat mask;                    // CV_8UC1, full frame, 255 inside the region
  std::vector<cv::Point> contour;  // outer contour, px (cv::findContours, no approximation)
  cv::Rect box;                    // bounding box of the mask, px
  double area_px = 0.0;            // number of pixels of the mask
  cv::Point2d centroid_px;         // mean pixel coordinate of the mask
};

// CV_8UC1 mask, 255 where `depth` (CV_32FC1, metres) is not a positive finite number (0 and NaN
// are the sensors' "no depth"; negative or infinite values count as invalid too) and
// `ignore_mask` is 0.
// `ignore_mask`: empty (ignore nothing) or CV_8UC1 of the depth's size, non-zero = ignore (for
// example the Kinect's registrationMask.png: pixels invalid only because of RGB-depth
// registration). Throws glassbench::Error on an empty depth, wrong types or sizes.
cv::Mat InvalidDepthMask(const cv::Mat& depth, const cv::Mat& ignore_mask = cv::Mat());

// The approximate object regions of papers/000 V-A from an invalid mask (CV_8UC1, non-zero = set),
// as the authors' GlassSegmentator::segment: closing and opening (options.closing_iterations,
// options.opening_iterations), removal of regions under options.min_area_px, then the components
// of the raw mask closed with the final ellipse that overlap a kept region, with their holes
// filled (options.fill_holes), again without those under options.min_area_px. The closings see
// the outside of the frame as valid depth. Returns CV_8UC1 (255 = object). Throws
// glassbench::Error on a wrong type or invalid options.
cv::Mat CleanInvalidMask(const cv::Mat& invalid, const SegmentationOptions& options);

// GrabCut refinement of a mask (CV_8UC1, non-zero = object) on `bgr` (CV_8UC3, same size), as the
// authors' refineSegmentationByGrabCut: for each connected component under its bounding box plus
// options.grabcut_margin_px, cv::grabCut (GC_INIT_WITH_MASK, options.grabcut_iterations) with sure
// foreground = the mask eroded options.grabcut_erosion_iterations times, probable foreground = the
// mask, probable background = a ring of options.grabcut_ring_px around it, and sure background in
// the rest of the window (other components inside the window keep their labels, as the authors').
// The result is the union of the foreground of all windows, so it lies inside the mask dilated by
// the ring. Components under options.min_area_px are dropped. Deterministic: the same inputs give
// the same mask in any thread and after any earlier call. Returns CV_8UC1 (255 = object). Throws
// glassbench::Error on wrong types or sizes or invalid options.
cv::Mat RefineWithGrabCut(const cv::Mat& bgr, const cv::Mat& mask,
                          const SegmentationOptions& options);

// The components (8-connected) of `mask` (CV_8UC1, non-zero = set) with at least `min_area_px`
// pixels, one Segment each, sorted by box.y, then box.x (then area, larger first). Used for the
// oracle-mask variants (a given mask split into objects) and by SegmentTransparentObjects. Throws
// glassbench::Error on a wrong type or a negative min_area_px.
std::vector<Segment> SegmentsFromMask(const cv::Mat& mask, double min_area_px);

// The whole of papers/000 V-A: InvalidDepthMask, CleanInvalidMask, RefineWithGrabCut (when
// options.use_grabcut), SegmentsFromMask(options.min_area_px). `bgr`: CV_8UC3 of the depth's size
// (may be empty when GrabCut is off); `depth`: CV_32FC1 metres, 0 or NaN = invalid;
// `ignore_mask` as for InvalidDepthMask. Finding nothing returns an empty vector. Throws
// glassbench::Error on bad inputs or invalid options.
std::vector<Segment> SegmentTransparentObjects(const cv::Mat& bgr, const cv::Mat& depth,
                                               const cv::Mat& ignore_mask,
                                               const SegmentationOptions& options);

}  // namespace glassbench::engine
