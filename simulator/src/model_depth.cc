#include "glassbench/simulator/model_depth.h"

#include <algorithm>
#include <cmath>

#include "glassbench/datasets/error.h"

namespace glassbench::sim {

cv::Mat RenderModelDepth(const RayScene& rays, int obj_id, const datasets::Rigid3d& cam_from_obj,
                         const datasets::CameraIntrinsics& k, const datasets::Aabb* box_in_obj) {
  if (k.width <= 0 || k.height <= 0 || !(k.fx > 0.0) || !(k.fy > 0.0))
    throw Error("RenderModelDepth", "the intrinsics need a positive size and focal length");
  cv::Mat depth(k.height, k.width, CV_64FC1, cv::Scalar(0.0));
  const datasets::Rigid3d obj_from_cam = cam_from_obj.Inverse();
  Eigen::Vector3d origins[16], dirs[16], dirs_in_cam[16];
  bool valid[16];
  double t[16];
  for (int i = 0; i < 16; ++i) origins[i] = obj_from_cam.translation;
  // The pixel window [u0, u1) x [v0, v1): the projected box corners (convex, all in front), a pixel
  // of margin.
  int u0 = 0, v0 = 0, u1 = k.width, v1 = k.height;
  if (box_in_obj) {
    double lo_u = 1e300, lo_v = 1e300, hi_u = -1e300, hi_v = -1e300;
    bool in_front = true;
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3d corner((c & 1) ? box_in_obj->max.x() : box_in_obj->min.x(),
                                   (c & 2) ? box_in_obj->max.y() : box_in_obj->min.y(),
                                   (c & 4) ? box_in_obj->max.z() : box_in_obj->min.z());
      const Eigen::Vector3d p = cam_from_obj * corner;
      if (!(p.z() > 1e-9)) {
        in_front = false;
        break;
      }
      const Eigen::Vector2d uv = k.Project(p);
      lo_u = std::min(lo_u, uv.x()), hi_u = std::max(hi_u, uv.x());
      lo_v = std::min(lo_v, uv.y()), hi_v = std::max(hi_v, uv.y());
    }
    if (in_front) {
      u0 = static_cast<int>(std::clamp(std::floor(lo_u) - 1.0, 0.0, double(k.width)));
      v0 = static_cast<int>(std::clamp(std::floor(lo_v) - 1.0, 0.0, double(k.height)));
      u1 = static_cast<int>(std::clamp(std::ceil(hi_u) + 2.0, 0.0, double(k.width)));
      v1 = static_cast<int>(std::clamp(std::ceil(hi_v) + 2.0, 0.0, double(k.height)));
    }
  }
  const int window_w = std::max(u1 - u0, 0);
  const int n = window_w * std::max(v1 - v0, 0);
  for (int first = 0; first < n; first += 16) {
    for (int i = 0; i < 16; ++i) {
      const int p = first + i;
      valid[i] = p < n;
      if (!valid[i]) continue;
      const int u = u0 + p % window_w, v = v0 + p / window_w;
      dirs_in_cam[i] = k.Unproject(u, v, 1.0).normalized();
      dirs[i] = obj_from_cam.rotation * dirs_in_cam[i];
    }
    rays.IntersectModel16(obj_id, origins, dirs, valid, t);
    for (int i = 0; i < 16; ++i) {
      if (!valid[i] || !std::isfinite(t[i])) continue;
      const int p = first + i;
      depth.at<double>(v0 + p / window_w, u0 + p % window_w) = t[i] * dirs_in_cam[i].z();
    }
  }
  return depth;
}

}  // namespace glassbench::sim
