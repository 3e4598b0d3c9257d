#include "irk/geometry/proximity.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "closest_points.hpp"
#include "fcl_bridge.hpp"
#include "irk/errors.hpp"
#include "irk/geometry/self_pairs.hpp"
#include "hull_distance.hpp"
#include "part_proximity.hpp"
#include "proximity_cost.hpp"
#include "voxel_index.hpp"
#include "voxel_tree.hpp"
#include "witness_ids.hpp"

// The build step, the broad phase and the dispatch of the distance queries. The kernels live in
// closest_points (closed forms and depth searches), voxel_index (clouds), fcl_bridge (meshes,
// octrees, exact link meshes) and srdf (disabled pairs).

namespace irk::geometry {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A link capsule in the world at the current configuration.
struct WorldCapsule {
  Eigen::Vector3d a, b;
  double radius;
  Eigen::Vector3d centre;
  double bound;  // radius of a sphere about centre containing the capsule
};

// A primitive's size in the URDF's words: "sphere of radius 0", "box of size 0 0 0.3".
std::string describeSize(const CollisionElement& e) {
  switch (e.type) {
    case GeometryType::kSphere: return "sphere of radius " + formatNumber(e.size.x());
    case GeometryType::kCylinder:
      return "cylinder of radius " + formatNumber(e.size.x()) + " and length " + formatNumber(e.size.y());
    case GeometryType::kBox:
      return "box of size " + formatNumber(e.size.x()) + " " + formatNumber(e.size.y()) + " " + formatNumber(e.size.z());
    case GeometryType::kMesh: break;
  }
  return "mesh";
}

}  // namespace

using namespace detail;

const char* to_string(LinkGeometry geometry) {
  switch (geometry) {
    case LinkGeometry::kCapsule:
      return "capsule";
    case LinkGeometry::kCapsules:
      return "capsules";
    case LinkGeometry::kConvex:
      return "convex";
    case LinkGeometry::kExactMeshes:
      return "mesh";
    case LinkGeometry::kConvexParts:
      return "convex_parts";
  }
  return "unknown";
}

LinkGeometry linkGeometryFromString(const std::string& name) {
  for (const LinkGeometry g : {LinkGeometry::kCapsule, LinkGeometry::kCapsules, LinkGeometry::kConvex,
                               LinkGeometry::kExactMeshes, LinkGeometry::kConvexParts}) {
    if (name == to_string(g)) return g;
  }
  throw InputError("link geometry '" + name + "': expected capsule, capsules, convex, convex_parts or mesh");
}

void ProximityOptions::validate() const {
  requirePositive(query_distance, "ProximityOptions.query_distance");
  if (max_capsules_per_link < 1 || max_capsules_per_link > kMaxCapsulesPerLink) {
    throw InputError("ProximityOptions.max_capsules_per_link: expected 1.." + std::to_string(kMaxCapsulesPerLink) +
                     ", got " + std::to_string(max_capsules_per_link));
  }
  if (!(capsules_volume_ratio > 1.0 && std::isfinite(capsules_volume_ratio))) {
    throw InputError("ProximityOptions.capsules_volume_ratio: expected a finite value > 1, got " +
                     formatNumber(capsules_volume_ratio));
  }
  checkPartTolerance(part_tolerance);
  if (!(self_collision_distance >= 0.0 && self_collision_distance <= 10.0)) {
    throw InputError("ProximityOptions.self_collision_distance: expected a distance in [0, 10] m, got " +
                     formatNumber(self_collision_distance));
  }
  if (cloud_sections < 1 || cloud_sections > 16) {
    throw InputError("ProximityOptions.cloud_sections: expected 1..16, got " + std::to_string(cloud_sections));
  }
  // < 0 means two voxels; a NaN (which no comparison takes) or a distance past a metre is no thinning.
  if (!(std::isfinite(cloud_thinning) && cloud_thinning <= 1.0)) {
    throw InputError("ProximityOptions.cloud_thinning: expected a distance up to 1 m (< 0: two voxels), got " +
                     formatNumber(cloud_thinning));
  }
}

