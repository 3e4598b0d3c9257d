#include "run.hpp"

#include "figures.hpp"

#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "irk/errors.hpp"
#include "scenario.hpp"
#include "text.hpp"

namespace irk::apps {

namespace fs = std::filesystem;

namespace {

std::atomic<bool> g_interrupted{false};
extern "C" void onInterrupt(int) { g_interrupted = true; }

std::string number(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", v);
  return buffer;
}

void writeCsv(const fs::path& path, const RobotModel& model, const SimulationResult& r) {
  std::ofstream f(path);
  const int m = model.numJoints();
  f << "t";
  for (int i = 0; i < m; ++i) f << ",q" << i;
  for (int i = 0; i < m; ++i) f << ",qdot" << i;
  f << ",x_d,y_d,z_d,x,y,z,position_error,orientation_error,sigma_min,min_distance";
  for (const Link& link : model.links()) f << ",clearance_" << link.name;
  f << ",rung,binding,status,rows,obstacle_rows,singular_directions,solve_time_us\n";
  for (const LogRow& row : r.log) {
    f << number(row.t);
    for (int i = 0; i < m; ++i) f << ',' << number(row.q[i]);
    for (int i = 0; i < m; ++i) f << ',' << number(row.qdot[i]);
    for (int k = 0; k < 3; ++k) f << ',' << number(row.p_desired[k]);
    for (int k = 0; k < 3; ++k) f << ',' << number(row.p_actual[k]);
    f << ',' << number(row.position_error) << ',' << number(row.orientation_error) << ','
      << number(row.sigma_min) << ',' << number(row.min_distance);
    for (double c : row.link_clearance) f << ',' << number(c);
    f << ',' << to_string(row.rung) << ',' << bindingToString(row.binding) << ',' << to_string(row.status)
      << ',' << row.rows << ',' << row.obstacle_rows << ',' << row.singular_directions << ','
      << number(row.solve_time_us) << '\n';
  }
  if (!f) throw std::runtime_error("cannot write " + path.string());
}

nlohmann::json toJson(const Metrics& m, const RobotModel& model) {
  auto finite = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  nlohmann::json j;
  j["steps"] = m.steps;
  j["position_error_rms"] = m.position_error_rms;
  j["position_error_max"] = m.position_error_max;
  j["position_error_max_after_settle"] = m.position_error_max_after_settle;
  j["orientation_error_rms"] = m.orientation_error_rms;
  j["orientation_error_max"] = m.orientation_error_max;
  j["min_clearance"] = finite(m.min_clearance);
  nlohmann::json per_link;
  for (std::size_t l = 0; l < m.min_clearance_per_link.size(); ++l) {
    if (std::isfinite(m.min_clearance_per_link[l])) per_link[model.links()[l].name] = m.min_clearance_per_link[l];
  }
  j["min_clearance_per_link"] = per_link;
  j["max_penetration_of_safety_distance"] = m.max_penetration_of_safety;
  j["max_velocity_ratio"] = m.max_velocity_ratio;
  j["max_acceleration_ratio"] = m.max_acceleration_ratio;
  j["max_position_violation"] = m.max_position_violation;
  j["min_joint_range_margin"] = finite(m.min_joint_range_margin);
  j["jerk_rms"] = m.jerk_rms;
  j["sigma_min"] = finite(m.sigma_min);
  j["steps_per_rung"] = {{"hard", m.steps_per_rung[0]},
                         {"task_relaxed", m.steps_per_rung[1]},
                         {"obstacles_softened", m.steps_per_rung[2]},
                         {"brake", m.steps_per_rung[3]}};
  j["invalid_input_steps"] = m.invalid_input_steps;
  j["limit_recovery_steps"] = m.limit_recovery_steps;
  j["solve_time_us"] = {{"p50", m.solve_time_p50_us}, {"p99", m.solve_time_p99_us}, {"max", m.solve_time_max_us}};
  return j;
}

}  // namespace

void runScenario(const RunArgs& args, std::ostream& out) {
  Scenario s = readScenario(args.scenario);
  overrideScenario(s, args.methods, args.duration, args.params);
  geometry::Proximity proximity(*s.model, s.obstacles, s.proximity);
  const WitnessProvider witnesses = [&](double t, const RobotModel&, const KinematicsData& data,
                                        std::vector<Witness>& w) { proximity.compute(data, t, w); };
  simulateAndWrite(s, witnesses, args.output, args.force, nullptr, out);
}

void simulateAndWrite(Scenario& s, const WitnessProvider& witnesses, const std::string& output, bool force,
                      const std::function<nlohmann::json()>& extra, std::ostream& out, const ControllerWrapper& wrap) {
  if (output.empty()) throw InputError("-o: expected an output folder");
  const fs::path target = fs::absolute(output);
  std::error_code ec;
  if (fs::exists(target, ec) && !force) {
    throw InputError(target.string() + ": exists already (use --force to replace it)");
  }
  // Everything goes to a fresh folder beside the target, renamed into place when complete.
  const fs::path partial = target.parent_path() / (target.filename().string() + ".partial");
  fs::remove_all(partial, ec);
  fs::create_directories(partial);
  std::ofstream(partial / "INCOMPLETE") << "irk run was interrupted or failed; this folder is not a result.\n";

  nlohmann::json summary;
  summary["scenario"] = s.name;
  summary["file"] = fs::absolute(s.file).string();
  summary["dt"] = s.controller.dt;
  summary["duration"] = s.simulation.duration > 0 ? s.simulation.duration : s.trajectory->duration();
  std::vector<SimulationResult> results;
  // Ctrl-C stops the run between steps; what was computed is kept in the .partial folder.
  g_interrupted = false;
  auto previous = std::signal(SIGINT, onInterrupt);
  s.simulation.cancelled = [] { return g_interrupted.load(); };
  for (const std::string& method : s.methods) {
    auto controller = makeController(*s.model, method, s.controller, s.baseline);
    if (wrap) controller = wrap(std::move(controller));
    out << "running " << method << " ... " << std::flush;
    const auto start = std::chrono::steady_clock::now();
    results.push_back(simulate(*s.model, *controller, *s.trajectory, witnesses, s.initial_q, s.simulation));
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    out << results.back().metrics.steps << " steps in " << fixed(seconds, 2) << " s\n";
    writeCsv(partial / (method + ".csv"), *s.model, results.back());
    summary["methods"][method] = toJson(results.back().metrics, *s.model);
    if (results.back().interrupted) break;
  }
  std::signal(SIGINT, previous);
  if (extra) {
    const nlohmann::json more = extra();  // kept alive for the loop (items() only refers to it)
    for (const auto& [key, value] : more.items()) summary[key] = value;
  }
  if (g_interrupted) {
    std::ofstream(partial / "summary.json") << summary.dump(2) << "\n";
    throw RunInterrupted("interrupted: kept " + partial.string() + " (" + std::to_string(results.size()) +
                         " of " + std::to_string(s.methods.size()) +
                         " methods, the last one cut short; it holds INCOMPLETE)");
  }
  std::ofstream(partial / "summary.json") << summary.dump(2) << "\n";
  out << "drawing figures ... " << std::flush;
  FigureInput figures;
  figures.model = s.model.get();
  figures.results = &results;
  figures.obstacles = &s.obstacles;
  figures.safety_distance = s.controller.vpcm.safety_distance;
  figures.title = s.name;
  fs::create_directories(partial / "plots");
  const std::vector<std::string> pngs = writeFigures(figures, partial / "plots");
  out << pngs.size() << " PNG files\n";
  fs::remove(partial / "INCOMPLETE");
  if (fs::exists(target, ec)) fs::remove_all(target);
  fs::rename(partial, target);

  out << "\n" << padRight("method", 20) << padRight("pos err rms", 13) << padRight("pos err max", 13)
      << padRight("clearance", 11) << padRight("max |qd|/lim", 14) << padRight("max |qdd|/lim", 15)
      << "hard/relaxed/soft/brake   p50 us\n";
  for (const SimulationResult& r : results) {
    const Metrics& m = r.metrics;
    out << padRight(r.method, 20) << padRight(fixed(m.position_error_rms, 5), 13)
        << padRight(fixed(m.position_error_max, 5), 13)
        << padRight(std::isfinite(m.min_clearance) ? fixed(m.min_clearance, 4) : "-", 11)
        << padRight(fixed(m.max_velocity_ratio, 3), 14) << padRight(fixed(m.max_acceleration_ratio, 3), 15)
        << padRight(std::to_string(m.steps_per_rung[0]) + "/" + std::to_string(m.steps_per_rung[1]) + "/" +
                        std::to_string(m.steps_per_rung[2]) + "/" + std::to_string(m.steps_per_rung[3]),
                    25)
        << fixed(m.solve_time_p50_us, 2) << "\n";
  }
  out << "\nwrote " << target.string() << " (summary.json and one CSV per method)\n";
  out << "plots: " << (target / "plots").string() << "/{";
  for (std::size_t k = 0; k < pngs.size(); ++k) out << (k ? "," : "") << pngs[k];
  out << "}\n";
}

}  // namespace irk::apps
