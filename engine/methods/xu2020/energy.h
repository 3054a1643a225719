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
//
// Every term comes twice: as an autodiff functor (the reference) and as an analytic cost function
// (the fit's default, the same residuals) sharing one RotationCache: R(a) and dR/da are computed
// once per parameter value instead of once per residual block.

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include <ceres/cubic_interpolation.h>
#include <ceres/jet.h>
#include <ceres/rotation.h>
#include <ceres/sized_cost_function.h>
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

// R(a) (column-major, as ceres::AngleAxisToRotationMatrix) and its derivatives dR/da_j, cached
// for the last angle-axis a asked for. One per Ceres problem; not thread safe (Ceres evaluates a
// problem on one thread here).
class RotationCache {
 public:
  void Update(const double* angle_axis) {
    if (valid_ && angle_axis[0] == a_[0] && angle_axis[1] == a_[1] && angle_axis[2] == a_[2])
      return;
    using Jet3 = ceres::Jet<double, 3>;
    const Jet3 a[3] = {Jet3(angle_axis[0], 0), Jet3(angle_axis[1], 1), Jet3(angle_axis[2], 2)};
    Jet3 r[9];
    ceres::AngleAxisToRotationMatrix(a, ceres::ColumnMajorAdapter3x3(r));
    for (int col = 0; col < 3; ++col) {
      for (int row = 0; row < 3; ++row) {
        const Jet3& e = r[col * 3 + row];
        rotation_(row, col) = e.a;
        for (int j = 0; j < 3; ++j) derivative_[j](row, col) = e.v[j];
      }
    }
    for (int i = 0; i < 3; ++i) a_[i] = angle_axis[i];
    valid_ = true;
  }
  const Eigen::Matrix3d& rotation() const { return rotation_; }
  // dR/da_j
  const Eigen::Matrix3d& derivative(int j) const { return derivative_[j]; }
  // d(R p)/da: column j is dR/da_j p.
  Eigen::Matrix3d PointJacobian(const Eigen::Vector3d& p) const {
    Eigen::Matrix3d out;
    for (int j = 0; j < 3; ++j) out.col(j) = derivative_[j] * p;
    return out;
  }

 private:
  bool valid_ = false;
  double a_[3] = {0.0, 0.0, 0.0};
  Eigen::Matrix3d rotation_ = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d derivative_[3];
};

namespace internal {

// q = R p + t and (unless null) d(pixel)/dq of the pinhole, rows u and v, each times `scale`;
// false behind the camera (as Pinhole::Project).
inline bool ProjectAnalytic(const RotationCache& cache, const double* translation,
                            const Eigen::Vector3d& p, const Pinhole& camera, double scale,
                            Eigen::Vector2d* uv, Eigen::Matrix<double, 2, 3>* duv_dq) {
  const Eigen::Vector3d q =
      cache.rotation() * p + Eigen::Vector3d(translation[0], translation[1], translation[2]);
  if (!(q.z() > 1e-6)) return false;
  const double inverse_z = 1.0 / q.z();
  *uv = Eigen::Vector2d(camera.fx * q.x() * inverse_z + camera.cx,
                        camera.fy * q.y() * inverse_z + camera.cy);
  if (duv_dq != nullptr) {
    *duv_dq << camera.fx * inverse_z, 0.0, -camera.fx * q.x() * inverse_z * inverse_z, 0.0,
        camera.fy * inverse_z, -camera.fy * q.y() * inverse_z * inverse_z;
    *duv_dq *= scale;
  }
  return true;
}

// Writes d/dq (rows x 3) chained to the row-major jacobians of (a, t), either may be null.
template <int Rows>
void WriteJacobians(const RotationCache& cache, const Eigen::Vector3d& p,
                    const Eigen::Matrix<double, Rows, 3>& d_dq, double** jacobians) {
  if (jacobians == nullptr) return;
  using Jacobian = Eigen::Map<Eigen::Matrix<double, Rows, 3, Eigen::RowMajor>>;
  if (jacobians[0] != nullptr) {
    Jacobian da(jacobians[0]);
    da = d_dq * cache.PointJacobian(p);
  }
  if (jacobians[1] != nullptr) {
    Jacobian dt(jacobians[1]);
    dt = d_dq;
  }
}

}  // namespace internal

