#pragma once
// `irk soak`: many control cycles of the method on a scenario's robot with random reachable
// targets and random moving obstacles (spheres, a box, a point cloud that changes), checking every
// cycle: finite commands, joint limits after integration, clearance below d_S only where the step
// says so, resident memory after warm-up, and the step-time distribution.

#include <nlohmann/json.hpp>

#include <ostream>
#include <string>

namespace irk::apps {

struct SoakArgs {
  std::string scenario;           ///< Robot, initial q and controller parameters come from it.
  long cycles = 1000000;
  unsigned seed = 1;
  double acceleration = 10.0;     ///< For joints without an acceleration limit (rad/s², m/s²).
  std::string json;               ///< Write the report here too.
  bool force = false;             ///< Replace an existing report that irk soak wrote.
};

/// Runs the soak, prints the report and returns it. Exit status: the caller fails the run
/// (std::runtime_error) when a check failed; the report says which.
nlohmann::json runSoak(const SoakArgs& args, std::ostream& out);

}  // namespace irk::apps
