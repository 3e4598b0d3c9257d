#include "irk/scenario/tune.hpp"

#include <ceres/ceres.h>
#include <glog/logging.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>

#include "irk/errors.hpp"
#include "irk/geometry/proximity.hpp"
#include "irk/scenario/scenario.hpp"
#include "irk/scenario/text.hpp"
#include "parallel.hpp"

namespace irk {

namespace fs = std::filesystem;
namespace {

// Scales of the objective's terms (README, "irk tune").
constexpr double kPositionScale = 0.005;    // 5 mm of RMS position error
constexpr double kOrientationScale = 0.05;  // 0.05 rad of RMS orientation error
constexpr double kClearanceScale = 0.001;   // each mm inside d_S
constexpr double kModificationWeight = 3.0; // all steps off the hard rung
constexpr double kFdStep = 0.02;            // central differences, in the unit box of the variables

struct Case {
  Scenario scenario;
  std::vector<std::unique_ptr<geometry::Proximity>> proximity;  // one a job
  double jerk_reference = 1.0;  // jerk RMS with the scenario's own parameters
  bool orientation = false;
};

// One fitted parameter, mapped from z in [0, 1]: log-scaled between lo and hi, linear for kappa,
// and sigma1 as the fraction sigma1/sigma2 in [0.1, 0.9] (so that sigma1 < sigma2 always holds).
struct Variable {
  std::string name;
  double lo, hi;
  bool logarithmic;
  double value(double z) const {
    z = std::clamp(z, 0.0, 1.0);
    return logarithmic ? lo * std::pow(hi / lo, z) : lo + (hi - lo) * z;
  }
  double unit(double v) const {
    const double z = logarithmic ? std::log(v / lo) / std::log(hi / lo) : (v - lo) / (hi - lo);
    return std::clamp(z, 0.0, 1.0);
  }
};

ParameterSet toParameters(const std::vector<Variable>& vars, const double* z, const ParameterSet& start) {
  ParameterSet p;
  double sigma2 = start.at("sigma2");
  for (std::size_t i = 0; i < vars.size(); ++i) {
    if (vars[i].name == "sigma2") sigma2 = vars[i].value(z[i]);
  }
  double ratio = start.at("sigma1") / start.at("sigma2");
  for (std::size_t i = 0; i < vars.size(); ++i) {
    if (vars[i].name == "sigma1") ratio = vars[i].value(z[i]);
    else p[vars[i].name] = vars[i].value(z[i]);
  }
  // sigma1 follows sigma2 at the fitted (or the starting) ratio, so that sigma1 < sigma2 holds.
  if (p.count("sigma2") != 0 || ratio != start.at("sigma1") / start.at("sigma2")) p["sigma1"] = ratio * sigma2;
  return p;
}

// One run of a scenario with `values` laid over its parameters (none: its own), measured with the
// geometry of job `job` (each thread has its own; the scenario itself is not changed).
TuneTerms runCase(const Case& c, const ParameterSet* values, const std::function<bool()>& cancelled, std::size_t job = 0) {
  Scenario s = c.scenario;  // shares the model and trajectory
  if (values != nullptr) applyParameters(s, *values, "irk tune");
  auto controller = makeController(*s.model, "irk", s.controller, s.baseline);
  SimulationOptions options = s.simulation;
  options.keep_log = false;
  options.cancelled = cancelled;
  const SimulationResult r =
      simulate(*s.model, *controller, *s.trajectory, proximityWitnesses(*c.proximity.at(job)), s.initial_q, options);
  const Metrics& m = r.metrics;
  TuneTerms t;
  t.tracking_position = m.position_error_rms / kPositionScale;
  t.tracking_orientation = c.orientation ? m.orientation_error_rms / kOrientationScale : 0.0;
  t.smoothness = std::isfinite(m.jerk_rms) ? m.jerk_rms / c.jerk_reference : 1e3;
  const double d_s = s.controller.vpcm.safety_distance;
  t.clearance = std::isfinite(m.min_clearance) ? std::max(0.0, d_s - m.min_clearance) / kClearanceScale : 0.0;
  const double steps = static_cast<double>(std::max<std::int64_t>(1, m.steps));
  t.modification = kModificationWeight *
                   (m.steps_per_rung[1] + 2.0 * m.steps_per_rung[2] + 4.0 * m.steps_per_rung[3]) / steps;
  t.position_rms = m.position_error_rms, t.orientation_rms = m.orientation_error_rms, t.jerk_rms = m.jerk_rms;
  t.min_clearance = m.min_clearance;
  t.orientation_tracked = c.orientation;
  t.off_hard = 1.0 - static_cast<double>(m.steps_per_rung[0]) / steps;
  t.limit_excess = std::max({m.max_position_violation, m.max_velocity_ratio - 1.0, m.max_acceleration_ratio - 1.0,
                             m.max_jerk_ratio - 1.0, 0.0});
  if (!std::isfinite(t.tracking_position)) t.tracking_position = 1e3;
  if (!std::isfinite(t.tracking_orientation)) t.tracking_orientation = 1e3;
  return t;
}

// The safety floor of a scenario, from its run with its own parameters: no closer than d_S, or than
// that run came when it came closer; no further beyond a limit than that run went.
struct SafetyFloor {
  double clearance = -std::numeric_limits<double>::infinity();
  double limit_excess = 0.0;
};

constexpr double kSafetySlack = 1e-9;  // m, and ratio: what two runs of the same values may differ by

SafetyFloor safetyFloor(const Case& c, const TuneTerms& before) {
  SafetyFloor f;
  if (std::isfinite(before.min_clearance)) f.clearance = std::min(c.scenario.controller.vpcm.safety_distance, before.min_clearance);
  f.limit_excess = before.limit_excess;
  return f;
}

bool safeAgainst(const TuneTerms& t, const SafetyFloor& f) {
  const bool clear = !(t.min_clearance < f.clearance - kSafetySlack);  // inf (nothing in reach) is clear
  return clear && !(t.limit_excess > f.limit_excess + kSafetySlack);
}

void residualsOf(const TuneTerms& t, double* r) {
  r[0] = t.tracking_position, r[1] = t.tracking_orientation, r[2] = t.smoothness, r[3] = t.clearance, r[4] = t.modification;
}

// What the fit's evaluations share with it: how they run, what they counted, what stopped them.
struct Evaluations {
  const TuneHooks& hooks;
  int jobs = 1;
  double sigma2_max = 0.0;
  std::optional<double> duration;
  int count = 0;             // simulations
  int unsafe = 0;            // points rejected by the safety constraint
  std::exception_ptr error;  // what the evaluation hook threw: the fit stops and rethrows it
  bool stopped() const { return error || (hooks.cancelled && hooks.cancelled()); }
};

class SimulationCost : public ceres::CostFunction {
 public:
  SimulationCost(std::vector<Case>& cases, const std::vector<SafetyFloor>& floors, const std::vector<Variable>& vars,
                 const ParameterSet& start, Evaluations& evaluations)
      : cases_(cases), floors_(floors), vars_(vars), start_(start), evaluations_(evaluations) {
    mutable_parameter_block_sizes()->push_back(static_cast<int>(vars.size()));
    set_num_residuals(5 * static_cast<int>(cases.size()));
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    if (evaluations_.stopped()) return false;  // Ceres may try again after a failed step: nothing more runs
    const int k = static_cast<int>(vars_.size()), n = num_residuals();
    const std::vector<double> z(parameters[0], parameters[0] + k);
    // The points to simulate: z, then for a Jacobian z ± the step along each variable (central
    // where the box allows, one-sided at its faces). Every (point, scenario) run is independent.
    std::vector<std::vector<double>> points{z};
    std::vector<double> up(static_cast<std::size_t>(k)), down(static_cast<std::size_t>(k));
    const bool jacobian = jacobians != nullptr && jacobians[0] != nullptr;
    for (int j = 0; jacobian && j < k; ++j) {
      const auto u = static_cast<std::size_t>(j);
      up[u] = std::min(1.0, z[u] + kFdStep), down[u] = std::max(0.0, z[u] - kFdStep);
      points.push_back(z), points.back()[u] = up[u];
      points.push_back(z), points.back()[u] = down[u];
    }
    std::vector<std::vector<double>> values(points.size(), std::vector<double>(static_cast<std::size_t>(n)));
    std::vector<char> safe(cases_.size(), 1);  // per training scenario, the run at z (point 0) against its floor
    const std::size_t cases = cases_.size();
    const std::vector<TuneTerms> terms = runAll(points);
    evaluations_.count += static_cast<int>(points.size());
    if (evaluations_.stopped()) return false;
    for (std::size_t task = 0; task < terms.size(); ++task) {
      const std::size_t point = task / cases, c = task % cases;
      residualsOf(terms[task], values[point].data() + 5 * c);
      if (point == 0) safe[c] = safeAgainst(terms[task], floors_[c]);
    }
    // The safety constraint: a point whose runs are less safe than the scenarios' own parameters'
    // fails to evaluate, which Ceres takes as a rejected step (it shrinks the trust region). The
    // start passes by construction (its runs are the floors'), so the fit never starts from a failure.
    if (std::find(safe.begin(), safe.end(), 0) != safe.end()) {
      ++evaluations_.unsafe;
      return false;
    }
    std::copy(values[0].begin(), values[0].end(), residuals);
    for (int j = 0; jacobian && j < k; ++j) {
      const auto u = static_cast<std::size_t>(j);
      const std::vector<double>& plus = values[1 + 2 * u];
      const std::vector<double>& minus = values[2 + 2 * u];
      for (int i = 0; i < n; ++i) {
        jacobians[0][i * k + j] = (plus[static_cast<std::size_t>(i)] - minus[static_cast<std::size_t>(i)]) / (up[u] - down[u]);
      }
    }
    return true;
  }

