#pragma once
// Distance from a point to a convex hull (internal to geometry): the hull's face planes bound it
// below, the faces the point sees give it exactly.

#include <Eigen/Core>
#include <vector>

#include <Eigen/Geometry>

#include "irk/geometry/shapes.hpp"
#include "irk/model.hpp"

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
  /// Measure the box or cylinder (size as in CollisionElement, at X in the hull's frame) that the
  /// hull contains by its closed form instead: distance() is then the primitive's own, exact (the
  /// hull of a cylinder's polygons reaches past it), in a few operations. Another type: the hull's.
  void measurePrimitive(GeometryType type, const Eigen::Isometry3d& X, const Eigen::Vector3d& size);
  /// A lower bound of distance(p) in a few operations: the distance to the hull's bounding box.
  double boxLowerBound(const Eigen::Vector3d& p) const {
    return (p - p.cwiseMax(box_lo_).cwiseMin(box_hi_)).norm();
  }

 private:
  void dropFalsePlanes();  // the planes of faces that some vertex lies beyond (rounding error)
  ConvexHull hull_;
  Eigen::Matrix<double, Eigen::Dynamic, 3> normals_;  // outward unit normal per triangle (a row each)
  Eigen::VectorXd offsets_;                           // nᵀ x = offset on the triangle's plane
  mutable Eigen::VectorXd heights_;                   // scratch: every plane's value at the query point
  Eigen::Vector3d box_lo_, box_hi_;       // the vertices' bounding box
  GeometryType primitive_ = GeometryType::kMesh;  // kBox, kCylinder: measured by its closed form
  Eigen::Isometry3d X_primitive_ = Eigen::Isometry3d::Identity(), X_primitive_inv_ = Eigen::Isometry3d::Identity();
  Eigen::Vector3d half_ = Eigen::Vector3d::Zero();  // box: half sides; cylinder: (radius, half length, 0)
};

}  // namespace irk::geometry::detail
