#pragma once
/// @file
/// Link collision shapes from URDF collision elements: mesh loading (assimp) and one capsule per
/// link that contains all of that link's collision geometry.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "irk/model.hpp"

namespace irk::geometry {

/// A triangle mesh in metres.
struct Mesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;
  /// What reading the file let pass that its user should hear, one line each naming the file (a
  /// defect of the file's metadata that does not touch the geometry). Empty for a mesh made in code.
  std::vector<std::string> warnings;
};

/// Loads a mesh (STL, OBJ, COLLADA .dae, PLY, glTF .gltf/.glb: the formats of robot descriptions;
/// assimp's other formats are refused by name) and scales it.
/// Axes follow the URDF convention (z up): a COLLADA file is read as ROS reads it (RViz, MoveIt's
/// geometric_shapes): in its own axes whatever its <up_axis> says (the URDF's origin places it),
/// with its <unit meter> applied (as RViz does; geometric_shapes leaves it out); a glTF file (y up
/// by its specification) is turned to z up; other formats are used as written. A file assimp's
/// validation refuses for what is not its geometry (cameras, lights, animations, textures,
/// materials, bones) is read without it, with a line in Mesh::warnings.
/// @throws InputError naming the file when it is missing, unreadable, of another format, holds no
///         triangles, a face index past its vertices, more than its size can hold (PLY) or
///         polygons too large to triangulate; when `scale` fails checkMeshScale or the scaled mesh
///         fails checkMesh.
Mesh loadMesh(const std::string& path, const Eigen::Vector3d& scale = Eigen::Vector3d::Ones());

/// The one check of a triangle mesh, run by every door (loadMesh, irk.Mesh in Python,
/// Obstacle::fromMesh): at least one triangle, vertex indices in range, finite vertices, and a
/// surface: a non-zero extent and some triangle of non-zero area (a flat mesh, a plate, passes:
/// distances to a surface are well defined; all vertices at one point, or every triangle with its
/// corners on one line, does not: it has no surface to measure to); every coordinate within
/// kMaxMeshCoordinate of the origin.
/// @throws InputError("vertex 2 (of 3, counting from 0): expected finite coordinates, got (nan, 0, 0)") and the like;
///         the callers put the source (file, obstacle) in front.
void checkMesh(const Mesh& mesh);

/// The largest coordinate a mesh may have (m), after its scale: far past any robot cell (a mesh in
/// micrometres read as metres, a scale of 1e10), where FCL's and qhull's arithmetic fails silently.
inline constexpr double kMaxMeshCoordinate = 1e5;

/// The check of a mesh's scale factors (URDF <mesh scale>, a scenario's `scale`, Mesh.load in
/// Python): each finite and > 0. @throws InputError("scale y: expected a finite value > 0, got 0").
void checkMeshScale(const Eigen::Vector3d& scale);
/// The problem with a mesh's scale factors, by axis ("y: expected a finite value > 0, got 0"), or ""
/// when there is none: for a caller that names the key itself (a scenario's `scale`).
std::string meshScaleProblem(const Eigen::Vector3d& scale);

/// Whether a mesh closes around a solid (watertight): with its vertices welded by their coordinates
/// (to 1e-9 of the mesh's size),
/// every edge is shared by an even number of triangles (two, on a manifold surface). An open mesh (a
/// plate, a shell with a hole, a part with a missing face) is a surface only: what lies wholly inside
/// it cannot be told from what lies outside.
bool isClosedMesh(const Mesh& mesh);

/// Whether p lies inside a closed mesh (isClosedMesh): the parity of the crossings of rays from p,
/// the majority of the first three of seven fixed directions that pass clear of every edge and
/// vertex (a ray within 1e-9, barycentric, of one is not counted). False outside the mesh's
/// bounding box and for a point on its surface.
bool insideClosedMesh(const Mesh& mesh, const Eigen::Vector3d& p);

/// A capsule: the points within `radius` of the segment [a, b].
struct Capsule {
  Eigen::Vector3d a = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::Zero();
  double radius = 0.0;
  double volume() const;
  /// Signed distance from p to the capsule's surface (negative inside).
  double distance(const Eigen::Vector3d& p) const;
};