struct Proximity::Impl {
  const RobotModel& model;
  ProximityOptions options;
  std::vector<Obstacle> obstacles;
  std::vector<LinkCapsule> capsules;
  std::vector<WorldCapsule> world;
  std::vector<std::pair<int, int>> self_pairs;  // indices into capsules
  std::vector<VoxelIndex> indices;              // per obstacle (clouds, CloudQuery::kVoxelIndex)
  std::vector<VoxelTree> trees;                 // per obstacle (clouds, CloudQuery::kVoxelTree)
  std::vector<double> resolutions;              // per obstacle (clouds): the voxel size
  std::vector<std::shared_ptr<fcl::CollisionGeometryd>> fcl_shapes;  // per obstacle
  std::vector<std::shared_ptr<fcl::CollisionGeometryd>> fcl_capsules;  // per link capsule
  std::vector<std::shared_ptr<fcl::CollisionGeometryd>> fcl_axes;      // per link capsule: its axis (radius 0)
  std::unique_ptr<FclContacts, void (*)(FclContacts*)> contacts = makeFclContacts();  // collide's, kept
  std::vector<std::shared_ptr<fcl::CollisionGeometryd>> link_meshes;   // per link, kExactMeshes
  std::vector<HullDistance> hulls;                                     // per link, kConvex
  std::vector<std::vector<MeasuredPart>> parts;                         // per link, kConvexParts
  std::vector<int> part_ids;  // per link, kConvexParts: the number of its first part over all links
  std::vector<Eigen::Vector3d> part_guesses;  // per part and obstacle, kConvexParts: GJK's last direction
  std::vector<Eigen::Vector3d> self_guesses;  // per pair of parts, kConvexParts: the same
  std::size_t part_count = 0;                 // kConvexParts: over all links
  std::vector<double> margins;  // per link, kExactMeshes: a simplified mesh's error, taken off its distances
  std::vector<LinkSurfaces> surfaces;  // per link, kExactMeshes: its elements' surfaces, closed or open
  std::vector<Eigen::Isometry3d> link_poses;                           // per link, this query
  ProximityStats stats;
  std::vector<ObstacleState> states;     // of the obstacles at the time of the query
  std::vector<double> bounds;            // bounding radius of each obstacle about its origin

  Impl(const RobotModel& m, std::vector<Obstacle> obs, const ProximityOptions& o)
      : model(m), options(o), obstacles(std::move(obs)) {
    options.validate();
    capsules = options.link_geometry == LinkGeometry::kCapsules
                   ? linkCapsuleParts(model, options.max_capsules_per_link, options.capsules_volume_ratio)
                   : linkCapsules(model);
    world.resize(capsules.size());
    for (const LinkCapsule& c : capsules) {
      fcl_capsules.push_back(capsuleGeometry(c.capsule.radius, (c.capsule.b - c.capsule.a).norm()));
      fcl_axes.push_back(capsuleGeometry(0.0, (c.capsule.b - c.capsule.a).norm()));
    }
    if (options.link_geometry == LinkGeometry::kExactMeshes) {
      for (std::size_t i = 0; i < capsules.size(); ++i) {
        margins.push_back(0.0);
        surfaces.emplace_back();
        std::shared_ptr<fcl::CollisionGeometryd> mesh =
            linkMeshGeometry(linkWithSurface(i), &margins.back(), &surfaces.back());
        link_meshes.push_back(mesh ? mesh : fcl_capsules[i]);  // none: a link fixed to the base, never measured
      }
    } else if (options.link_geometry == LinkGeometry::kConvex) {
      for (std::size_t i = 0; i < capsules.size(); ++i) {
        const Link& link = linkWithSurface(i);
        std::vector<Eigen::Vector3d> points = linkBoundingPoints(model, capsules[i].link, kHullSegments);
        if (std::none_of(link.collisions.begin(), link.collisions.end(), hasSurface)) {
          points = {Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()};
          for (Eigen::Vector3d& p : points) p = capsules[i].capsule.a + 1e-6 * p;  // a placeholder, never measured
        }
        hulls.emplace_back(convexHull(points));
        link_meshes.push_back(linkHullGeometry(hulls.back().hull()));
      }
    } else if (options.link_geometry == LinkGeometry::kConvexParts) {
      buildParts();
    }
    for (const Obstacle& o : obstacles) o.validate();
    if (!parts.empty()) {  // the warm starts, sized here: the step allocates nothing
      part_count = static_cast<std::size_t>(part_ids.back()) + parts.back().size();
      part_guesses.assign(part_count * obstacles.size(), Eigen::Vector3d::Zero());
      self_guesses.assign(part_count * part_count, Eigen::Vector3d::Zero());
    }
    indices.resize(obstacles.size());
    trees.resize(obstacles.size());
    resolutions.resize(obstacles.size());
    fcl_shapes.resize(obstacles.size());
    bounds.resize(obstacles.size());
    for (std::size_t k = 0; k < obstacles.size(); ++k) {
      buildObstacle(static_cast<int>(k));
      checkFclSupports(k);
    }
    buildSelfPairs();
  }

