#pragma once
/// @file
/// Link collision meshes as irk uses them: each file read and checked once per process, and a mesh
/// above a stated size simplified once for the `mesh` link shape and the viewer, with a measured
/// bound of how far the simplified surface may lie from the original.

#include <Eigen/Core>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "irk/geometry/shapes.hpp"

namespace irk::geometry {

/// The most triangles a link's collision mesh file may have to be used as it is: by the `mesh` link
/// shape (as an FCL BVH) and drawn in view.html. A file with more is simplified to at most this many
/// (simplifyMesh); the capsule and convex shapes use its convex hull's vertices, the same hull.
inline constexpr std::size_t kLinkMeshTriangleBudget = 50000;

/// The most vertices of the hull that bounds a large link mesh (LinkMesh::boundingPoints): GJK and
/// the point-to-hull distance pay for each.
inline constexpr std::size_t kLinkHullVertexBudget = 1000;

/// A mesh simplified by vertex clustering, and how far it may lie from the original.
struct SimplifiedMesh {
  Mesh mesh;
  std::size_t original_triangles = 0;
  double cell = 0.0;  ///< The clustering grid's cell (m); 0 when the mesh was kept as it is.
  /// A one-sided bound (m): every point of the original surface lies within `error` of the
  /// simplified surface, so a distance to the simplified mesh less `error` is never more than the
  /// distance to the original (the safe side). Measured: each original triangle is sampled with
  /// points no farther than h apart (h ≤ half a cell), each sample's distance to the simplified
  /// triangles is bounded above, and h is added (a distance changes by at most the step). The other
  /// side is not bounded: the simplified surface may reach past the original (it is never unsafe).
  double error = 0.0;
  bool simplified() const { return cell > 0.0; }
};

/// `mesh` with at most `max_triangles` triangles (≥ 4): as it is when it has no more, else
/// clustered on the coarsest-needed grid (each cell's vertices merged at their mean; triangles whose
/// corners merged dropped). @throws InputError when the mesh fails checkMesh.
SimplifiedMesh simplifyMesh(const Mesh& mesh, std::size_t max_triangles = kLinkMeshTriangleBudget);

/// An upper bound of the distance from p to the mesh's surface (exact for the mesh's nearest
/// triangle; used by the tests as the brute-force reference): the least point-triangle distance.
double bruteForceDistance(const Mesh& mesh, const Eigen::Vector3d& p);

/// A link's collision mesh file as read and checked once (loadMesh), what stands for it in each
/// link shape, and the simplified mesh for `mesh` (made when first asked for).
class LinkMesh {
 public:
  LinkMesh(const std::string& path, Mesh original);
  const std::string& path() const { return path_; }
  const Mesh& original() const { return original_; }
  /// Points whose convex hull contains the mesh: its vertices; above kLinkMeshTriangleBudget
  /// triangles its hull's vertices only (the same hull), and when that hull has more than
  /// kLinkHullVertexBudget vertices, the corners of the grid cells that hold them (a hull that
  /// contains the mesh's and lies within boundingError() of it).
  const std::vector<Eigen::Vector3d>& boundingPoints() const { return bounding_; }
  /// How far the hull of boundingPoints() may reach beyond the mesh's own hull (m): 0, or a grid
  /// cell's diagonal.
  double boundingError() const { return bounding_error_; }
  /// The mesh the `mesh` link shape and the viewer use (the original within the budget).
  const SimplifiedMesh& collision() const;

 private:
  std::string path_;
  Mesh original_;
  std::vector<Eigen::Vector3d> bounding_;
  double bounding_error_ = 0.0;
  mutable std::once_flag simplified_once_;
  mutable SimplifiedMesh simplified_;
};

/// The warnings of reading the collision meshes of `model`'s links (Mesh::warnings), each once,
/// as "link 'NAME': " and the warning (which names the file). Reads the meshes (linkMesh).
/// @throws InputError as loadMesh, naming the URDF, the link and the element (collisionElementName).
std::vector<std::string> linkMeshWarnings(const RobotModel& model);

/// The link mesh of a file at a scale, from the process's cache (read the first time; read again
/// when the file's size or time of change differs). @throws InputError as loadMesh.
std::shared_ptr<const LinkMesh> linkMesh(const std::string& path, const Eigen::Vector3d& scale);

}  // namespace irk::geometry
