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
};

/// Loads a mesh (STL, OBJ, DAE, glTF, PLY and what else assimp reads) and scales it.
/// Axes follow the URDF convention (z up, as ROS and Drake read these files): a COLLADA file is
/// taken in the axes its <up_axis> declares, converted to z up; a glTF file (y up by its
/// specification) is turned to z up; other formats are used as written. COLLADA <unit> is honoured.
/// @throws InputError naming the file when it is missing, unreadable or holds no triangles.
Mesh loadMesh(const std::string& path, const Eigen::Vector3d& scale = Eigen::Vector3d::Ones());

/// A capsule: the points within `radius` of the segment [a, b].
struct Capsule {
  Eigen::Vector3d a = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::Zero();
  double radius = 0.0;
  double volume() const;
  /// Signed distance from p to the capsule's surface (negative inside).
  double distance(const Eigen::Vector3d& p) const;
};

/// The points that bound a collision element, in its link's frame: mesh vertices; box corners;
/// cylinder rims and sphere surfaces sampled finely enough that the fitted capsule, grown by
/// the sampling error bound, contains the primitive.
std::vector<Eigen::Vector3d> boundingPoints(const CollisionElement& element);

/// A small capsule containing every point: axis from the principal directions (the best of the
/// three), radius the largest distance to the axis, segment shortened as far as the points allow.
/// @throws InputError when `points` is empty.
Capsule fitCapsule(const std::vector<Eigen::Vector3d>& points);

/// Volume of the convex hull of `points` (Qhull; 0 when it has no volume).
double convexHullVolume(const std::vector<Eigen::Vector3d>& points);

/// The capsule of one link, in its frame, and how tight it is.
struct LinkCapsule {
  int link = -1;
  Capsule capsule;
  double capsule_volume = 0.0;
  double hull_volume = 0.0;  ///< Convex hull of the link's collision geometry.
  std::size_t points = 0;    ///< Bounding points the fit used.
};

/// One capsule per link that has collision geometry (meshes loaded from their resolved paths).
/// @throws InputError naming the link and the mesh file when a mesh cannot be read.
std::vector<LinkCapsule> linkCapsules(const RobotModel& model);

}  // namespace irk::geometry
