#include "glassbench/engine/segmentation.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/core/check.hpp>
#include <opencv2/imgproc.hpp>

#include "glassbench/datasets/error.h"

namespace glassbench::engine {
namespace {

// cv::grabCut seeds its GMMs with k-means++ drawn from cv::theRNG(), a thread-local generator whose
// state depends on whatever ran before on the thread. Setting it to this constant before every call
// makes a refinement a pure function of its inputs (STYLE.md: no global RNG state).
constexpr std::uint64_t kGrabCutRngState = 0x9e3779b97f4a7c15ull;

// GrabCut fits 5-component GMMs to each side (k-means needs at least as many samples as clusters);
// a window with fewer samples on one side keeps its component unchanged.
constexpr int kMinGrabCutSamples = 16;

std::string TypeName(int type) { return cv::typeToString(type); }

void CheckMask(const char* where, const char* name, const cv::Mat& mask) {
  if (mask.empty()) throw Error(where, std::string(name) + " must not be empty");
  if (mask.type() != CV_8UC1)
    throw Error(where, std::string(name) + " must be CV_8UC1 (got " + TypeName(mask.type()) + ")");
}

void CheckSameSize(const char* where, const char* name, const cv::Mat& m, const cv::Size& size) {
  if (m.size() != size) {
    std::ostringstream what;
    what << name << " must be " << size.width << "x" << size.height << " (got " << m.cols << "x"
         << m.rows << ")";
    throw Error(where, what.str());
  }
}

void CheckOptions(const char* where, const SegmentationOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(where, "invalid SegmentationOptions: " + why);
}

// Closing of `binary` as if the world outside the frame had no invalid pixels. OpenCV's default
// border lets the erosion half of a closing see the outside as set, so that a speckle a few pixels
// from the frame border would grow into a region joined to the border (the authors' code has this
// artefact); a zero frame as wide as the element's reach avoids it.
cv::Mat CloseInFrame(const cv::Mat& binary, const cv::Mat& element, int iterations, int reach_px) {
  if (iterations == 0 || reach_px == 0) return binary.clone();
  cv::Mat padded;
  cv::copyMakeBorder(binary, padded, reach_px, reach_px, reach_px, reach_px, cv::BORDER_CONSTANT,
                     cv::Scalar(0));
  cv::morphologyEx(padded, padded, cv::MORPH_CLOSE, element, cv::Point(-1, -1), iterations,
                   cv::BORDER_CONSTANT, cv::Scalar(0));
  return padded(cv::Rect(reach_px, reach_px, binary.cols, binary.rows)).clone();
}

// Outer contours drawn filled: a region with its holes closed.
cv::Mat FillHoles(const cv::Mat& binary) {
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(binary.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  cv::Mat filled = cv::Mat::zeros(binary.size(), CV_8UC1);
  cv::drawContours(filled, contours, -1, cv::Scalar(255), cv::FILLED);
  return filled;
}

// The 8-connected components of `binary` with at least `min_area_px` pixels.
cv::Mat KeepLargeComponents(const cv::Mat& binary, double min_area_px) {
  cv::Mat labels, stats, centroids;
  const int count = cv::connectedComponentsWithStats(binary, labels, stats, centroids, 8, CV_32S);
  std::vector<std::uint8_t> keep(static_cast<std::size_t>(count), 0);
  for (int i = 1; i < count; ++i) keep[i] = stats.at<int>(i, cv::CC_STAT_AREA) >= min_area_px;
  cv::Mat kept = cv::Mat::zeros(binary.size(), CV_8UC1);
  for (int y = 0; y < labels.rows; ++y) {
    const int* label = labels.ptr<int>(y);
    std::uint8_t* out = kept.ptr<std::uint8_t>(y);
    for (int x = 0; x < labels.cols; ++x) out[x] = keep[label[x]] ? 255 : 0;
  }
  return kept;
}

}  // namespace

bool SegmentationOptions::IsValid(std::string* error) const {
  std::ostringstream why;
  if (closing_iterations < 0)
    why << "closing_iterations must be >= 0 (got " << closing_iterations << ")";
  else if (opening_iterations < 0)
    why << "opening_iterations must be >= 0 (got " << opening_iterations << ")";
  else if (final_closing_radius_px < 0)
    why << "final_closing_radius_px must be >= 0 (got " << final_closing_radius_px << ")";
  else if (!(std::isfinite(min_area_px) && min_area_px >= 0.0))
    why << "min_area_px must be a finite number >= 0 (got " << min_area_px << ")";
  else if (grabcut_iterations < 1)
    why << "grabcut_iterations must be >= 1 (got " << grabcut_iterations << ")";
  else if (grabcut_erosion_iterations < 0)
    why << "grabcut_erosion_iterations must be >= 0 (got " << grabcut_erosion_iterations << ")";
  else if (grabcut_ring_px < 0)
    why << "grabcut_ring_px must be >= 0 (got " << grabcut_ring_px << ")";
  else if (grabcut_margin_px <= grabcut_ring_px)
    why << "grabcut_margin_px must be > grabcut_ring_px = " << grabcut_ring_px << " (got "
        << grabcut_margin_px << ")";
  if (why.str().empty()) return true;
  if (error != nullptr) *error = why.str();
  return false;
}

cv::Mat InvalidDepthMask(const cv::Mat& depth, const cv::Mat& ignore_mask) {
  constexpr const char* kWhere = "InvalidDepthMask";
  if (depth.empty()) throw Error(kWhere, "depth must not be empty");
  if (depth.type() != CV_32FC1)
    throw Error(kWhere, "depth must be CV_32FC1 metres (got " + TypeName(depth.type()) + ")");
  if (!ignore_mask.empty()) {
    if (ignore_mask.type() != CV_8UC1)
      throw Error(kWhere, "ignore_mask must be empty or CV_8UC1 (got " +
                              TypeName(ignore_mask.type()) + ")");
    CheckSameSize(kWhere, "ignore_mask", ignore_mask, depth.size());
  }
  cv::Mat invalid(depth.size(), CV_8UC1);
  for (int y = 0; y < depth.rows; ++y) {
    const float* d = depth.ptr<float>(y);
    const std::uint8_t* ignore = ignore_mask.empty() ? nullptr : ignore_mask.ptr<std::uint8_t>(y);
    std::uint8_t* out = invalid.ptr<std::uint8_t>(y);
    for (int x = 0; x < depth.cols; ++x) {
      const bool has_depth = std::isfinite(d[x]) && d[x] > 0.0f;
      const bool ignored = ignore != nullptr && ignore[x] != 0;
      out[x] = (!has_depth && !ignored) ? 255 : 0;
    }
  }
  return invalid;
}

cv::Mat CleanInvalidMask(const cv::Mat& invalid, const SegmentationOptions& options) {
  constexpr const char* kWhere = "CleanInvalidMask";
  CheckMask(kWhere, "invalid", invalid);
  CheckOptions(kWhere, options);
  const cv::Mat raw = invalid != 0;

  // Closing joins the speckles of a glass (the sensor sees the background through parts of it);
  // opening then removes what is thin (invalid bands along depth edges, shadows). The opening keeps
  // OpenCV's default border, so that an object cut by the frame border is not eroded from there.
  cv::Mat regions =
      CloseInFrame(raw, cv::Mat(), options.closing_iterations, options.closing_iterations);
  cv::morphologyEx(regions, regions, cv::MORPH_OPEN, cv::Mat(), cv::Point(-1, -1),
                   options.opening_iterations);
  const cv::Mat seeds = FillHoles(KeepLargeComponents(regions, options.min_area_px));

  // Closing and opening with 3x3 squares leave blocky shapes a few pixels off the silhouette, so
  // (as the authors) they only decide which regions are objects; the shape comes from the raw mask
  // closed with a round element, and a component of it is kept when it overlaps a seed.
  const int r = options.final_closing_radius_px;
  const cv::Mat shaped = CloseInFrame(
      raw, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * r + 1, 2 * r + 1)), 1, r);
  cv::Mat labels;
  const int count = cv::connectedComponents(shaped, labels, 8, CV_32S);
  std::vector<std::uint8_t> keep(static_cast<std::size_t>(count), 0);
  for (int y = 0; y < labels.rows; ++y) {
    const int* label = labels.ptr<int>(y);
    const std::uint8_t* seed = seeds.ptr<std::uint8_t>(y);
    for (int x = 0; x < labels.cols; ++x) {
      if (seed[x] != 0 && label[x] != 0) keep[label[x]] = 1;
    }
  }
  cv::Mat kept = cv::Mat::zeros(raw.size(), CV_8UC1);
  for (int y = 0; y < labels.rows; ++y) {
    const int* label = labels.ptr<int>(y);
    std::uint8_t* out = kept.ptr<std::uint8_t>(y);
    for (int x = 0; x < labels.cols; ++x) out[x] = keep[label[x]] ? 255 : 0;
  }
  if (options.fill_holes) kept = FillHoles(kept);
  return KeepLargeComponents(kept, options.min_area_px);
}

