#pragma once
// The terms of the extended-point-cloud energy of specs/002.md section 2, one Ceres functor each
// (autodiff), over the pose parameters (angle-axis a of R, translation t: cam_from_obj):
//
//   E(R,t) = w_uv sum_i rho(|pi(R p_c(i) + t) - x_i| / s_uv) + w_n sum_i rho(|R n_c(i) - n_i| /
//   s_n)
//          + w_sil (N / |C|) sum_{q in C} rho(DT_S(q) / s_uv)
//          + w_pl N [ (softmin_k d_k / s_pl)^2 + sum_k (max(0, -d_k - 1 mm) / s_pl)^2 ]
//
// with d_k = n_pl^T (R p_k + t) + o_pl. The weights and the Huber loss rho are applied where the
// residual blocks are added (pose_fit.cc); the functors give the scaled residuals.

#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include <ceres/cubic_interpolation.h>
#include <ceres/rotation.h>
#include <Eigen/Core>

#include "glassbench/datasets/camera.h"
#include "glassbench/engine/plane.h"

namespace glassbench::engine::xu2020 {

template <typename T>
void TransformPoint(const T* angle_axis, const T* translation, const Eigen::Vector3d& p, T* out) {
  const T in[3] = {T(p.x()), T(p.y()), T(p.z())};
  ceres::AngleAxisRotatePoint(angle_axis, in, out);
  for (int i = 0; i < 3; ++i) out[i] += translation[i];
}

// pi(R p + t) of the two image-space terms; false behind the camera.
struct Pinhole {
  explicit Pinhole(const datasets::CameraIntrinsics& camera)
      : fx(camera.fx), fy(camera.fy), cx(camera.cx), cy(camera.cy) {}
  template <typename T>
  bool Project(const T* angle_axis, const T* translation, const Eigen::Vector3d& p, T* u,
               T* v) const {
    T q[3];
    TransformPoint(angle_axis, translation, p, q);
    if (!(q[2] > T(1e-6))) return false;
    *u = T(fx) * q[0] / q[2] + T(cx);
    *v = T(fy) * q[1] / q[2] + T(cy);
    return true;
  }
  double fx, fy, cx, cy;
};

// (pi(R p + t) - x) / s_uv: 2 residuals.
struct UvResidual {
  UvResidual(const Eigen::Vector3d& p, const Eigen::Vector2d& x,
             const datasets::CameraIntrinsics& camera, double sigma_px)
      : p_(p), x_(x), camera_(camera), inverse_sigma_(1.0 / sigma_px) {}
  template <typename T>
  bool operator()(const T* angle_axis, const T* translation, T* residual) const {
    T u, v;
    if (!camera_.Project(angle_axis, translation, p_, &u, &v)) return false;
    residual[0] = (u - T(x_.x())) * T(inverse_sigma_);
    residual[1] = (v - T(x_.y())) * T(inverse_sigma_);
    return true;
  }

 private:
  Eigen::Vector3d p_;
  Eigen::Vector2d x_;
  Pinhole camera_;
  double inverse_sigma_;
};

// (R n - n_obs) / s_n: 3 residuals (translation unused but kept for one parameter layout).
struct NormalResidual {
  NormalResidual(const Eigen::Vector3d& n_obj, const Eigen::Vector3d& n_observed, double sigma)
      : n_(n_obj), observed_(n_observed), inverse_sigma_(1.0 / sigma) {}
  template <typename T>
  bool operator()(const T* angle_axis, const T* /*translation*/, T* residual) const {
    const T in[3] = {T(n_.x()), T(n_.y()), T(n_.z())};
    T out[3];
    ceres::AngleAxisRotatePoint(angle_axis, in, out);
    for (int i = 0; i < 3; ++i) residual[i] = (out[i] - T(observed_[i])) * T(inverse_sigma_);
    return true;
  }

 private:
  Eigen::Vector3d n_, observed_;
  double inverse_sigma_;
};

// The distance (px) outside the mask at the projection of a contour sample, from a bicubic
// interpolation of the distance transform DT_S (row-major, rows x cols), / s_uv: 1 residual.
using DistanceGrid = ceres::Grid2D<float, 1>;
using DistanceInterpolator = ceres::BiCubicInterpolator<DistanceGrid>;
struct SilhouetteResidual {
  SilhouetteResidual(const Eigen::Vector3d& p, const DistanceInterpolator* distance,
                     const datasets::CameraIntrinsics& camera, double sigma_px)
      : p_(p), distance_(distance), camera_(camera), inverse_sigma_(1.0 / sigma_px) {}
  template <typename T>
  bool operator()(const T* angle_axis, const T* translation, T* residual) const {
    T u, v;
    if (!camera_.Project(angle_axis, translation, p_, &u, &v)) return false;
    T d;
    distance_->Evaluate(v, u, &d);
    residual[0] = d * T(inverse_sigma_);
    return true;
  }

 private:
  Eigen::Vector3d p_;
  const DistanceInterpolator* distance_;
  Pinhole camera_;
  double inverse_sigma_;
};

// The plane contact: residual 0 = softmin_tau(d_k) / s_pl, residual 1 + k = max(0, -d_k - margin)
// / s_pl, over the contact set; 1 + |B| residuals, each times `scale` (sqrt(w_pl N)).
struct PlaneContactResidual {
  PlaneContactResidual(std::vector<Eigen::Vector3d> base, const Plane3d& plane, double sigma_m,
                       double tau_m, double margin_m, double scale)
      : base_(std::move(base)),
        plane_(plane),
        inverse_sigma_(1.0 / sigma_m),
        tau_(tau_m),
        margin_(margin_m),
        scale_(scale) {}
  int num_residuals() const { return 1 + static_cast<int>(base_.size()); }
  template <typename T>
  bool operator()(const T* angle_axis, const T* translation, T* residual) const {
    using std::exp;
    using std::log;
    std::vector<T> d(base_.size());
    T lowest = T(std::numeric_limits<double>::infinity());
    for (std::size_t k = 0; k < base_.size(); ++k) {
      T q[3];
      TransformPoint(angle_axis, translation, base_[k], q);
      d[k] = T(plane_.normal.x()) * q[0] + T(plane_.normal.y()) * q[1] +
             T(plane_.normal.z()) * q[2] + T(plane_.offset);
      if (d[k] < lowest) lowest = d[k];
    }
    // softmin = lowest - tau log sum exp(-(d_k - lowest) / tau), stable.
    T sum = T(0.0);
    for (const T& dk : d) sum += exp(-(dk - lowest) / T(tau_));
    residual[0] = (lowest - T(tau_) * log(sum)) * T(inverse_sigma_ * scale_);
    for (std::size_t k = 0; k < d.size(); ++k) {
      const T below = -d[k] - T(margin_);
      residual[1 + k] = below > T(0.0) ? below * T(inverse_sigma_ * scale_) : T(0.0);
    }
    return true;
  }

 private:
  std::vector<Eigen::Vector3d> base_;
  Plane3d plane_;
  double inverse_sigma_, tau_, margin_, scale_;
};

}  // namespace glassbench::engine::xu2020
