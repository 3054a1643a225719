// The support-plane constraint of papers/000 section V-D (eq. 6-8): the equality-constrained QP,
// the linearised constraints and the closed-form alignment onto the plane.
#include "methods/lysenkov2012/plane_constraint.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <Eigen/Geometry>
#include <Eigen/QR>
#include <Eigen/SVD>

#include "glassbench/datasets/error.h"
#include "test_support.h"

namespace glassbench::engine {
namespace {

using datasets::Rigid3d;

Eigen::MatrixXd RandomMatrix(std::mt19937_64* rng, int rows, int cols) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::MatrixXd m(rows, cols);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) m(r, c) = g(*rng);
  return m;
}

Eigen::Vector3d RandomUnit(std::mt19937_64* rng) {
  return RandomMatrix(rng, 3, 1).col(0).normalized();
}

Rigid3d RandomPose(std::mt19937_64* rng) {
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), u(-0.2, 0.2);
  return {datasets::AxisAngle(RandomUnit(rng), angle(*rng)),
          Eigen::Vector3d(u(*rng), u(*rng), 0.8 + u(*rng))};
}

// A table seen from above: the normal points towards the camera, offset > 0.
Plane3d RandomPlane(std::mt19937_64* rng) {
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  Plane3d plane;
  plane.normal = Eigen::Vector3d(u(*rng), -1.0, -0.6 + u(*rng)).normalized();
  plane.offset = 0.5 + u(*rng);
  return plane;
}

double Objective(const Eigen::MatrixXd& Q, const Eigen::VectorXd& x) { return x.dot(Q * x); }

// The closed-form solution by the null-space method: x = x_p + N z with E x_p = d (least norm),
// N an orthonormal basis of null(E), z minimising (x_p + N z)^T Q (x_p + N z).
Eigen::VectorXd NullSpaceSolution(const Eigen::MatrixXd& Q, const Eigen::MatrixXd& E,
                                  const Eigen::VectorXd& d, Eigen::MatrixXd* null_basis) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(E, Eigen::ComputeFullV);
  const Eigen::Index rank = svd.rank();
  const Eigen::MatrixXd N = svd.matrixV().rightCols(E.cols() - rank);
  const Eigen::VectorXd xp = E.completeOrthogonalDecomposition().solve(d);
  const Eigen::MatrixXd H = N.transpose() * Q * N;
  const Eigen::VectorXd z = H.completeOrthogonalDecomposition().solve(-N.transpose() * Q * xp);
  if (null_basis != nullptr) *null_basis = N;
  return xp + N * z;
}

TEST(SolveEqualityConstrainedQp, SatisfiesTheConstraintsAndMinimises) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::MatrixXd J = RandomMatrix(&rng, 40, 6);
    const Eigen::MatrixXd Q = J.transpose() * J;
    const Eigen::MatrixXd E = RandomMatrix(&rng, 3, 6);
    const Eigen::VectorXd d = RandomMatrix(&rng, 3, 1).col(0);
    const Eigen::VectorXd x = SolveEqualityConstrainedQp(Q, E, d);
    EXPECT_LT((E * x - d).norm(), 1e-9);

    Eigen::MatrixXd N;
    const Eigen::VectorXd expected = NullSpaceSolution(Q, E, d, &N);
    EXPECT_LT((x - expected).norm(), 1e-9 * (1.0 + expected.norm()));

    const double f = Objective(Q, x);
    std::normal_distribution<double> g(0.0, 1.0);
    for (int k = 0; k < 50; ++k) {
      Eigen::VectorXd z(N.cols());
      for (Eigen::Index i = 0; i < z.size(); ++i) z(i) = g(rng) * std::pow(10.0, -(k % 6));
      const Eigen::VectorXd feasible = x + N * z;
      EXPECT_LT((E * feasible - d).norm(), 1e-9);
      EXPECT_GE(Objective(Q, feasible), f - 1e-9 * f);
    }
  }
}

