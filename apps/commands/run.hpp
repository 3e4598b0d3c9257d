#pragma once
// `irk run`: every requested method on one scenario; per-step CSV, summary.json, a comparison table.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>

#include "irk/sim.hpp"

namespace irk::apps {

struct Scenario;
class OutputFolder;

/// The most control steps (over all methods) a run may have unless --max-steps raises it: about
/// 5.5 hours of one method at 1 ms (--duration stops at one hour: six methods of an hour at 1 ms need
/// --max-steps).
inline constexpr std::int64_t kDefaultMaxSteps = 20'000'000;

struct RunArgs {
  std::string scenario;
  std::string output;                ///< Output folder; written whole, or not at all.
  std::string methods;               ///< "a,b": overrides the scenario's list.
  std::optional<double> duration;    ///< Overrides the scenario's duration (finite, > 0).
  bool force = false;                ///< Replace an existing output folder that irk wrote.
  std::string params;                ///< A parameter file (from `irk tune`) laid over the scenario.
  std::int64_t max_steps = kDefaultMaxSteps;  ///< Refuse runs of more steps (all methods).
};

/// The size of a run, known before it starts.
struct RunSize {
  std::int64_t steps_per_method = 0;
  std::uintmax_t csv_bytes = 0;   ///< Estimate of the CSV files' size (all methods).
  std::uintmax_t bytes = 0;       ///< Estimate of the whole output (CSV, summary, figures).
};

/// Counts the steps of `scenario` and estimates what its run writes.
/// @throws InputError naming dt, duration and the estimate when there are no steps, or more than
///         `max_steps` over all methods ("--max-steps" raises the limit).
RunSize checkRunSize(const Scenario& scenario, std::int64_t max_steps);

/// @throws InputError on bad input (nothing is written then); Interrupted (interrupt.hpp) after Ctrl-C, SIGTERM or SIGHUP.
void runScenario(const RunArgs& args, std::ostream& out);

/// Wraps each method's controller (replay's stale-data guard); may be empty.
using ControllerWrapper = std::function<std::unique_ptr<VelocityController>(std::unique_ptr<VelocityController>)>;

/// Runs `methods` of `scenario` with `witnesses` into `output`'s partial folder, the CSV of each
/// method streamed as it runs, adding what `extra` returns (called once the runs are done) to
/// summary.json, then commits the folder; prints progress and the comparison table. Ctrl-C (or
/// SIGTERM, SIGHUP) stops between steps and keeps the partial folder. Shared by run and replay.
void simulateAndWrite(Scenario& scenario, const WitnessProvider& witnesses, OutputFolder& output,
                      const std::function<nlohmann::json()>& extra, std::ostream& out,
                      const ControllerWrapper& wrap = nullptr);

/// JSON text that never throws: bytes that are not UTF-8 (a path can hold any) become U+FFFD.
std::string jsonText(const nlohmann::json& j);

}  // namespace irk::apps