  // The link of capsule i, when its collision elements have a surface to measure (hasSurface) or
  // it is fixed to the base (no obstacle rows: its shape is never measured).
  const Link& linkWithSurface(std::size_t i) const {
    const Link& link = model.links()[static_cast<std::size_t>(capsules[i].link)];
    if (link.body >= 0 && std::none_of(link.collisions.begin(), link.collisions.end(), hasSurface)) {
      throw InputError(model.source() + ": link '" + link.name + "': none of its collision elements has a surface (" +
                       describeSize(link.collisions[0]) +
                       "; a box needs two sizes > 0, a sphere or cylinder a radius > 0): the " + to_string(options.link_geometry) +
                       " link shape has nothing to measure");
    }
    return link;
  }

  // The convex parts of each link with a surface; none for a link fixed to the base without one.
  void buildParts() {
    const std::vector<LinkParts> fitted = linkConvexParts(model, options.part_tolerance);
    std::vector<std::vector<MeasuredPart>> by_link = measuredParts(fitted);
    parts.resize(capsules.size());
    for (std::size_t i = 0; i < capsules.size(); ++i) {
      linkWithSurface(i);
      for (std::size_t l = 0; l < fitted.size(); ++l) {
        if (fitted[l].link == capsules[i].link) parts[i] = std::move(by_link[l]);
      }
      part_ids.push_back(i == 0 ? 0 : part_ids.back() + static_cast<int>(parts[i - 1].size()));
    }
  }

  // Which pairs go to FCL is known now: refuse those FCL cannot measure here, not during a run.
  // (Octrees are not probed: FCL measures every link geometry against them, and a replay's map
  // starts empty.)
  void checkFclSupports(std::size_t k) {
    const Obstacle& o = obstacles[k];
    if (o.shape == ObstacleShape::kPointCloud) return;
    const bool exact = !link_meshes.empty() || !parts.empty();
    if (!exact && o.shape != ObstacleShape::kMesh) return;  // closed forms
    std::vector<int> checked;  // FCL node types of the link geometries already probed
    for (std::size_t i = 0; i < capsules.size(); ++i) {
      std::vector<const fcl::CollisionGeometryd*> geometries;
      for (const MeasuredPart& p : parts.empty() ? std::vector<MeasuredPart>{} : parts[i]) geometries.push_back(p.geometry.get());
      if (parts.empty()) geometries.push_back(exact ? link_meshes[i].get() : fcl_capsules[i].get());
      for (const fcl::CollisionGeometryd* link : geometries) {
        if (std::find(checked.begin(), checked.end(), link->getNodeType()) != checked.end()) continue;
        checked.push_back(link->getNodeType());
        if (!fclSupportsPair(*link, *fcl_shapes[k])) {
          throw InputError("obstacle '" + o.name + "' (" + to_string(o.shape) + "): FCL cannot measure link '" +
                           model.links()[capsules[i].link].name + "' against it");
        }
      }
    }
  }

  // Self pairs: bodies more than one joint apart, and not disabled (given, or generated).
  void buildSelfPairs() {
    if (options.self_collision && options.generate_disabled_pairs && options.disabled_pairs.empty()) {
      options.disabled_pairs = pairNames(generateDisabledPairs(model, options));
    }
    for (const auto& [a, b] : options.disabled_pairs) {
      for (const std::string& name : {a, b}) {
        if (model.linkIndex(name) < 0 &&
            std::find(model.unmodelledLinks().begin(), model.unmodelledLinks().end(), name) ==
                model.unmodelledLinks().end()) {
          throw InputError("disabled collision pair (" + a + ", " + b + "): no link '" + name + "' in " + model.source());
        }
      }
    }
    if (!options.self_collision) return;
    for (std::size_t i = 0; i < capsules.size(); ++i) {
      for (std::size_t j = i + 1; j < capsules.size(); ++j) {
        const Link& li = model.links()[capsules[i].link];
        const Link& lj = model.links()[capsules[j].link];
        if (std::abs(li.body - lj.body) <= 1) continue;  // includes two links on the base
        bool disabled = false;
        for (const auto& [a, b] : options.disabled_pairs) {
          if ((a == li.name && b == lj.name) || (a == lj.name && b == li.name)) disabled = true;
        }
        if (!disabled) self_pairs.emplace_back(static_cast<int>(i), static_cast<int>(j));
      }
    }
  }