cv::Mat RefineWithGrabCut(const cv::Mat& bgr, const cv::Mat& mask,
                          const SegmentationOptions& options) {
  constexpr const char* kWhere = "RefineWithGrabCut";
  CheckMask(kWhere, "mask", mask);
  if (bgr.type() != CV_8UC3)
    throw Error(kWhere, "bgr must be CV_8UC3 (got " + TypeName(bgr.type()) + ")");
  CheckSameSize(kWhere, "bgr", bgr, mask.size());
  CheckOptions(kWhere, options);

  const cv::Mat object = mask != 0;
  cv::Mat labels, stats, centroids;
  const int count = cv::connectedComponentsWithStats(object, labels, stats, centroids, 8, CV_32S);
  cv::Mat sure_object, ring_outer;
  cv::erode(object, sure_object, cv::Mat(), cv::Point(-1, -1), options.grabcut_erosion_iterations);
  cv::dilate(object, ring_outer, cv::Mat(), cv::Point(-1, -1), options.grabcut_ring_px);

  cv::Mat refined = cv::Mat::zeros(mask.size(), CV_8UC1);
  const cv::Rect frame(0, 0, mask.cols, mask.rows);
  const std::uint64_t caller_rng_state = cv::theRNG().state;
  for (int i = 1; i < count; ++i) {
    if (stats.at<int>(i, cv::CC_STAT_AREA) < options.min_area_px) continue;
    const int m = options.grabcut_margin_px;
    const cv::Rect box(stats.at<int>(i, cv::CC_STAT_LEFT), stats.at<int>(i, cv::CC_STAT_TOP),
                       stats.at<int>(i, cv::CC_STAT_WIDTH), stats.at<int>(i, cv::CC_STAT_HEIGHT));
    const cv::Rect window =
        cv::Rect(box.x - m, box.y - m, box.width + 2 * m, box.height + 2 * m) & frame;

    // Labels in the order of the authors' createMasksForGrabCut: each later one overrides.
    cv::Mat labels_gc(window.size(), CV_8UC1, cv::Scalar(cv::GC_BGD));
    labels_gc.setTo(cv::GC_PR_BGD, ring_outer(window));
    labels_gc.setTo(cv::GC_PR_FGD, object(window));
    labels_gc.setTo(cv::GC_FGD, sure_object(window));

    const int foreground = cv::countNonZero(object(window));
    const int background = window.area() - foreground;
    if (foreground >= kMinGrabCutSamples && background >= kMinGrabCutSamples) {
      cv::theRNG().state = kGrabCutRngState;
      cv::Mat bgd_model, fgd_model;
      cv::grabCut(bgr(window), labels_gc, cv::Rect(), bgd_model, fgd_model,
                  options.grabcut_iterations, cv::GC_INIT_WITH_MASK);
      cv::Mat refined_window = refined(window);
      refined_window.setTo(255, (labels_gc == cv::GC_FGD) | (labels_gc == cv::GC_PR_FGD));
    } else {
      // Too little of one side to fit a colour model: the component stays as it is.
      cv::Mat refined_window = refined(window);
      refined_window.setTo(255, labels(window) == i);
    }
  }
  cv::theRNG().state = caller_rng_state;
  return refined;
}