// UvResidual with analytic jacobians.
class UvCost final : public ceres::SizedCostFunction<2, 3, 3> {
 public:
  UvCost(RotationCache* cache, const Eigen::Vector3d& p, const Eigen::Vector2d& x,
         const datasets::CameraIntrinsics& camera, double sigma_px)
      : cache_(cache), p_(p), x_(x), camera_(camera), inverse_sigma_(1.0 / sigma_px) {}
  // Another correspondence, the rest kept (a pool's cost reused).
  void Reset(const Eigen::Vector3d& p, const Eigen::Vector2d& x) {
    p_ = p;
    x_ = x;
  }
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    cache_->Update(parameters[0]);
    Eigen::Vector2d uv;
    Eigen::Matrix<double, 2, 3> duv_dq;
    if (!internal::ProjectAnalytic(*cache_, parameters[1], p_, camera_, inverse_sigma_, &uv,
                                   jacobians != nullptr ? &duv_dq : nullptr))
      return false;
    residuals[0] = (uv.x() - x_.x()) * inverse_sigma_;
    residuals[1] = (uv.y() - x_.y()) * inverse_sigma_;
    if (jacobians != nullptr) internal::WriteJacobians<2>(*cache_, p_, duv_dq, jacobians);
    return true;
  }

 private:
  RotationCache* cache_;
  Eigen::Vector3d p_;
  Eigen::Vector2d x_;
  Pinhole camera_;
  double inverse_sigma_;
};

// NormalResidual with analytic jacobians.
class NormalCost final : public ceres::SizedCostFunction<3, 3, 3> {
 public:
  NormalCost(RotationCache* cache, const Eigen::Vector3d& n_obj, const Eigen::Vector3d& n_observed,
             double sigma)
      : cache_(cache), n_(n_obj), observed_(n_observed), inverse_sigma_(1.0 / sigma) {}
  void Reset(const Eigen::Vector3d& n_obj, const Eigen::Vector3d& n_observed) {
    n_ = n_obj;
    observed_ = n_observed;
  }
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    cache_->Update(parameters[0]);
    const Eigen::Vector3d r = (cache_->rotation() * n_ - observed_) * inverse_sigma_;
    for (int i = 0; i < 3; ++i) residuals[i] = r[i];
    if (jacobians != nullptr) {
      using Jacobian = Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>;
      if (jacobians[0] != nullptr) {
        Jacobian da(jacobians[0]);
        da = cache_->PointJacobian(n_) * inverse_sigma_;
      }
      if (jacobians[1] != nullptr) {
        Jacobian dt(jacobians[1]);
        dt.setZero();
      }
    }
    return true;
  }

 private:
  RotationCache* cache_;
  Eigen::Vector3d n_, observed_;
  double inverse_sigma_;
};

// SilhouetteResidual with analytic jacobians.
class SilhouetteCost final : public ceres::SizedCostFunction<1, 3, 3> {
 public:
  SilhouetteCost(RotationCache* cache, const Eigen::Vector3d& p,
                 const DistanceInterpolator* distance, const datasets::CameraIntrinsics& camera,
                 double sigma_px)
      : cache_(cache),
        p_(p),
        distance_(distance),
        camera_(camera),
        inverse_sigma_(1.0 / sigma_px) {}
  void Reset(const Eigen::Vector3d& p) { p_ = p; }
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    cache_->Update(parameters[0]);
    Eigen::Vector2d uv;
    Eigen::Matrix<double, 2, 3> duv_dq;
    if (!internal::ProjectAnalytic(*cache_, parameters[1], p_, camera_, 1.0, &uv,
                                   jacobians != nullptr ? &duv_dq : nullptr))
      return false;
    double d = 0.0, dd_dv = 0.0, dd_du = 0.0;
    distance_->Evaluate(uv.y(), uv.x(), &d, &dd_dv, &dd_du);
    residuals[0] = d * inverse_sigma_;
    if (jacobians != nullptr) {
      const Eigen::Matrix<double, 1, 3> d_dq =
          (dd_du * duv_dq.row(0) + dd_dv * duv_dq.row(1)) * inverse_sigma_;
      internal::WriteJacobians<1>(*cache_, p_, d_dq, jacobians);
    }
    return true;
  }

 private:
  RotationCache* cache_;
  Eigen::Vector3d p_;
  const DistanceInterpolator* distance_;
  Pinhole camera_;
  double inverse_sigma_;
};

