#include "proximity_impl.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "closest_points.hpp"
#include "irk/errors.hpp"
#include "irk/geometry/self_pairs.hpp"

// A Proximity's build: the link shapes (capsules, hulls, meshes or convex parts), the obstacles'
// structures (a cloud's voxel index or tree, FCL's geometry), the checks that FCL can measure each
// pair, and the self pairs.

namespace irk::geometry {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A primitive's size in the URDF's words: "sphere of radius 0", "box of size 0 0 0.3".
std::string describeSize(const CollisionElement& e) {
  switch (e.type) {
    case GeometryType::kSphere:
      return "sphere of radius " + formatNumber(e.size.x());
    case GeometryType::kCylinder:
      return "cylinder of radius " + formatNumber(e.size.x()) + " and length " + formatNumber(e.size.y());
    case GeometryType::kBox:
      return "box of size " + formatNumber(e.size.x()) + " " + formatNumber(e.size.y()) + " " +
             formatNumber(e.size.z());
    case GeometryType::kMesh:
      break;
  }
  return "mesh";
}

}  // namespace

using namespace detail;

Proximity::Impl::Impl(const RobotModel& m, std::vector<Obstacle> obs, const ProximityOptions& o)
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
        points = {Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                  Eigen::Vector3d::UnitZ()};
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

const Link& Proximity::Impl::linkWithSurface(std::size_t i) const {
  const Link& link = model.links()[static_cast<std::size_t>(capsules[i].link)];
  if (link.body >= 0 && std::none_of(link.collisions.begin(), link.collisions.end(), hasSurface)) {
    throw InputError(model.source() + ": link '" + link.name + "': none of its collision elements has a surface (" +
                     describeSize(link.collisions[0]) +
                     "; a box needs two sizes > 0, a sphere or cylinder a radius > 0): the " +
                     to_string(options.link_geometry) + " link shape has nothing to measure");
  }
  return link;
}

void Proximity::Impl::buildParts() {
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

void Proximity::Impl::checkFclSupports(std::size_t k) {
  const Obstacle& o = obstacles[k];
  if (o.shape == ObstacleShape::kPointCloud) return;
  const bool exact = !link_meshes.empty() || !parts.empty();
  if (!exact && o.shape != ObstacleShape::kMesh) return;  // closed forms
  std::vector<int> checked;                               // FCL node types of the link geometries already probed
  for (std::size_t i = 0; i < capsules.size(); ++i) {
    std::vector<const fcl::CollisionGeometryd*> geometries;
    for (const MeasuredPart& p : parts.empty() ? std::vector<MeasuredPart>{} : parts[i])
      geometries.push_back(p.geometry.get());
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

void Proximity::Impl::buildSelfPairs() {
  if (options.self_collision && options.generate_disabled_pairs && options.disabled_pairs.empty()) {
    options.disabled_pairs = pairNames(generateDisabledPairs(model, options));
  }
  for (const auto& [a, b] : options.disabled_pairs) {
    for (const std::string& name : {a, b}) {
      if (model.linkIndex(name) < 0 && std::find(model.unmodelledLinks().begin(), model.unmodelledLinks().end(),
                                                 name) == model.unmodelledLinks().end()) {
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

bool Proximity::Impl::treeQuery() const {
  return options.cloud_query == CloudQuery::kVoxelTree || options.cloud_query == CloudQuery::kVoxelTreeBinary;
}

void Proximity::Impl::buildObstacle(int k) {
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
        trees[k].walk =
            options.cloud_query == CloudQuery::kVoxelTreeBinary ? VoxelTree::Walk::kBinary : VoxelTree::Walk::kWide;
        trees[k].build(*o.cloud);
      }
      break;
  }
  fcl_shapes[k] = obstacleGeometry(o);
}

}  // namespace irk::geometry
