#pragma once
// Internal to geometry: the state of a Proximity (what its build fitted and measured once, and each
// query's scratch) and its steps. proximity_build.cpp builds it, proximity_query.cpp answers the
// queries, proximity.cpp is the public class.

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "fcl_bridge.hpp"
#include "hull_distance.hpp"
#include "irk/geometry/proximity.hpp"
#include "part_proximity.hpp"
#include "voxel_index.hpp"
#include "voxel_tree.hpp"
#include "witness_ids.hpp"

namespace irk::geometry {

namespace detail {

// A link capsule in the world at the current configuration.
struct WorldCapsule {
  Eigen::Vector3d a, b;
  double radius;
  Eigen::Vector3d centre;
  double bound;  // radius of a sphere about centre containing the capsule
};

}  // namespace detail

struct Proximity::Impl {
  const RobotModel& model;
  ProximityOptions options;
  std::vector<Obstacle> obstacles;
  std::vector<LinkCapsule> capsules;
  std::vector<detail::WorldCapsule> world;
  std::vector<std::pair<int, int>> self_pairs;                         // indices into capsules
  std::vector<detail::VoxelIndex> indices;                             // per obstacle (clouds, CloudQuery::kVoxelIndex)
  std::vector<detail::VoxelTree> trees;                                // per obstacle (clouds, CloudQuery::kVoxelTree)
  std::vector<double> resolutions;                                     // per obstacle (clouds): the voxel size
  std::vector<std::shared_ptr<fcl::CollisionGeometryd>> fcl_shapes;    // per obstacle
  std::vector<std::shared_ptr<fcl::CollisionGeometryd>> fcl_capsules;  // per link capsule
  std::vector<std::shared_ptr<fcl::CollisionGeometryd>> fcl_axes;      // per link capsule: its axis (radius 0)
  std::unique_ptr<detail::FclContacts, void (*)(detail::FclContacts*)> contacts =
      detail::makeFclContacts();                                      // collide's, kept
  std::vector<std::shared_ptr<fcl::CollisionGeometryd>> link_meshes;  // per link, kExactMeshes
  std::vector<detail::HullDistance> hulls;                            // per link, kConvex
  std::vector<std::vector<detail::MeasuredPart>> parts;               // per link, kConvexParts
  std::vector<int> part_ids;                  // per link, kConvexParts: the number of its first part over all links
  std::vector<Eigen::Vector3d> part_guesses;  // per part and obstacle, kConvexParts: GJK's last direction
  std::vector<Eigen::Vector3d> self_guesses;  // per pair of parts, kConvexParts: the same
  std::size_t part_count = 0;                 // kConvexParts: over all links
  std::vector<double> margins;  // per link, kExactMeshes: a simplified mesh's error, taken off its distances
  std::vector<detail::LinkSurfaces> surfaces;  // per link, kExactMeshes: its elements' surfaces, closed or open
  std::vector<Eigen::Isometry3d> link_poses;   // per link, this query
  ProximityStats stats;
  std::vector<detail::ObstacleState> states;  // of the obstacles at the time of the query
  std::vector<double> bounds;                 // bounding radius of each obstacle about its origin

  // Fits the link shapes, builds each obstacle's structures and the self pairs; throws InputError
  // on what cannot be measured.
  Impl(const RobotModel& m, std::vector<Obstacle> obs, const ProximityOptions& o);

  // The link of capsule i, when its collision elements have a surface to measure (hasSurface) or
  // it is fixed to the base (no obstacle rows: its shape is never measured).
  const Link& linkWithSurface(std::size_t i) const;

  // The convex parts of each link with a surface; none for a link fixed to the base without one.
  void buildParts();

  // Which pairs go to FCL is known now: refuse those FCL cannot measure here, not during a run.
  // (Octrees are not probed: FCL measures every link geometry against them, and a replay's map
  // starts empty.)
  void checkFclSupports(std::size_t k);

  // Self pairs: bodies more than one joint apart, and not disabled (given, or generated).
  void buildSelfPairs();

  // Whether clouds go through the voxel tree (either walk).
  bool treeQuery() const;

  // Obstacle k's bounding radius, its cloud structure (index or tree) and its FCL geometry; again
  // when setCloud gives it a new map.
  void buildObstacle(int k);

  // A witness from a point on the hull's surface and a voxel ball (centre, radius) at `distance`
  // (negative: the centre is inside the hull, and the normal is the nearest face's outward one).
  static void hullWitness(const Eigen::Vector3d& on_hull, const Eigen::Vector3d& voxel, double half, double distance,
                          Witness& w);

  // The rows of link i's convex parts against obstacle k, one a part within reach: a ball's by its
  // closed forms, a cloud's nearest voxel by the voxel index (one section a part, against the
  // part's hull), every other shape through FCL.
  void partRows(int i, int k, std::vector<Witness>& out);

  // The self rows of links i and j on the run's shape: one a pair of convex parts within reach, or
  // the two convex hulls (FCL's GJK), or the two capsules (closed form).
  void selfRows(int i, int j, std::vector<Witness>& out);

  // The section number of a witness of capsule i: its part and the section of that part (< 100).
  int partSection(std::size_t i, int section) const { return capsules[i].part * 20 + section; }

  // FCL measures to a mesh's surface: an obstacle wholly inside a closed link mesh comes back apart
  // from it. When the obstacle's witness point lies inside one of the link's closed surfaces, the
  // pair is penetrating: out through the surface's nearest point, the link moving from there toward
  // the obstacle, as deep as the obstacle's deepest point (a sphere's; another shape's witness point,
  // at least as deep).
  void insideLinkMesh(int i, const Obstacle& o, const Eigen::Isometry3d& X, Witness& w) const;

  // Link capsule i against obstacle k's FCL shape at pose X (the capsule itself, or the link's exact
  // mesh).
  // A capsule's axis measured first: clear of the shape, the capsule's witness is the axis's less
  // the radius, exact in penetration too, without FCL's contacts (whose GJK objects allocate).
  bool fclPair(int i, int k, const Eigen::Isometry3d& X, Witness& w) const;

  // The section witnesses of link capsule i against the cloud of obstacle k (voxel tree, or index).
  int cloudSections(int i, int k, detail::SectionWitness* found);

  // The section witnesses of link capsule i against the cloud of obstacle k.
  void cloudWitnesses(int i, int k, std::vector<Witness>& out);

  // The link poses and world capsules at configuration `data`.
  void placeLinks(const KinematicsData& data);

  // Link capsule i against obstacle k by the capsule's closed forms (box, cylinder, sphere,
  // capsule) or FCL (mesh, a cloud through FCL's octree); false when FCL gives no answer.
  bool capsuleWitness(int i, int k, Witness& w) const;

  // The rows of link i against obstacle k (past the broad phase), by the run's link shape.
  void obstacleRows(int i, int k, std::vector<Witness>& out);

  // The witnesses at configuration `data` and time t (Proximity::compute).
  void compute(const KinematicsData& data, double t, std::vector<Witness>& out);
};

}  // namespace irk::geometry