  // Whether clouds go through the voxel tree (either walk).
  bool treeQuery() const {
    return options.cloud_query == CloudQuery::kVoxelTree || options.cloud_query == CloudQuery::kVoxelTreeBinary;
  }

  void buildObstacle(int k) {
    const Obstacle& o = obstacles[k];
    double& bound = bounds[k];
    switch (o.shape) {
      case ObstacleShape::kSphere:
        bound = o.size.x();
        break;
      case ObstacleShape::kBox:
        bound = 0.5 * o.size.norm();
        break;
      case ObstacleShape::kCylinder:
        bound = std::hypot(o.size.x(), 0.5 * o.size.y());
        break;
      case ObstacleShape::kCapsule:
        bound = 0.5 * o.size.y() + o.size.x();
        break;
      case ObstacleShape::kMesh:
        bound = 0.0;
        for (const Eigen::Vector3d& v : o.mesh->vertices) bound = std::max(bound, v.norm());
        break;
      case ObstacleShape::kPointCloud:
        bound = kInf;
        resolutions[k] = o.cloud->resolution();
        if (options.cloud_query == CloudQuery::kVoxelIndex) indices[k].build(*o.cloud);
        if (treeQuery()) {
          trees[k].walk = options.cloud_query == CloudQuery::kVoxelTreeBinary ? VoxelTree::Walk::kBinary : VoxelTree::Walk::kWide;
          trees[k].build(*o.cloud);
        }
        break;
    }
    fcl_shapes[k] = obstacleGeometry(o);
  }

  // A witness from a point on the hull's surface and a voxel ball (centre, radius) at `distance`
  // (negative: the centre is inside the hull, and the normal is the nearest face's outward one).
  static void hullWitness(const Eigen::Vector3d& on_hull, const Eigen::Vector3d& voxel, double half, double distance,
                          Witness& w) {
    ballWitness(on_hull, voxel, half, distance, w);
  }

  // The rows of link i's convex parts against obstacle k, one a part within reach: a ball's by its
  // closed forms, a cloud's nearest voxel by the voxel index (one section a part, against the
  // part's hull), every other shape through FCL.
  void partRows(int i, int k, std::vector<Witness>& out) {
    const Obstacle& o = obstacles[static_cast<std::size_t>(k)];
    const ObstacleState& state = states[static_cast<std::size_t>(k)];
    const Eigen::Isometry3d& X_link = link_poses[static_cast<std::size_t>(i)];
    const bool sections = o.shape == ObstacleShape::kPointCloud && options.cloud_query != CloudQuery::kFclOctree;
    SupportShape other;  // GJK's core of the obstacle, when it has one; FCL's when the cores touch
    const bool core = obstacleSupport(o, state.X, other);
    for (std::size_t p = 0; p < parts[static_cast<std::size_t>(i)].size(); ++p) {
      const MeasuredPart& part = parts[static_cast<std::size_t>(i)][p];
      const Eigen::Vector3d centre = X_link * part.part.centre;
      if (apart(centre, part.part.radius, state.X.translation(), bounds[k], options.query_distance) ||
          (core && beyondReach(other, centre, part.part.radius, options.query_distance))) {
        continue;
      }
      Witness w;
      w.link = capsules[i].link;
      w.pair_id = partPairId(w.link, static_cast<std::size_t>(k), static_cast<int>(p));
      if (sections) {
        const std::size_t c = static_cast<std::size_t>(k);
        const bool tree = options.cloud_query == CloudQuery::kVoxelTree;
        const double thinning = options.cloud_thinning >= 0 ? options.cloud_thinning : 2.0 * resolutions[c];
        if (!partCloudWitness(part, X_link, tree ? &trees[c] : nullptr, tree ? nullptr : &indices[c], state.X,
                              resolutions[c], options.query_distance, thinning, stats.voxels_visited, w)) {
          continue;
        }
      } else if (o.shape == ObstacleShape::kSphere) {
        // A mesh part by GJK from last cycle's direction (its hull's vertices); a primitive, or the
        // centre on or inside the hull: the closed form.
        if (part.part.type != GeometryType::kMesh ||
            !warmWitness(partSupport(part, X_link), other, part_guesses[(part_ids[i] + p) * obstacles.size() + k], w)) {
          partBallWitness(part, X_link, state.X.translation(), o.size.x(), w);
        }
      } else if (!(core && warmWitness(partSupport(part, X_link), other, part_guesses[(part_ids[i] + p) * obstacles.size() + k], w)) &&
                 !partShapeWitness(part, X_link, *fcl_shapes[static_cast<std::size_t>(k)], state.X, *contacts, w)) {
        continue;
      }
      if (w.distance > options.query_distance) continue;
      w.obstacle_velocity_W = state.velocityAt(w.p_obstacle_W);
      out.push_back(w);
    }
  }