 private:
  // The runs of every point on every training scenario (point-major), by the caller's evaluation
  // hook or on local threads; empty when the hook threw (kept in evaluations_.error).
  std::vector<TuneTerms> runAll(const std::vector<std::vector<double>>& points) const {
    std::vector<TuneRun> runs;
    for (const std::vector<double>& p : points) {
      const ParameterSet set = toParameters(vars_, p.data(), start_);
      for (std::size_t c = 0; c < cases_.size(); ++c) {
        runs.push_back({c, set, cases_[c].jerk_reference, evaluations_.sigma2_max, evaluations_.duration});
      }
    }
    const TuneHooks& hooks = evaluations_.hooks;
    if (hooks.evaluate) {
      try {
        std::vector<TuneTerms> terms = hooks.evaluate(runs);
        if (terms.size() != runs.size()) {
          throw std::runtime_error("tune: the evaluation hook returned " + std::to_string(terms.size()) +
                                   " runs' terms for " + std::to_string(runs.size()) + " runs");
        }
        return terms;
      } catch (...) {
        evaluations_.error = std::current_exception();
        return {};
      }
    }
    std::vector<TuneTerms> terms(runs.size());
    detail::parallelFor(
        runs.size(), evaluations_.jobs,
        [&](std::size_t task, std::size_t job) {
          terms[task] = runCase(cases_[runs[task].scenario], &runs[task].values, hooks.cancelled, job);
        },
        [&] { return evaluations_.stopped(); });
    return terms;
  }