std::vector<Segment> SegmentsFromMask(const cv::Mat& mask, double min_area_px) {
  constexpr const char* kWhere = "SegmentsFromMask";
  CheckMask(kWhere, "mask", mask);
  if (!(std::isfinite(min_area_px) && min_area_px >= 0.0)) {
    std::ostringstream what;
    what << "min_area_px must be a finite number >= 0 (got " << min_area_px << ")";
    throw Error(kWhere, what.str());
  }
  cv::Mat labels, stats, centroids;
  const int count =
      cv::connectedComponentsWithStats(mask != 0, labels, stats, centroids, 8, CV_32S);
  std::vector<Segment> segments;
  for (int i = 1; i < count; ++i) {
    const int area = stats.at<int>(i, cv::CC_STAT_AREA);
    if (area < min_area_px) continue;
    Segment s;
    s.box = cv::Rect(stats.at<int>(i, cv::CC_STAT_LEFT), stats.at<int>(i, cv::CC_STAT_TOP),
                     stats.at<int>(i, cv::CC_STAT_WIDTH), stats.at<int>(i, cv::CC_STAT_HEIGHT));
    s.area_px = area;
    s.centroid_px = cv::Point2d(centroids.at<double>(i, 0), centroids.at<double>(i, 1));
    s.mask = labels == i;
    // One 8-connected component has exactly one outer contour; the longest is taken for safety.
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(s.mask(s.box).clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE,
                     s.box.tl());
    for (std::vector<cv::Point>& c : contours) {
      if (c.size() > s.contour.size()) s.contour = std::move(c);
    }
    segments.push_back(std::move(s));
  }
  std::stable_sort(segments.begin(), segments.end(), [](const Segment& a, const Segment& b) {
    return std::make_tuple(a.box.y, a.box.x, -a.area_px) <
           std::make_tuple(b.box.y, b.box.x, -b.area_px);
  });
  return segments;
}

std::vector<Segment> SegmentTransparentObjects(const cv::Mat& bgr, const cv::Mat& depth,
                                               const cv::Mat& ignore_mask,
                                               const SegmentationOptions& options) {
  constexpr const char* kWhere = "SegmentTransparentObjects";
  CheckOptions(kWhere, options);
  const cv::Mat invalid = InvalidDepthMask(depth, ignore_mask);
  if (options.use_grabcut) {
    if (bgr.type() != CV_8UC3 || bgr.empty())
      throw Error(kWhere, "bgr must be CV_8UC3 when use_grabcut is on (got " +
                              (bgr.empty() ? std::string("an empty image") : TypeName(bgr.type())) +
                              ")");
    CheckSameSize(kWhere, "bgr", bgr, depth.size());
  }
  cv::Mat mask = CleanInvalidMask(invalid, options);
  if (options.use_grabcut) mask = RefineWithGrabCut(bgr, mask, options);
  return SegmentsFromMask(mask, options.min_area_px);
}

}  // namespace glassbench::engine
