#pragma once
// The object model of Lysenkov et al. (papers/000 section IV): a silhouette model (points over the
// whole surface, whose projection gives the silhouette edges) and a surface-edge model (points on
// creases of the surface: rims, the joint of stem and bowl). Transparent objects have no
// self-occlusion in this model: every point projects, seen or not.

#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>

#include "glassbench/datasets/camera.h"
#include "glassbench/datasets/rigid.h"

namespace glassbench::engine {

struct EdgeModel {
  int obj_id = 0;
  std::string name;
  // Silhouette model: points over the whole surface, metres, obj frame.
  std::vector<Eigen::Vector3d> points_in_obj;
  // Triangles over points_in_obj when the model came from a mesh (its vertices come first in
  // points_in_obj); empty for a captured point cloud, whose silhouette is drawn from splats.
  std::vector<Eigen::Vector3i> faces;
  // Radius of the disc drawn for each point of a point cloud, metres: about half the spacing of
  // neighbouring points, so that the discs of a surface join into one blob.
  double splat_radius = 0.0;
  // Surface-edge model: points where the surface orientation is discontinuous, metres, obj frame.
  std::vector<Eigen::Vector3d> surface_edge_points_in_obj;
  // Unit; points up when the object stands on a table; and the point it stands on (obj frame).
  Eigen::Vector3d up_axis_in_obj = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d base_point_in_obj = Eigen::Vector3d::Zero();
  // True when the object looks the same after any rotation about up_axis_in_obj through
  // base_point_in_obj (then templates need no rotation about that axis).
  bool symmetric_about_up = false;
  double diameter = 0.0;  // metres
};

// The silhouette of a model in an image: a filled mask of the projection and its outer contour.
struct Silhouette {
  cv::Mat mask;                    // CV_8UC1, 255 inside, covering `roi` of the image
  cv::Rect roi;                    // where mask lies in image pixels (may extend past the image)
  std::vector<cv::Point> contour;  // outer contour, image pixels (largest blob)
  // Whether the points were drawn as discs of EdgeModel::splat_radius (a point cloud with
  // SilhouetteOptions::point_closing_radius_px = 0): then the contour lies a splat radius outside
  // the points that make it. Meshes and single-pixel clouds: false (the contour passes through the
  // outermost points).
  bool splatted = false;
  bool empty() const { return contour.empty(); }
};

struct SilhouetteOptions {
  // Closing (3x3, this many iterations) applied to the projected blob before its contour is taken
  // (papers/000 IV: "morphological operations are applied to get a single blob"); point clouds
  // need it to join the splats, meshes are drawn closed.
  int closing_iterations = 2;
  // Border of empty pixels kept around the projection inside `roi`, px, so that the closing and
  // the contour do not touch the mask's edge.
  int margin_px = 4;
  // Point clouds: R > 0 draws each point as one pixel and closes the image with an elliptical
  // element of 2 R + 1 px instead of the closing above, as the authors' implementation does
  // (wg-perception/transparent_objects 0.4.3, EdgeModel::computePointsMask, R = 10 there; the
  // default): the silhouette does not grow. 0 draws each point as a disc of
  // EdgeModel::splat_radius, then the closing above (glassbench's way until session 14: the
  // silhouette grows by a splat radius; docs/reproductions/lysenkov2012.md measures both). Meshes
  // ignore it.
  int point_closing_radius_px = 10;
};

// Projects the model by cam_from_obj (pinhole `camera`) and returns its silhouette. Points behind
// the camera (z <= 1 mm) are skipped; an empty Silhouette when nothing projects. A pure function.
Silhouette RenderSilhouette(const EdgeModel& model, const datasets::Rigid3d& cam_from_obj,
                            const datasets::CameraIntrinsics& camera,
                            const SilhouetteOptions& options = {});

// Indices of the silhouette-model points whose projection lies within `tolerance_px` of the
// silhouette's contour (plus, for a splatted silhouette (Silhouette::splatted), the point's
// projected splat radius: its contour lies that far outside the points that make it): the 3D
// points that generate the silhouette edge in this pose (what LM-ICP aligns with the test contour).
std::vector<int> SilhouettePointIndices(const EdgeModel& model,
                                        const datasets::Rigid3d& cam_from_obj,
                                        const datasets::CameraIntrinsics& camera,
                                        const Silhouette& silhouette, double tolerance_px = 1.5);

}  // namespace glassbench::engine