  std::vector<Case>& cases_;
  const std::vector<SafetyFloor>& floors_;
  const std::vector<Variable>& vars_;
  const ParameterSet& start_;
  Evaluations& evaluations_;
};

// Hands each Ceres iteration to the caller's hook, and stops the solver when the caller cancels.
class Progress : public ceres::IterationCallback {
 public:
  Progress(const std::vector<Variable>& vars, const std::vector<double>& z, const ParameterSet& start,
           const Evaluations& evaluations, const TuneHooks& hooks)
      : vars_(vars), z_(z), start_(start), evaluations_(evaluations), hooks_(hooks),
        start_time_(std::chrono::steady_clock::now()) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    // A cancel fails the evaluation under way, which Ceres reports as a rejected step of cost
    // DBL_MAX: that is no iteration, and the caller hears of the cancel instead.
    if (evaluations_.stopped()) return ceres::SOLVER_ABORT;
    if (hooks_.iteration) {
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time_).count();
      hooks_.iteration(s.iteration, s.step_is_successful, s.cost, evaluations_.count, seconds,
                       toParameters(vars_, z_.data(), start_));
    }
    return ceres::SOLVER_CONTINUE;
  }

 private:
  const std::vector<Variable>& vars_;
  const std::vector<double>& z_;
  const ParameterSet& start_;
  const Evaluations& evaluations_;
  const TuneHooks& hooks_;
  std::chrono::steady_clock::time_point start_time_;
};

