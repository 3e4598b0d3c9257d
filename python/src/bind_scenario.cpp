// Scenario files and scenarios built in Python, their runs (logs as NumPy arrays keyed by the CSV's
// column names, the summary as summary.json has it), and parameter files (irk tune's fit: bind_tune.cpp).

#include "common.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include "irk/scenario/checks.hpp"
#include "irk/scenario/output.hpp"
#include "irk/scenario/params.hpp"
#include "irk/scenario/run.hpp"
#include "irk/scenario/scenario.hpp"

namespace irk::python {

namespace {

using namespace pybind11::literals;

// A copy of a trajectory of a known kind (a Scenario owns its own).
std::unique_ptr<Trajectory> cloneTrajectory(const Trajectory& trajectory) {
  if (auto* circle = dynamic_cast<const CircleTrajectory*>(&trajectory)) return std::make_unique<CircleTrajectory>(*circle);
  if (auto* line = dynamic_cast<const WaypointTrajectory*>(&trajectory)) return std::make_unique<WaypointTrajectory>(*line);
  throw InputError("trajectory: expected a CircleTrajectory or a WaypointTrajectory");
}

// Raises InputError("ARGUMENT: PROBLEM") for a problem of checks.hpp that is not "": the text the
// scenario file gives after its key, for the same value.
void requireArg(const std::string& argument, const std::string& problem) {
  if (!problem.empty()) throw InputError(argument + ": " + problem);
}

// A scenario's start: any 1-D array, then the check every door runs on one (initialQProblem); a
// start outside the limits is said in the scenario's warnings (in place of what an earlier start
// set there), as the file reader says it.
Eigen::VectorXd initialQArg(Scenario& s, const RobotModel& model, const py::handle& q) {
  Eigen::VectorXd value = vectorValue(q, "initial_q");
  requireArg("initial_q", initialQProblem(model, value));
  const auto earlier = [](const std::string& w) { return w.rfind("initial_q: ", 0) == 0; };
  s.warnings.erase(std::remove_if(s.warnings.begin(), s.warnings.end(), earlier), s.warnings.end());
  if (const std::string note = initialQOutsideNote(model, value); !note.empty()) {
    s.warnings.push_back("initial_q: " + note);
  }
  return value;
}

// A duration argument: None is the trajectory's (0 in SimulationOptions), a number is checked as the
// file's controller.duration is, so that 0 is refused in the file's words.
double durationArg(const std::optional<double>& duration, const std::string& argument) {
  if (!duration) return 0.0;
  requireArg(argument, durationProblem(*duration));
  return *duration;
}

// The obstacles of a scenario: as many as one may have, no name twice.
void checkObstacles(const std::vector<geometry::Obstacle>& obstacles) {
  requireArg("obstacles", obstacleCountProblem(obstacles.size()));
  for (std::size_t k = 0; k < obstacles.size(); ++k) {
    requireArg("obstacles[" + std::to_string(k) + "].name", obstacleNameProblem(obstacles, k));
  }
}

// One method's log, column by column, filled as the run computes its rows (without the GIL): the
// numbers straight into float64 arrays made (with the GIL) for the run's steps, the text cells as
// indices into the few distinct texts seen. Its arrays are released with the GIL held.
class LogTable {
 public:
  LogTable(const RobotModel& model, std::int64_t steps) : names_(logColumns(model)), capacity_(steps) {
    LogRow probe;  // which columns are text: visit a row of the model's sizes
    probe.q = probe.qdot = Eigen::VectorXd::Zero(model.numJoints());
    probe.link_clearance.assign(model.links().size(), 0.0);
    visitLogRow(
        probe, [&](double) { kinds_.push_back(-1); },
        [&](const char*) { kinds_.push_back(static_cast<int>(codes_.size())), codes_.emplace_back(); });
    for (std::size_t c = 0; c < names_.size(); ++c) {
      if (kinds_[c] < 0) {
        arrays_.emplace_back(static_cast<py::ssize_t>(capacity_));
        data_.push_back(arrays_.back().mutable_data());
      } else {
        arrays_.emplace_back();
        data_.push_back(nullptr);
      }
    }
    for (auto& codes : codes_) codes.reserve(static_cast<std::size_t>(capacity_));
    texts_.resize(codes_.size());
  }
  void add(const LogRow& row) {
    if (rows_ >= capacity_) return;  // never: the run has as many steps as checkRunSize counted
    std::size_t c = 0;
    visitLogRow(
        row, [&](double v) { data_[c++][rows_] = v; },
        [&](const char* text) {
          std::vector<std::string>& seen = texts_[static_cast<std::size_t>(kinds_[c])];
          std::size_t k = 0;
          while (k < seen.size() && seen[k] != text) ++k;
          if (k == seen.size()) seen.emplace_back(text);
          codes_[static_cast<std::size_t>(kinds_[c++])].push_back(static_cast<std::uint16_t>(k));
        });
    ++rows_;
  }
  /// The table of rows kept in a result's log (a folder run's thinned share).
  static py::dict of(const RobotModel& model, const std::vector<LogRow>& rows) {
    LogTable table(model, static_cast<std::int64_t>(rows.size()));
    for (const LogRow& row : rows) table.add(row);
    return table.take();
  }
  /// Column name -> array (float64, or str for the text columns), of the rows added.
  py::dict take() {
    const py::object np = py::module_::import("numpy");
    py::dict out;
    for (std::size_t c = 0; c < names_.size(); ++c) {
      if (kinds_[c] < 0) {
        out[py::str(names_[c])] = rows_ == capacity_ ? py::object(arrays_[c])
                                                     : arrays_[c][py::slice(0, static_cast<py::ssize_t>(rows_), 1)];
      } else {
        const auto k = static_cast<std::size_t>(kinds_[c]);
        py::array_t<std::uint16_t> codes(static_cast<py::ssize_t>(codes_[k].size()));
        std::copy(codes_[k].begin(), codes_[k].end(), codes.mutable_data());
        py::list distinct;
        for (const std::string& t : texts_[k]) distinct.append(py::str(t));
        if (texts_[k].empty()) distinct.append(py::str(""));
        out[py::str(names_[c])] = np.attr("array")(distinct, "dtype"_a = "str")[codes];
      }
    }
    return out;
  }

