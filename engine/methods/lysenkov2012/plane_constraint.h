#pragma once
// The support-plane constraint of Lysenkov et al. (papers/000 section V-D, eq. 6-8): a pose that
// explains the silhouette but floats above the table or lies tilted is moved onto the table by the
// smallest change of its projection (a quadratic programme with linear equality constraints), then
// snapped onto the plane exactly.
//
// The 6-DOF pose increment shared with refinement.h. A pose increment x = (omega, delta_t) (omega:
// angle-axis, radians, camera frame; delta_t: metres, camera frame) acts on cam_from_obj as a
// rotation about the object's base point c = cam_from_obj * base_in_obj followed by a translation:
//   p_in_cam' = Exp(omega) (p_in_cam - c) + c + delta_t,
// that is  R' = Exp(omega) R,  t' = Exp(omega) (t - c) + c + delta_t.
// The pivot is the base point so that the base-point constraint is exactly linear (n . delta_t) and
// the in-plane motions of RefinePoseOnPlane (rotation about the plane normal through the base
// point, translation in the plane) keep a pose on the plane exactly.
//
// Frames: poses are cam_from_obj; planes, omega and delta_t are in the camera frame; up and base
// points in the object frame.

#include <Eigen/Core>

#include "glassbench/datasets/rigid.h"
#include "glassbench/engine/plane.h"

namespace glassbench::engine {

using PoseIncrement = Eigen::Matrix<double, 6, 1>;  // (omega [rad], delta_t [m]), camera frame

// Applies the increment x (parametrisation above) to cam_from_obj, pivoting at base_in_obj. Exact
// (Rodrigues' formula), for any size of omega. ApplyPoseIncrement(T, b, 0) == T.
datasets::Rigid3d ApplyPoseIncrement(const datasets::Rigid3d& cam_from_obj,
                                     const Eigen::Vector3d& base_in_obj, const PoseIncrement& x);

// Eq. 7 and 8: argmin_x x^T Q x subject to E x = d, from the KKT system
//   [Q E^T; E 0] [x; lambda] = [0; d].
// Q (n x n) symmetric positive semidefinite, E (m x n, m <= n), d (m). Before factorising, Q is
// scaled to unit max-abs entry and every row of E (with its entry of d) to unit norm (neither
// changes the minimiser), and `relative_tikhonov` * trace(Q) / n is added to Q's diagonal (0: the
// plain eq. 8; a small value, e.g. 1e-6, picks among near-equivalent minimisers the shortest
// step, which keeps a step along a direction the residuals barely see, like the rotation of a
// symmetric object about its axis, from growing large). The system is solved by a complete
// orthogonal decomposition, so a singular KKT matrix is no failure: when Q is only semidefinite and
// its null space meets E's, the minimisers form an affine set and the solution is the one of least
// norm of (x, lambda); when the constraints are inconsistent (E rank-deficient and d outside its
// range) E x = d holds only in the least-squares sense. Throws glassbench::Error on mismatched
// sizes.
Eigen::VectorXd SolveEqualityConstrainedQp(const Eigen::MatrixXd& Q, const Eigen::MatrixXd& E,
                                           const Eigen::VectorXd& d,
                                           double relative_tikhonov = 0.0);

// The constraints "the object stands on the plane" linearised at cam_from_obj in the increment x of
// ApplyPoseIncrement (pivot base_in_obj): E (3 x 6) and d (3) with E x = d to first order.
// Rows 0-1: the up axis u = R up_in_obj becomes parallel to plane.normal: e_k . (u + omega x u) = 0
// for an orthonormal pair e_0, e_1 perpendicular to the normal, i.e. (u x e_k) . omega = -e_k . u.
// Row 2: the base point lies on the plane: n . delta_t = -(n . c + offset) (exact, since the pivot
// is the base point). Rows 0-1 vanish when u is perpendicular to the normal (an object lying on its
// side cannot be stood up by a first-order step; the QP then solves them in the least-squares
// sense and AlignToPlane does the rest). Parallel and antiparallel up axes both satisfy rows 0-1;
// AlignToPlane rights an upside-down object. up_in_obj need not be unit; the normal must be.
void PlaneConstraintsLinearised(const datasets::Rigid3d& cam_from_obj,
                                const Eigen::Vector3d& up_in_obj,
                                const Eigen::Vector3d& base_in_obj, const Plane3d& plane,
                                Eigen::MatrixXd* E, Eigen::VectorXd* d);

// Closed form: rotates cam_from_obj about its base point by the smallest rotation that takes the up
// axis (camera frame) onto plane.normal, then translates along the normal so that the base point
// lies on the plane. An upside-down object (up more than 90 degrees from the normal) is turned
// upright the same way, by the smallest rotation onto +normal (angle > 90 degrees); when up is
// exactly opposite to the normal, the rotation is by 180 degrees about the axis normal x (1, 0, 0)
// (or normal x (0, 1, 0) when that is degenerate). An already aligned pose is returned unchanged
// up to rounding. Postconditions: R up_in_obj / |up_in_obj| == normal and
// plane.SignedDistance(T base_in_obj) == 0 to rounding.
datasets::Rigid3d AlignToPlane(const datasets::Rigid3d& cam_from_obj,
                               const Eigen::Vector3d& up_in_obj, const Eigen::Vector3d& base_in_obj,
                               const Plane3d& plane);

}  // namespace glassbench::engine