// Ceres logs through glog whatever Solver::Options::logging_type says: a residual evaluation that
// fails (as a cancelled one does) gives "Terminating: Residual and Jacobian evaluation failed." at
// ERROR from trust_region_minimizer.cc, and glog, never initialised by irk, adds "Logging before
// InitGoogleLogging() is written to STDERR". The fit reports what Ceres says itself (TuneResult::
// message, a cancelled fit's `interrupted`), so while a fit runs glog drops everything below FATAL
// (a FATAL is a failed CHECK, which aborts anyway). The flag is the process's: fits on several
// threads share one lowering, and the last to end restores the caller's level.
class QuietGlog {
 public:
  QuietGlog() {
    const std::lock_guard<std::mutex> lock(mutex());
    if (count()++ == 0) {
      saved() = FLAGS_minloglevel;
      FLAGS_minloglevel = std::max(FLAGS_minloglevel, static_cast<int>(google::GLOG_FATAL));
    }
  }
  ~QuietGlog() {
    const std::lock_guard<std::mutex> lock(mutex());
    if (--count() == 0) FLAGS_minloglevel = saved();
  }
  QuietGlog(const QuietGlog&) = delete;
  QuietGlog& operator=(const QuietGlog&) = delete;

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  static int& count() {
    static int n = 0;
    return n;
  }
  static int& saved() {
    static int level = 0;
    return level;
  }
};

Case caseOf(Scenario scenario, const std::optional<double>& duration) {
  Case c{std::move(scenario), {}, 1.0, false};
  overrideScenario(c.scenario, "", duration);
  for (int a = 3; a < 6; ++a) c.orientation = c.orientation || c.scenario.controller.task.axes.enabled[static_cast<std::size_t>(a)];
  return c;
}

Case readCase(const std::string& path, const std::optional<double>& duration) {
  return caseOf(readScenario(path), duration);
}

// One geometry per scenario and job, reaching as far as the largest sigma2 the fit may try.
void buildGeometry(Case& c, double sigma2_max, int jobs) {
  geometry::ProximityOptions po = c.scenario.proximity;
  VpcmOptions widest = c.scenario.controller.vpcm;
  widest.sigma2 = std::max(sigma2_max, widest.sigma2);
  po.query_distance = widest.reach();
  c.proximity.clear();
  for (int j = 0; j < jobs; ++j) {
    c.proximity.push_back(std::make_unique<geometry::Proximity>(*c.scenario.model, c.scenario.obstacles, po));
  }
}

// The "after" runs: every scenario with the fitted values.
void runAfter(std::vector<Case>& train, std::vector<Case>& held, const TuneHooks& hooks, TuneResult& result) {
  std::size_t k = 0;
  for (auto* set : {&train, &held}) {
    for (Case& c : *set) result.rows[k++].after = runCase(c, &result.fitted, hooks.cancelled);
  }
}

}  // namespace

TuneTerms tuneRunTerms(const Scenario& scenario, const TuneRun& run, const std::function<bool()>& cancelled) {
  // The fit's own runs have a reference > 0 (a run of no jerk counts 1); another gives an infinite term.
  requirePositive(run.jerk_reference, "tune run: jerk_reference");
  Case c = caseOf(scenario, run.duration);
  c.jerk_reference = run.jerk_reference;
  buildGeometry(c, run.sigma2_max, 1);
  return runCase(c, &run.values, cancelled);
}

double TuneTerms::objective() const {
  return 0.5 * (tracking_position * tracking_position + tracking_orientation * tracking_orientation +
                smoothness * smoothness + clearance * clearance + modification * modification);
}

struct TunePlan::Impl {
  TuneOptions options;
  std::vector<Case> train, held;
  std::vector<std::string> inputs, names;
  std::vector<Variable> vars;
  ParameterSet start;
  double sigma2_max = 0.0;  // the geometry's reach
};