 private:
  std::vector<std::string> names_;
  std::int64_t capacity_, rows_ = 0;
  std::vector<int> kinds_;  // per column: -1 a number, else the index of its text column
  std::vector<py::array_t<double>> arrays_;
  std::vector<double*> data_;
  std::vector<std::vector<std::uint16_t>> codes_;
  std::vector<std::vector<std::string>> texts_;  // per text column, the distinct texts seen
};

py::object jsonObject(const nlohmann::json& j) { return py::module_::import("json").attr("loads")(jsonText(j)); }

struct PyRun {
  py::dict logs;     // method -> {column -> array}
  py::object summary;
  bool interrupted = false;
  std::string folder;
  std::vector<std::string> figures;
  std::string view;  // folder/view.html, '' when none
  std::vector<Eigen::VectorXd> final_q;
  std::vector<std::string> methods;
};

PyRun runScenario(Scenario& s, const py::object& output, bool force, std::int64_t max_steps, const std::string& figures) {
  const FigureFormats formats = FigureFormats::parse(figures, "figures");
  // Fields may have changed in place since the scenario was made (s.simulation.settle_time = ...).
  checkScenario(s);
  // What scenario files derive from the controller, derived the same way.
  s.simulation.dt = s.controller.dt;
  s.simulation.safety_distance = s.controller.vpcm.safety_distance;
  s.proximity.query_distance = s.controller.vpcm.reach();
  const RunSize size = checkRunSize(s, max_steps);
  // The run reads a copy (sharing the immutable model and trajectory): another thread may change
  // the scenario meanwhile.
  const Scenario snapshot = s;
  geometry::Proximity proximity(*snapshot.model, snapshot.obstacles, snapshot.proximity);
  // The scene that cannot keep the control rate, said as irk run says it (timed on this proximity).
  if (const std::string slow = rateWarning(snapshot, proximity); !slow.empty()) {
    if (PyErr_WarnEx(PyExc_RuntimeWarning, slow.c_str(), 1) < 0) throw py::error_already_set();
  }
  std::unique_ptr<OutputFolder> folder;
  if (!output.is_none()) folder = std::make_unique<OutputFolder>(pathArg(output), "run", force, s.inputs, size.bytes);

  SignalPoll poll;  // Ctrl-C in the interpreter stops the run between steps
  RunHooks hooks;
  hooks.cancelled = std::ref(poll);
  // In memory, every row goes straight into its method's arrays, made here for the run's steps.
  std::map<std::string, std::unique_ptr<LogTable>> tables;
  if (!folder) {
    for (const std::string& method : snapshot.methods) {
      tables[method] = std::make_unique<LogTable>(*snapshot.model, size.steps_per_method);
    }
    hooks.rows = [&tables](const std::string& method) -> std::function<void(const LogRow&)> {
      LogTable* table = tables.at(method).get();
      return [table](const LogRow& row) { table->add(row); };
    };
  }
  ScenarioRun run;
  {
    py::gil_scoped_release release;
    run = folder ? writeScenarioRun(snapshot, proximityWitnesses(proximity), *folder, nullptr, hooks, formats)
                 : runScenarioMethods(snapshot, proximityWitnesses(proximity), hooks);
  }
  if (poll.signalled) {
    if (!folder) throw py::error_already_set();  // the KeyboardInterrupt
    // A folder run keeps its partial folder: the KeyboardInterrupt says where, as irk run does.
    raiseKeyboardInterrupt("interrupted: kept " + run.folder.string() + " (" + std::to_string(run.results.size()) +
                           " of " + std::to_string(snapshot.methods.size()) +
                           " methods, the last one cut short; it holds INCOMPLETE)");
  }
  PyRun out;
  for (const SimulationResult& r : run.results) {
    out.logs[py::str(r.method)] = folder ? LogTable::of(*s.model, r.log) : tables.at(r.method)->take();
    out.final_q.push_back(r.final_q);
    out.methods.push_back(r.method);
  }
  out.summary = jsonObject(run.summary);
  out.interrupted = run.interrupted;
  out.folder = run.folder.string();
  out.figures = run.figures;
  if (run.view) out.view = (run.folder / "view.html").string();
  return out;
}

const char* kRunDoc = R"doc(Runs every method of the scenario.

output: a folder to write as `irk run -o` does (one CSV per method, summary.json, plots/); None
    keeps everything in memory. An existing folder is replaced only when irk wrote it and force is set.
max_steps: refuse runs of more control steps (all methods together).
figures: the figure files of a folder run: "png", "svg" or "png,svg".

Returns a Run: logs (method -> {CSV column name -> array}; a folder run keeps every row up to 32768
steps, then a thinned share: the CSV has them all) and summary (the dict summary.json holds).
Ctrl-C stops the run between steps (KeyboardInterrupt).)doc";

}  // namespace

