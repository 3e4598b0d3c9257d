#pragma once
// Distance from a point to a convex hull (internal to geometry): the hull's face planes bound it
// below, the faces the point sees give it exactly.

#include <Eigen/Core>
#include <vector>

#include "irk/geometry/shapes.hpp"

namespace irk::geometry::detail {

class HullDistance {
 public:
  explicit HullDistance(const ConvexHull& hull);
  /// Signed distance from p to the hull's surface (negative inside) and the nearest point of the
  /// surface. Outside, faces whose plane lies farther than `upper` are not measured: the answer is
  /// exact when it is below `upper`, and some value ≥ `upper` otherwise.
  double distance(const Eigen::Vector3d& p, double upper, Eigen::Vector3d& nearest) const;
  const ConvexHull& hull() const { return hull_; }

 private:
  ConvexHull hull_;
  std::vector<Eigen::Vector3d> normals_;  // outward unit normal per triangle
  std::vector<double> offsets_;           // nᵀ x = offset on the triangle's plane
};

}  // namespace irk::geometry::detail