/// Whether a collision element has a surface: a mesh (checkMesh makes sure), a sphere or cylinder
/// of radius > 0, a box with two sizes > 0. URDF allows sizes of 0 (a sphere of radius 0 is a
/// placeholder of some vendors' base links); such an element is a point or a line.
bool hasSurface(const CollisionElement& element);

/// The half thickness of the hull of a flat link (convexHull): 1 µm, far below any clearance.
inline constexpr double kFlatHullHalfThickness = 1e-6;

/// The points that bound a collision element, in its link's frame: mesh vertices; box corners;
/// cylinder rims and sphere surfaces on circumscribed polygons of `segments` sides (8..1024; a
/// sphere in 16 latitude steps), so that their convex hull contains the primitive.
std::vector<Eigen::Vector3d> boundingPoints(const CollisionElement& element, int segments = 64);

/// The segments of the primitives' polygons for the convex-hull link shapes: fewer vertices (and
/// faster GJK) for at most 0.9 % of a cylinder's and 2.9 % of a sphere's radius.
inline constexpr int kHullSegments = 24;

/// A small capsule containing every point: axis from the principal directions (the best of the
/// three), radius the largest distance to the axis, segment shortened as far as the points allow.
/// @throws InputError when `points` is empty.
Capsule fitCapsule(const std::vector<Eigen::Vector3d>& points);

/// Volume of the convex hull of `points` (Qhull; 0 when it has no volume).
double convexHullVolume(const std::vector<Eigen::Vector3d>& points);

/// A convex hull: its vertices (points of the input, unchanged) and outward triangles.
struct ConvexHull {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;
  double volume = 0.0;
};

/// The convex hull of `points` (Qhull). Flat input (a plate, one triangle): the hull of the points
/// and their copies kFlatHullHalfThickness to either side of their plane, a plate that thin (a
/// solid, which GJK and the face planes need). @throws InputError when the points lie on one line
/// or at one point (no polygon).
ConvexHull convexHull(const std::vector<Eigen::Vector3d>& points);

/// The capsule of one link (or of one part of it), in its frame, and how tight it is.
struct LinkCapsule {
  int link = -1;
  int part = 0;   ///< Which of the link's capsules (0 ... parts − 1).
  int parts = 1;  ///< How many capsules stand for the link.
  Capsule capsule;
  double capsule_volume = 0.0;
  double hull_volume = 0.0;  ///< Convex hull of the link's collision geometry.
  std::size_t points = 0;    ///< Bounding points the fit used.
};

/// One capsule per link that has collision geometry (meshes loaded from their resolved paths).
/// @throws InputError naming the link and the mesh file when a mesh cannot be read.
std::vector<LinkCapsule> linkCapsules(const RobotModel& model);

/// The most capsules linkCapsuleParts() fits to one link.
inline constexpr int kMaxCapsulesPerLink = 4;

/// Up to `max_parts` (1..kMaxCapsulesPerLink) capsules per link whose union contains the convex
/// hull of the link's collision geometry: the hull is cut across its longest axis into equal
/// slabs, and each slab's capsule contains the hull's vertices in it and the points where the
/// hull's edges cross its faces. The number is the smallest whose total volume is within
/// `volume_ratio` (> 1) of the hull's, else the one with the smallest total volume.
std::vector<LinkCapsule> linkCapsuleParts(const RobotModel& model, int max_parts = kMaxCapsulesPerLink,
                                          double volume_ratio = 1.3);

/// How errors name a link's collision element `element` (from 0): "URDF: link 'NAME' <collision> #N".
std::string collisionElementName(const RobotModel& model, const Link& link, std::size_t element);

/// The points of a link's collision geometry that bound it (boundingPoints of every element, in
/// the link frame). @throws InputError naming the link and the element as linkCapsules.
std::vector<Eigen::Vector3d> linkBoundingPoints(const RobotModel& model, int link, int segments = 64);

}  // namespace irk::geometry
