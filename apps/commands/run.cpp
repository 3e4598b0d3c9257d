#include "run.hpp"

#include "figures.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <cstdint>
#include <fstream>

#include "irk/errors.hpp"
#include "interrupt.hpp"
#include "output.hpp"
#include "scenario.hpp"
#include "text.hpp"

namespace irk::apps {

namespace fs = std::filesystem;

namespace {

std::string number(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", v);
  return buffer;
}

int csvColumns(const RobotModel& model) {
  return 1 + 2 * model.numJoints() + 6 + 4 + static_cast<int>(model.links().size()) + 7;
}

// One method's CSV, a row at a time as the run computes them (memory does not grow with the run).
class CsvLog {
 public:
  CsvLog(const fs::path& path, const RobotModel& model) : path_(path), file_(path), m_(model.numJoints()) {
    file_ << "t";
    for (int i = 0; i < m_; ++i) file_ << ",q" << i;
    for (int i = 0; i < m_; ++i) file_ << ",qdot" << i;
    file_ << ",x_d,y_d,z_d,x,y,z,position_error,orientation_error,sigma_min,min_distance";
    for (const Link& link : model.links()) file_ << ",clearance_" << link.name;
    file_ << ",rung,binding,status,rows,obstacle_rows,singular_directions,solve_time_us\n";
    check();
  }
  void add(const LogRow& row) {
    file_ << number(row.t);
    for (int i = 0; i < m_; ++i) file_ << ',' << number(row.q[i]);
    for (int i = 0; i < m_; ++i) file_ << ',' << number(row.qdot[i]);
    for (int k = 0; k < 3; ++k) file_ << ',' << number(row.p_desired[k]);
    for (int k = 0; k < 3; ++k) file_ << ',' << number(row.p_actual[k]);
    file_ << ',' << number(row.position_error) << ',' << number(row.orientation_error) << ','
          << number(row.sigma_min) << ',' << number(row.min_distance);
    for (double c : row.link_clearance) file_ << ',' << number(c);
    file_ << ',' << to_string(row.rung) << ',' << bindingToString(row.binding) << ',' << to_string(row.status)
          << ',' << row.rows << ',' << row.obstacle_rows << ',' << row.singular_directions << ','
          << number(row.solve_time_us) << '\n';
    if ((++rows_ & 4095) == 0) check();
  }
  void close() {
    file_.flush();
    check();
    file_.close();
  }

 private:
  void check() {
    if (!file_) throw std::runtime_error(path_.string() + ": cannot write (disk full?)");
  }
  fs::path path_;
  std::ofstream file_;
  int m_;
  std::int64_t rows_ = 0;
};

// The rows the figures are drawn from, in bounded memory: every row of a run up to kCapacity
// steps; beyond, every k-th (k doubling each time the store fills).
class FigureLog {
 public:
  static constexpr std::size_t kCapacity = 1u << 15;
  void add(const LogRow& row) {
    if (seen_++ % stride_ == 0) rows_.push_back(row);
    if (rows_.size() > kCapacity) {
      std::size_t kept = 0;
      for (std::size_t i = 0; i < rows_.size(); i += 2) rows_[kept++] = std::move(rows_[i]);
      rows_.resize(kept);
      stride_ *= 2;
    }
  }
  std::vector<LogRow> take() { return std::move(rows_); }

