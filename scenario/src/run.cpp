#include "irk/scenario/run.hpp"

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <future>
#include <limits>
#include <mutex>
#include <optional>
#include <stdexcept>

#include "irk/errors.hpp"
#include "irk/scenario/figures.hpp"
#include "irk/scenario/output.hpp"
#include "irk/scenario/scenario.hpp"
#include "irk/scenario/text.hpp"
#include "irk/scenario/view_camera.hpp"
#include "parallel.hpp"
#include "scenario_perception.hpp"
#include "scenario_plant.hpp"

namespace irk {

namespace fs = std::filesystem;

namespace {

constexpr std::int64_t kNoStepLimit = std::numeric_limits<std::int64_t>::max();

// The shortest text that reads back as the same double (inf, -inf and nan as such): the CSV holds
// exactly the numbers the run computed.
void writeNumber(std::ofstream& file, double v) {
  char buffer[32];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, v).ptr;
  file.write(buffer, end - buffer);
}

// One method's CSV, a row at a time as the run computes them (memory does not grow with the run).
class CsvLog {
 public:
  CsvLog(const fs::path& path, const RobotModel& model) : path_(path), file_(path) {
    const std::vector<std::string> columns = logColumns(model);
    for (std::size_t k = 0; k < columns.size(); ++k) file_ << (k ? "," : "") << columns[k];
    file_ << '\n';
    check();
  }
  void add(const LogRow& row) {
    bool first = true;
    auto separate = [&] {
      if (!first) file_ << ',';
      first = false;
    };
    visitLogRow(
        row, [&](double v) { separate(), writeNumber(file_, v); }, [&](const char* s) { separate(), file_ << s; });
    file_ << '\n';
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
      // Row 0 stays where it is: moving it onto itself would empty its vectors (std::vector's
      // self-move leaves it empty), and a row with no link clearances misaligns every column.
      std::size_t kept = 1;
      for (std::size_t i = 2; i < rows_.size(); i += 2) rows_[kept++] = std::move(rows_[i]);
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

nlohmann::json summaryHead(const Scenario& s) {
  nlohmann::json summary;
  summary["scenario"] = s.name;
  summary["file"] = s.file.empty() ? std::string() : fs::absolute(s.file).string();
  summary["dt"] = s.controller.dt;
  summary["duration"] = s.simulation.duration > 0 ? s.simulation.duration : s.trajectory->duration();
  if (s.plant != "kinematic") {
    const plant::MujocoPlantOptions& o = s.plant_options;
    summary["plant"] = {{"kind", s.plant},
                        {"actuation", plant::to_string(o.actuation)},
                        {"timestep", o.timestep},
                        {"command_latency", o.command_latency},
                        {"measurement_latency", o.measurement_latency},
                        {"encoder_noise", o.encoder_noise}};
    if (o.actuation == plant::Actuation::kVelocity) summary["plant"]["velocity_gain"] = o.velocity_gain;
    else summary["plant"]["kp"] = o.kp, summary["plant"]["kv"] = o.kv;
  }
  if (s.perception.isCamera()) summary["perception"] = detail::perceptionJson(s.perception);
  return summary;
}

// What one method's run streams or keeps as it goes (a folder run: its CSV, figure rows and
// viewer frames). Each member may be empty: no handler keeps every row in the log.
struct MethodSinks {
  std::function<void(const LogRow&)> rows;
  /// The method's plant, before it runs (MuJoCo only).
  std::function<void(std::shared_ptr<const plant::MujocoPlant>)> plant;
  std::function<WitnessProvider(const WitnessProvider&)> witnesses;
  std::function<void(SimulationResult&)> done;
};
using SinkFactory = std::function<MethodSinks(std::size_t method)>;

// The one loop over the methods, one after another or on RunHooks::jobs threads: `sinks(k)` gives
// method k's handlers (none: hooks.rows, or every row in the log).
ScenarioRun runMethods(const Scenario& s, const WitnessProvider& witnesses, const RunHooks& hooks, const SinkFactory& sinks) {
  if (!s.model || !s.trajectory) throw InputError(s.file + ": the scenario has no robot or no trajectory");
  const std::size_t n = s.methods.size();
  std::vector<std::optional<SimulationResult>> results(n);
  std::vector<std::optional<plant::PhysicsMetrics>> physics(n);
  std::vector<nlohmann::json> perception(n);
  std::vector<std::optional<CameraFrameLog>> camera_frames(n);
  detail::checkPerception(s);
  std::mutex hook_mutex;
  std::atomic<bool> stop{false}, failed{false};
  const std::function<bool()> cancelled = [&] { return failed.load() || (hooks.cancelled && hooks.cancelled()); };
  auto runOne = [&](std::size_t k, const WitnessProvider& provider) {
    const std::string& method = s.methods[k];
    auto controller = makeController(*s.model, method, s.controller, s.baseline);
    if (hooks.wrap) controller = hooks.wrap(std::move(controller));
    if (hooks.started) {
      std::lock_guard<std::mutex> lock(hook_mutex);
      hooks.started(method);
    }
    const auto start = std::chrono::steady_clock::now();
    MethodSinks sink = sinks ? sinks(k) : MethodSinks{};
    if (!sink.rows && hooks.rows) sink.rows = hooks.rows(method);
    SimulationOptions options = s.simulation;
    options.cancelled = cancelled;
    options.on_row = sink.rows;
    options.keep_log = !options.on_row;
    const std::shared_ptr<plant::MujocoPlant> plant = detail::makePlant(s);
    options.plant = plant;
    if (plant && sink.plant) sink.plant(plant);
    // With the camera, the method knows the world only through its frames in the plant's scene.
    std::unique_ptr<detail::CameraRun> camera;
    if (s.perception.isCamera()) camera = std::make_unique<detail::CameraRun>(s, *plant);
    if (camera) controller = camera->guard(std::move(controller));
    const WitnessProvider measured = camera ? camera->witnesses() : provider;
    results[k] = simulate(*s.model, *controller, *s.trajectory, sink.witnesses ? sink.witnesses(measured) : measured,
                          s.initial_q, options);
    SimulationResult& result = *results[k];
    if (plant) physics[k] = plant->metrics();
    if (camera) perception[k] = camera->summary(), camera_frames[k] = camera->log();
    if (sink.done) sink.done(result);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (hooks.finished) {
      std::lock_guard<std::mutex> lock(hook_mutex);
      hooks.finished(result, seconds);
    }
    if (result.interrupted) stop = true;
  };
  const int jobs = methodJobs(s, hooks);
  if (jobs <= 1) {
    for (std::size_t k = 0; k < n && !stop; ++k) runOne(k, witnesses);
  } else {
    // Each thread measures with its own provider: the first thread the run's, the others one made on
    // first use.
    std::vector<WitnessProvider> own(static_cast<std::size_t>(jobs));
    own[0] = witnesses;
    detail::parallelFor(n, jobs, [&](std::size_t k, std::size_t job) {
      try {
        if (!own[job]) own[job] = hooks.job_witnesses();
        runOne(k, own[job]);
      } catch (...) {
        failed = true;  // the other methods stop at their next step
        throw;
      }
    }, [&] { return stop.load(); });
  }
  ScenarioRun run;
  run.summary = summaryHead(s);
  for (std::size_t k = 0; k < n; ++k) {
    if (!results[k]) continue;
    run.summary["methods"][s.methods[k]] = metricsJson(results[k]->metrics, *s.model);
    if (physics[k]) run.summary["methods"][s.methods[k]]["physics"] = detail::physicsJson(*physics[k]);
    if (!perception[k].is_null()) run.summary["methods"][s.methods[k]]["perception"] = perception[k];
    run.interrupted = run.interrupted || results[k]->interrupted;
    run.results.push_back(std::move(*results[k]));
  }
  if (s.perception.isCamera()) run.camera_logs = std::move(camera_frames);
  return run;
}

}  // namespace

std::vector<std::string> logColumns(const RobotModel& model) {
  std::vector<std::string> names{"t"};
  for (int i = 0; i < model.numJoints(); ++i) names.push_back("q" + std::to_string(i));
  for (int i = 0; i < model.numJoints(); ++i) names.push_back("qdot" + std::to_string(i));
  for (const char* name : {"x_d", "y_d", "z_d", "x", "y", "z", "position_error", "orientation_error", "sigma_min",
                           "min_distance"}) {
    names.emplace_back(name);
  }
  for (const Link& link : model.links()) names.push_back("clearance_" + link.name);
  for (const char* name : {"rung", "binding", "status", "rows", "obstacle_rows", "singular_directions", "solve_time_us"}) {
    names.emplace_back(name);
  }
  return names;
}

nlohmann::json metricsJson(const Metrics& m, const RobotModel& model) {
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
  nlohmann::json per_link;  // null when no link has a clearance (as summary.json has always said)
  for (std::size_t l = 0; l < m.min_clearance_per_link.size(); ++l) {
    if (std::isfinite(m.min_clearance_per_link[l])) per_link[model.links()[l].name] = m.min_clearance_per_link[l];
  }
  j["min_clearance_per_link"] = per_link;
  // The links' distances to each other (self-collision), apart from those to the obstacles.
  j["min_self_clearance"] = finite(m.min_self_clearance);
  j["min_self_clearance_pair"] =
      m.min_self_clearance_link >= 0
          ? nlohmann::json::array({model.links()[static_cast<std::size_t>(m.min_self_clearance_link)].name,
                                   model.links()[static_cast<std::size_t>(m.min_self_clearance_other)].name})
          : nlohmann::json(nullptr);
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

std::string jsonText(const nlohmann::json& j) {
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

WitnessProvider proximityWitnesses(geometry::Proximity& proximity) {
  return [&proximity](double t, const RobotModel&, const KinematicsData& data, std::vector<Witness>& w) {
    proximity.compute(data, t, w);
  };
}

std::string rateWarning(const Scenario& s, geometry::Proximity& proximity) {
  if (s.obstacles.empty() || !s.initial_q.allFinite()) return {};
  KinematicsData start(*s.model);
  forwardKinematics(*s.model, start, s.initial_q);
  const double cost = geometry::queryCost(proximity, start);
  if (!(cost > s.simulation.dt)) return {};
  return (s.file.empty() ? std::string() : s.file + ": ") + "robot.link_geometry " +
         geometry::to_string(s.proximity.link_geometry) + " with these obstacles: one proximity query takes " +
         fixed(1e3 * cost, 2) + " ms at robot.initial_q, more than the control step (controller.dt " +
         fixed(1e3 * s.simulation.dt, 2) + " ms): the run is about " + fixed(cost / s.simulation.dt, 0) +
         " times slower than real time (capsule and capsules are the fastest link shapes)";
}

namespace {

// What a run writes beside its CSV files, in proportion to what it holds (no fixed floor, so that a
// small run fits a small disk): the summary (a few KiB a method); the figures (each file drawn
// from at most 32 768 points a curve: 256 KiB for each of six, in PNG and SVG, is above what they
// take); the viewer's page: its bundle, the meshes (twice their files: base64 and indices) and per
// frame the link poses, the witnesses and the series.
double summaryFiguresAndViewBytes(const Scenario& s, std::int64_t steps_per_method) {
  const auto methods = static_cast<double>(s.methods.size());
  const double summary = 16384.0 + 8192.0 * methods;
  const double figures = 6.0 * 2.0 * 262144.0;
  if (!viewerAvailable()) return summary + figures;
  double meshes = 0.0;
  std::error_code ec;
  for (const std::string& mesh : meshFiles(*s.model)) {
    const std::uintmax_t bytes = std::filesystem::file_size(mesh, ec);
    if (!ec) meshes += 2.0 * static_cast<double>(bytes);
  }
  const double frames = std::min<double>(static_cast<double>(steps_per_method), kMaxViewFrames) * methods;
  const double view = static_cast<double>(viewerBundleBytes()) + meshes +
                      frames * (40.0 * static_cast<double>(s.model->links().size()) + 1200.0) +
                      (s.perception.isCamera() ? static_cast<double>(kMaxViewCameraBytes) : 0.0);
  return summary + figures + view;
}

}  // namespace

RunSize checkRunSize(const Scenario& s, std::int64_t max_steps) {
  const double dt = s.simulation.dt;
  const double duration = s.simulation.duration > 0 ? s.simulation.duration : s.trajectory->duration();
  const std::string what = "controller.dt " + formatNumber(dt) + " s, duration " + formatNumber(duration) + " s";
  RunSize size;
  size.steps_per_method = stepCount(duration, dt);
  if (size.steps_per_method < 1) throw InputError(s.file + ": " + what + ": no control step to run");
  const auto methods = static_cast<std::int64_t>(s.methods.size());
  const double total = static_cast<double>(size.steps_per_method) * static_cast<double>(methods);
  // About 20 bytes a number (17 digits, sign, point, comma) and a few words per row.
  const double row_bytes = 20.0 * static_cast<double>(logColumns(*s.model).size()) + 40.0;
  const double csv = total * row_bytes;
  if (total > static_cast<double>(max_steps)) {
    throw InputError(s.file + ": " + what + ": " + formatNumber(static_cast<double>(size.steps_per_method)) +
                     " steps x " + std::to_string(methods) + " methods = " + formatNumber(total) +
                     " steps (about " + fixed(csv / 1e9, 1) + " GB of CSV), over the limit of " +
                     std::to_string(max_steps) + " (--max-steps raises it)");
  }
  size.csv_bytes = static_cast<std::uintmax_t>(csv);
  size.bytes = size.csv_bytes + static_cast<std::uintmax_t>(summaryFiguresAndViewBytes(s, size.steps_per_method));
  return size;
}

int methodJobs(const Scenario& s, const RunHooks& hooks) {
  if (!hooks.job_witnesses || hooks.live_cloud) return 1;
  return static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(std::max(hooks.jobs, 1)), s.methods.size()));
}

ScenarioRun runScenarioMethods(const Scenario& s, const WitnessProvider& witnesses, const RunHooks& hooks) {
  return runMethods(s, witnesses, hooks, nullptr);
}

ScenarioRun writeScenarioRun(const Scenario& s, const WitnessProvider& witnesses, OutputFolder& folder,
                             const std::function<nlohmann::json()>& extra, const RunHooks& hooks,
                             const FigureFormats& formats) {
  const fs::path& partial = folder.partial();
  const std::size_t n = s.methods.size();
  std::vector<std::unique_ptr<CsvLog>> csv(n);
  std::vector<FigureLog> figure_rows(n);
  std::unique_ptr<ViewRecorder> view;
  if (viewerAvailable()) view = std::make_unique<ViewRecorder>(s, checkRunSize(s, kNoStepLimit).steps_per_method, hooks.live_cloud);
  const SinkFactory sinks = [&](std::size_t k) {
    csv[k] = std::make_unique<CsvLog>(partial / (s.methods[k] + ".csv"), *s.model);
    MethodSinks sink;
    auto physics = std::make_shared<std::shared_ptr<const plant::MujocoPlant>>();
    sink.plant = [physics](std::shared_ptr<const plant::MujocoPlant> plant) { *physics = std::move(plant); };
    sink.rows = [&, k, physics](const LogRow& row) {
      csv[k]->add(row);
      figure_rows[k].add(row);
      if (!view) return;
      ViewRecorder::PhysicsNow now;
      if (*physics) now = {(*physics)->contactsNow(), (*physics)->clearanceNow()};
      view->add(k, row, *physics ? &now : nullptr);
    };
    if (view) sink.witnesses = [&, k](const WitnessProvider& inner) { return view->wrap(inner, k); };
    sink.done = [&, k](SimulationResult& result) {
      result.log = figure_rows[k].take();
      csv[k]->close();
      physics->reset();
    };
    return sink;
  };
  ScenarioRun run = runMethods(s, witnesses, hooks, sinks);
  if (extra) {
    const nlohmann::json more = extra();  // kept alive for the loop (items() only refers to it)
    for (const auto& [key, value] : more.items()) run.summary[key] = value;
  }
  writeText(partial / "summary.json", jsonText(run.summary));
  if (run.interrupted || (hooks.cancelled && hooks.cancelled())) {
    run.interrupted = true;
    run.folder = partial;
    return run;
  }
  if (hooks.drawing) hooks.drawing();
  FigureInput figures;
  figures.model = s.model.get();
  figures.results = &run.results;
  figures.obstacles = &s.obstacles;
  figures.safety_distance = s.controller.vpcm.safety_distance;
  figures.title = s.name;
  figures.formats = formats;
  fs::create_directories(partial / "plots");
  // With jobs to spare, the page is written while the figures are drawn.
  std::future<ViewFile> page;
  ViewExtras extras;
  extras.summary = &run.summary;
  if (!run.camera_logs.empty()) extras.camera_logs = &run.camera_logs;
  if (view && hooks.jobs > 1) {
    page = std::async(std::launch::async, [&] { return writeRunView(s, *view, partial / "view.html", extras); });
  }
  run.figures = writeFigures(figures, partial / "plots");
  if (page.valid()) run.view = page.get();
  else if (view) run.view = writeRunView(s, *view, partial / "view.html", extras);
  folder.commit();
  run.folder = folder.target();
  return run;
}

}  // namespace irk
