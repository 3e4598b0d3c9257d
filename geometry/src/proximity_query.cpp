#include "proximity_impl.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "closest_points.hpp"

// A Proximity's query: the broad phase and the dispatch of each pair to its kernel. The kernels live
// in closest_points (closed forms and depth searches), voxel_index and voxel_tree (clouds),
// part_proximity (convex parts) and fcl_bridge (meshes, octrees, exact link meshes).

namespace irk::geometry {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

using namespace detail;

void Proximity::Impl::hullWitness(const Eigen::Vector3d& on_hull, const Eigen::Vector3d& voxel, double half,
                                  double distance, Witness& w) {
  ballWitness(on_hull, voxel, half, distance, w);
}

void Proximity::Impl::partRows(int i, int k, std::vector<Witness>& out) {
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
    } else if (!(core && warmWitness(partSupport(part, X_link), other,
                                     part_guesses[(part_ids[i] + p) * obstacles.size() + k], w)) &&
               !partShapeWitness(part, X_link, *fcl_shapes[static_cast<std::size_t>(k)], state.X, *contacts, w)) {
      continue;
    }
    if (w.distance > options.query_distance) continue;
    w.obstacle_velocity_W = state.velocityAt(w.p_obstacle_W);
    out.push_back(w);
  }
}

void Proximity::Impl::selfRows(int i, int j, std::vector<Witness>& out) {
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
        if (apart(Xi * a.part.centre, a.part.radius, Xj * b.part.centre, b.part.radius, options.query_distance))
          continue;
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

void Proximity::Impl::insideLinkMesh(int i, const Obstacle& o, const Eigen::Isometry3d& X, Witness& w) const {
  if (surfaces.empty() || !(w.distance > 0.0)) return;
  const WorldCapsule& c = world[i];
  if (Capsule{c.a, c.b, c.radius}.distance(w.p_obstacle_W) > 0.0) return;  // the capsule contains the link
  if (!surfaces[static_cast<std::size_t>(i)].contains(link_poses[i].inverse() * w.p_obstacle_W)) return;
  const Eigen::Vector3d n = w.p_obstacle_W - w.p_link_W;
  if (n.norm() > 1e-12) w.normal_W = n.normalized();
  if (o.shape == ObstacleShape::kSphere) w.p_obstacle_W = X.translation() + o.size.x() * w.normal_W;
  w.distance = -(w.p_obstacle_W - w.p_link_W).norm();
}

bool Proximity::Impl::fclPair(int i, int k, const Eigen::Isometry3d& X, Witness& w) const {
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

int Proximity::Impl::cloudSections(int i, int k, SectionWitness* found) {
  const WorldCapsule& c = world[i];
  const ObstacleState& state = states[k];
  const double reach = options.query_distance;
  const int sections = options.cloud_sections;
  const double thinning = options.cloud_thinning >= 0 ? options.cloud_thinning : 2.0 * resolutions[k];
  int& visited = stats.voxels_visited;
  if (treeQuery()) {
    return hulls.empty()
               ? querySections(trees[k], c.a, c.b, c.radius, state.X, reach, sections, thinning, found, visited)
               : querySectionsHull(trees[k], hulls[i], link_poses[i], c.a, c.b, c.radius, state.X, reach, sections,
                                   thinning, found, visited);
  }
  return hulls.empty()
             ? querySections(indices[k], c.a, c.b, c.radius, state.X, reach, sections, thinning, found, visited)
             : querySectionsHull(indices[k], hulls[i], link_poses[i], c.a, c.b, c.radius, state.X, reach, sections,
                                 thinning, found, visited);
}

void Proximity::Impl::cloudWitnesses(int i, int k, std::vector<Witness>& out) {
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

void Proximity::Impl::placeLinks(const KinematicsData& data) {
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
}

bool Proximity::Impl::capsuleWitness(int i, int k, Witness& w) const {
  const WorldCapsule& c = world[static_cast<std::size_t>(i)];
  const Obstacle& o = obstacles[static_cast<std::size_t>(k)];
  const Eigen::Isometry3d& X = states[static_cast<std::size_t>(k)].X;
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
              : segmentToConvex(
                    a, b, [&](const Eigen::Vector3d& p) { return nearestOnCylinder(p, o.size.x(), 0.5 * o.size.y()); },
                    u, on_set);
      if (core > 1e-9) {
        // Apart, or the capsule's surface overlaps while its axis stays outside: exact.
        roundWitness(X * (a + u * (b - a)), c.radius, X * on_set, 0.0, c.b - c.a, w);
      } else if (o.shape == ObstacleShape::kBox) {
        deepestInBox(a, b, half, c.radius, X, w);  // the axis enters the solid
      } else {
        deepestInCylinder(a, b, o.size.x(), 0.5 * o.size.y(), c.radius, X, w);
      }
      return true;
    }
    case ObstacleShape::kSphere: {
      const Eigen::Vector3d centre = X.translation();
      const Eigen::Vector3d ab = c.b - c.a;
      const double u = closestOnSegment(c.a, c.b, centre);
      roundWitness(c.a + u * ab, c.radius, centre, o.size.x(), ab, w);
      return true;
    }
    case ObstacleShape::kCapsule: {
      const Eigen::Vector3d oa = X * Eigen::Vector3d(0, 0, -0.5 * o.size.y());
      const Eigen::Vector3d ob = X * Eigen::Vector3d(0, 0, 0.5 * o.size.y());
      double s, u;
      segmentSegment(c.a, c.b, oa, ob, s, u);
      const Eigen::Vector3d across = (c.b - c.a).cross(ob - oa);
      roundWitness(c.a + s * (c.b - c.a), c.radius, oa + u * (ob - oa), o.size.x(),
                   across.norm() > 0 ? across : Eigen::Vector3d(c.b - c.a), w);
      return true;
    }
    case ObstacleShape::kPointCloud:  // through FCL's octree (the voxel structures go by sections)
    case ObstacleShape::kMesh:
      return fclPair(i, k, X, w);
  }
  return false;
}

void Proximity::Impl::obstacleRows(int i, int k, std::vector<Witness>& out) {
  const Obstacle& o = obstacles[static_cast<std::size_t>(k)];
  const ObstacleState& state = states[static_cast<std::size_t>(k)];
  if (!parts.empty()) return partRows(i, k, out);
  const bool capsules_or_hulls = link_meshes.empty() || !hulls.empty();  // not the exact meshes
  if (o.shape == ObstacleShape::kPointCloud && options.cloud_query != CloudQuery::kFclOctree && capsules_or_hulls) {
    return cloudWitnesses(i, k, out);  // the nearest voxel of each section
  }
  Witness w;
  w.link = capsules[static_cast<std::size_t>(i)].link;
  w.pair_id = obstaclePairId(w.link, static_cast<std::size_t>(k), partSection(static_cast<std::size_t>(i), 0));
  if (!hulls.empty() && o.shape == ObstacleShape::kSphere) {
    // A sphere against a hull: its centre's exact distance to the hull, less its radius.
    const Eigen::Vector3d centre = state.X.translation();
    const Eigen::Isometry3d& X_link = link_poses[static_cast<std::size_t>(i)];
    Eigen::Vector3d on_hull;
    const double d = hulls[static_cast<std::size_t>(i)].distance(X_link.inverse() * centre, kInf, on_hull) - o.size.x();
    hullWitness(X_link * on_hull, centre, o.size.x(), d, w);
  } else if (!link_meshes.empty()) {  // convex hulls or meshes: FCL for every shape
    if (!fclPair(i, k, state.X, w)) return;
  } else if (!capsuleWitness(i, k, w)) {
    return;
  }
  if (w.distance > options.query_distance) return;
  w.obstacle_velocity_W = state.velocityAt(w.p_obstacle_W);
  out.push_back(w);
}

void Proximity::Impl::compute(const KinematicsData& data, double t, std::vector<Witness>& out) {
  stats = {};
  placeLinks(data);
  states.resize(obstacles.size());
  for (std::size_t k = 0; k < obstacles.size(); ++k) {
    obstacles[k].motion.state(t, states[k].X, states[k].v, states[k].omega);
  }
  for (std::size_t i = 0; i < capsules.size(); ++i) {
    const WorldCapsule& c = world[i];
    // A link fixed to the base cannot move away: no obstacle rows for it.
    if (model.links()[capsules[i].link].body < 0) continue;
    for (std::size_t k = 0; k < obstacles.size(); ++k) {
      // Broad phase: bounding spheres (clouds use their voxel index instead).
      if ((c.centre - states[k].X.translation()).norm() - c.bound - bounds[k] > options.query_distance) {
        ++stats.pairs_culled;
        continue;
      }
      ++stats.pairs_tested;
      obstacleRows(static_cast<int>(i), static_cast<int>(k), out);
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

}  // namespace irk::geometry
