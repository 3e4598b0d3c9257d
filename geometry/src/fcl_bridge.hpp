#pragma once
// The bridge to FCL (internal to geometry): shapes of obstacles and links as FCL geometries, and
// the witness of a link against an FCL shape, with FCL's workarounds in one place (a tight GJK
// tolerance, the nearest points FCL 0.7 swaps for shapes against meshes or leaves in local frames
// for a sphere against a mesh, libccd contacts for penetration).

#include <fcl/common/types.h>
#include <fcl/geometry/collision_geometry.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "irk/geometry/obstacles.hpp"
#include "irk/geometry/shapes.hpp"
#include "irk/model.hpp"
#include "irk/vpcm.hpp"
#include "mesh_solid.hpp"

namespace irk::geometry::detail {

fcl::Transform3d toFcl(const Eigen::Isometry3d& X);

/// Pose of an FCL capsule (centred, along z) for the segment [a, b].
fcl::Transform3d capsulePose(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

/// An FCL capsule of radius r for a segment of `length` (a sphere when the length is ~0).
std::shared_ptr<fcl::CollisionGeometryd> capsuleGeometry(double radius, double length);

/// The surfaces of a link's collision elements as measured (link frame), one mesh an element:
/// those that close (isClosedMesh), which tell an obstacle inside the link from one outside (FCL
/// measures to the surface only), and the count of those that do not.
struct LinkSurfaces {
  std::vector<ClosedSurface> closed;
  int open = 0;
  /// Whether p (link frame) lies inside one of the closed surfaces.
  bool contains(const Eigen::Vector3d& p) const;
};

/// The collision elements of `link` as one BVH mesh in the link's frame (primitives tessellated;
/// a mesh file above kLinkMeshTriangleBudget simplified, the largest SimplifiedMesh::error of its
/// files in `simplification_error`), each element's surface added to `surfaces`.
/// Null when no element has a surface (hasSurface).
std::shared_ptr<fcl::CollisionGeometryd> linkMeshGeometry(const Link& link, double* simplification_error = nullptr,
                                                          LinkSurfaces* surfaces = nullptr);

/// A convex hull (in the link's frame) as an FCL convex polytope: GJK/EPA through libccd.
std::shared_ptr<fcl::CollisionGeometryd> linkHullGeometry(const ConvexHull& hull);

/// The obstacle in its own frame as an FCL geometry (a point cloud: FCL's OcTree of its map).
std::shared_ptr<fcl::CollisionGeometryd> obstacleGeometry(const Obstacle& obstacle);

/// Whether FCL measures distances between these two geometries (for a pair it does not support it
/// leaves the distance at its largest double): decided when a Proximity is built, not in the
/// control loop.
bool fclSupportsPair(const fcl::CollisionGeometryd& link_geometry, const fcl::CollisionGeometryd& shape);

/// The contacts of FCL's collide, kept from call to call by its caller: cleared, not freed, so that a
/// pair that stays in penetration does not grow a new list every control step.
struct FclContacts;
std::unique_ptr<FclContacts, void (*)(FclContacts*)> makeFclContacts();

/// The witness of a link (geometry at T_link; its capsule a–b of radius r in the world, which
/// contains the link) against `shape` at pose X: nearest points when apart, the deepest libccd
/// contact (into `contacts`) when touching or penetrating (a contact-less answer gives a touching
/// witness pushing away from the obstacle's origin). Returns false when FCL's answer is not finite.
bool fclWitness(const fcl::CollisionGeometryd& link_geometry, const fcl::Transform3d& T_link,
                const fcl::CollisionGeometryd& shape, const Eigen::Isometry3d& X, const Eigen::Vector3d& a,
                const Eigen::Vector3d& b, double r, FclContacts& contacts, Witness& w);

}  // namespace irk::geometry::detail
