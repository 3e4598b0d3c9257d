#pragma once
// A closed link surface's inside test for the control loop (internal to geometry): the parity test
// of insideClosedMesh, each ray meeting only the triangles binned under it.

#include <Eigen/Core>
#include <array>
#include <vector>

#include "irk/geometry/shapes.hpp"

namespace irk::geometry::detail {

/// A closed mesh (isClosedMesh) with its triangles binned, for each of insideClosedMesh's ray
/// directions, by the cells of a grid across that direction that their shadows' bounding boxes
/// overlap: a ray from p meets only the triangles of p's cell. Allocates nothing when asked.
class ClosedSurface {
 public:
  explicit ClosedSurface(Mesh mesh);
  /// The answer of insideClosedMesh(mesh, p).
  bool contains(const Eigen::Vector3d& p) const;
  const Mesh& mesh() const { return mesh_; }

 private:
  struct Shadow {
    Eigen::Vector3d u, v;   // across the direction
    Eigen::Vector2d origin;
    double cell = 0.0;
    int n = 1;
    std::vector<int> start;  // per cell, where its triangles begin in `items` (and one past the last)
    std::vector<int> items;
    int index(double offset) const;  // the cell along one axis of an offset from the origin
  };
  Mesh mesh_;
  Eigen::Vector3d lo_, hi_;
  double on_surface_ = 0.0;
  std::array<Shadow, 7> shadows_;
};

}  // namespace irk::geometry::detail