// PlaneContactResidual with analytic jacobians: d softmin / d d_k is the softmax weight of k,
// d d_k / d(a, t) = n_pl^T (dR/da p_k, I).
class PlaneContactCost final : public ceres::CostFunction {
 public:
  PlaneContactCost(RotationCache* cache, std::vector<Eigen::Vector3d> base, const Plane3d& plane,
                   double sigma_m, double tau_m, double margin_m, double scale)
      : cache_(cache),
        base_(std::move(base)),
        plane_(plane),
        factor_(scale / sigma_m),
        tau_(tau_m),
        margin_(margin_m) {
    set_num_residuals(1 + static_cast<int>(base_.size()));
    mutable_parameter_block_sizes()->assign({3, 3});
  }
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    cache_->Update(parameters[0]);
    const Eigen::Vector3d t(parameters[1][0], parameters[1][1], parameters[1][2]);
    const Eigen::Vector3d& n = plane_.normal;
    const std::size_t m = base_.size();
    d_.resize(m);
    double lowest = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < m; ++k) {
      d_[k] = n.dot(cache_->rotation() * base_[k] + t) + plane_.offset;
      lowest = std::min(lowest, d_[k]);
    }
    double sum = 0.0;
    weights_.resize(m);
    for (std::size_t k = 0; k < m; ++k) {
      weights_[k] = std::exp(-(d_[k] - lowest) / tau_);
      sum += weights_[k];
    }
    residuals[0] = (lowest - tau_ * std::log(sum)) * factor_;
    for (std::size_t k = 0; k < m; ++k) {
      const double below = -d_[k] - margin_;
      residuals[1 + k] = below > 0.0 ? below * factor_ : 0.0;
    }
    if (jacobians == nullptr) return true;
    // n^T dR/da_j, one row per j: d d_k / d a_j = (n^T dR/da_j) p_k.
    Eigen::Matrix3d n_dr;
    for (int j = 0; j < 3; ++j) n_dr.row(j) = n.transpose() * cache_->derivative(j);
    const int rows = num_residuals();
    if (jacobians[0] != nullptr) std::fill(jacobians[0], jacobians[0] + 3 * rows, 0.0);
    if (jacobians[1] != nullptr) std::fill(jacobians[1], jacobians[1] + 3 * rows, 0.0);
    for (std::size_t k = 0; k < m; ++k) {
      const Eigen::Vector3d dd_da = n_dr * base_[k];
      const double w = weights_[k] / sum * factor_;
      const bool below = -d_[k] - margin_ > 0.0;
      for (int j = 0; j < 3; ++j) {
        if (jacobians[0] != nullptr) {
          jacobians[0][j] += w * dd_da[j];
          if (below) jacobians[0][3 * (1 + k) + j] = -factor_ * dd_da[j];
        }
        if (jacobians[1] != nullptr) {
          jacobians[1][j] += w * n[j];
          if (below) jacobians[1][3 * (1 + k) + j] = -factor_ * n[j];
        }
      }
    }
    return true;
  }

 private:
  RotationCache* cache_;
  std::vector<Eigen::Vector3d> base_;
  Plane3d plane_;
  double factor_, tau_, margin_;
  mutable std::vector<double> d_, weights_;  // scratch (one problem, one thread)
};

}  // namespace glassbench::engine::xu2020
