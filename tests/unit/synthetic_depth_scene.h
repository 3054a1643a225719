#pragma once
// Ideal depth images of opaque library objects standing on a table, rendered in code by
// z-buffering the models' triangles (perspective-correct: 1/z is affine in the image over a planar
// triangle) and ray-casting the table rectangle: the analytic fixtures of the depth-based baseline
// tests (depth_icp, ppf). No noise, no sensor model: the known answer is the pose the scene was
// built with.
//
// Frames: world +z up, the table top is the rectangle |x| <= 0.6, |y| <= 0.4 at z = 0; the camera
// is the OpenCV camera (x right, y down, z forward), placed by world_from_cam. Metres.

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "glassbench/datasets/camera.h"
#include "glassbench/datasets/frame.h"
#include "glassbench/datasets/object_model.h"
#include "glassbench/datasets/rigid.h"
#include "glassbench/engine/registry.h"

namespace glassbench::testing {

// 640 x 480, fx = fy = 580 px, principal point at the centre (a Kinect v1's depth camera).
inline datasets::CameraIntrinsics KinectLikeCamera() {
  return {580.0, 580.0, 319.5, 239.5, 640, 480};
}

// The camera at `eye` looking at `target` (world frame) with the world's +z up in the image.
inline datasets::Rigid3d LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d r;
  r.col(0) = x;
  r.col(1) = y;
  r.col(2) = z;
  return {r, eye};
}

// An object standing on the table: upright, base at (x, y, 0), turned by `yaw` about +z.
inline datasets::Rigid3d OnTable(double x, double y, double yaw) {
  return {datasets::AxisAngle(Eigen::Vector3d::UnitZ(), yaw), Eigen::Vector3d(x, y, 0.0)};
}

struct SyntheticDepthScene {
  datasets::Observation observation;            // depth only (rgb is a grey image)
  std::vector<datasets::Rigid3d> cam_from_obj;  // per object, the ground truth
  std::vector<cv::Mat> masks;                   // per object, CV_8UC1, 255 where it is visible
};