TunePlan::TunePlan(const TuneOptions& args) : impl_(std::make_unique<Impl>()) {
  Impl& plan = *impl_;
  plan.options = args;
  if (args.scenarios.empty()) throw InputError("tune: expected at least one training scenario");
  if (args.iterations < 1 || args.iterations > 1000) throw InputError("--iterations " + std::to_string(args.iterations) + ": expected 1..1000");
  if (args.jobs < 1 || args.jobs > 256) throw InputError("--jobs " + std::to_string(args.jobs) + ": expected 1..256");

  std::vector<Case>& train = plan.train;
  std::vector<Case>& held = plan.held;
  for (const std::string& f : args.scenarios) train.push_back(readCase(f, args.duration));
  for (const std::string& f : args.held_out) held.push_back(readCase(f, args.duration));
  for (auto* set : {&train, &held}) {
    for (const Case& c : *set) {
      checkRunSize(c.scenario, args.max_steps);  // each evaluation runs every training scenario once
      plan.inputs.insert(plan.inputs.end(), c.scenario.inputs.begin(), c.scenario.inputs.end());
    }
  }
  // The first training scenario's parameters are the start; bounds follow from them.
  const ParameterSet& start = plan.start = currentParameters(train.front().scenario);
  std::vector<std::string>& names = plan.names;
  if (args.params.empty()) {
    for (const TunableParameter& p : tunableParameters()) {
      if (p.name == "characteristic_length") continue;  // fixed by the task's units, not a tuning knob
      bool matters = false;
      for (const Case& c : train) matters = matters || parameterMatters(c.scenario, p.name);
      if (matters) names.push_back(p.name);
    }
  } else {
    for (const std::string& name : splitNames(args.params, "--params")) {
      try {
        tunableParameter(name);
      } catch (const InputError& e) {
        throw InputError(std::string("--params: ") + e.what());
      }
      names.push_back(name);
    }
  }
  if (names.empty()) throw InputError("tune: none of the parameters matters for these scenarios (no obstacles, OTMM off, paper velocity)");
  std::vector<Variable>& vars = plan.vars;
  double& sigma2_max = plan.sigma2_max = start.at("sigma2");
  for (const std::string& n : names) {
    const TunableParameter* p = &tunableParameter(n);
    const double v = start.at(n);
    if (n == "sigma1") {
      vars.push_back({n, 0.1, 0.9, false});
    } else if (n == "kappa") {
      vars.push_back({n, std::min(1.0, v), std::max(5.0, v), false});
    } else {
      const double lo = std::max(p->lo > 0.0 ? p->lo : 1e-6, v / 4.0), hi = std::min(p->hi, v * 4.0);
      if (!(v > 0.0) || !(hi > lo)) throw InputError("--params: " + n + " = " + std::to_string(v) + " cannot be fitted (it must be > 0)");
      vars.push_back({n, lo, hi, true});
      if (n == "sigma2") sigma2_max = hi;
    }
  }

  for (auto* set : {&train, &held}) {
    for (Case& c : *set) buildGeometry(c, sigma2_max, args.jobs);
  }
  // Every scenario must accept the parameters being fitted (a gain on a paper-velocity scenario does not).
  for (auto* set : {&train, &held}) {
    for (Case& c : *set) {
      ParameterSet p;
      for (const std::string& n : names) p[n] = currentParameters(c.scenario).at(n);
      applyParameters(c.scenario, p, "--params");
    }
  }
}

TunePlan::~TunePlan() = default;
TunePlan::TunePlan(TunePlan&&) noexcept = default;
const std::vector<std::string>& TunePlan::inputs() const { return impl_->inputs; }
const std::vector<std::string>& TunePlan::parameters() const { return impl_->names; }

