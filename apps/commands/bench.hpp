#pragma once
// `irk bench`: times, in one run, the full control step and its stages for the project's 7-joint arm
// with 8 primitive obstacles and with a 10k-voxel cloud, beside KDL's pinv and wdls velocity solvers
// and FCL's octree distance query; prints medians and the ratios to the peers.

#include <memory>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "irk/geometry/obstacles.hpp"

namespace irk::apps {

struct BenchArgs {
  bool json = false;          ///< Write JSON instead of the table.
  double seconds = 0.2;       ///< Time per measurement batch (each measurement takes 7 batches).
  std::string robots_dir;     ///< Where robots/irk7 lives (default: next to the executable's tree).
  bool growth = false;        ///< The growth curves (runGrowth) instead of the stages.
  std::string output;         ///< --growth: also write growth.json and the charts into this folder.
  bool force = false;         ///< Replace an output folder that irk wrote.
};

void runBench(const BenchArgs& args, std::ostream& out);

/// The step's time against the number of joints (generated serial chains of 6 to 30 joints, beside
/// KDL's pinv) and against the number of obstacle rows (irk7, 0 to 64), with the fitted exponents.
void runGrowth(const BenchArgs& args, std::ostream& out);

/// Median over 7 batches of the time per call (ns), each batch about `seconds` long.
double medianNs(const std::function<void()>& call, double seconds);

}  // namespace irk::apps
