#include "run.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "interrupt.hpp"
#include "sweep.hpp"
#include "irk/errors.hpp"
#include "irk/scenario/mjcf_output.hpp"
#include "irk/scenario/output.hpp"
#include "irk/scenario/scenario.hpp"
#include "irk/scenario/text.hpp"

namespace irk::apps {
namespace {

// --plant over the scenario's plant.
void overridePlant(Scenario& s, const RunArgs& args) {
  if (!args.plant.empty()) {
    if (args.plant != "kinematic" && args.plant != "mujoco")
      throw InputError("--plant: expected kinematic or mujoco, got '" + args.plant + "'");
    s.plant = args.plant;
    if (const std::string problem = perceptionPlantProblem(s.perception, s.plant); !problem.empty())
      throw InputError(s.file + ": " + problem + " (--plant " + args.plant + ")");
  }
}

// The methods of `s` into `folder`, each further job measuring with a proximity of its own.
void runInto(Scenario& s, geometry::Proximity& proximity, OutputFolder& folder, int jobs, const FigureFormats& formats,
             std::ostream& out) {
  RunHooks hooks;
  hooks.jobs = jobs;
  // Each further job measures with a proximity of its own (built from the same obstacles, so the same
  // witnesses); the first uses the one given.
  hooks.job_witnesses = [&s]() -> WitnessProvider {
    auto own = std::make_shared<geometry::Proximity>(*s.model, s.obstacles, s.proximity);
    return [own](double t, const RobotModel&, const KinematicsData& data, std::vector<Witness>& w) {
      own->compute(data, t, w);
    };
  };
  simulateAndWrite(s, proximityWitnesses(proximity), folder, nullptr, out, std::move(hooks), formats);
}

// What the physics said, a row a method, when the plant was MuJoCo's.
void printPhysics(const ScenarioRun& run, std::ostream& out) {
  const nlohmann::json& methods = run.summary["methods"];
  bool any = false;
  for (const auto& item : methods.items()) any = any || item.value().contains("physics");
  if (!any) return;
  out << "\n" << padRight("physics (MuJoCo)", 20) << padRight("contacts", 10) << padRight("steps in", 10)
      << padRight("deepest", 10) << padRight("clearance", 11) << padRight("self", 7) << padRight("saturated", 11)
      << padRight("spikes", 8) << "tracking rms / max\n";
  for (const SimulationResult& r : run.results) {
    if (!methods.contains(r.method) || !methods[r.method].contains("physics")) continue;
    const nlohmann::json& p = methods[r.method]["physics"];
    out << padRight(r.method, 20) << padRight(std::to_string(p["contacts"].get<long long>()), 10)
        << padRight(std::to_string(p["contact_steps"].get<long long>()), 10)
        << padRight(fixed(p["max_penetration"].get<double>(), 4), 10)
        << padRight(p["min_clearance"].is_null() ? "-" : fixed(p["min_clearance"].get<double>(), 4), 11)
        << padRight(std::to_string(p["self_contact_steps"].get<long long>()), 7)
        << padRight(std::to_string(p["torque_saturation_steps"].get<long long>()), 11)
        << padRight(std::to_string(p["torque_spike_steps"].get<long long>()), 8) << fixed(p["tracking_error_rms"].get<double>(), 5) << " / " << fixed(p["tracking_error_max"].get<double>(), 5)
        << "\n";
  }
}

}  // namespace

void runScenario(const RunArgs& args, std::ostream& out) {
  const FigureFormats formats = FigureFormats::parse(args.figures, "--figures");
  Scenario s = readScenario(args.scenario);
  overrideScenario(s, args.methods, args.duration, args.params);
  overridePlant(s, args);
  const Sweep sweep = applySweepLists(s, args.sweeps);
  const RunSize size = sweep ? checkSweepSize(s, sweep, args.max_steps) : checkRunSize(s, args.max_steps);
  geometry::Proximity proximity(*s.model, s.obstacles, s.proximity);
  if (std::string slow = rateWarning(s, proximity); !slow.empty()) s.warnings.push_back(std::move(slow));
  // The model's files are checked before the folder is made: a refused one leaves nothing behind.
  std::optional<MjcfOutput> mjcf;
  if (!args.write_mjcf.empty()) {
    std::vector<std::string> inputs = s.inputs;
    inputs.push_back(args.output);
    mjcf.emplace(*s.model, s.obstacles, args.write_mjcf, "--write-mjcf", args.force, inputs);
  }
  OutputFolder folder(args.output, "run", args.force, s.inputs, size.bytes);
  if (mjcf)
    for (const std::string& file : mjcf->write()) out << "wrote " << file << "\n";
  // Once nothing refuses the run (a refused one prints its one error line only).
  for (const std::string& warning : s.warnings) out << "warning: " << warning << "\n";
  for (const std::string& note : s.notes) std::cerr << "irk: " << note << "\n";
  if (!sweep) return runInto(s, proximity, folder, args.jobs, formats, out);
  runSweep(s, sweep, folder, formats,
           [&](Scenario& value, OutputFolder& run) { runInto(value, proximity, run, args.jobs, formats, out); }, out);
}

void simulateAndWrite(Scenario& s, const WitnessProvider& witnesses, OutputFolder& folder,
                      const std::function<nlohmann::json()>& extra, std::ostream& out, RunHooks hooks,
                      const FigureFormats& formats) {
  InterruptScope interrupt_scope;
  hooks.cancelled = [] { return InterruptScope::requested(); };
  const int jobs = methodJobs(s, hooks);
  if (jobs > 1) {  // a line a method as it ends (the jobs end in any order)
    out << "running " << s.methods.size() << " methods, " << jobs << " at a time\n";
    hooks.finished = [&](const SimulationResult& r, double seconds) {
      out << "ran " << r.method << ": " << r.metrics.steps << " steps in " << fixed(seconds, 2) << " s\n" << std::flush;
    };
  } else {
    hooks.started = [&](const std::string& method) { out << "running " << method << " ... " << std::flush; };
    hooks.finished = [&](const SimulationResult& r, double seconds) {
      out << r.metrics.steps << " steps in " << fixed(seconds, 2) << " s\n";
    };
  }
  hooks.drawing = [&] { out << "drawing figures ... " << std::flush; };
  const ScenarioRun run = writeScenarioRun(s, witnesses, folder, extra, hooks, formats);
  if (run.interrupted) {
    const auto cut = std::count_if(run.results.begin(), run.results.end(), [](const SimulationResult& r) { return r.interrupted; });
    throw Interrupted("interrupted: kept " + run.folder.string() + " (" + std::to_string(run.results.size()) +
                      " of " + std::to_string(s.methods.size()) + " methods, " +
                      (cut == 1 ? std::string("the last one") : std::to_string(cut) + " of them") +
                      " cut short; it holds INCOMPLETE)");
  }
  out << run.figures.size() << " files\n";
  if (run.view) {
    out << "view.html: " << fixed(static_cast<double>(run.view->bytes) / 1e6, 1) << " MB, " << run.view->frames
        << (run.view->frames == 1 ? " frame" : " frames") << " a method (one every " << run.view->stride
        << " control steps)\n";
    for (const std::string& note : run.view->notes) out << "view.html: " << note << "\n";
  } else {
    out << "view.html not written: irk was built without the viewer (node and viewer/node_modules)\n";
  }

  out << "\n" << padRight("method", 20) << padRight("pos err rms", 13) << padRight("pos err max", 13)
      << padRight("clearance", 11) << padRight("self clr", 10) << padRight("max |qd|/lim", 14) << padRight("max |qdd|/lim", 15)
      << padRight("jerk max", 10) << padRight("reversals", 11) << "hard/relaxed/soft/brake   p50 us\n";
  const bool has_acceleration = s.model->accelerationLimits().array().isFinite().any();
  for (const SimulationResult& r : run.results) {
    const Metrics& m = r.metrics;
    out << padRight(r.method, 20) << padRight(fixed(m.position_error_rms, 5), 13)
        << padRight(fixed(m.position_error_max, 5), 13)
        << padRight(std::isfinite(m.min_clearance) ? fixed(m.min_clearance, 4) : "-", 11)
        << padRight(std::isfinite(m.min_self_clearance) ? fixed(m.min_self_clearance, 4) : "-", 10)
        << padRight(fixed(m.max_velocity_ratio, 3), 14)
        << padRight(has_acceleration ? fixed(m.max_acceleration_ratio, 3) : "none", 15)
        << padRight(m.steps_after_settle > 0 ? fixed(m.jerk_max_after_settle, 0) : "-", 10)
        << padRight(has_acceleration ? std::to_string(m.acceleration_reversals) : "-", 11)
        << padRight(std::to_string(m.steps_per_rung[0]) + "/" + std::to_string(m.steps_per_rung[1]) + "/" +
                        std::to_string(m.steps_per_rung[2]) + "/" + std::to_string(m.steps_per_rung[3]),
                    25)
        << fixed(m.solve_time_p50_us, 2) << "\n";
  }
  printPhysics(run, out);
  out << perceptionTable(run);
  out << "\nwrote " << run.folder.string() << " (summary.json, one CSV per method" << (run.view ? ", view.html" : "") << ")\n";
  out << "plots: " << (run.folder / "plots").string() << "/{";
  for (std::size_t k = 0; k < run.figures.size(); ++k) out << (k ? "," : "") << run.figures[k];
  out << "}\n";
}

}  // namespace irk::apps
