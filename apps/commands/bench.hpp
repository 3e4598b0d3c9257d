#pragma once
// `irk bench`: times, in one run, the full control step and its stages for the project's 7-joint arm
// with 8 primitive obstacles and with a 10k-voxel cloud, beside KDL's pinv and wdls velocity solvers
// and FCL's octree distance query; prints medians and the ratios to the peers.

#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "irk/geometry/obstacles.hpp"

namespace irk::apps {

struct BenchArgs {
  bool json = false;          ///< Write JSON instead of the table.
  double seconds = 0.2;       ///< Time per measurement batch (each measurement takes 7 batches).
  std::string robots_dir;     ///< Where robots/irk7 lives (default: next to the executable's tree).
};

void runBench(const BenchArgs& args, std::ostream& out);

}  // namespace irk::apps
