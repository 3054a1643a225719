#pragma once
// Initial pose estimation of Lysenkov et al. (papers/000 section V-B): each training template's
// silhouette is aligned with the test silhouette by a 2D similarity (Procrustes analysis, eq. 1-2,
// then 2D-2D ICP), the similarity is turned into a 3D pose under weak perspective (eq. 3-5), the
// poses are scored by the Chamfer distance, and bad and duplicate poses are dropped.
//
// Pixel coordinates: x right, y down (OpenCV). A positive 2D angle turns +x towards +y (clockwise
// on screen), the same sense as a positive rotation about the camera's z axis.

#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>

#include "glassbench/datasets/camera.h"
#include "glassbench/datasets/rigid.h"
#include "methods/lysenkov2012/training.h"

namespace glassbench::engine {

// dst = scale * R(angle) * src + translation, px.
struct Similarity2d {
  double scale = 1.0;
  double angle = 0.0;  // radians
  Eigen::Vector2d translation = Eigen::Vector2d::Zero();

  // The 3x3 homogeneous matrix S of papers/000 eq. 3.
  Eigen::Matrix3d Matrix() const;
  Eigen::Vector2d operator*(const Eigen::Vector2d& src) const;
  // (this * other)(p) = this(other(p)).
  Similarity2d operator*(const Similarity2d& other) const;
  Similarity2d Inverse() const;
};

// Papers/000 eq. 1-2: translation from the centroids, scale from the ratio of the scatters (RMS
// distances from the centroid), rotation 0. Both point sets non-empty; a zero-scatter src gives
// scale 1.
Similarity2d ProcrustesInit(const std::vector<Eigen::Vector2d>& src,
                            const std::vector<Eigen::Vector2d>& dst);

struct Icp2dOptions {
  // Upper bound on the iterations (each: closest points, then the closed-form similarity).
  int max_iterations = 40;
  // Converged when an iteration moves no src point by more than this, px.
  double convergence_px = 0.01;
  // Fraction of the closest-point pairs kept each iteration, the nearest ones (trimmed ICP): robust
  // to the parts of a segmentation that the model does not explain. 1 = all pairs.
  double trim_fraction = 0.9;
  // When true, src and dst are taken as closed polylines in their order (as cv::findContours gives
  // them) and a point is paired with the closest point on the two segments at its nearest vertex,
  // not with the vertex itself: sub-pixel pairs from pixel contours.
  bool closed_polylines = true;
  // When true each iteration also pairs every dst point with its closest src point (symmetric
  // ICP): a wider basin of convergence in rotation, and src cannot slide along a longer dst.
  bool bidirectional = true;
  // Weight of the tangential part of a pair's residual against its normal part (the normal of the
  // polyline at the closest point): 1 is point-to-point (Umeyama's closed form), 0 pure
  // point-to-line. Point-to-line converges in a few iterations where point-to-point ICP crawls
  // along the contour; a little tangential weight keeps the problem well posed for a circle.
  double tangential_weight = 0.05;
  // When false only rotation and translation are estimated (the initial scale is kept; the pairs
  // are then fitted point-to-point).
  bool estimate_scale = true;
  // At most this many points of each side query (evenly spaced along it; 0 = all): the speed knob.
  // The closest points are still found on the whole contours.
  int max_points = 200;

