#pragma once
// The reference scenes of the benchmarks (irk bench, bench/*) and the tests: the project's 7-joint
// arm at its sample configuration, eight primitive obstacles around it and a 10k-voxel cloud.

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "irk/geometry/obstacles.hpp"
#include "irk/geometry/occupancy_map.hpp"

namespace irk::reference {

/// irk7's sample configuration (7 joints), away from limits and singularities.
Eigen::VectorXd irk7SampleQ();

/// Eight primitives around irk7 at its sample configuration (3 spheres, 3 capsules, 2 boxes).
std::vector<geometry::Obstacle> benchPrimitives();

/// A 10k-voxel cloud at 2 cm: a wall, and a table top at height `table_z`.
std::shared_ptr<geometry::OccupancyMap> benchCloud(float table_z);
/// The occupied-only map of `cloud` at `resolution` (m).
std::shared_ptr<geometry::OccupancyMap> occupiedMap(const geometry::PointCloud& cloud, double resolution);

}  // namespace irk::reference
