#pragma once
// A triangle mesh's surface binned on a grid (internal to geometry), for the distance of many points
// to it, and the largest distance of a convex hull's surface outside it: what the convex parts'
// fit (convex_parts.cpp) measures each part by.

#include <Eigen/Core>
#include <vector>

#include "irk/geometry/shapes.hpp"
#include "mesh_solid.hpp"

namespace irk::geometry::detail {

/// The triangles of a mesh by the grid cells near them. Not for concurrent queries on one object
/// (it keeps a scratch list of the triangles already measured). Keeps a reference to the mesh.
class TriangleGrid {
 public:
  /// `cell`: the grid's cell (m), at least the mesh's extent / 64.
  TriangleGrid(const Mesh& mesh, double cell);
  /// The distance from p to the mesh's surface when it is less than `limit`; otherwise some value
  /// ≥ `limit` (the triangles farther than it are not measured). It stops at the first triangle
  /// within `enough` (then the answer is that triangle's distance, ≥ the surface's, ≤ `enough`).
  /// `nearest`: where given, the point of the surface at the answer (unset when none is within `limit`).
  double distance(const Eigen::Vector3d& p, double limit, double enough = 0.0, Eigen::Vector3d* nearest = nullptr) const;

 private:
  const Mesh& mesh_;
  Eigen::Vector3d lo_;
  double cell_ = 0.0;
  Eigen::Vector3i n_;
  std::vector<std::vector<int>> cells_;
  mutable std::vector<int> stamp_;
  mutable int query_ = 0;
};

/// How far a hull's surface reaches outside a mesh: bounds of the largest distance to the mesh of
/// the surface's points outside it (inside: 0, told by `solid` when the mesh closes; an open mesh
/// counts every point's distance to its surface).
struct OutwardBound {
  double lower = 0.0;  ///< Reached at a point of the hull (`witness`).
  double upper = 0.0;  ///< No point of the hull lies farther outside.
  /// The point of the hull where `lower` was found, and the mesh's nearest point to it (both the
  /// hull's first vertex when lower is 0): the concavity a cut should divide.
  Eigen::Vector3d witness = Eigen::Vector3d::Zero(), nearest = Eigen::Vector3d::Zero();
};

/// Branch and bound over the hull's triangles, each split in four until its bound (its centre's
/// distance plus the piece's reach from its centre: the distance is 1-Lipschitz) is within
/// `precision` of the largest distance found, or at most `pass`; it stops early once the distance
/// found exceeds `fail` (then upper is infinite).
OutwardBound outwardDistance(const ConvexHull& hull, const TriangleGrid& grid, const ClosedSurface* solid,
                             double pass, double fail, double precision);

/// The same bounds over the whole solid hull of a closed mesh's part, not only its surface (a hull
/// can enclose a pocket of the outside that its surface does not touch): branch and bound over
/// cubes, each bounded by its centre's signed distance to the mesh plus its half diagonal (the
/// signed distance is 1-Lipschitz), a cube beyond a face plane of the hull dropped, split in eight
/// until its bound is at most `pass` or within `precision` of the largest found. A cube's inside
/// test (the parity of `solid`) is made only where its bound depends on it, and inherited from
/// the parent cube where the parent's centre lies farther from the surface than the child's.
OutwardBound outwardOfSolid(const ConvexHull& hull, const TriangleGrid& grid, const ClosedSurface& solid, double pass,
                            double fail, double precision);

}  // namespace irk::geometry::detail