// Q only semidefinite, its null space meeting E's (the rotation of a symmetric object about its
// axis): the KKT matrix is singular, yet the solution is feasible, finite and optimal.
TEST(SolveEqualityConstrainedQp, SingularKktMatrixGivesAFeasibleMinimiser) {
  std::mt19937_64 rng(11);
  Eigen::MatrixXd J = RandomMatrix(&rng, 30, 6);
  J.col(2).setZero();  // the residuals do not see x_2
  const Eigen::MatrixXd Q = J.transpose() * J;
  Eigen::MatrixXd E = RandomMatrix(&rng, 3, 6);
  E.col(2).setZero();  // nor do the constraints
  const Eigen::VectorXd d = RandomMatrix(&rng, 3, 1).col(0);
  for (double tikhonov : {0.0, 1e-6}) {
    const Eigen::VectorXd x = SolveEqualityConstrainedQp(Q, E, d, tikhonov);
    ASSERT_TRUE(x.allFinite());
    EXPECT_LT((E * x - d).norm(), 1e-9);
    EXPECT_NEAR(x(2), 0.0, 1e-9);  // the least-norm (or damped) choice of the free direction
    const Eigen::VectorXd expected = NullSpaceSolution(Q, E, d, nullptr);
    EXPECT_NEAR(Objective(Q, x), Objective(Q, expected), 1e-6 * (1.0 + Objective(Q, expected)));
  }
}

TEST(SolveEqualityConstrainedQp, ZeroRightHandSideGivesZeroStep) {
  std::mt19937_64 rng(3);
  const Eigen::MatrixXd J = RandomMatrix(&rng, 20, 6);
  const Eigen::VectorXd x = SolveEqualityConstrainedQp(J.transpose() * J, RandomMatrix(&rng, 3, 6),
                                                       Eigen::VectorXd::Zero(3));
  EXPECT_LT(x.norm(), 1e-12);
}

TEST(SolveEqualityConstrainedQp, RejectsMismatchedSizes) {
  GB_EXPECT_ERROR(SolveEqualityConstrainedQp(Eigen::MatrixXd::Identity(6, 6),
                                             Eigen::MatrixXd::Zero(3, 5), Eigen::VectorXd::Zero(3)),
                  "SolveEqualityConstrainedQp", "E 3x5");
  GB_EXPECT_ERROR(SolveEqualityConstrainedQp(Eigen::MatrixXd::Identity(6, 6),
                                             Eigen::MatrixXd::Zero(3, 6), Eigen::VectorXd::Zero(2)),
                  "d 2");
  GB_EXPECT_ERROR(
      SolveEqualityConstrainedQp(Eigen::MatrixXd::Identity(6, 6), Eigen::MatrixXd::Zero(3, 6),
                                 Eigen::VectorXd::Zero(3), -1.0),
      "relative_tikhonov", "-1");
}

TEST(ApplyPoseIncrement, ZeroIsIdentityAndTheBasePointMovesByDeltaT) {
  std::mt19937_64 rng(5);
  const Rigid3d pose = RandomPose(&rng);
  const Eigen::Vector3d base(0.01, -0.02, 0.005);
  const Rigid3d same = ApplyPoseIncrement(pose, base, PoseIncrement::Zero());
  EXPECT_EQ(testing::RotationDistance(same, pose), 0.0);
  EXPECT_EQ(testing::TranslationDistance(same, pose), 0.0);

  PoseIncrement x;
  x << 0.3, -0.2, 0.1, 0.01, 0.02, -0.03;
  const Rigid3d moved = ApplyPoseIncrement(pose, base, x);
  EXPECT_TRUE(datasets::IsRotation(moved.rotation, 1e-12));
  EXPECT_LT((moved * base - (pose * base + x.tail<3>())).norm(), 1e-15);
  EXPECT_LT((moved.rotation -
             datasets::AxisAngle(x.head<3>().normalized(), x.head<3>().norm()) * pose.rotation)
                .cwiseAbs()
                .maxCoeff(),
            1e-15);
}

