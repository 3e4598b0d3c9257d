#pragma once
/// @file
/// Distance queries between the arm's link capsules and the obstacles (and between links), filled
/// into libirk's Witness structs for the VPCM rows.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "irk/geometry/convex_parts.hpp"
#include "irk/geometry/obstacles.hpp"
#include "irk/geometry/shapes.hpp"
#include "irk/kinematics.hpp"
#include "irk/vpcm.hpp"

namespace irk::geometry {

/// How a point cloud is queried.
enum class CloudQuery {
  kVoxelIndex,  ///< Blocks → cells → voxel centres, nearest first (the voxel tree's witnesses, slower).
  kFclOctree,   ///< FCL's capsule vs fcl::OcTree distance (the reference; slow).
  kVoxelTree,   ///< A bounding-box tree over the voxel centres, eight children a node, exact capsule and hull distances (fast path).
  kVoxelTreeBinary,  ///< The same tree walked two children a node (the walk before; the same witnesses, slower).
};

/// What stands for a link in the queries.
enum class LinkGeometry {
  kCapsule,      ///< One fitted capsule per link (closed forms where possible; the default).
  kCapsules,     ///< Up to kMaxCapsulesPerLink capsules per link (linkCapsuleParts; closed forms).
  kConvex,       ///< The convex hull of each link's collision geometry (GJK through FCL/libccd).
  kExactMeshes,  ///< The link's collision elements as one FCL BVH mesh (primitives tessellated).
  kConvexParts,  ///< Each mesh cut in convex parts within part_tolerance, each primitive itself (convex_parts.hpp).
};

/// "capsule", "capsules", "convex", "mesh" or "convex_parts".
const char* to_string(LinkGeometry geometry);
/// The inverse of to_string. @throws InputError listing the names for any other text.
LinkGeometry linkGeometryFromString(const std::string& name);

struct ProximityOptions {
  LinkGeometry link_geometry = LinkGeometry::kCapsule;
  /// For kCapsules: at most this many capsules per link (1..kMaxCapsulesPerLink), as few as bring
  /// their total volume within capsules_volume_ratio (> 1) of the link's convex hull.
  int max_capsules_per_link = kMaxCapsulesPerLink;
  double capsules_volume_ratio = 1.3;
  /// For kConvexParts: how far the parts may reach outside their mesh (m; checkPartTolerance).
  double part_tolerance = kDefaultPartTolerance;
  /// Pairs farther apart than this are not reported: the method's reach, VpcmOptions::reach()
  /// (the default is that of the default VpcmOptions).
  double query_distance = VpcmOptions{}.reach();
  /// Against a point cloud, one witness per section of a link's capsule axis (the nearest voxel of
  /// each), so that a link near several parts of a cloud gets several rows, each of a stable pair.
  int cloud_sections = 3;
  /// Section witnesses whose voxels lie closer than this to a nearer one are dropped (m);
  /// < 0: two voxels; at most 1 m, finite.
  double cloud_thinning = -1.0;
  CloudQuery cloud_query = CloudQuery::kVoxelTree;
  /// Link pairs too: non-adjacent links (bodies more than one joint apart), less the disabled pairs.
  bool self_collision = true;
  /// Link pairs never checked (for example an SRDF's disable_collisions).
  std::vector<std::pair<std::string, std::string>> disabled_pairs;
  /// With self_collision and no disabled_pairs, the Proximity computes them as MoveIt's Setup
  /// Assistant does (generateDisabledPairs, irk/geometry/self_pairs.hpp); false: every pair of
  /// links more than one joint apart is checked.
  bool generate_disabled_pairs = true;
  /// For generateDisabledPairs: link shapes closer than this are "in collision" (m; d_S, the
  /// distance inside which a row allows no approach; 0: touching).
  double self_collision_distance = VpcmOptions{}.safety_distance;
  /// For generateDisabledPairs: the "default" configuration, where a pair closer than
  /// self_collision_distance is disabled (a scenario's initial_q; empty: the neutral configuration).
  Eigen::VectorXd default_configuration;
  void validate() const;
};

/// The disable_collisions pairs of an SRDF file. @throws InputError naming the file and element.
std::vector<std::pair<std::string, std::string>> readSrdfDisabledPairs(const std::string& path);

/// Counts of the last query, for reports and benchmarks.
struct ProximityStats {
  int pairs_tested = 0;    ///< Narrow-phase queries run.
  int pairs_culled = 0;    ///< Pairs the bounding-sphere test skipped.
  int voxels_visited = 0;  ///< Voxel centres measured.
};

class Proximity {
 public:
  /// @throws InputError when a mesh of the model cannot be read, an obstacle is invalid or a
  ///         disabled pair names an unknown link.
  Proximity(const RobotModel& model, std::vector<Obstacle> obstacles, const ProximityOptions& options);
  ~Proximity();
  Proximity(Proximity&&) noexcept;

  /// Appends the witnesses of every pair within query_distance at time t. @pre forwardKinematics.
  /// @throws InputError("t: expected a finite time (s), got nan") for a t that is not finite.
  void compute(const KinematicsData& data, double t, std::vector<Witness>& out);

  /// Replaces the map of point-cloud obstacle `index` (a new frame) and rebuilds its index.
  void setCloud(int index, std::shared_ptr<const OccupancyMap> map);

  /// The capsules that stand for the links (several per link with kCapsules; with kConvex,
  /// kConvexParts and kExactMeshes they bound the link's geometry for the broad phase and the
  /// point-cloud index).
  const std::vector<LinkCapsule>& capsules() const;
  const std::vector<Obstacle>& obstacles() const;
  const std::vector<std::pair<int, int>>& selfPairs() const;
  /// The pairs skipped: options.disabled_pairs, or those generated (generate_disabled_pairs).
  const std::vector<std::pair<std::string, std::string>>& disabledPairs() const;
  const ProximityStats& stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The cost of one query (s): the least wall time of a few compute() calls at `data` (at most 5,
/// fewer once they have taken a second), for the check that a scene can run at the control rate.
double queryCost(Proximity& proximity, const KinematicsData& data);

}  // namespace irk::geometry
