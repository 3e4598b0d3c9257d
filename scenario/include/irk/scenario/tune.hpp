#pragma once
/// @file
/// Fitting the method's smoothing, singularity and gain parameters to scenarios with Ceres
/// (bounded Levenberg-Marquardt over whole closed-loop simulations): the objective, the plan read
/// and checked before the fit, and the fit. `irk tune` and the Python module's irk.tune print and
/// write what it returns.

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "irk/scenario/params.hpp"
#include "irk/scenario/run.hpp"

namespace irk {

/// The first line of every parameter file a fit writes: only such a file may be replaced.
inline constexpr const char* kTuneMarker = "# written by irk tune";

/// What to fit, to what.
struct TuneOptions {
  std::vector<std::string> scenarios;  ///< Training scenario files (at least one).
  std::vector<std::string> held_out;   ///< Evaluated before and after, never fitted.
  std::string params;                  ///< "a,b": the parameters to fit; empty: every one that matters.
  int iterations = 12;                 ///< Ceres iterations at most (1..1000).
  std::optional<double> duration;      ///< Simulated time per scenario (default: each one's).
  std::int64_t max_steps = kDefaultMaxSteps;  ///< Refuse a scenario of more steps (all its methods).
  /// Simulations run at once (each on its own thread, with its own geometry), 1..256: the
  /// finite-difference runs of each Jacobian. The fit is the same for any number.
  int jobs = 1;
};

/// The residuals of one scenario's run (the objective is half their sum of squares over the
/// training scenarios); see the README for the scales.
struct TuneTerms {
  double tracking_position = 0, tracking_orientation = 0, smoothness = 0, clearance = 0, modification = 0;
  double objective() const;
  // The metrics behind them, as measured.
  double position_rms = 0, orientation_rms = 0, jerk_rms = 0, min_clearance = 0, off_hard = 0;
  /// How far the run went beyond a limit: the largest of the position violation (rad or m) and of
  /// the velocity, acceleration and jerk ratios' excess over 1; 0 within every limit.
  double limit_excess = 0;
  bool orientation_tracked = false;
};

/// One scenario before and after the fit.
struct TuneRow {
  std::string name, role;  ///< The scenario's name; "train" or "held out".
  TuneTerms before, after;
};

/// What a fit produced.
struct TuneResult {
  std::vector<std::string> parameters;  ///< The names fitted.
  ParameterSet start, fitted;           ///< The first training scenario's values, and the fit's.
  std::vector<TuneRow> rows;            ///< Training scenarios first, then the held-out ones.
  std::string termination;              ///< Ceres' termination type ("CONVERGENCE", ...).
  std::string message;                  ///< Ceres' word on it.
  int iterations = 0;
  double initial_cost = 0, final_cost = 0;
  /// The safety constraint of the fit: a step whose training runs come closer than min(d_S, the
  /// scenario's own clearance) or go beyond a limit more than the scenario's own parameters did is
  /// rejected (Ceres shrinks its trust region). How many were, and, when a held-out run of the
  /// fitted set breaks the same bound, which one: the start's values are then the result.
  int unsafe_steps = 0;
  std::string unsafe_held_out;
  /// `cancelled` stopped it: "before the fit", "during the fit" or "after the fit" (in the runs
  /// with the fitted values); nothing else is then valid.
  std::string interrupted;
};

/// One simulation of a fit's evaluation: training scenario `scenario` (its index in
/// TuneOptions::scenarios) with `values` laid over its parameters, measured as the fit measures it.
/// It carries everything tuneRunTerms needs besides the scenario, so it may run in another process.
struct TuneRun {
  std::size_t scenario = 0;
  ParameterSet values;
  double jerk_reference = 1.0;     ///< The jerk RMS of the scenario's own run: the smoothness term's unit.
  double sigma2_max = 0.0;         ///< The geometry reaches as far as the largest sigma2 the fit may try.
  std::optional<double> duration;  ///< TuneOptions::duration.
};

/// The terms of `run` on `scenario` (as read from its file; it is not changed), as a fit's
/// evaluation computes them: what an evaluation hook runs for each run, wherever it runs.
TuneTerms tuneRunTerms(const Scenario& scenario, const TuneRun& run, const std::function<bool()>& cancelled = {});

/// What the caller may watch or stop. Every member may be empty.
struct TuneHooks {
  /// Once the plan is built and the "before" runs are about to start.
  std::function<void(const std::vector<std::string>& parameters, std::size_t training, std::size_t held_out)> started;
  /// After each Ceres iteration: its number, whether its step was taken, the objective, the
  /// simulations so far, the seconds so far and the parameters of the iterate.
  std::function<void(int iteration, bool successful, double objective, int simulations, double seconds,
                     const ParameterSet& values)>
      iteration;
  std::function<bool()> cancelled;  ///< Polled every step of every simulation.
  /// Runs the simulations of one Ceres evaluation (the point and, for a Jacobian, its
  /// finite-difference neighbours, each on every training scenario) and returns each run's terms in
  /// the order given (tuneRunTerms of each, e.g. on other machines). Empty: TuneOptions::jobs
  /// local threads. The fit is the same either way; what it throws stops the fit and is rethrown.
  std::function<std::vector<TuneTerms>(const std::vector<TuneRun>& runs)> evaluate;
};

/// A fit read and checked (the scenarios, the parameters and their bounds) before it runs: a fit of
/// minutes never ends in bad input.
class TunePlan {
 public:
  /// @throws InputError for a bad option, scenario or parameter name, or when no parameter matters.
  explicit TunePlan(const TuneOptions& options);
  ~TunePlan();
  TunePlan(TunePlan&&) noexcept;
  /// Every file the scenarios made irk read (an output may be none of them).
  const std::vector<std::string>& inputs() const;
  /// The names of the parameters to fit.
  const std::vector<std::string>& parameters() const;
  /// Runs every scenario with its own parameters, fits, runs every scenario with the fitted ones.
  /// @throws std::runtime_error when Ceres fails.
  TuneResult fit(const TuneHooks& hooks = {});

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The text of the parameter file of `result` (irk run --params reads it), whose comment names the
/// training and held-out scenarios and the objective; `file_name` is the name it is written as.
std::string tuneFileText(const TuneResult& result, const TuneOptions& options, const std::string& file_name);

}  // namespace irk
