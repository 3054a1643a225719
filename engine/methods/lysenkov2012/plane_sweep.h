#pragma once
// Initial poses of an upright object on a known support plane by a sweep over its position on the
// plane: glassbench's complement to the template search of papers/000 V-B, for segments that hold
// more than one object (two glasses overlapping in the image form one invalid-depth region, and the
// Procrustes alignment of eq. 1-2 then matches neither: papers/000 VI leaves overlapping objects
// to future work, but its authors' implementation finds both glasses of its sample frame).
//
// An object standing on the plane has 3 degrees of freedom (2 for one symmetric about its up axis):
// its position on the plane and its rotation about the normal. The model's silhouette is rendered
// once standing at a reference point under the segment; shifted in the image, its contour is scored
// against the edges the segment shows (the nearer of the segment's contour and the Canny edges
// inside it), a one-directional Chamfer that a part of a merged segment can satisfy. The best
// shifts, separated by non-maximum suppression, are back-projected onto the plane.

#include <string>
#include <vector>

#include "glassbench/datasets/camera.h"
#include "glassbench/engine/plane.h"
#include "glassbench/engine/segmentation.h"
#include "methods/lysenkov2012/initial_pose.h"
#include "methods/lysenkov2012/refinement.h"
#include "methods/lysenkov2012/training.h"

namespace glassbench::engine {

struct PlaneSweepOptions {
  // Grid step of the image shifts, px. 2 px is below the accuracy the refinement reaches anyway.
  int step_px = 2;
  // The sweep covers shifts that keep the reference silhouette's base inside the segment's box
  // grown by this margin, px.
  int margin_px = 10;
  // Per-point distances are truncated at this, px, so that a part of the model over a part of the
  // segment without edges costs a bounded amount.
  double truncate_px = 8.0;
  // Contour points scored per shift (evenly subsampled).
  int max_points = 120;
  // Rotations about the plane normal tried for models not symmetric about their up axis.
  int yaw_count = 8;
  // Hypotheses returned per model (the best local minima), and how far apart (px) two must lie.
  int max_hypotheses = 3;
  double nms_radius_px = 12.0;

  bool IsValid(std::string* error) const;
};

// Upright poses of `trained` standing on `plane` whose silhouette contour best fits the edges of
// `segment` (`maps` built from it), best first (chamfer_px = the truncated one-directional score;
// template_index = -1). Empty when the segment's pixels do not see the plane (rays parallel to or
// away from it). Throws Error for invalid options.
std::vector<PoseHypothesis> PlaneSweepPoses(const TrainedObject& trained, const Segment& segment,
                                            const EdgeMaps& maps, const Plane3d& plane,
                                            const PlaneSweepOptions& options = {});

}  // namespace glassbench::engine