  // The self rows of links i and j on the run's shape: one a pair of convex parts within reach, or
  // the two convex hulls (FCL's GJK), or the two capsules (closed form).
  void selfRows(int i, int j, std::vector<Witness>& out) {
    const WorldCapsule& ci = world[i];
    const WorldCapsule& cj = world[j];
    Witness w;
    w.link = capsules[i].link;
    w.other_link = capsules[j].link;
    if (!parts.empty()) {
      const Eigen::Isometry3d &Xi = link_poses[i], &Xj = link_poses[j];
      for (std::size_t p = 0; p < parts[i].size(); ++p) {
        for (std::size_t q = 0; q < parts[j].size(); ++q) {
          const MeasuredPart &a = parts[i][p], &b = parts[j][q];
          if (apart(Xi * a.part.centre, a.part.radius, Xj * b.part.centre, b.part.radius, options.query_distance)) continue;
          Eigen::Vector3d& guess = self_guesses[(part_ids[i] + p) * part_count + part_ids[j] + q];
          if (!warmWitness(partSupport(a, Xi), partSupport(b, Xj), guess, w) &&
              !partShapeWitness(a, Xi, *b.geometry, Xj * b.X_link_geometry, *contacts, w)) {
            continue;
          }
          w.pair_id = selfPairId(part_ids[i] + static_cast<int>(p), part_ids[j] + static_cast<int>(q));
          if (w.distance <= options.query_distance) out.push_back(w);
        }
      }
      return;
    }
    w.pair_id = selfPairId(i, j);  // capsule indices: one id per pair of parts
    if (!hulls.empty()) {
      if (!fclWitness(*link_meshes[i], toFcl(link_poses[i]), *link_meshes[j], link_poses[j], ci.a, ci.b, ci.radius,
                      *contacts, w)) {
        return;
      }
    } else {
      double s, u;
      segmentSegment(ci.a, ci.b, cj.a, cj.b, s, u);
      roundWitness(ci.a + s * (ci.b - ci.a), ci.radius, cj.a + u * (cj.b - cj.a), cj.radius, ci.b - ci.a, w);
    }
    if (w.distance <= options.query_distance) out.push_back(w);
  }

  // The section number of a witness of capsule i: its part and the section of that part (< 100).
  int partSection(std::size_t i, int section) const { return capsules[i].part * 20 + section; }

  // FCL measures to a mesh's surface: an obstacle wholly inside a closed link mesh comes back apart
  // from it. When the obstacle's witness point lies inside one of the link's closed surfaces, the
  // pair is penetrating: out through the surface's nearest point, the link moving from there toward
  // the obstacle, as deep as the obstacle's deepest point (a sphere's; another shape's witness point,
  // at least as deep).
  void insideLinkMesh(int i, const Obstacle& o, const Eigen::Isometry3d& X, Witness& w) const {
    if (surfaces.empty() || !(w.distance > 0.0)) return;
    const WorldCapsule& c = world[i];
    if (Capsule{c.a, c.b, c.radius}.distance(w.p_obstacle_W) > 0.0) return;  // the capsule contains the link
    if (!surfaces[static_cast<std::size_t>(i)].contains(link_poses[i].inverse() * w.p_obstacle_W)) return;
    const Eigen::Vector3d n = w.p_obstacle_W - w.p_link_W;
    if (n.norm() > 1e-12) w.normal_W = n.normalized();
    if (o.shape == ObstacleShape::kSphere) w.p_obstacle_W = X.translation() + o.size.x() * w.normal_W;
    w.distance = -(w.p_obstacle_W - w.p_link_W).norm();
  }

