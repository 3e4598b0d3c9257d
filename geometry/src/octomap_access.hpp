#pragma once
// Internal: the OctoMap tree behind an OccupancyMap, for the FCL reference query.

#include <octomap/OcTree.h>

#include <memory>

#include "irk/geometry/occupancy_map.hpp"

namespace irk::geometry {

struct OccupancyMapAccess {
  static std::shared_ptr<const octomap::OcTree> tree(const OccupancyMap& map);
};

}  // namespace irk::geometry