 private:
  std::vector<LogRow> rows_;
  std::int64_t seen_ = 0, stride_ = 1;
};

void writeText(const fs::path& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
  f.flush();
  if (!f) throw std::runtime_error(path.string() + ": cannot write (disk full?)");
}

nlohmann::json toJson(const Metrics& m, const RobotModel& model) {
  auto finite = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  nlohmann::json j;
  j["steps"] = m.steps;
  j["position_error_rms"] = m.position_error_rms;
  j["position_error_max"] = m.position_error_max;
  // null when the run ended before settle_time (nothing to measure "after settle")
  auto settled = [&](double v) { return m.steps_after_settle > 0 ? nlohmann::json(v) : nlohmann::json(nullptr); };
  j["position_error_rms_after_settle"] = settled(m.position_error_rms_after_settle);
  j["position_error_max_after_settle"] = settled(m.position_error_max_after_settle);
  j["orientation_error_rms"] = m.orientation_error_rms;
  j["orientation_error_max"] = m.orientation_error_max;
  j["orientation_error_rms_after_settle"] = settled(m.orientation_error_rms_after_settle);
  j["orientation_error_max_after_settle"] = settled(m.orientation_error_max_after_settle);
  j["min_clearance"] = finite(m.min_clearance);
  nlohmann::json per_link;
  for (std::size_t l = 0; l < m.min_clearance_per_link.size(); ++l) {
    if (std::isfinite(m.min_clearance_per_link[l])) per_link[model.links()[l].name] = m.min_clearance_per_link[l];
  }
  j["min_clearance_per_link"] = per_link;
  j["max_penetration_of_safety_distance"] = m.max_penetration_of_safety;
  j["max_velocity_ratio"] = m.max_velocity_ratio;
  // null when no joint has an acceleration (jerk) limit: there is no ratio to report
  const bool has_acceleration = model.accelerationLimits().array().isFinite().any();
  const bool has_jerk = model.jerkLimits().array().isFinite().any();
  j["max_acceleration_ratio"] = has_acceleration ? nlohmann::json(m.max_acceleration_ratio) : nlohmann::json(nullptr);
  j["max_jerk_ratio"] = has_jerk ? nlohmann::json(m.max_jerk_ratio) : nlohmann::json(nullptr);
  j["max_position_violation"] = m.max_position_violation;
  j["min_joint_range_margin"] = finite(m.min_joint_range_margin);
  j["jerk_rms"] = m.jerk_rms;
  j["jerk_rms_after_settle"] = settled(m.jerk_rms_after_settle);
  j["jerk_max_after_settle"] = settled(m.jerk_max_after_settle);
  j["acceleration_reversals"] = has_acceleration ? nlohmann::json(m.acceleration_reversals) : nlohmann::json(nullptr);
  j["acceleration_reversals_unforced"] =
      has_acceleration ? nlohmann::json(m.acceleration_reversals_unforced) : nlohmann::json(nullptr);
  j["first_reversal_time"] = m.acceleration_reversals > 0 ? nlohmann::json(m.first_reversal_time) : nlohmann::json(nullptr);
  j["sigma_min"] = finite(m.sigma_min);
  for (int k = 0; k < 4; ++k) j["steps_per_rung"][to_string(static_cast<Rung>(k))] = m.steps_per_rung[static_cast<std::size_t>(k)];
  j["invalid_input_steps"] = m.invalid_input_steps;
  j["limit_recovery_steps"] = m.limit_recovery_steps;
  j["solve_time_us"] = {{"p50", m.solve_time_p50_us}, {"p99", m.solve_time_p99_us}, {"max", m.solve_time_max_us}};
  return j;
}

}  // namespace

std::string jsonText(const nlohmann::json& j) {
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

RunSize checkRunSize(const Scenario& s, std::int64_t max_steps) {
  const double dt = s.simulation.dt;
  const double duration = s.simulation.duration > 0 ? s.simulation.duration : s.trajectory->duration();
  const std::string what = "controller.dt " + formatNumber(dt) + " s, duration " + formatNumber(duration) + " s";
  RunSize size;
  size.steps_per_method = stepCount(duration, dt);
  if (size.steps_per_method < 1) throw InputError(s.file + ": " + what + ": no control step to run");
  const auto methods = static_cast<std::int64_t>(s.methods.size());
  const double total = static_cast<double>(size.steps_per_method) * static_cast<double>(methods);
  // About 12 bytes a number and a few words per row.
  const double row_bytes = 12.0 * csvColumns(*s.model) + 40.0;
  const double csv = total * row_bytes;
  if (total > static_cast<double>(max_steps)) {
    throw InputError(s.file + ": " + what + ": " + formatNumber(static_cast<double>(size.steps_per_method)) +
                     " steps x " + std::to_string(methods) + " methods = " + formatNumber(total) +
                     " steps (about " + fixed(csv / 1e9, 1) + " GB of CSV), over the limit of " +
                     std::to_string(max_steps) + " (--max-steps raises it)");
  }
  size.csv_bytes = static_cast<std::uintmax_t>(csv);
  size.bytes = size.csv_bytes + (4u << 20);  // summary and figures
  return size;
}

void runScenario(const RunArgs& args, std::ostream& out) {
  Scenario s = readScenario(args.scenario);
  overrideScenario(s, args.methods, args.duration, args.params);
  const RunSize size = checkRunSize(s, args.max_steps);
  geometry::Proximity proximity(*s.model, s.obstacles, s.proximity);
  OutputFolder folder(args.output, "run", args.force, s.inputs, size.bytes);
  // Once nothing refuses the run (a refused one prints its one error line only).
  for (const std::string& warning : s.warnings) out << "warning: " << warning << "\n";
  const WitnessProvider witnesses = [&](double t, const RobotModel&, const KinematicsData& data,
                                        std::vector<Witness>& w) { proximity.compute(data, t, w); };
  simulateAndWrite(s, witnesses, folder, nullptr, out);
}

void simulateAndWrite(Scenario& s, const WitnessProvider& witnesses, OutputFolder& folder,
                      const std::function<nlohmann::json()>& extra, std::ostream& out, const ControllerWrapper& wrap) {
  const fs::path& partial = folder.partial();
  const fs::path& target = folder.target();
  nlohmann::json summary;
  summary["scenario"] = s.name;
  summary["file"] = fs::absolute(s.file).string();
  summary["dt"] = s.controller.dt;
  summary["duration"] = s.simulation.duration > 0 ? s.simulation.duration : s.trajectory->duration();
  std::vector<SimulationResult> results;
  // Ctrl-C stops the run between steps; what was computed is kept in the partial folder.
  InterruptScope interrupt_scope;
  s.simulation.cancelled = [] { return InterruptScope::requested(); };
  s.simulation.keep_log = false;  // rows are streamed to the CSV; the figures keep a bounded share
  for (const std::string& method : s.methods) {
    auto controller = makeController(*s.model, method, s.controller, s.baseline);
    if (wrap) controller = wrap(std::move(controller));
    out << "running " << method << " ... " << std::flush;
    const auto start = std::chrono::steady_clock::now();
    CsvLog csv(partial / (method + ".csv"), *s.model);
    FigureLog figure_rows;
    SimulationOptions options = s.simulation;
    options.on_row = [&](const LogRow& row) {
      csv.add(row);
      figure_rows.add(row);
    };
    results.push_back(simulate(*s.model, *controller, *s.trajectory, witnesses, s.initial_q, options));
    results.back().log = figure_rows.take();
    csv.close();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    out << results.back().metrics.steps << " steps in " << fixed(seconds, 2) << " s\n";
    summary["methods"][method] = toJson(results.back().metrics, *s.model);
    if (results.back().interrupted) break;
  }
  if (extra) {
    const nlohmann::json more = extra();  // kept alive for the loop (items() only refers to it)
    for (const auto& [key, value] : more.items()) summary[key] = value;
  }
  if (InterruptScope::requested()) {
    writeText(partial / "summary.json", jsonText(summary));
    throw Interrupted("interrupted: kept " + partial.string() + " (" + std::to_string(results.size()) +
                         " of " + std::to_string(s.methods.size()) +
                         " methods, the last one cut short; it holds INCOMPLETE)");
  }
  writeText(partial / "summary.json", jsonText(summary));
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
  folder.commit();

  out << "\n" << padRight("method", 20) << padRight("pos err rms", 13) << padRight("pos err max", 13)
      << padRight("clearance", 11) << padRight("max |qd|/lim", 14) << padRight("max |qdd|/lim", 15)
      << padRight("jerk max", 10) << padRight("reversals", 11) << "hard/relaxed/soft/brake   p50 us\n";
  const bool has_acceleration = s.model->accelerationLimits().array().isFinite().any();
  for (const SimulationResult& r : results) {
    const Metrics& m = r.metrics;
    out << padRight(r.method, 20) << padRight(fixed(m.position_error_rms, 5), 13)
        << padRight(fixed(m.position_error_max, 5), 13)
        << padRight(std::isfinite(m.min_clearance) ? fixed(m.min_clearance, 4) : "-", 11)
        << padRight(fixed(m.max_velocity_ratio, 3), 14)
        << padRight(has_acceleration ? fixed(m.max_acceleration_ratio, 3) : "none", 15)
        << padRight(m.steps_after_settle > 0 ? fixed(m.jerk_max_after_settle, 0) : "-", 10)
        << padRight(has_acceleration ? std::to_string(m.acceleration_reversals) : "-", 11)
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
