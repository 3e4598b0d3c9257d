#pragma once
// `irk run`: every requested method on one scenario; per-step CSV, summary.json, a comparison table.
// The running and writing are the scenario library's (irk/scenario/run.hpp); this is the command.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "irk/scenario/run.hpp"

namespace irk::apps {

struct RunArgs {
  std::string scenario;
  std::string output;                ///< Output folder; written whole, or not at all.
  std::string methods;               ///< "a,b": overrides the scenario's list.
  std::optional<double> duration;    ///< Overrides the scenario's duration (finite, > 0).
  bool force = false;                ///< Replace an existing output folder that irk wrote.
  std::string params;                ///< A parameter file (from `irk tune`) laid over the scenario.
  std::int64_t max_steps = kDefaultMaxSteps;  ///< Refuse runs of more steps (all methods).
  std::string figures = "png";       ///< "png", "svg" or "png,svg".
  int jobs = 1;                      ///< Methods run at once, each on its own thread (the command: the cores).
  std::string plant;                 ///< "kinematic" or "mujoco": overrides the scenario's plant; empty: its own.
  /// The values of the list options (sweep.hpp's sweepOptions(), in order: --latency, --velocity-gain,
  /// --camera-rate);
  /// one value overrides the scenario's, more run once each (a sweep).
  std::vector<std::vector<double>> sweeps;
  std::string write_mjcf;            ///< Also write the MuJoCo model of the scenario here; empty: none.
};

/// @throws InputError on bad input (nothing is written then); Interrupted (interrupt.hpp) after Ctrl-C, SIGTERM or SIGHUP.
void runScenario(const RunArgs& args, std::ostream& out);

/// writeScenarioRun with the command's progress lines, Ctrl-C (or SIGTERM, SIGHUP) stopping between
/// steps (the partial folder is kept: Interrupted says so) and the comparison table. Shared by run
/// and replay; `hooks` brings the caller's wrap, live_cloud, jobs and job_witnesses.
void simulateAndWrite(Scenario& scenario, const WitnessProvider& witnesses, OutputFolder& output,
                      const std::function<nlohmann::json()>& extra, std::ostream& out, RunHooks hooks = {},
                      const FigureFormats& formats = {});

}  // namespace irk::apps