  // Link capsule i against obstacle k's FCL shape at pose X (the capsule itself, or the link's exact
  // mesh).
  // A capsule's axis measured first: clear of the shape, the capsule's witness is the axis's less
  // the radius, exact in penetration too, without FCL's contacts (whose GJK objects allocate).
  bool fclPair(int i, int k, const Eigen::Isometry3d& X, Witness& w) const {
    const fcl::CollisionGeometryd& shape = *fcl_shapes[static_cast<std::size_t>(k)];
    const WorldCapsule& c = world[i];
    const bool exact = !link_meshes.empty();
    if (!exact) {
      Witness axis;
      const bool ok = fclWitness(*fcl_axes[i], capsulePose(c.a, c.b), shape, X, c.a, c.b, 0.0, *contacts, axis);
      if (ok && axis.distance > 1e-9) {
        roundWitness(axis.p_link_W, c.radius, axis.p_obstacle_W, 0.0, c.b - c.a, w);
        return std::isfinite(w.distance);
      }
    }
    const fcl::CollisionGeometryd& link_geometry = exact ? *link_meshes[i] : *fcl_capsules[i];
    const fcl::Transform3d Tc = exact ? toFcl(link_poses[i]) : capsulePose(c.a, c.b);
    const bool ok = fclWitness(link_geometry, Tc, shape, X, c.a, c.b, c.radius, *contacts, w);
    if (ok) insideLinkMesh(i, obstacles[static_cast<std::size_t>(k)], X, w);
    // A simplified link mesh's surface may lie up to its error inside the original's: the
    // distance less the error is never more than the original's (the safe side).
    if (!margins.empty()) w.distance -= margins[static_cast<std::size_t>(i)];
    return ok;
  }

  // The section witnesses of link capsule i against the cloud of obstacle k (voxel tree, or index).
  int cloudSections(int i, int k, SectionWitness* found) {
    const WorldCapsule& c = world[i];
    const ObstacleState& state = states[k];
    const double reach = options.query_distance;
    const int sections = options.cloud_sections;
    const double thinning = options.cloud_thinning >= 0 ? options.cloud_thinning : 2.0 * resolutions[k];
    int& visited = stats.voxels_visited;
    if (treeQuery()) {
      return hulls.empty() ? querySections(trees[k], c.a, c.b, c.radius, state.X, reach, sections, thinning, found, visited)
                           : querySectionsHull(trees[k], hulls[i], link_poses[i], c.a, c.b, c.radius, state.X, reach,
                                               sections, thinning, found, visited);
    }
    return hulls.empty() ? querySections(indices[k], c.a, c.b, c.radius, state.X, reach, sections, thinning, found, visited)
                         : querySectionsHull(indices[k], hulls[i], link_poses[i], c.a, c.b, c.radius, state.X, reach,
                                             sections, thinning, found, visited);
  }

  // The section witnesses of link capsule i against the cloud of obstacle k.
  void cloudWitnesses(int i, int k, std::vector<Witness>& out) {
    const WorldCapsule& c = world[i];
    const ObstacleState& state = states[k];
    SectionWitness found[16];
    const bool hull = !hulls.empty();
    const int n = cloudSections(i, k, found);
    const double half = 0.5 * resolutions[k];
    for (int s = 0; s < n; ++s) {
      Witness w;
      w.link = capsules[i].link;
      w.pair_id = obstaclePairId(capsules[i].link, static_cast<std::size_t>(k), partSection(i, found[s].section));
      if (hull) {
        // The hull's surface point against the voxel's ball; inside the hull, out along the face.
        hullWitness(found[s].on_link_W, found[s].voxel_W, half, found[s].distance, w);
      } else {
        roundWitness(found[s].on_link_W, c.radius, found[s].voxel_W, half, c.b - c.a, w);
      }
      w.obstacle_velocity_W = state.velocityAt(w.p_obstacle_W);
      out.push_back(w);
    }
  }

