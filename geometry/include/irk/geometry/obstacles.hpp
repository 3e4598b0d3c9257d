#pragma once
/// @file
/// Obstacles for VPCM: primitive shapes, meshes and point clouds, each with a motion that gives the
/// exact velocity of any of its points at any time.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "irk/geometry/occupancy_map.hpp"
#include "irk/geometry/point_cloud.hpp"
#include "irk/geometry/shapes.hpp"

namespace irk::geometry {

/// How an obstacle moves. Poses are of the obstacle frame in the world frame.
class Motion {
 public:
  /// Standing still at `pose`.
  static Motion fixed(const Eigen::Isometry3d& pose);
  /// From `pose` at t = 0 with constant linear velocity v (of the frame origin) and angular
  /// velocity ω, both in the world frame: X(t) = (exp(ω t) R0, p0 + v t).
  static Motion constantVelocity(const Eigen::Isometry3d& pose, const Eigen::Vector3d& v,
                                 const Eigen::Vector3d& omega);
  /// Through timed poses, at constant twist between two of them; still before the first and after
  /// the last. @throws InputError unless times increase strictly and match the poses.
  static Motion waypoints(std::vector<double> times, std::vector<Eigen::Isometry3d> poses);

  Eigen::Isometry3d pose(double t) const;
  /// Velocity at time t of the obstacle point that is at p_W then.
  Eigen::Vector3d pointVelocity(const Eigen::Vector3d& p_W, double t) const;
  bool isStatic() const { return kind_ == Kind::kFixed; }
  /// Pose and twist at time t: v of the frame origin and ω, in the world frame; the velocity of a
  /// point p is v + ω × (p − origin).
  void state(double t, Eigen::Isometry3d& pose, Eigen::Vector3d& v, Eigen::Vector3d& omega) const;

 private:
  enum class Kind { kFixed, kConstant, kWaypoints } kind_ = Kind::kFixed;
  Eigen::Isometry3d pose0_ = Eigen::Isometry3d::Identity();
  Eigen::Vector3d v_ = Eigen::Vector3d::Zero(), omega_ = Eigen::Vector3d::Zero();
  std::vector<double> times_;
  std::vector<Eigen::Isometry3d> poses_;
};

enum class ObstacleShape { kSphere, kBox, kCylinder, kCapsule, kMesh, kPointCloud };
const char* to_string(ObstacleShape shape);

/// One obstacle. Sizes: sphere (radius); box (x, y, z); cylinder and capsule (radius, length,
/// along the frame's z).
struct Obstacle {
  std::string name;
  ObstacleShape shape = ObstacleShape::kSphere;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  std::shared_ptr<const Mesh> mesh;             ///< kMesh, in the obstacle frame.
  std::shared_ptr<const OccupancyMap> cloud;    ///< kPointCloud, in the obstacle frame.
  Motion motion = Motion::fixed(Eigen::Isometry3d::Identity());

  static Obstacle sphere(std::string name, double radius, Motion motion);
  static Obstacle box(std::string name, const Eigen::Vector3d& size, Motion motion);
  static Obstacle cylinder(std::string name, double radius, double length, Motion motion);
  static Obstacle capsule(std::string name, double radius, double length, Motion motion);
  static Obstacle fromMesh(std::string name, std::shared_ptr<const Mesh> mesh, Motion motion);
  static Obstacle fromCloud(std::string name, std::shared_ptr<const OccupancyMap> map, Motion motion);
  /// A point cloud voxelised into a new map of `options`. Standing still at `pose` (no `motion`),
  /// it is voxelised in the world frame, where it stands; moving, it is a rigid body voxelised in
  /// its own frame and carried by `motion`. The map may be empty (callers say why that is wrong).
  /// @throws InputError naming the obstacle when a point lies beyond the map's reach
  ///         (OccupancyMap::reaches) or, casting rays, the sensor origin does.
  static Obstacle fromPoints(std::string name, const PointCloud& cloud, const OccupancyMapOptions& options,
                             const Eigen::Isometry3d& pose, const Motion* motion);
  /// @throws InputError naming the obstacle when a size is not finite and > 0.
  void validate() const;
};

}  // namespace irk::geometry
