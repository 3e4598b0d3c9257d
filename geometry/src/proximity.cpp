#include "irk/geometry/proximity.hpp"

#include <cmath>
#include <string>

#include "irk/errors.hpp"
#include "proximity_cost.hpp"
#include "proximity_impl.hpp"

// The public class: the names of the link shapes, the options' check, and Proximity over its Impl
// (built in proximity_build.cpp, queried in proximity_query.cpp).

namespace irk::geometry {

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