// The constraint functions g(x) = (e_0 . u(x), e_1 . u(x), signed distance of the base point): E is
// their Jacobian at x = 0 and d = -g(0), so g(x) = -d + E x + O(|x|^2).
TEST(PlaneConstraintsLinearised, AgreesWithTheConstraintsToFirstOrder) {
  std::mt19937_64 rng(13);
  for (int trial = 0; trial < 20; ++trial) {
    const Rigid3d pose = RandomPose(&rng);
    const Plane3d plane = RandomPlane(&rng);
    const Eigen::Vector3d up = 2.0 * RandomUnit(&rng);  // not unit on purpose
    const Eigen::Vector3d base = 0.05 * RandomUnit(&rng);
    Eigen::MatrixXd E;
    Eigen::VectorXd d;
    PlaneConstraintsLinearised(pose, up, base, plane, &E, &d);
    ASSERT_EQ(E.rows(), 3);
    ASSERT_EQ(E.cols(), 6);

    // The e_k of the function are not exposed; recover them as the unit rows' directions: any
    // orthonormal pair perpendicular to n gives the same constraint set, so test the set instead:
    // the parallel component of u, and the base point distance.
    auto g = [&](const PoseIncrement& x, Eigen::Vector3d* u_perp) {
      const Rigid3d moved = ApplyPoseIncrement(pose, base, x);
      const Eigen::Vector3d u = moved.rotation * up.normalized();
      *u_perp = u - u.dot(plane.normal) * plane.normal;
      return plane.SignedDistance(moved * base);
    };
    Eigen::Vector3d u0_perp;
    const double dist0 = g(PoseIncrement::Zero(), &u0_perp);
    EXPECT_NEAR(d(2), -dist0, 1e-15);
    EXPECT_NEAR(std::hypot(d(0), d(1)), u0_perp.norm(), 1e-12);

    std::normal_distribution<double> gauss(0.0, 1.0);
    for (double h : {1e-2, 1e-3, 1e-4}) {
      PoseIncrement x;
      for (int i = 0; i < 6; ++i) x(i) = gauss(rng);
      x *= h / x.norm();
      Eigen::Vector3d u_perp;
      const double dist = g(x, &u_perp);
      // The base point constraint is exactly linear (the pivot is the base point).
      EXPECT_NEAR(dist, -d(2) + E.row(2).dot(x), 1e-15);
      // The up rows: |e_k . u(x) - (-d_k + E_k x)| = O(h^2), as the component of u along the plane.
      const Eigen::Vector2d linear = -d.head<2>() + E.topRows<2>() * x;
      EXPECT_NEAR(u_perp.norm(), linear.norm(), 2.0 * h * h) << "h = " << h;
    }
  }
}

// Solving E x = d and applying x leaves a constraint violation of second order: the Newton
// property.
TEST(PlaneConstraintsLinearised, OneStepReducesTheViolationQuadratically) {
  std::mt19937_64 rng(17);
  const Plane3d plane = RandomPlane(&rng);
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ(), base = Eigen::Vector3d::Zero();
  Rigid3d on_plane = AlignToPlane(RandomPose(&rng), up, base, plane);
  for (double eps : {1e-1, 1e-2, 1e-3}) {
    PoseIncrement tilt;
    tilt << eps, -0.5 * eps, 0.2 * eps, 0.0, 0.0, eps;
    const Rigid3d start = ApplyPoseIncrement(on_plane, base, tilt);
    Eigen::MatrixXd E;
    Eigen::VectorXd d;
    PlaneConstraintsLinearised(start, up, base, plane, &E, &d);
    const Eigen::VectorXd x = SolveEqualityConstrainedQp(Eigen::MatrixXd::Identity(6, 6), E, d);
    const Rigid3d after = ApplyPoseIncrement(start, base, x);
    const double angle = std::acos(std::clamp((after.rotation * up).dot(plane.normal), -1.0, 1.0));
    EXPECT_LT(angle, 2.0 * eps * eps) << "eps = " << eps;
    EXPECT_LT(std::abs(plane.SignedDistance(after * base)), 1e-15);
  }
}

