#pragma once
// nanoflann k-d trees over Eigen points that the caller keeps alive (the tree holds a pointer to
// them): the nearest-neighbour index shared by the pose errors (reports), the symmetry test and the
// 2D ICP (engine). Include only from .cc files of modules that link nanoflann.

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <nanoflann.hpp>

namespace glassbench::datasets {

// nanoflann's dataset adaptor over a std::vector of Dim-dimensional points.
template <int Dim>
struct PointsAdaptor {
  const std::vector<Eigen::Matrix<double, Dim, 1>>* points = nullptr;
  std::size_t kdtree_get_point_count() const { return points->size(); }
  double kdtree_get_pt(std::size_t i, std::size_t dim) const { return (*points)[i][dim]; }
  template <class BBox>
  bool kdtree_get_bbox(BBox&) const {
    return false;
  }
};

// Exact Euclidean (squared L2) k-d tree over PointsAdaptor<Dim>.
template <int Dim>
using KdTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointsAdaptor<Dim>>,
                                        PointsAdaptor<Dim>, Dim, std::uint32_t>;

}  // namespace glassbench::datasets
