#pragma once
/// @file
/// The `convex_parts` link shape: each collision mesh cut, once at load, into convex parts whose
/// union contains the mesh and reaches at most a tolerance outside it; each primitive element
/// (box, cylinder, sphere) is a part of its own, exact.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "irk/geometry/shapes.hpp"
#include "irk/model.hpp"

namespace irk::geometry {

/// How far the convex parts may reach outside their mesh by default (m): a scenario's
/// `part_tolerance`.
inline constexpr double kDefaultPartTolerance = 0.005;
/// The range of the tolerance (m): below 1 mm the parts are as many as the budget allows on any
/// curved mesh and the fit's cost grows as 1/tolerance (the UR5: 11 s at 2 mm, 30 s at 0.5 mm,
/// 193 s at 0.1 mm, on a loaded machine), finer than vendor meshes are to their links; past 10 cm
/// the parts are the mesh's hull.
inline constexpr double kMinPartTolerance = 1e-3, kMaxPartTolerance = 0.1;
/// The most convex parts one mesh is cut into: a mesh that needs more keeps the last cut's parts,
/// and states how far they reach out (ConvexPart::outward above the tolerance).
inline constexpr int kMaxPartsPerMesh = 32;

/// The check of a part tolerance, by every door. @throws InputError("part_tolerance: expected a
/// distance in [0.0001, 0.1] m, got 0").
void checkPartTolerance(double tolerance);
/// Its problem ("expected a distance in [0.0001, 0.1] m, got 0"), or "": for a door that names the
/// key itself (a scenario's robot.part_tolerance).
std::string partToleranceProblem(double tolerance);

/// A mesh's convex parts (mesh frame) and how far each reaches outside the mesh.
struct MeshParts {
  std::vector<ConvexHull> hulls;
  /// Per hull: no point of it (of a closed mesh: of its solid; of an open one, which has no inside:
  /// of its surface, counting every point's distance to the mesh's surface) lies farther than this
  /// outside the mesh (m; at most the tolerance, unless the part budget ran out).
  std::vector<double> outward;
  /// Per hull: the largest distance outside the mesh found at a point of it (m; ≤ outward).
  std::vector<double> found;
};

/// Cuts `mesh` into convex parts: the piece (at first the whole mesh) whose hull reaches farthest
/// outside the mesh, past `tolerance`, is clipped in two by a plane through the concavity there
/// (through the hull's farthest point and the mesh's nearest one; or across that segment; or
/// across a principal axis of its points: of the three whose two hulls have the least volume, the
/// one whose farther half reaches least far out), each triangle that crosses the plane clipped
/// into both halves, until every hull passes or kMaxPartsPerMesh parts. How far a hull reaches out
/// is measured over its solid for a closed mesh, over its surface for an open one. Every vertex of
/// the mesh lies in some part (it belongs to a piece, and a piece's hull contains it).
/// @throws InputError when the mesh fails checkMesh or the tolerance checkPartTolerance.
MeshParts decomposeMesh(const Mesh& mesh, double tolerance);

/// One convex part of a link.
struct ConvexPart {
  /// kMesh: a part of a mesh element (`hull`); otherwise the element's primitive itself
  /// (X_link_part, size as in CollisionElement).
  GeometryType type = GeometryType::kMesh;
  /// Link frame. For a primitive, the hull of its boundingPoints (kHullSegments): what draws it and
  /// bounds it; its distances are the primitive's own.
  ConvexHull hull;
  Eigen::Isometry3d X_link_part = Eigen::Isometry3d::Identity();
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  int element = 0;       ///< Which collision element of the link (from 0).
  double outward = 0.0;  ///< MeshParts::outward (0 for a primitive).
  double found = 0.0;    ///< MeshParts::found (0 for a primitive).
  double volume = 0.0;
  /// A sphere (link frame) that contains the part.
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double radius = 0.0;
};

/// A link's convex parts and how tight they are.
struct LinkParts {
  int link = -1;
  std::vector<ConvexPart> parts;
  double outward = 0.0;      ///< The largest of its parts' (a bound).
  double found = 0.0;        ///< The largest of its parts' found distances.
  double volume = 0.0;       ///< The parts' volumes summed (where they overlap, counted twice).
  double hull_volume = 0.0;  ///< The convex hull of the link's collision geometry.
};

/// The convex parts of every link that has collision geometry with a surface (hasSurface), in link
/// order; each mesh file's decomposition is made once per process and tolerance.
/// @throws InputError naming the link and the element when a mesh cannot be read.
std::vector<LinkParts> linkConvexParts(const RobotModel& model, double tolerance = kDefaultPartTolerance);

/// One line per link whose parts reach farther outside its mesh than `tolerance` (the part budget
/// ran out): "link 'j2s7s300_link_base': 32 convex parts reach up to 6.24 mm outside its mesh, more than
/// part_tolerance 5.00 mm (the mesh needs more than 32 parts)"; none when every link's parts pass.
std::vector<std::string> partToleranceWarnings(const RobotModel& model, const std::vector<LinkParts>& parts,
                                               double tolerance);

}  // namespace irk::geometry
