#pragma once
// `irk run`: every requested method on one scenario; per-step CSV, summary.json, a comparison table.

#include <nlohmann/json.hpp>

#include <functional>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <string>

#include "irk/sim.hpp"

namespace irk::apps {

struct RunArgs {
  std::string scenario;
  std::string output;      ///< Output folder; written whole, or not at all.
  std::string methods;     ///< "a,b": overrides the scenario's list.
  double duration = 0.0;   ///< > 0: overrides the scenario's duration.
  bool force = false;      ///< Replace an existing output folder.
  std::string params;      ///< A parameter file (from `irk tune`) laid over the scenario.
};

/// Thrown when Ctrl-C stopped a run; the message says what was kept.
class RunInterrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// @throws InputError on bad input (nothing is written then); RunInterrupted after Ctrl-C.
void runScenario(const RunArgs& args, std::ostream& out);

struct Scenario;

/// Wraps each method's controller (replay's stale-data guard); may be empty.
using ControllerWrapper = std::function<std::unique_ptr<VelocityController>(std::unique_ptr<VelocityController>)>;

/// Runs `methods` of `scenario` with `witnesses` and writes DIR whole (DIR.partial first), adding
/// what `extra` returns (called once the runs are done) to summary.json; prints progress and the
/// comparison table. Shared by run and replay.
void simulateAndWrite(Scenario& scenario, const WitnessProvider& witnesses, const std::string& output,
                      bool force, const std::function<nlohmann::json()>& extra, std::ostream& out,
                      const ControllerWrapper& wrap = nullptr);

}  // namespace irk::apps
