#include "proximity_cost.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "irk/errors.hpp"

namespace irk::geometry {

void refuseMeshesAgainstClouds(Proximity& proximity, const RobotModel& model, LinkGeometry geometry) {
  if (geometry != LinkGeometry::kExactMeshes) return;
  const std::vector<Obstacle>& obstacles = proximity.obstacles();
  const auto cloud = std::find_if(obstacles.begin(), obstacles.end(),
                                  [](const Obstacle& o) { return o.shape == ObstacleShape::kPointCloud; });
  if (cloud == obstacles.end()) return;
  std::string cost = "not measured: its map is empty";
  if (cloud->cloud->numOccupied() > 0) {
    KinematicsData data(model);
    forwardKinematics(model, data, model.neutralConfiguration());
    std::vector<Witness> out;
    const auto start = std::chrono::steady_clock::now();
    proximity.compute(data, 0.0, out);
    const double ms = 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    cost = "one proximity query took " + formatNumber(std::round(10.0 * ms) / 10.0) + " ms at the neutral configuration";
  }
  throw InputError("link_geometry mesh against the point cloud obstacle '" + cloud->name + "' (" +
                   std::to_string(cloud->cloud->numOccupied()) +
                   " voxels): FCL's octree distance to the link meshes grows with the voxels, hundreds of ms a query "
                   "on thousands (here " + cost + "); use convex_parts, convex, capsules or capsule with clouds");
}

double queryCost(Proximity& proximity, const KinematicsData& data) {
  using Clock = std::chrono::steady_clock;
  std::vector<Witness> out;
  double least = std::numeric_limits<double>::infinity(), total = 0.0;
  for (int k = 0; k < 5 && total < 1.0; ++k) {
    out.clear();
    const Clock::time_point start = Clock::now();
    proximity.compute(data, 0.0, out);
    const double s = std::chrono::duration<double>(Clock::now() - start).count();
    least = std::min(least, s);
    total += s;
  }
  return least;
}

}  // namespace irk::geometry
