#pragma once
/// @file
/// Running a scenario's methods: in memory (every logged row kept, for a script or a notebook) or
/// into an output folder (one CSV per method streamed as it runs, summary.json and the figures).
/// The `irk run` and `irk replay` commands and the Python module are built on these.

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "irk/geometry/proximity.hpp"
#include "irk/plant/camera_witnesses.hpp"
#include "irk/scenario/figures.hpp"
#include "irk/scenario/view.hpp"
#include "irk/sim.hpp"

namespace irk {

struct Scenario;
class OutputFolder;

/// The most control steps (over all methods) a run may have unless the caller raises it: about
/// 5.5 hours of one method at 1 ms.
inline constexpr std::int64_t kDefaultMaxSteps = 20'000'000;

/// The size of a run, known before it starts.
struct RunSize {
  std::int64_t steps_per_method = 0;
  std::uintmax_t csv_bytes = 0;  ///< Estimate of the CSV files' size (all methods).
  std::uintmax_t bytes = 0;      ///< Estimate of the whole output (CSV, summary, figures).
};

/// Counts the steps of `scenario` and estimates what its run writes.
/// @throws InputError naming dt, duration and the estimate when there are no steps, or more than
///         `max_steps` over all methods.
RunSize checkRunSize(const Scenario& scenario, std::int64_t max_steps);

/// The column names of a method's CSV, in order: t, q0.., qdot0.., x_d, y_d, z_d, x, y, z,
/// position_error, orientation_error, sigma_min, min_distance, clearance_LINK.., rung, binding,
/// status, rows, obstacle_rows, singular_directions, solve_time_us (docs/scenario.md).
std::vector<std::string> logColumns(const RobotModel& model);

/// Calls `number(double)` or `text(const char*)` for each cell of `row`, in logColumns order (the
/// rung, the binding families and the status are text; every other cell a number).
template <class Number, class Text>
void visitLogRow(const LogRow& row, Number&& number, Text&& text);

/// Each method's metrics as summary.json holds them (null where there is nothing to measure).
nlohmann::json metricsJson(const Metrics& metrics, const RobotModel& model);

/// JSON text that never throws: bytes that are not UTF-8 (a path can hold any) become U+FFFD.
std::string jsonText(const nlohmann::json& j);

/// The witnesses of `proximity` for the simulation (it must outlive the provider).
WitnessProvider proximityWitnesses(geometry::Proximity& proximity);

/// The warning that the run's `proximity` cannot keep the control rate: one query of it at
/// robot.initial_q (queryCost) takes longer than the control step; "" when it keeps it (or has no
/// obstacle). Timed on the proximity the run uses, by every door: irk run and irk replay print it
/// before the run, Python's run_scenario issues it as a RuntimeWarning.
std::string rateWarning(const Scenario& scenario, geometry::Proximity& proximity);

/// Wraps each method's controller (replay's stale-data guard).
using ControllerWrapper = std::function<std::unique_ptr<VelocityController>(std::unique_ptr<VelocityController>)>;

/// What a caller may watch or change while the methods run. Every member may be empty. With
/// `jobs` > 1 the hooks are called from the jobs' threads, one at a time (`cancelled` and `rows`'
/// handlers excepted: those must be safe to call from any thread).
struct RunHooks {
  std::function<void(const std::string& method)> started;                   ///< Before a method.
  std::function<void(const SimulationResult& result, double seconds)> finished;  ///< After it.
  /// The methods run on up to `jobs` threads at once, each with its own witnesses from
  /// `job_witnesses` (a proximity is not shared between threads), when both are given; else one
  /// after another with the witnesses given to the run. Every method's result is the same either way.
  int jobs = 1;
  std::function<WitnessProvider()> job_witnesses;
  std::function<void()> drawing;    ///< Before the figures are drawn (folder runs only).
  std::function<bool()> cancelled;  ///< Polled every step: true stops the run there.
  /// In-memory runs: the handler of each method's rows, as they are computed (given, the rows are
  /// not kept in the result's log).
  std::function<std::function<void(const LogRow&)>(const std::string& method)> rows;
  ControllerWrapper wrap;
  /// Folder runs of a replay: the map it feeds the controller now (the viewer shows it per frame;
  /// the methods then run one after another).
  std::function<std::shared_ptr<const geometry::OccupancyMap>()> live_cloud;
};

/// How many threads the methods of `scenario` run on with `hooks` (1: one after another).
int methodJobs(const Scenario& scenario, const RunHooks& hooks);

/// What a run produced.
struct ScenarioRun {
  /// One per method that ran, in the scenario's order. In memory every row is in `log` (unless
  /// RunHooks::rows takes them); in a folder run `log` holds a bounded share of them (every row up
  /// to 32768 steps, then every k-th).
  std::vector<SimulationResult> results;
  nlohmann::json summary;               ///< What summary.json holds.
  bool interrupted = false;             ///< `cancelled` stopped it (the last method is cut short).
  std::vector<std::string> figures;     ///< PNG file names in folder/plots (folder runs only).
  std::filesystem::path folder;         ///< Where it was written (folder runs only).
  /// view.html (folder runs, when irk was built with the viewer).
  std::optional<ViewFile> view;
  /// With perception: camera, what each method's depth camera gave, frame by frame, in the
  /// scenario's order of methods (a method that did not run: nullopt); empty without the camera.
  /// writeScenarioRun draws these in view.html (ViewExtras::camera_logs).
  std::vector<std::optional<CameraFrameLog>> camera_logs;
};

/// With perception: camera, the table of what each method's camera gave (frames, unused ones,
/// points seen and removed by the self-filter per frame, steps braked on stale maps), a row a
/// method, after a blank line; "" otherwise.
std::string perceptionTable(const ScenarioRun& run);

/// Runs every method of `scenario` with `witnesses` and keeps every row in memory.
/// @throws InputError when the scenario's options do not fit its model.
ScenarioRun runScenarioMethods(const Scenario& scenario, const WitnessProvider& witnesses, const RunHooks& hooks = {});

/// Runs every method of `scenario` into `output`'s partial folder, each method's CSV streamed as it
/// runs, adds what `extra` returns (called once the runs are done) to summary.json, draws the
/// figures (in `formats`) and the viewer (view.html) and commits the folder. When `hooks.cancelled` stops it, the partial folder (with
/// summary.json) is kept uncommitted and the result says `interrupted`.
/// @throws InputError as runScenarioMethods; std::runtime_error when the disk refuses a write.
ScenarioRun writeScenarioRun(const Scenario& scenario, const WitnessProvider& witnesses, OutputFolder& output,
                             const std::function<nlohmann::json()>& extra = nullptr, const RunHooks& hooks = {},
                             const FigureFormats& formats = {});

// ---- implementation of the template ----

template <class Number, class Text>
void visitLogRow(const LogRow& row, Number&& number, Text&& text) {
  number(row.t);
  for (Eigen::Index i = 0; i < row.q.size(); ++i) number(row.q[i]);
  for (Eigen::Index i = 0; i < row.qdot.size(); ++i) number(row.qdot[i]);
  for (int k = 0; k < 3; ++k) number(row.p_desired[k]);
  for (int k = 0; k < 3; ++k) number(row.p_actual[k]);
  number(row.position_error);
  number(row.orientation_error);
  number(row.sigma_min);
  number(row.min_distance);
  for (double c : row.link_clearance) number(c);
  text(to_string(row.rung));
  text(bindingToString(row.binding).c_str());
  text(to_string(row.status));
  number(static_cast<double>(row.rows));
  number(static_cast<double>(row.obstacle_rows));
  number(static_cast<double>(row.singular_directions));
  number(row.solve_time_us);
}

}  // namespace irk