TuneResult TunePlan::fit(const TuneHooks& hooks) {
  Impl& plan = *impl_;
  std::vector<Case>& train = plan.train;
  std::vector<Case>& held = plan.held;
  const std::vector<Variable>& vars = plan.vars;
  const ParameterSet& start = plan.start;
  auto cancelled = [&] { return hooks.cancelled && hooks.cancelled(); };
  TuneResult result;
  result.parameters = plan.names;
  result.start = start;
  if (hooks.started) hooks.started(plan.names, train.size(), held.size());

  // Before: each scenario with its own parameters; this also fixes the jerk reference.
  for (auto* set : {&train, &held}) {
    for (Case& c : *set) {
      c.jerk_reference = 1.0;
      const TuneTerms t = runCase(c, nullptr, hooks.cancelled);
      // jerk term is relative to this run: recompute it as 1 by construction.
      c.jerk_reference = t.smoothness > 0.0 ? t.smoothness : 1.0;
      TuneRow r{c.scenario.name, set == &train ? "train" : "held out", t, {}};
      r.before.smoothness = 1.0;
      result.rows.push_back(r);
      if (cancelled()) {
        result.interrupted = "before the fit";
        return result;
      }
    }
  }

  std::vector<double> z(vars.size());
  for (std::size_t i = 0; i < vars.size(); ++i) {
    const double v = vars[i].name == "sigma1" ? start.at("sigma1") / start.at("sigma2") : start.at(vars[i].name);
    z[i] = vars[i].unit(v);
  }
  const std::vector<double> z_start = z;
  std::vector<SafetyFloor> floors;  // training rows come first in result.rows
  for (std::size_t c = 0; c < train.size(); ++c) floors.push_back(safetyFloor(train[c], result.rows[c].before));
  Evaluations evaluations{hooks, plan.options.jobs, plan.sigma2_max, plan.options.duration, 0, 0, nullptr};
  ceres::Problem problem;
  problem.AddResidualBlock(new SimulationCost(train, floors, vars, start, evaluations), nullptr, z.data());
  for (int i = 0; i < static_cast<int>(vars.size()); ++i) {
    problem.SetParameterLowerBound(z.data(), i, 0.0);
    problem.SetParameterUpperBound(z.data(), i, 1.0);
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = plan.options.iterations;
  options.minimizer_progress_to_stdout = false;
  options.logging_type = ceres::SILENT;
  options.update_state_every_iteration = true;
  options.function_tolerance = 1e-4;
  options.num_threads = 1;
  Progress progress(vars, z, start, evaluations, hooks);
  options.callbacks.push_back(&progress);
  ceres::Solver::Summary summary;
  {
    const QuietGlog quiet;
    ceres::Solve(options, &problem, &summary);
  }
  result.unsafe_steps = evaluations.unsafe;
  if (evaluations.error) std::rethrow_exception(evaluations.error);
  if (cancelled()) {
    result.interrupted = "during the fit";
    return result;
  }
  if (summary.termination_type == ceres::FAILURE) throw std::runtime_error("tune: Ceres failed: " + summary.message);
  result.termination = ceres::TerminationTypeToString(summary.termination_type);
  result.message = summary.message;
  result.iterations = static_cast<int>(summary.iterations.size()) - 1;
  result.initial_cost = summary.initial_cost;
  result.final_cost = summary.final_cost;

  result.fitted = toParameters(vars, z.data(), start);
  runAfter(train, held, hooks, result);
  if (cancelled()) {
    result.interrupted = "after the fit";  // its "after" runs cut short
    return result;
  }
  // A held-out run less safe than with its own parameters: the fitted set is no result there, and
  // the start's values are kept (and run again, so that "after" shows what is written).
  for (std::size_t k = train.size(); k < result.rows.size() && result.unsafe_held_out.empty(); ++k) {
    const TuneRow& r = result.rows[k];
    if (!safeAgainst(r.after, safetyFloor(held[k - train.size()], r.before))) result.unsafe_held_out = r.name;
  }
  if (!result.unsafe_held_out.empty()) {
    result.fitted = toParameters(vars, z_start.data(), start);
    runAfter(train, held, hooks, result);
    if (cancelled()) result.interrupted = "after the fit";
  }
  return result;
}

std::string tuneFileText(const TuneResult& result, const TuneOptions& options, const std::string& file_name) {
  std::vector<std::string> comment = {std::string(kTuneMarker + 2) + " (Ceres " + std::string(CERES_VERSION_STRING) + ")",
                                      "training scenarios:"};
  for (const std::string& f : options.scenarios) comment.push_back("  " + fs::absolute(f).string());
  for (const std::string& f : options.held_out) comment.push_back("  held out: " + fs::absolute(f).string());
  comment.push_back("objective " + fixed(result.initial_cost, 5) + " -> " + fixed(result.final_cost, 5) +
                    " (README, irk tune); use with: irk run SCENARIO --params " + file_name);
  return parameterFileText(result.fitted, comment);
}

}  // namespace irk
