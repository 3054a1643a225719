#include "methods/lysenkov2012/plane_sweep.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include <opencv2/imgproc.hpp>

#include "glassbench/datasets/error.h"
#include "methods/lysenkov2012/plane_constraint.h"

namespace glassbench::engine {
namespace {

// Where the ray through pixel (u, v) meets the plane, if it does in front of the camera.
std::optional<Eigen::Vector3d> RayOnPlane(const datasets::CameraIntrinsics& camera, double u,
                                          double v, const Plane3d& plane) {
  const Eigen::Vector3d ray = camera.Unproject(u, v, 1.0);
  const double denom = plane.normal.dot(ray);
  if (std::abs(denom) < 1e-9) return std::nullopt;
  const double s = -plane.offset / denom;
  if (!(s > 0.0)) return std::nullopt;
  return s * ray;
}

double SampleClamped(const cv::Mat& image, int x, int y) {
  x = std::clamp(x, 0, image.cols - 1);
  y = std::clamp(y, 0, image.rows - 1);
  return image.at<float>(y, x);
}

}  // namespace

bool PlaneSweepOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  if (step_px < 1) return fail("step_px must be >= 1 (got " + std::to_string(step_px) + ")");
  if (margin_px < 0) return fail("margin_px must be >= 0 (got " + std::to_string(margin_px) + ")");
  if (!(truncate_px > 0.0))
    return fail("truncate_px must be > 0 (got " + std::to_string(truncate_px) + ")");
  if (max_points < 3)
    return fail("max_points must be >= 3 (got " + std::to_string(max_points) + ")");
  if (yaw_count < 1) return fail("yaw_count must be >= 1 (got " + std::to_string(yaw_count) + ")");
  if (max_hypotheses < 1)
    return fail("max_hypotheses must be >= 1 (got " + std::to_string(max_hypotheses) + ")");
  if (!(nms_radius_px >= 0.0))
    return fail("nms_radius_px must be >= 0 (got " + std::to_string(nms_radius_px) + ")");
  return true;
}

std::vector<PoseHypothesis> PlaneSweepPoses(const TrainedObject& trained, const Segment& segment,
                                            const EdgeMaps& maps, const Plane3d& plane,
                                            const PlaneSweepOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw Error("PlaneSweepOptions", error);
  const datasets::CameraIntrinsics& camera = trained.camera;
  const EdgeModel& model = trained.model;
  std::vector<PoseHypothesis> out;
  if (segment.contour.empty()) return out;

  // The reference base point: under the bottom of the segment, in the middle of its width.
  const double ref_u = segment.box.x + 0.5 * segment.box.width;
  const double ref_v = segment.box.y + segment.box.height - 1;
  const std::optional<Eigen::Vector3d> ref_base = RayOnPlane(camera, ref_u, ref_v, plane);
  if (!ref_base) return out;

  // Edges the segment shows: its contour or a Canny edge, whichever is nearer.
  cv::Mat edges_distance;
  cv::min(maps.silhouette_distance, maps.edge_distance, edges_distance);

  const int yaws = model.symmetric_about_up ? 1 : options.yaw_count;
  struct Candidate {
    double score;
    int dx, dy, yaw;
  };
  std::vector<Candidate> candidates;
  std::vector<Eigen::Matrix3d> rotations;
  for (int k = 0; k < yaws; ++k) {
    // Upright at the reference point, then turned about the normal through the base.
    datasets::Rigid3d pose(CanonicalCamFromObj(model.up_axis_in_obj), *ref_base);
    pose = AlignToPlane(pose, model.up_axis_in_obj, model.base_point_in_obj, plane);
    PoseIncrement turn = PoseIncrement::Zero();
    turn.head<3>() = plane.normal * (2.0 * std::numbers::pi * k / yaws);
    pose = ApplyPoseIncrement(pose, model.base_point_in_obj, turn);
    // Put the base exactly on the reference point (AlignToPlane kept it on the ray's plane point
    // only up to the base offset).
    pose.translation += *ref_base - pose * model.base_point_in_obj;
    rotations.push_back(pose.rotation);

    const Silhouette silhouette = RenderSilhouette(model, pose, camera);
    if (silhouette.empty()) continue;
    std::vector<cv::Point> points;
    const std::size_t n = silhouette.contour.size();
    const std::size_t m = std::min<std::size_t>(n, static_cast<std::size_t>(options.max_points));
    for (std::size_t i = 0; i < m; ++i) points.push_back(silhouette.contour[i * n / m]);

    const cv::Point2d base_px(ref_u, ref_v);
    const int x0 = segment.box.x - options.margin_px, x1 = segment.box.br().x + options.margin_px;
    const int y0 = segment.box.y - options.margin_px, y1 = segment.box.br().y + options.margin_px;
    for (int by = y0; by <= y1; by += options.step_px) {
      for (int bx = x0; bx <= x1; bx += options.step_px) {
        const int dx = bx - static_cast<int>(base_px.x), dy = by - static_cast<int>(base_px.y);
        double sum = 0.0;
        for (const cv::Point& p : points) {
          sum += std::min(options.truncate_px, SampleClamped(edges_distance, p.x + dx, p.y + dy));
        }
        candidates.push_back({sum / static_cast<double>(points.size()), dx, dy, k});
      }
    }
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& a, const Candidate& b) { return a.score < b.score; });
  for (const Candidate& c : candidates) {
    if (static_cast<int>(out.size()) >= options.max_hypotheses) break;
    const std::optional<Eigen::Vector3d> base =
        RayOnPlane(camera, ref_u + c.dx, ref_v + c.dy, plane);
    if (!base) continue;
    const Eigen::Vector2d at = camera.Project(*base);
    const bool near_kept = std::any_of(out.begin(), out.end(), [&](const PoseHypothesis& h) {
      return (camera.Project(h.cam_from_obj * model.base_point_in_obj) - at).norm() <
             options.nms_radius_px;
    });
    if (near_kept) continue;
    PoseHypothesis h;
    h.cam_from_obj.rotation = rotations[static_cast<std::size_t>(c.yaw)];
    h.cam_from_obj.translation = *base - h.cam_from_obj.rotation * model.base_point_in_obj;
    h.chamfer_px = c.score;
    h.template_index = -1;
    out.push_back(h);
  }
  return out;
}

}  // namespace glassbench::engine
