#pragma once
// Distance from a point to a convex hull (internal to geometry): the hull's face planes bound it
// below, the faces the point sees give it exactly.

#include <Eigen/Core>
#include <vector>

#include "irk/geometry/shapes.hpp"

namespace irk::geometry::detail {

/// Not for concurrent queries on one object (it keeps a scratch vector, to allocate nothing).
class HullDistance {
 public:
  explicit HullDistance(const ConvexHull& hull);
  /// Signed distance from p to the hull's surface (negative inside) and the nearest point of the
  /// surface. Outside, faces whose plane lies farther than `upper` are not measured: the answer is
  /// exact when it is below `upper`, and some value ≥ `upper` otherwise.
  double distance(const Eigen::Vector3d& p, double upper, Eigen::Vector3d& nearest) const;
  const ConvexHull& hull() const { return hull_; }
  /// A lower bound of distance(p) in a few operations: the distance to the hull's bounding box.
  double boxLowerBound(const Eigen::Vector3d& p) const {
    return (p - p.cwiseMax(box_lo_).cwiseMin(box_hi_)).norm();
  }

 private:
  ConvexHull hull_;
  Eigen::Matrix<double, Eigen::Dynamic, 3> normals_;  // outward unit normal per triangle (a row each)
  Eigen::VectorXd offsets_;                           // nᵀ x = offset on the triangle's plane
  mutable Eigen::VectorXd heights_;                   // scratch: every plane's value at the query point
  Eigen::Vector3d box_lo_, box_hi_;       // the vertices' bounding box
};

}  // namespace irk::geometry::detail
