#pragma once
// An oriented plane in the camera frame, the support plane (table) of papers/000 section V-D.

#include <Eigen/Core>

namespace glassbench::engine {

// The points p with normal.dot(p) + offset = 0. `normal` is unit and points to the side the camera
// is on (up, away from the table), so SignedDistance is positive above the table and the camera
// centre (the origin) has offset > 0.
struct Plane3d {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit, camera frame
  double offset = 0.0;                                // metres

  double SignedDistance(const Eigen::Vector3d& p_in_cam) const {
    return normal.dot(p_in_cam) + offset;
  }
  // The orthogonal projection of p onto the plane.
  Eigen::Vector3d Project(const Eigen::Vector3d& p_in_cam) const {
    return p_in_cam - SignedDistance(p_in_cam) * normal;
  }
};

}  // namespace glassbench::engine