  bool IsValid(std::string* error) const;
};

struct Icp2dResult {
  Similarity2d dst_from_src;
  double rms_px = 0.0;  // RMS distance of the kept pairs at dst_from_src, px
  int iterations = 0;
  bool converged = false;
};

// 2D-2D ICP (Besl and McKay) for a similarity: closest points by nanoflann k-d trees (on dst, and
// on src for the bidirectional pairs), then the closed-form (linear least-squares) similarity of
// the trimmed pairs: Umeyama (1991) for tangential_weight = 1, point-to-line below. src and dst may
// have different point counts. Throws Error for invalid options, an empty src or dst, or an initial
// scale that is not positive.
Icp2dResult Icp2d(const std::vector<Eigen::Vector2d>& src, const std::vector<Eigen::Vector2d>& dst,
                  const Similarity2d& initial, const Icp2dOptions& options = {});

// Papers/000 eq. 5: the pose whose weak-perspective image is the template's image mapped by
// `test_from_template`. With A = K^-1 S K: t_z = (1/sqrt(det A) - 1) z̄, t_x = a13 (z̄ + t_z),
// t_y = a23 (z̄ + t_z), R_z = (1 + t_z/z̄) A_2x2 (re-orthonormalised; exact when fx = fy). Returns
// cam_from_obj = (R_z, t) * template.CamFromObj(): t is the motion of the template's centre, so
// that the centre lands at (t_x, t_y, z̄ + t_z).
datasets::Rigid3d PoseFromSimilarity(const Similarity2d& test_from_template,
                                     const SilhouetteTemplate& templ,
                                     const datasets::CameraIntrinsics& camera);

// Papers/000 eq. 3, the forward direction: the image similarity that moving the template by
// (R_z, t) = cam_from_obj * template.CamFromObj()^-1 induces under weak perspective. Precondition:
// that motion's rotation is about the optical axis (only its z-angle is used); PoseFromSimilarity
// inverts this exactly when fx = fy.
Similarity2d SimilarityFromPose(const datasets::Rigid3d& cam_from_obj,
                                const SilhouetteTemplate& templ,
                                const datasets::CameraIntrinsics& camera);

// A perspective correction of eq. 5 (not in the paper): weak perspective treats an object off the
// optical axis as the template translated, but a pinhole camera sees it along the ray through it,
// so its silhouette is that of the template seen along that ray. Rotates the object about its
// centre by the smallest rotation taking the optical axis onto the ray through `center_in_obj` (the
// template's centre), keeping the centre where it is. Without it an object 10 cm off the axis at
// 0.85 m comes out tilted by the 6.7 deg between the axis and its ray.
datasets::Rigid3d AlignToViewingRay(const datasets::Rigid3d& cam_from_obj,
                                    const Eigen::Vector3d& center_in_obj);

// Mean over `points_px` of `distance_px` (CV_32FC1, one value per image pixel: the distance of that
// pixel to the test contour, e.g. cv::distanceTransform of an image that is 0 on the contour)
// sampled bilinearly at each point. A point outside the image counts as its distance to the nearest
// in-image position plus the distance value there (an upper bound of its true distance, continuous
// across the border). +infinity for no points.
double ChamferDistance(const std::vector<Eigen::Vector2d>& points_px, const cv::Mat& distance_px);

struct InitialPoseOptions {
  Icp2dOptions icp;
  // Coarse stage: every template is aligned from every starting rotation with this many points per
  // side (0 = all) and this many ICP iterations, and scored on those points; then only the
  // templates whose coarse score is within refine_ratio of the best coarse score are refined (full
  // `icp` options from their best start) and scored on all points. refine_ratio above
  // max_ratio_to_best keeps every template that could pass the rejection. 32 points and 6
  // iterations rank the templates (the starts are 60 deg apart, and point-to-line ICP closes 30 deg
  // in ~5 iterations) at half the cost of 48 and 10; typically 2-5 templates are refined.
  int coarse_max_points = 32;
  int coarse_iterations = 6;
  double refine_ratio = 2.0;
  // In-plane starting angles tried per template: k * 360 / num_initial_rotations deg; the start
  // with the lowest Chamfer distance is kept. The Procrustes start has angle 0 and ICP only reaches
  // nearby rotations, so a test silhouette rotated by R_z needs several; 6 covers 60 deg steps.
  int num_initial_rotations = 6;
  // Score = mean of the two one-sided Chamfer distances (template -> test through the distance
  // image, test -> template through a k-d tree) when true; only template -> test when false. The
  // two-sided score stops a template that covers part of the test silhouette from scoring well.
  bool symmetric_chamfer = true;
  // Rejection (papers/000 "poses with large Chamfer distance are discarded"): a hypothesis is kept
  // only when its score is at most max_chamfer_px, at most max_chamfer_relative * the test
  // contour's scale (eq. 2, px: scale-independent), and at most max_ratio_to_best * the best score
  // (the paper's "another is 1.5 times better"). The right template scores 0.3-1 px on rendered
  // silhouettes; 8 px and 15 % of the scale leave room for segmentation errors of a few pixels.
  double max_chamfer_px = 8.0;
  double max_chamfer_relative = 0.15;
  double max_ratio_to_best = 1.5;
  // Non-maximum suppression: a template is kept only when its score is below that of every
  // neighbour in the template grid (tilt +-1, yaw +-1 cyclic, and their diagonals), ties broken by
  // the lower template index.
  bool grid_nms = true;
  // Apply AlignToViewingRay to each eq. 5 pose (true) or return the paper's weak-perspective pose
  // (false).
  bool align_to_viewing_ray = true;
  // At most this many hypotheses are returned (the best).
  int max_hypotheses = 5;

  bool IsValid(std::string* error) const;
};

struct PoseHypothesis {
  datasets::Rigid3d cam_from_obj;
  double chamfer_px = 0.0;  // the score (lower is better), px
  int template_index = 0;   // into TrainedObject::templates
  Similarity2d test_from_template;
};

// Papers/000 V-B for one test segment. `test_contour`: the outer contour of the segment (image px,
// ordered, e.g. cv::findContours with CHAIN_APPROX_NONE); `test_contour_distance`: CV_32FC1, the
// image-sized distance of each pixel to that contour. The images have trained.camera's intrinsics.
// Per template: eq. 1-2 (ProcrustesInit), then ICP from each initial rotation (coarse, then fine
// for the promising templates), the Chamfer score of the template contour mapped by the similarity
// (the silhouette match of the paper, without re-rendering the model), eq. 5 pose (then
// AlignToViewingRay unless disabled); then rejection and NMS. Sorted by score, ties by template
// index. Empty when the contour is empty or a single pixel, or nothing passes. Throws Error for
// invalid options or a distance image that is not CV_32FC1 of the camera's size.
std::vector<PoseHypothesis> EstimateInitialPoses(const TrainedObject& trained,
                                                 const std::vector<cv::Point>& test_contour,
                                                 const cv::Mat& test_contour_distance,
                                                 const InitialPoseOptions& options = {});

}  // namespace glassbench::engine