// Renders `models` at `world_from_obj` (one each) on the table, seen from `world_from_cam`.
inline SyntheticDepthScene RenderDepthScene(
    const std::vector<datasets::ObjectModel>& models,
    const std::vector<datasets::Rigid3d>& world_from_obj, const datasets::Rigid3d& world_from_cam,
    const datasets::CameraIntrinsics& camera = KinectLikeCamera()) {
  SyntheticDepthScene scene;
  const int w = camera.width, h = camera.height;
  cv::Mat depth(h, w, CV_32FC1, cv::Scalar(0.0f));
  cv::Mat owner(h, w, CV_32SC1, cv::Scalar(-1));
  const datasets::Rigid3d cam_from_world = world_from_cam.Inverse();
  // The table: the ray through each pixel meets z = 0 in the world.
  const Eigen::Vector3d eye = world_from_cam.translation;
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const Eigen::Vector3d ray_in_cam((u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy,
                                       1.0);
      const Eigen::Vector3d ray = world_from_cam.rotation * ray_in_cam;
      if (ray.z() >= 0.0) continue;
      const double t = -eye.z() / ray.z();  // camera z of the hit (ray_in_cam.z = 1)
      const Eigen::Vector3d hit = eye + t * ray;
      if (std::abs(hit.x()) <= 0.6 && std::abs(hit.y()) <= 0.4)
        depth.at<float>(v, u) = static_cast<float>(t);
    }
  }
  for (std::size_t k = 0; k < models.size(); ++k) {
    const datasets::Rigid3d cam_from_obj = cam_from_world * world_from_obj[k];
    scene.cam_from_obj.push_back(cam_from_obj);
    const datasets::TriangleMesh& mesh = models[k].mesh;
    std::vector<Eigen::Vector3d> p(mesh.vertices.size());
    for (std::size_t i = 0; i < p.size(); ++i) p[i] = cam_from_obj * mesh.vertices[i];
    for (const Eigen::Vector3i& f : mesh.faces) {
      const Eigen::Vector3d& a = p[static_cast<std::size_t>(f[0])];
      const Eigen::Vector3d& b = p[static_cast<std::size_t>(f[1])];
      const Eigen::Vector3d& c = p[static_cast<std::size_t>(f[2])];
      if (a.z() < 0.05 || b.z() < 0.05 || c.z() < 0.05) continue;
      const Eigen::Vector2d pa = camera.Project(a), pb = camera.Project(b), pc = camera.Project(c);
      const double area = (pb - pa).x() * (pc - pa).y() - (pb - pa).y() * (pc - pa).x();
      if (std::abs(area) < 1e-12) continue;
      const int x0 = std::max(0, static_cast<int>(std::ceil(std::min({pa.x(), pb.x(), pc.x()}))));
      const int x1 =
          std::min(w - 1, static_cast<int>(std::floor(std::max({pa.x(), pb.x(), pc.x()}))));
      const int y0 = std::max(0, static_cast<int>(std::ceil(std::min({pa.y(), pb.y(), pc.y()}))));
      const int y1 =
          std::min(h - 1, static_cast<int>(std::floor(std::max({pa.y(), pb.y(), pc.y()}))));
      for (int y = y0; y <= y1; ++y) {
        for (int x = x0; x <= x1; ++x) {
          const Eigen::Vector2d q(x, y);
          // Screen barycentrics of q.
          const double wa = ((pb - q).x() * (pc - q).y() - (pb - q).y() * (pc - q).x()) / area;
          const double wb = ((pc - q).x() * (pa - q).y() - (pc - q).y() * (pa - q).x()) / area;
          const double wc = 1.0 - wa - wb;
          if (wa < 0.0 || wb < 0.0 || wc < 0.0) continue;
          const double z = 1.0 / (wa / a.z() + wb / b.z() + wc / c.z());
          float& d = depth.at<float>(y, x);
          if (d > 0.0f && d <= z) continue;
          d = static_cast<float>(z);
          owner.at<int>(y, x) = static_cast<int>(k);
        }
      }
    }
  }
  for (std::size_t k = 0; k < models.size(); ++k) {
    cv::Mat mask = owner == static_cast<int>(k);
    scene.masks.push_back(mask);
  }
  scene.observation.depth = depth;
  scene.observation.rgb = cv::Mat(h, w, CV_8UC3, cv::Scalar(128, 128, 128));
  scene.observation.intrinsics = camera;
  scene.observation.sensor = "synthetic";
  return scene;
}

// ADD-S (METRICS.md; Hinterstoisser et al. 2012): the mean distance from each eval point at the
// estimated pose to the nearest eval point at the true pose, metres (brute force; every `step`-th
// point is measured against all of them, so a pose symmetric to the truth scores about the
// samples' spacing, 1-3 mm on the library objects).
inline double AddS(const datasets::ObjectModel& model, const datasets::Rigid3d& estimate,
                   const datasets::Rigid3d& truth, int step = 4) {
  std::vector<Eigen::Vector3d> gt;
  for (const Eigen::Vector3d& p : model.eval_points_in_obj) gt.push_back(truth * p);
  double sum = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < model.eval_points_in_obj.size();
       i += static_cast<std::size_t>(step)) {
    const Eigen::Vector3d p = estimate * model.eval_points_in_obj[i];
    double best = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3d& q : gt) best = std::min(best, (p - q).squaredNorm());
    sum += std::sqrt(best);
    ++n;
  }
  return n > 0 ? sum / n : 0.0;
}

// The camera of the baselines' tests: 1 m from the table's centre, looking down at 40 deg.
inline datasets::Rigid3d DefaultCamera() { return LookAt({0.1, -0.75, 0.65}, {0.0, 0.0, 0.06}); }

// `variant` made (with `options` when given) and trained on `models` for KinectLikeCamera().
inline std::unique_ptr<engine::PoseEstimator> TrainedEstimator(
    const std::string& variant, const std::vector<datasets::ObjectModel>& models,
    const engine::MethodOptions* options = nullptr) {
  const engine::Registry& registry = engine::Registry::Default();
  std::unique_ptr<engine::PoseEstimator> e =
      options ? registry.Create(variant, *options) : registry.Create(variant);
  e->Train({models, KinectLikeCamera(), {}});
  return e;
}

}  // namespace glassbench::testing
