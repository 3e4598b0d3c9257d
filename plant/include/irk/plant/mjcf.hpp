#pragma once
/// @file
/// The MuJoCo model (MJCF) irk builds from what it loaded: the chain with the URDF's inertias,
/// damping and friction, the links' collision geometry as geoms, and the obstacles (static ones as
/// geoms of the world, moving ones as mocap bodies, a point cloud as boxes of its occupied voxels).

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "irk/geometry/obstacles.hpp"
#include "irk/model.hpp"

namespace irk::plant {

/// The inertia a moving body gets when the URDF gives its links none (no <inertial>, or a zero
/// mass): a small solid of this mass and principal moments, at the joint's origin.
inline constexpr double kStatedMass = 0.01;      ///< kg
inline constexpr double kStatedInertia = 1e-5;   ///< kg·m², each principal moment
/// The most boxes a point cloud obstacle becomes (one per occupied voxel); more is an error.
inline constexpr std::size_t kMaxCloudVoxels = 20000;

/// The most contacts MuJoCo keeps at a time (its nconmax): the plant's clearance query finds every
/// arm–obstacle pair within its reach as a contact, one or two per voxel of a cloud near the arm.
inline constexpr int kMjcfContactCapacity = 5000;

struct MjcfOptions {
  /// The physics timestep (s).
  double timestep = 0.001;
  /// Pairs of moving bodies (chain joint indices; −1 the base) whose geoms never collide, written as
  /// MuJoCo's contact excludes: the pairs of links that touch at the start (a parent and its child
  /// never collide in MuJoCo anyway).
  std::vector<std::pair<int, int>> excluded_bodies;
  /// Whether the arm's links collide with each other (else only with the obstacles: irk lets links
  /// pass through each other unless its self-collision rows are on).
  bool self_collision = false;
};

/// A model ready to compile or to write.
struct Mjcf {
  std::string xml;
  /// The mesh files the xml names (binary STL), by the name it uses.
  std::vector<std::pair<std::string, std::string>> files;
  /// One line for each moving body given the stated inertia: "joint 'J' (links a, b): the URDF
  /// gives no inertia; the MuJoCo model gives it 0.01 kg and 1e-05 kg·m²".
  std::vector<std::string> stated_inertias;
};

/// The names of the model's parts, which the plant looks up.
std::string mjcfJointName(const RobotModel& model, int joint);
std::string mjcfLinkSiteName(const RobotModel& model, int link);
std::string mjcfObstacleBodyName(std::size_t obstacle);
inline constexpr const char* kMjcfArmGeomPrefix = "arm:";

/// Builds the MJCF of `model` among `obstacles`. `mesh_prefix` is put before each mesh file's
/// name (a model written to disk names its meshes beside it).
/// @throws InputError naming the obstacle when a point cloud has more than kMaxCloudVoxels voxels,
///         or as the link meshes' loader when a mesh cannot be read.
Mjcf buildMjcf(const RobotModel& model, const std::vector<geometry::Obstacle>& obstacles,
               const MjcfOptions& options = {}, const std::string& mesh_prefix = "");

/// The inertia lines of buildMjcf(model, {}).stated_inertias, without reading the meshes.
std::vector<std::string> statedInertias(const RobotModel& model);

}  // namespace irk::plant
