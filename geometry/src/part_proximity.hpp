#pragma once
// The convex parts of the `convex_parts` link shape as they are measured (internal to geometry):
// each part's FCL geometry (its hull, or the primitive itself), its point distance (exact for a
// primitive, the hull's for a mesh part), and the witnesses of a part against a ball, an FCL shape
// and another part.

#include <fcl/geometry/collision_geometry.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "fcl_bridge.hpp"
#include "hull_distance.hpp"
#include "irk/geometry/convex_parts.hpp"
#include "irk/geometry/obstacles.hpp"
#include "support_gjk.hpp"
#include "voxel_index.hpp"
#include "voxel_tree.hpp"
#include "irk/vpcm.hpp"

namespace irk::geometry::detail {

/// One convex part of a link, ready to measure.
struct MeasuredPart {
  explicit MeasuredPart(const ConvexPart& part);
  ConvexPart part;
  /// FCL's geometry: the hull as a convex polytope, or the primitive; at X_link_geometry (link frame).
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
  Eigen::Isometry3d X_link_geometry = Eigen::Isometry3d::Identity();
  /// The part's distance, and the cloud structures' query: a mesh part's hull; a box's or a
  /// cylinder's closed form (its hull of polygons only bounds it).
  HullDistance hull;
  Capsule capsule;    ///< Contains the part (link frame): what bounds the cloud index's search.
};

/// The measured parts of every link of `parts`.
std::vector<std::vector<MeasuredPart>> measuredParts(const std::vector<LinkParts>& parts);

/// Signed distance from p (link frame) to the part's surface (negative inside) and the nearest point
/// of the surface (link frame): closed forms for a box, a cylinder and a sphere, the hull's faces
/// for a mesh part.
double partDistance(const MeasuredPart& part, const Eigen::Vector3d& p, Eigen::Vector3d& nearest);

/// A witness from the link's surface point `on_link` and a ball (centre, radius) `distance` apart
/// (negative: the centre inside the link, and the normal the way out through on_link).
void ballWitness(const Eigen::Vector3d& on_link, const Eigen::Vector3d& centre, double radius, double distance,
                 Witness& w);

/// The part of the link at X_link against the ball (centre, radius) in the world.
void partBallWitness(const MeasuredPart& part, const Eigen::Isometry3d& X_link, const Eigen::Vector3d& centre,
                     double radius, Witness& w);

/// The part of the link at X_link against FCL's `shape` at X (fclWitness; `other` a part too: a
/// self pair). Returns false when FCL's answer is not finite.
bool partShapeWitness(const MeasuredPart& part, const Eigen::Isometry3d& X_link, const fcl::CollisionGeometryd& shape,
                      const Eigen::Isometry3d& X, FclContacts& contacts, Witness& w);

/// The part's core and margin for GJK (support_gjk.hpp), the link at X_link: a sphere is its
/// centre swept by its radius, a box and a cylinder themselves, a mesh part its hull's vertices.
SupportShape partSupport(const MeasuredPart& part, const Eigen::Isometry3d& X_link);

/// The core of obstacle o at X (a sphere its centre, a capsule its axis, swept by the radius);
/// false for a mesh or a cloud (FCL's and the voxel structures' to measure).
bool obstacleSupport(const Obstacle& o, const Eigen::Isometry3d& X, SupportShape& out);

/// Whether a shape within the sphere (centre, radius) lies beyond `reach` of the core and its
/// margin, by the core's closed-form distance to the centre (a few operations, before any GJK).
bool beyondReach(const SupportShape& core, const Eigen::Vector3d& centre, double radius, double reach);

/// The witness of the link's shape against another by GJK on their cores, the margins taken off
/// (negative: the balls overlap though the cores are apart); false when the cores touch or
/// overlap (FCL's penetration then). `guess`: the direction from the other's core to the link's
/// last found (any, or zero).
bool supportWitness(const SupportShape& link, const SupportShape& other, const Eigen::Vector3d& guess, Witness& w);

/// supportWitness from the direction found last cycle (the nearest features move little between
/// cycles), which it then keeps in `guess` (zero when the cores touch).
bool warmWitness(const SupportShape& part, const SupportShape& other, Eigen::Vector3d& guess, Witness& w);

/// The nearest voxel of a cloud (pose X_cloud, voxels of `resolution`) to the part of the link at
/// X_link within `reach`, by the voxel tree (or, without one, the index): a sphere part as itself
/// (a capsule of length 0), any other part by `hull` (a primitive's own distance). False when no voxel is within reach.
bool partCloudWitness(const MeasuredPart& part, const Eigen::Isometry3d& X_link, const VoxelTree* tree, VoxelIndex* index,
                      const Eigen::Isometry3d& X_cloud, double resolution, double reach, double thinning, int& visited,
                      Witness& w);

/// Whether two spheres (centre, radius), `reach` or more apart, can be skipped.
inline bool apart(const Eigen::Vector3d& c1, double r1, const Eigen::Vector3d& c2, double r2, double reach) {
  return (c1 - c2).norm() - r1 - r2 > reach;
}

}  // namespace irk::geometry::detail