  void compute(const KinematicsData& data, double t, std::vector<Witness>& out) {
    stats = {};
    link_poses.resize(capsules.size());
    for (std::size_t i = 0; i < capsules.size(); ++i) {
      const Eigen::Isometry3d& X = linkPose(data, capsules[i].link);
      link_poses[i] = X;
      WorldCapsule& c = world[i];
      c.a = X * capsules[i].capsule.a;
      c.b = X * capsules[i].capsule.b;
      c.radius = capsules[i].capsule.radius;
      c.centre = 0.5 * (c.a + c.b);
      c.bound = 0.5 * (c.b - c.a).norm() + c.radius;
    }
    states.resize(obstacles.size());
    for (std::size_t k = 0; k < obstacles.size(); ++k) {
      obstacles[k].motion.state(t, states[k].X, states[k].v, states[k].omega);
    }
    for (std::size_t i = 0; i < capsules.size(); ++i) {
      const WorldCapsule& c = world[i];
      // A link fixed to the base cannot move away: no obstacle rows for it.
      if (model.links()[capsules[i].link].body < 0) continue;
      for (std::size_t k = 0; k < obstacles.size(); ++k) {
        const Obstacle& o = obstacles[k];
        const Eigen::Isometry3d& X = states[k].X;
        // Broad phase: bounding spheres (clouds use their voxel index instead).
        if ((c.centre - X.translation()).norm() - c.bound - bounds[k] > options.query_distance) {
          ++stats.pairs_culled;
          continue;
        }
        ++stats.pairs_tested;
        Witness w;
        w.link = capsules[i].link;
        w.pair_id = obstaclePairId(capsules[i].link, k, partSection(i, 0));
        bool ok = true;
        if (!parts.empty()) {
          partRows(static_cast<int>(i), static_cast<int>(k), out);
          continue;
        }
        if (!hulls.empty() && o.shape == ObstacleShape::kPointCloud && options.cloud_query != CloudQuery::kFclOctree) {
          cloudWitnesses(static_cast<int>(i), static_cast<int>(k), out);
          continue;
        }
        if (!hulls.empty() && o.shape == ObstacleShape::kSphere) {
          // A sphere against a hull: its centre's exact distance to the hull, less its radius.
          const Eigen::Vector3d centre = X.translation();
          Eigen::Vector3d on_hull;
          const double d = hulls[i].distance(link_poses[i].inverse() * centre, kInf, on_hull) - o.size.x();
          hullWitness(link_poses[i] * on_hull, centre, o.size.x(), d, w);
          if (w.distance > options.query_distance) continue;
          w.obstacle_velocity_W = states[k].velocityAt(w.p_obstacle_W);
          out.push_back(w);
          continue;
        }
        if (!link_meshes.empty()) {  // convex hulls or meshes: FCL for every shape
          ok = fclPair(static_cast<int>(i), static_cast<int>(k), X, w);
          if (!ok || w.distance > options.query_distance) continue;
          w.obstacle_velocity_W = states[k].velocityAt(w.p_obstacle_W);
          out.push_back(w);
          continue;
        }
        switch (o.shape) {
          case ObstacleShape::kBox:
          case ObstacleShape::kCylinder: {
            // Segment vs the solid in its frame; touching or inside goes to FCL's contact.
            const Eigen::Isometry3d Xi = X.inverse();
            const Eigen::Vector3d a = Xi * c.a, b = Xi * c.b;
            const Eigen::Vector3d half = 0.5 * o.size;
            double u;
            Eigen::Vector3d on_set;
            const double core =
                o.shape == ObstacleShape::kBox
                    ? segmentToBox(a, b, half, u, on_set)
                    : segmentToConvex(a, b, [&](const Eigen::Vector3d& p) { return nearestOnCylinder(p, o.size.x(), 0.5 * o.size.y()); }, u, on_set);
            if (core > 1e-9) {
              // Apart, or the capsule's surface overlaps while its axis stays outside: exact.
              roundWitness(X * (a + u * (b - a)), c.radius, X * on_set, 0.0, c.b - c.a, w);
            } else if (o.shape == ObstacleShape::kBox) {
              deepestInBox(a, b, half, c.radius, X, w);  // the axis enters the solid
            } else {
              deepestInCylinder(a, b, o.size.x(), 0.5 * o.size.y(), c.radius, X, w);
            }
            break;
          }
          case ObstacleShape::kSphere: {
            const Eigen::Vector3d centre = X.translation();
            const Eigen::Vector3d ab = c.b - c.a;
            const double u = closestOnSegment(c.a, c.b, centre);
            roundWitness(c.a + u * ab, c.radius, centre, o.size.x(), ab, w);
            break;
          }
          case ObstacleShape::kCapsule: {
            const Eigen::Vector3d oa = X * Eigen::Vector3d(0, 0, -0.5 * o.size.y());
            const Eigen::Vector3d ob = X * Eigen::Vector3d(0, 0, 0.5 * o.size.y());
            double s, u;
            segmentSegment(c.a, c.b, oa, ob, s, u);
            roundWitness(c.a + s * (c.b - c.a), c.radius, oa + u * (ob - oa), o.size.x(),
                         (c.b - c.a).cross(ob - oa).norm() > 0 ? Eigen::Vector3d((c.b - c.a).cross(ob - oa)) : Eigen::Vector3d(c.b - c.a), w);
            break;
          }
          case ObstacleShape::kPointCloud:
            if (options.cloud_query != CloudQuery::kFclOctree) {
              cloudWitnesses(static_cast<int>(i), static_cast<int>(k), out);
              continue;
            }
            ok = fclPair(static_cast<int>(i), static_cast<int>(k), X, w);
            break;
          case ObstacleShape::kMesh:
            ok = fclPair(static_cast<int>(i), static_cast<int>(k), X, w);
            break;
        }
        if (!ok || w.distance > options.query_distance) continue;
        w.obstacle_velocity_W = states[k].velocityAt(w.p_obstacle_W);
        out.push_back(w);
      }
    }
    for (auto [i, j] : self_pairs) {
      // The witness's own link is the one that moves (a base-fixed link is only ever the other).
      if (model.links()[capsules[i].link].body < 0) std::swap(i, j);
      const WorldCapsule& ci = world[i];
      const WorldCapsule& cj = world[j];
      if ((ci.centre - cj.centre).norm() - ci.bound - cj.bound > options.query_distance) {
        ++stats.pairs_culled;
        continue;
      }
      ++stats.pairs_tested;
      selfRows(i, j, out);
    }
  }
};