void bindScenario(py::module_& m) {
  using namespace pybind11::literals;
  py::enum_<TaskVelocityForm>(m, "TaskVelocityForm", "How the task velocity is formed from the trajectory.")
      .value("FEEDFORWARD_GAIN", TaskVelocityForm::kFeedforwardGain)
      .value("PAPER_FINITE_DIFFERENCE", TaskVelocityForm::kPaperFiniteDifference);

  py::class_<SimulationOptions>(m, "SimulationOptions",
                                "The simulated run: duration (None: the trajectory's), task velocity form, settle time. "
                                "dt and safety_distance follow the scenario's controller.")
      .def_readonly("dt", &SimulationOptions::dt)
      .def_property(
          "duration",
          [](const SimulationOptions& o) { return o.duration == 0.0 ? std::nullopt : std::optional<double>(o.duration); },
          [](SimulationOptions& o, const std::optional<double>& duration) { o.duration = durationArg(duration, "simulation.duration"); },
          "Simulated time (s): None (the trajectory's) or in [MIN_DURATION, MAX_DURATION]; 0 is refused, as in a "
          "scenario file.")
      .def_readwrite("form", &SimulationOptions::form)
      .def_property(
          "settle_time", [](const SimulationOptions& o) { return o.settle_time; },
          [](SimulationOptions& o, double settle_time) {
            // Its run's duration is checked by Scenario.run (the options do not know their scenario).
            requireArg("simulation.settle_time", rangeProblem(settle_time, 0.0, kMaxSettleTime));
            o.settle_time = settle_time;
          },
          "Time (s) before the metrics 'after settle' count: in [0, 3600], not beyond the run.")
      .def_readonly("safety_distance", &SimulationOptions::safety_distance);

  py::class_<PyRun>(m, "Run", "What a scenario run produced.")
      .def_readonly("logs", &PyRun::logs, "method -> {CSV column name -> NumPy array}.")
      .def_readonly("summary", &PyRun::summary, "The dict summary.json holds.")
      .def_readonly("interrupted", &PyRun::interrupted)
      .def_readonly("folder", &PyRun::folder, "The output folder ('' for a run in memory).")
      .def_readonly("figures", &PyRun::figures, "PNG file names in folder/plots.")
      .def_readonly("view", &PyRun::view,
                    "The 3-D viewer folder/view.html ('' for a run in memory, or an irk built without the viewer).")
      .def_readonly("methods", &PyRun::methods)
      .def_property_readonly("final_q", [](const PyRun& r) {
        py::dict out;
        for (std::size_t k = 0; k < r.methods.size(); ++k) out[py::str(r.methods[k])] = r.final_q[k];
        return out;
      }, "method -> the configuration at the end of the run.");

  py::class_<Scenario>(m, "Scenario",
                       "A robot, a task, obstacles, controller parameters and the methods to run: read from a\n"
                       "scenario file (Scenario.load) or built here. Fields keep the file's meaning.")
      .def(py::init([](const RobotModel& model, const Trajectory& trajectory, const py::object& initial_q,
                       std::vector<std::string> methods, const ControllerOptions& controller,
                       const BaselineOptions& baseline, std::vector<geometry::Obstacle> obstacles,
                       const geometry::ProximityOptions& proximity, std::string name, const std::optional<double>& duration,
                       double settle_time, TaskVelocityForm form) {
             // Each argument as the file checks its key (checks.hpp), then the whole as a run checks it.
             auto s = std::make_unique<Scenario>();
             s->name = std::move(name);
             s->model = std::make_unique<RobotModel>(model);
             s->urdf = model.source();
             s->trajectory = cloneTrajectory(trajectory);
             s->initial_q = initial_q.is_none() ? model.neutralConfiguration() : initialQArg(*s, model, initial_q);
             requireArg("methods", methodsProblem(methods));
             s->methods = std::move(methods);
             s->controller = controller;
             s->baseline = baseline;
             checkObstacles(obstacles);
             s->obstacles = std::move(obstacles);
             s->proximity = proximity;
             // Pairs computed when none are given: "in collision" is closer than the controller's d_S, "default"
             // at initial_q, as in a file.
             s->proximity.self_collision_distance = controller.vpcm.safety_distance;
             if (s->proximity.default_configuration.size() == 0) s->proximity.default_configuration = s->initial_q;
             s->simulation.duration = durationArg(duration, "duration");
             requireArg("settle_time", settleTimeProblem(settle_time, runDuration(*s)));
             s->simulation.settle_time = settle_time;
             s->simulation.form = form;
             checkScenario(*s);
             return s;
           }),
           py::arg("model"), py::arg("trajectory"), py::kw_only(), py::arg("initial_q") = py::none(),
           py::arg("methods") = std::vector<std::string>{"irk"}, py::arg("controller") = ControllerOptions{},
           py::arg("baseline") = BaselineOptions{}, py::arg("obstacles") = std::vector<geometry::Obstacle>{},
           py::arg("proximity") = geometry::ProximityOptions{}, py::arg("name") = "python", py::arg("duration") = py::none(),
           py::arg("settle_time") = 0.0, py::arg("form") = TaskVelocityForm::kFeedforwardGain,
           "A scenario from Python objects (the model and the trajectory are copied).")
      .def_static("load", [](const py::object& path) { return readScenario(pathArg(path)); }, py::arg("path"),
                  "Reads and validates a scenario file; raises InputError naming the file, key, line and value.")
      .def(
          "override",
          [](Scenario& s, const std::optional<std::string>& methods, const std::optional<double>& duration,
             const py::object& params) {
            // None is "not given"; an empty text is an error, as irk run's --methods '' and --params '' are.
            if (methods && methods->empty()) throw InputError("methods: expected a value, got an empty one");
            const std::string params_file = params.is_none() ? std::string() : pathArg(params);
            if (!params.is_none() && params_file.empty()) throw InputError("params: expected a value, got an empty one");
            overrideScenario(s, methods.value_or(std::string()), duration, params_file);
          },
          py::kw_only(), py::arg("methods") = py::none(), py::arg("duration") = py::none(), py::arg("params") = py::none(),
          "As irk run's --methods \"a,b\", --duration and --params (a parameter file from irk tune); None leaves "
          "the file's.")
      .def("run", &runScenario, py::kw_only(), py::arg("output") = py::none(), py::arg("force") = false,
           py::arg("max_steps") = kDefaultMaxSteps, py::arg("figures") = "png", kRunDoc)
      .def_readonly("file", &Scenario::file)
      .def_readwrite("name", &Scenario::name)
      .def_readonly("description", &Scenario::description)
      .def_readonly("urdf", &Scenario::urdf)
      .def_property_readonly("model", [](const Scenario& s) -> const RobotModel& { return *s.model; },
                             py::return_value_policy::reference_internal)
      .def_property_readonly("trajectory", [](const Scenario& s) -> const Trajectory& { return *s.trajectory; },
                             py::return_value_policy::reference_internal)
      // The setters check what they set as the constructor does; run() checks the whole again
      // (a field of s.simulation or s.controller may be changed in place).
      .def_property(
          "initial_q", [](const Scenario& s) { return Eigen::VectorXd(s.initial_q); },
          [](Scenario& s, const py::handle& q) { s.initial_q = initialQArg(s, *s.model, q); })
      .def_property(
          "controller", [](Scenario& s) -> ControllerOptions& { return s.controller; },
          [](Scenario& s, const ControllerOptions& o) {
            o.validate(*s.model);
            s.controller = o;
          },
          py::return_value_policy::reference_internal)
      .def_property(
          "baseline", [](Scenario& s) -> BaselineOptions& { return s.baseline; },
          [](Scenario& s, const BaselineOptions& o) {
            o.validate();
            s.baseline = o;
          },
          py::return_value_policy::reference_internal)
      .def_property(
          "simulation", [](Scenario& s) -> SimulationOptions& { return s.simulation; },
          [](Scenario& s, const SimulationOptions& o) {
            Scenario probe = s;  // the cross checks (settle time within the run) on the new value
            probe.simulation = o;
            if (o.duration != 0.0) requireArg("simulation.duration", durationProblem(o.duration));
            requireArg("simulation.settle_time", settleTimeProblem(o.settle_time, runDuration(probe)));
            s.simulation = o;
          },
          py::return_value_policy::reference_internal)
      .def_property(
          "obstacles", [](const Scenario& s) { return s.obstacles; },
          [](Scenario& s, const std::vector<geometry::Obstacle>& obstacles) {
            checkObstacles(obstacles);
            s.obstacles = obstacles;
          })
      .def_readwrite("proximity", &Scenario::proximity)
      .def_property(
          "methods", [](const Scenario& s) { return s.methods; },
          [](Scenario& s, const std::vector<std::string>& methods) {
            requireArg("methods", methodsProblem(methods));
            s.methods = methods;
          })
      .def_property_readonly(
          "perception", [](const Scenario& s) { return s.perception.kind; },
          "What the controller knows of the world: 'exact' or 'camera' (the file's perception:).")
      .def_property(
          "camera", [](const Scenario& s) { return s.perception.camera; },
          [](Scenario& s, const DepthCameraOptions& o) {
            o.validate();  // the one check of every door
            s.perception.camera = o;
          },
          "The depth camera of perception: camera (a DepthCameraOptions; set: validated as a whole).")
      .def_property(
          "self_filter", [](const Scenario& s) { return s.perception.self_filter; },
          [](Scenario& s, const std::optional<geometry::SelfFilterOptions>& o) {
            if (o) o->validate();
            s.perception.self_filter = o;
          },
          "The camera's self-filter (a SelfFilterOptions), or None: off.")
      .def_readonly("inputs", &Scenario::inputs, "Every file the scenario made irk read.")
      .def_readonly("warnings", &Scenario::warnings, "What the reader noticed but allowed.")
      .def_readonly("notes", &Scenario::notes,
                    "With self_collision and no robot.srdf: how many link pairs were disabled and why (as irk run\n"
                    "prints on stderr).")
      .def("log_columns", [](const Scenario& s) { return logColumns(*s.model); }, "The CSV's column names.")
      .def("current_parameters", [](const Scenario& s) { return currentParameters(s); },
           "The scenario's value of each tunable parameter.")
      .def(
          "apply_parameters",
          [](Scenario& s, const ParameterSet& values, const std::string& origin) { applyParameters(s, values, origin); },
          py::arg("values"), py::arg("origin") = "apply_parameters",
          "Lays parameters (name -> value, as a parameter file holds them) over the scenario.");

  m.def("log_columns", &logColumns, py::arg("model"), "The column names of a method's CSV for this model.");
  m.def("read_parameter_file", [](const py::object& path) { return readParameterFile(pathArg(path)); }, py::arg("path"),
        "A parameter file (irk tune's output) as a dict name -> value.");
  m.def(
      "tunable_parameters",
      [] {
        py::list out;
        for (const TunableParameter& p : tunableParameters()) {
          out.append(py::dict("name"_a = p.name, "section"_a = p.section, "lo"_a = p.lo, "hi"_a = p.hi,
                              "meaning"_a = p.meaning));
        }
        return out;
      },
      "Every parameter a parameter file may hold, with its section and range.");
  m.attr("DEFAULT_MAX_STEPS") = kDefaultMaxSteps;
  m.attr("MIN_DURATION") = kMinDuration;
  m.attr("MAX_DURATION") = kMaxDuration;
  m.attr("MAX_SETTLE_TIME") = kMaxSettleTime;
  m.def(
      "check_scenario", [](const Scenario& s) { checkScenario(s); }, py::arg("scenario"),
      "Every check a scenario file's values get, on a scenario as it is now (run() does it first); raises InputError.");
}

}  // namespace irk::python
