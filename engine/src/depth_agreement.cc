#include "glassbench/engine/depth_agreement.h"

#include <cmath>

#include "glassbench/datasets/error.h"

namespace glassbench::engine {

DepthAgreement MeasureDepthAgreement(const PointCloud& model_in_obj,
                                     const datasets::Rigid3d& cam_from_obj, const cv::Mat& depth,
                                     const datasets::CameraIntrinsics& camera, double tolerance_m) {
  GB_CHECK(model_in_obj.normals.size() == model_in_obj.points.size());
  GB_CHECK(depth.type() == CV_32FC1 && depth.cols == camera.width && depth.rows == camera.height);
  GB_CHECK(tolerance_m > 0.0);
  DepthAgreement out;
  for (std::size_t i = 0; i < model_in_obj.size(); ++i) {
    const Eigen::Vector3d p = cam_from_obj * model_in_obj.points[i];
    const Eigen::Vector3d n = cam_from_obj.rotation * model_in_obj.normals[i];
    if (n.dot(-p) <= 0.0) continue;  // back-facing: the camera cannot see it
    if (!(p.z() > 0.0)) {
      ++out.unknown;
      continue;
    }
    const Eigen::Vector2d uv = camera.Project(p);
    const int x = static_cast<int>(std::lround(uv.x())), y = static_cast<int>(std::lround(uv.y()));
    if (x < 0 || y < 0 || x >= depth.cols || y >= depth.rows) {
      ++out.unknown;
      continue;
    }
    const float measured = depth.at<float>(y, x);
    if (!(measured > 0.0f) || !std::isfinite(measured)) {
      ++out.unknown;
    } else if (measured > p.z() + tolerance_m) {
      ++out.violations;
    } else if (measured < p.z() - tolerance_m) {
      ++out.occluded;
    } else {
      ++out.inliers;
    }
  }
  return out;
}

}  // namespace glassbench::engine
