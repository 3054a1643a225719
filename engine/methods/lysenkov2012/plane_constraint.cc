#include "methods/lysenkov2012/plane_constraint.h"

#include <cmath>
#include <sstream>

#include <Eigen/Geometry>
#include <Eigen/QR>

#include "glassbench/datasets/error.h"

namespace glassbench::engine {
namespace {

Eigen::Matrix3d ExpRotation(const Eigen::Vector3d& omega) {
  const double angle = omega.norm();
  if (angle == 0.0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, omega / angle).toRotationMatrix();
}

// An orthonormal pair perpendicular to the unit n, chosen deterministically from the coordinate
// axis least aligned with n (so it is never degenerate).
void PerpendicularPair(const Eigen::Vector3d& n, Eigen::Vector3d* e0, Eigen::Vector3d* e1) {
  Eigen::Index axis = 0;
  n.cwiseAbs().minCoeff(&axis);
  const Eigen::Vector3d a = Eigen::Vector3d::Unit(axis);
  *e0 = (a - a.dot(n) * n).normalized();
  *e1 = n.cross(*e0);
}

}  // namespace

datasets::Rigid3d ApplyPoseIncrement(const datasets::Rigid3d& cam_from_obj,
                                     const Eigen::Vector3d& base_in_obj, const PoseIncrement& x) {
  const Eigen::Matrix3d dr = ExpRotation(x.head<3>());
  const Eigen::Vector3d c = cam_from_obj * base_in_obj;
  return {dr * cam_from_obj.rotation, dr * (cam_from_obj.translation - c) + c + x.tail<3>()};
}

Eigen::VectorXd SolveEqualityConstrainedQp(const Eigen::MatrixXd& Q, const Eigen::MatrixXd& E,
                                           const Eigen::VectorXd& d, double relative_tikhonov) {
  const Eigen::Index n = Q.rows(), m = E.rows();
  if (Q.cols() != n || E.cols() != n || d.size() != m || n == 0) {
    std::ostringstream got;
    got << "Q " << Q.rows() << "x" << Q.cols() << ", E " << E.rows() << "x" << E.cols() << ", d "
        << d.size();
    throw Error("SolveEqualityConstrainedQp",
                "Q must be n x n (n >= 1), E m x n and d of size m (got " + got.str() + ")");
  }
  if (!(std::isfinite(relative_tikhonov) && relative_tikhonov >= 0.0)) {
    std::ostringstream got;
    got << relative_tikhonov;
    throw Error("SolveEqualityConstrainedQp",
                "relative_tikhonov must be >= 0 (got " + got.str() + ")");
  }
  // Equilibrate: Q's scale (px^2 per unit step) and E's (unit vectors) differ by many orders of
  // magnitude, which would make the rank decision of the factorisation meaningless.
  Eigen::MatrixXd q = 0.5 * (Q + Q.transpose());
  const double q_scale = q.cwiseAbs().maxCoeff();
  if (q_scale > 0.0) q /= q_scale;
  if (relative_tikhonov > 0.0) {
    const double trace = q.trace();
    q.diagonal().array() +=
        relative_tikhonov * (trace > 0.0 ? trace / static_cast<double>(n) : 1.0);
  }
  Eigen::MatrixXd e = E;
  Eigen::VectorXd rhs_d = d;
  for (Eigen::Index r = 0; r < m; ++r) {
    const double norm = e.row(r).norm();
    if (norm > 0.0) {
      e.row(r) /= norm;
      rhs_d(r) /= norm;
    }
  }
  Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(n + m, n + m);
  kkt.topLeftCorner(n, n) = q;
  kkt.topRightCorner(n, m) = e.transpose();
  kkt.bottomLeftCorner(m, n) = e;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n + m);
  rhs.tail(m) = rhs_d;
  // Complete orthogonal decomposition: the minimum-norm solution when the KKT matrix is singular.
  const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(kkt);
  return cod.solve(rhs).head(n);
}

void PlaneConstraintsLinearised(const datasets::Rigid3d& cam_from_obj,
                                const Eigen::Vector3d& up_in_obj,
                                const Eigen::Vector3d& base_in_obj, const Plane3d& plane,
                                Eigen::MatrixXd* E, Eigen::VectorXd* d) {
  GB_CHECK(E != nullptr && d != nullptr);
  GB_CHECK_MSG(up_in_obj.norm() > 0.0, "up_in_obj must not be zero");
  const Eigen::Vector3d& n = plane.normal;
  const Eigen::Vector3d u = cam_from_obj.rotation * up_in_obj.normalized();
  const Eigen::Vector3d c = cam_from_obj * base_in_obj;
  Eigen::Vector3d e[2];
  PerpendicularPair(n, &e[0], &e[1]);
  E->setZero(3, 6);
  d->setZero(3);
  for (int k = 0; k < 2; ++k) {
    // e_k . (u + omega x u) = 0  <=>  (u x e_k) . omega = -e_k . u
    E->block<1, 3>(k, 0) = u.cross(e[k]).transpose();
    (*d)(k) = -e[k].dot(u);
  }
  // The pivot is the base point, so only delta_t moves it: n . (c + delta_t) + offset = 0.
  E->block<1, 3>(2, 3) = n.transpose();
  (*d)(2) = -plane.SignedDistance(c);
}

datasets::Rigid3d AlignToPlane(const datasets::Rigid3d& cam_from_obj,
                               const Eigen::Vector3d& up_in_obj, const Eigen::Vector3d& base_in_obj,
                               const Plane3d& plane) {
  GB_CHECK_MSG(up_in_obj.norm() > 0.0, "up_in_obj must not be zero");
  const Eigen::Vector3d& n = plane.normal;
  const Eigen::Vector3d u = cam_from_obj.rotation * up_in_obj.normalized();
  const Eigen::Vector3d axis = u.cross(n);
  const double sin_angle = axis.norm(), cos_angle = u.dot(n);
  Eigen::Matrix3d align = Eigen::Matrix3d::Identity();
  if (sin_angle > 1e-15) {
    align =
        Eigen::AngleAxisd(std::atan2(sin_angle, cos_angle), axis / sin_angle).toRotationMatrix();
  } else if (cos_angle < 0.0) {
    // Exactly upside down: every axis perpendicular to n is a smallest rotation; pick one fixed.
    Eigen::Vector3d flip_axis = n.cross(Eigen::Vector3d::UnitX());
    if (flip_axis.norm() < 1e-6) flip_axis = n.cross(Eigen::Vector3d::UnitY());
    align = Eigen::AngleAxisd(M_PI, flip_axis.normalized()).toRotationMatrix();
  }
  const Eigen::Vector3d c = cam_from_obj * base_in_obj;
  datasets::Rigid3d out(align * cam_from_obj.rotation, align * (cam_from_obj.translation - c) + c);
  // The base point did not move under the rotation; slide it along the normal onto the plane.
  out.translation -= plane.SignedDistance(c) * n;
  return out;
}

}  // namespace glassbench::engine