TEST(AlignToPlane, PutsTheUpAxisAlongTheNormalAndTheBaseOnThePlane) {
  std::mt19937_64 rng(19);
  for (int trial = 0; trial < 50; ++trial) {
    const Rigid3d pose = RandomPose(&rng);
    const Plane3d plane = RandomPlane(&rng);
    const Eigen::Vector3d up = RandomUnit(&rng);
    const Eigen::Vector3d base = 0.05 * RandomUnit(&rng);
    const Rigid3d aligned = AlignToPlane(pose, up, base, plane);
    EXPECT_TRUE(datasets::IsRotation(aligned.rotation, 1e-12));
    EXPECT_LT(((aligned.rotation * up) - plane.normal).norm(), 1e-12);
    EXPECT_LT(std::abs(plane.SignedDistance(aligned * base)), 1e-12);
    // The base point moved along the normal only: onto its orthogonal projection.
    EXPECT_LT((aligned * base - plane.Project(pose * base)).norm(), 1e-12);
    // The smallest rotation: its angle is the angle between the up axis and the normal, and its
    // axis is perpendicular to both (upside-down starts included).
    const Eigen::Vector3d u = pose.rotation * up;
    const double expected_angle = std::acos(std::clamp(u.dot(plane.normal), -1.0, 1.0));
    const Eigen::AngleAxisd applied(aligned.rotation * pose.rotation.transpose());
    EXPECT_NEAR(applied.angle(), expected_angle, 1e-9);
    EXPECT_NEAR(applied.axis().dot(plane.normal), 0.0, 1e-9);
    EXPECT_NEAR(applied.axis().dot(u), 0.0, 1e-9);
  }
}

TEST(AlignToPlane, AnAlignedPoseIsUnchanged) {
  std::mt19937_64 rng(23);
  for (int trial = 0; trial < 10; ++trial) {
    const Plane3d plane = RandomPlane(&rng);
    const Eigen::Vector3d up = Eigen::Vector3d::UnitZ(), base = Eigen::Vector3d::Zero();
    const Rigid3d aligned = AlignToPlane(RandomPose(&rng), up, base, plane);
    const Rigid3d again = AlignToPlane(aligned, up, base, plane);
    EXPECT_LT(testing::RotationDistance(again, aligned), 1e-12);
    EXPECT_LT(testing::TranslationDistance(again, aligned), 1e-12);
  }
}

TEST(AlignToPlane, TurnsAnUpsideDownObjectUpright) {
  Plane3d plane;
  plane.normal = Eigen::Vector3d(0.0, -0.8, -0.6);
  plane.offset = 0.4;
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ(), base(0.0, 0.0, 0.0);
  // Exactly upside down: obj z along -normal.
  const Eigen::Vector3d x_axis = Eigen::Vector3d::UnitX();
  Eigen::Matrix3d r;
  r.col(0) = x_axis;
  r.col(2) = -plane.normal;
  r.col(1) = r.col(2).cross(r.col(0));
  const Rigid3d upside_down(r, Eigen::Vector3d(0.05, 0.1, 0.9));
  const Rigid3d upright = AlignToPlane(upside_down, up, base, plane);
  EXPECT_LT((upright.rotation * up - plane.normal).norm(), 1e-12);
  EXPECT_NEAR(Eigen::AngleAxisd(upright.rotation * r.transpose()).angle(), M_PI, 1e-12);
  EXPECT_LT(std::abs(plane.SignedDistance(upright * base)), 1e-12);
}

}  // namespace
}  // namespace glassbench::engine
