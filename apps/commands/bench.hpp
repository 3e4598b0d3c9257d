#pragma once
// `irk bench`: times, in one run, the full control step and its stages for the project's 7-joint arm
// with 8 primitive obstacles and with a 10k-voxel cloud, beside KDL's pinv and wdls velocity solvers
// and FCL's octree distance query; prints medians and the ratios to the peers.

#include <memory>
#include <functional>
#include <ostream>
#include <string>

#include "irk/controller.hpp"
#include "irk/model.hpp"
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

// What runBench and runGrowth share.

/// @throws InputError naming --seconds when it is not in (0, 10].
void checkBenchSeconds(const BenchArgs& args);
/// irk7 with its tip and joint limits, from args.robots_dir (default: the source tree's robots/).
RobotModel benchIrk7(const BenchArgs& args);
/// The benchmarks' controller: every witness beyond d_S = 0, so that the step stays on the hard rung.
ControllerOptions benchControllerOptions();
/// The task twist every benchmark asks for: [v; w] in the world frame.
Vector6d benchTwist();

}  // namespace irk::apps
