#pragma once
// What every witness of a pair carries besides its geometry (internal to geometry): a pair id that
// stays the same from step to step (VPCM latches its P_C by it), and the obstacle point's velocity.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

namespace irk::geometry::detail {

/// Link `link` against obstacle `obstacle`; `section` numbers the witnesses of one pair (a cloud's
/// sections of the link axis, < 100).
inline std::int64_t obstaclePairId(int link, std::size_t obstacle, int section = 0) {
  return (static_cast<std::int64_t>(link) + 1) * 1000000 + static_cast<std::int64_t>(obstacle + 1) * 100 + section;
}

/// Part `part` of link `link` (the convex_parts shape) against obstacle `obstacle`, `section` as
/// above: above every obstaclePairId (links < 1000).
inline std::int64_t partPairId(int link, std::size_t obstacle, int part, int section = 0) {
  return (static_cast<std::int64_t>(link) + 1) * 1000000000 + static_cast<std::int64_t>(obstacle + 1) * 100000 +
         static_cast<std::int64_t>(part) * 100 + section;
}

/// Link `link` against link `other` (negative: self pairs never meet obstacle pairs).
inline std::int64_t selfPairId(int link, int other) {
  return -((static_cast<std::int64_t>(link) + 1) * 1000 + other + 1);
}

/// An obstacle's pose and twist at the time of a query (v of the frame origin and ω, world).
struct ObstacleState {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  Eigen::Vector3d v = Eigen::Vector3d::Zero(), omega = Eigen::Vector3d::Zero();
  /// The velocity of the obstacle point at p (world): v + ω × (p − origin).
  Eigen::Vector3d velocityAt(const Eigen::Vector3d& p) const { return v + omega.cross(p - X.translation()); }
};

}  // namespace irk::geometry::detail