Proximity::Proximity(const RobotModel& model, std::vector<Obstacle> obstacles, const ProximityOptions& options)
    : impl_(new Impl(model, std::move(obstacles), options)) {
  refuseMeshesAgainstClouds(*this, model, options.link_geometry);
}
Proximity::~Proximity() = default;
Proximity::Proximity(Proximity&&) noexcept = default;

void Proximity::compute(const KinematicsData& data, double t, std::vector<Witness>& out) {
  // A moving obstacle at a NaN time is nowhere: its distances would be NaN.
  if (!std::isfinite(t)) throw InputError("t: expected a finite time (s), got " + formatNumber(t));
  impl_->compute(data, t, out);
}

void Proximity::setCloud(int index, std::shared_ptr<const OccupancyMap> map) {
  if (index < 0 || index >= static_cast<int>(impl_->obstacles.size()) ||
      impl_->obstacles[index].shape != ObstacleShape::kPointCloud) {
    throw InputError("Proximity::setCloud: obstacle " + std::to_string(index) + " is not a point cloud");
  }
  if (!map) throw InputError("Proximity::setCloud: expected a map, got none");
  impl_->obstacles[index].cloud = std::move(map);
  impl_->buildObstacle(index);
}

const std::vector<LinkCapsule>& Proximity::capsules() const { return impl_->capsules; }
const std::vector<Obstacle>& Proximity::obstacles() const { return impl_->obstacles; }
const std::vector<std::pair<int, int>>& Proximity::selfPairs() const { return impl_->self_pairs; }
const std::vector<std::pair<std::string, std::string>>& Proximity::disabledPairs() const {
  return impl_->options.disabled_pairs;
}
const ProximityStats& Proximity::stats() const { return impl_->stats; }

}  // namespace irk::geometry
