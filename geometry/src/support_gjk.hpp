#pragma once
// The distance of two convex shapes by GJK on their support functions (internal to geometry):
// each shape a convex core (a point, a segment, a box, a cylinder or the vertices of a hull) swept
// by a ball of `margin`, so that spheres and capsules are a point and a segment. Measures the
// cores apart; the caller hands cores that touch or overlap to FCL (their depth is EPA's job).
// Allocates nothing.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace irk::geometry::detail {

/// A convex core in the world and its margin.
struct SupportShape {
  enum class Kind { kPoint, kSegment, kBox, kCylinder, kVertices };
  Kind kind = Kind::kPoint;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();  ///< the core's frame (box, cylinder, vertices)
  Eigen::Vector3d a = Eigen::Vector3d::Zero();          ///< the point, or the segment's first end (world)
  Eigen::Vector3d b = Eigen::Vector3d::Zero();          ///< the segment's second end (world)
  Eigen::Vector3d half = Eigen::Vector3d::Zero();       ///< box: half sides; cylinder: (radius, half length, 0) along z
  const std::vector<Eigen::Vector3d>* vertices = nullptr;  ///< kVertices: in the frame X
  double margin = 0.0;                                  ///< the ball swept over the core

  /// The core's point farthest along d (world).
  Eigen::Vector3d support(const Eigen::Vector3d& d) const;
};

/// The nearest points of two cores that are apart.
struct CoreDistance {
  double distance = 0.0;  ///< between the cores, margins not taken off
  Eigen::Vector3d on_a = Eigen::Vector3d::Zero(), on_b = Eigen::Vector3d::Zero();  ///< world
};

/// GJK on the two cores, from the direction `guess` (any; the last answer's makes it quicker).
/// Returns false when the cores touch or overlap (closer than ~1e-9 m): no direction apart.
bool coreDistance(const SupportShape& A, const SupportShape& B, const Eigen::Vector3d& guess, CoreDistance& out);

}  // namespace irk::geometry::detail
