// irk tune's fit for Python (irk.tune, the parameter file of irk tune) and the runs of its
// evaluations (tune_run_terms, what an evaluate hook maps elsewhere: irk.campaign.tune on Dask).

#include "common.hpp"

#include <cmath>
#include <optional>

#include "irk/scenario/output.hpp"
#include "irk/scenario/run.hpp"
#include "irk/scenario/scenario.hpp"
#include "irk/scenario/tune.hpp"

namespace irk::python {

namespace {

using namespace pybind11::literals;

py::dict termsDict(const TuneTerms& t) {
  return py::dict("objective"_a = t.objective(), "tracking_position"_a = t.tracking_position,
                  "tracking_orientation"_a = t.tracking_orientation, "smoothness"_a = t.smoothness,
                  "clearance"_a = t.clearance, "modification"_a = t.modification, "position_rms"_a = t.position_rms,
                  "orientation_rms"_a = t.orientation_rms, "orientation_tracked"_a = t.orientation_tracked,
                  "jerk_rms"_a = t.jerk_rms, "min_clearance"_a = t.min_clearance, "off_hard"_a = t.off_hard,
                  "limit_excess"_a = t.limit_excess);
}

// A run of a fit's evaluation as a dict (what an evaluation hook maps, tune_run_terms runs), and back.
py::dict runDict(const TuneRun& r) {
  return py::dict("scenario"_a = r.scenario, "values"_a = r.values, "jerk_reference"_a = r.jerk_reference,
                  "sigma2_max"_a = r.sigma2_max, "duration"_a = r.duration);
}

TuneRun runOf(const py::dict& d) {
  const auto scenario = d["scenario"].cast<long long>();
  if (scenario < 0)
    throw InputError("run: scenario: expected the index of a training scenario (>= 0), got " +
                     std::to_string(scenario));
  return {static_cast<std::size_t>(scenario), d["values"].cast<ParameterSet>(), d["jerk_reference"].cast<double>(),
          d["sigma2_max"].cast<double>(), d["duration"].cast<std::optional<double>>()};
}

TuneTerms termsOf(const py::handle& d) {
  TuneTerms t;
  std::size_t k = 0;
  for (auto [key, field] : {std::pair{"tracking_position", &t.tracking_position},
                            {"tracking_orientation", &t.tracking_orientation},
                            {"smoothness", &t.smoothness},
                            {"clearance", &t.clearance},
                            {"modification", &t.modification},
                            {"position_rms", &t.position_rms},
                            {"orientation_rms", &t.orientation_rms},
                            {"jerk_rms", &t.jerk_rms},
                            {"min_clearance", &t.min_clearance},
                            {"off_hard", &t.off_hard},
                            {"limit_excess", &t.limit_excess}}) {
    *field = d[key].cast<double>();
    // A run's residuals are finite, its metrics not NaN (a clearance of nothing in reach is +inf): a
    // NaN would pass the safety check, an infinite residual fail Ceres.
    const bool residual = k++ < 5;  // the list's first five
    if (std::isnan(*field) || (residual && !std::isfinite(*field))) {
      throw std::runtime_error(std::string("tune: the evaluation hook's ") + key + " is " + formatNumber(*field));
    }
  }
  t.orientation_tracked = d["orientation_tracked"].cast<bool>();
  return t;
}

// A Python evaluation hook, (list of run dicts) -> list of terms dicts in the same order, called
// with the GIL held by the fit's thread.
std::function<std::vector<TuneTerms>(const std::vector<TuneRun>&)> evaluationHook(const py::object& evaluate) {
  return [evaluate](const std::vector<TuneRun>& runs) {
    py::gil_scoped_acquire gil;
    py::list arg;
    for (const TuneRun& r : runs) arg.append(runDict(r));
    std::vector<TuneTerms> terms;
    for (const py::handle& d : evaluate(arg)) terms.push_back(termsOf(d));
    return terms;
  };
}

py::dict tune(const py::object& scenarios, const py::object& held_out, const std::string& params, int iterations,
              const std::optional<double>& duration, const py::object& output, bool force, bool progress,
              std::int64_t max_steps, const py::object& evaluate) {
  if (!evaluate.is_none() && PyCallable_Check(evaluate.ptr()) == 0) {
    throw py::type_error("evaluate: expected a callable (runs -> their terms) or None, got " +
                         std::string(py::str(py::type::handle_of(evaluate).attr("__name__"))));
  }
  TuneOptions options;
  options.scenarios = pathListArg(scenarios);
  options.held_out = pathListArg(held_out);
  options.params = params;
  options.iterations = iterations;
  options.duration = duration;
  options.max_steps = max_steps;
  TunePlan plan(options);
  std::unique_ptr<OutputFile> file;
  if (!output.is_none()) file = std::make_unique<OutputFile>(pathArg(output), "output", kTuneMarker, force, plan.inputs());
  SignalPoll poll;
  TuneHooks hooks;
  hooks.cancelled = std::ref(poll);
  if (!evaluate.is_none()) hooks.evaluate = evaluationHook(evaluate);
  if (progress) {
    hooks.iteration = [](int iteration, bool successful, double cost, int simulations, double seconds,
                         const ParameterSet& values) {
      py::gil_scoped_acquire gil;
      py::print("iteration", iteration, successful ? "objective" : "step rejected, its objective", cost,
                "simulations", simulations, "seconds", seconds, py::cast(values), "flush"_a = true);
    };
  }
  TuneResult result;
  {
    py::gil_scoped_release release;
    result = plan.fit(hooks);
  }
  if (!result.interrupted.empty()) {
    if (!poll.signalled) throw std::runtime_error("tune: stopped " + result.interrupted);
    raiseKeyboardInterrupt("interrupted " + result.interrupted + ": nothing written");
  }
  if (file) file->write(tuneFileText(result, options, file->target().filename().string()));
  py::list rows;
  for (const TuneRow& r : result.rows) {
    rows.append(py::dict("scenario"_a = r.name, "role"_a = r.role, "before"_a = termsDict(r.before),
                         "after"_a = termsDict(r.after)));
  }
  return py::dict("parameters"_a = result.parameters, "start"_a = result.start, "fitted"_a = result.fitted,
                  "rows"_a = rows, "termination"_a = result.termination, "message"_a = result.message,
                  "iterations"_a = result.iterations, "objective_before"_a = result.initial_cost,
                  "objective_after"_a = result.final_cost, "unsafe_steps"_a = result.unsafe_steps,
                  "unsafe_held_out"_a = result.unsafe_held_out,
                  "file"_a = file ? py::object(py::str(file->target().string())) : py::object(py::none()));
}

const char* kTuneDoc = R"doc(Fits the method's parameters to scenarios, as `irk tune` does (Ceres, bounded
Levenberg-Marquardt over whole closed-loop runs; the objective's terms are in the README).

scenarios: the training scenario files (one path or several); held_out: scenarios evaluated before
    and after, never fitted; params: "a,b" (default: every parameter that matters);
    iterations: at most this many Ceres iterations; duration: simulated time per scenario.
output: a parameter file to write (irk run --params reads it); an existing one is replaced only
    when irk tune wrote it and force is set. progress: print each iteration.
evaluate: where the fit's simulations run (None: on this process's threads); a callable given the
    runs of one Ceres evaluation (a list of dicts: scenario, the index of a training scenario;
    values, jerk_reference, sigma2_max, duration) that returns, in the same order, the dict
    tune_run_terms gives for each (irk.campaign.tune maps them over a Dask cluster).

Returns a dict: parameters, start, fitted, rows (each scenario's terms before and after),
termination, message, iterations, objective_before, objective_after, file.
Ctrl-C stops the fit (KeyboardInterrupt; nothing is written).)doc";

}  // namespace

void bindTune(py::module_& m) {
  m.def("tune", &tune, py::arg("scenarios"), py::kw_only(), py::arg("held_out") = py::none(), py::arg("params") = "",
        py::arg("iterations") = 12, py::arg("duration") = py::none(), py::arg("output") = py::none(),
        py::arg("force") = false, py::arg("progress") = true, py::arg("max_steps") = kDefaultMaxSteps,
        py::arg("evaluate") = py::none(), kTuneDoc);
  m.def(
      "tune_run_terms",
      [](const Scenario& scenario, const py::dict& run) {
        const TuneRun r = runOf(run);
        TuneTerms t;
        {
          py::gil_scoped_release release;
          t = tuneRunTerms(scenario, r);
        }
        return termsDict(t);
      },
      py::arg("scenario"), py::arg("run"),
      "The terms of one run of a fit's evaluation (a dict tune's evaluate hook is given) on the scenario "
      "(read from the training scenario's file): what the fit computes for it on its own threads.");
}

}  // namespace irk::python
