#include "sweep.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>

#include "interrupt.hpp"
#include "irk/errors.hpp"
#include "irk/option_ranges.hpp"
#include "irk/scenario/chart.hpp"
#include "number_options.hpp"

namespace irk::apps {
namespace fs = std::filesystem;
namespace {

// The plant options a sweep sets are the MuJoCo plant's: the kinematic one refuses them.
void needMujoco(const Scenario& s, const std::string& option, const std::string& what) {
  if (s.plant != "mujoco")
    throw InputError(option + ": the kinematic plant has no " + what + " (give --plant mujoco, or plant: mujoco in " +
                     s.file + ")");
}

// One list item of a number option within `range`: "OPTION 'ITEM': expected a value in [...]" else.
double rangedNumber(const char* option, const std::string& item, const OptionRange& range) {
  const double value = numberOption(option, item);
  if (const std::string problem = range.problem(value); !problem.empty())
    throw InputError(std::string(option) + " '" + item + "': " + problem);
  return value;
}

// An option's names and texts; its reading and setting are the caller's.
SweepOption named(const char* option, const char* name, const char* key, const char* label, const char* help) {
  SweepOption o;
  o.option = option, o.name = name, o.key = key, o.label = label, o.help = help;
  return o;
}

SweepOption latencyOption() {
  SweepOption o = named("--latency", "latency", "plant.command_latency", "command latency (control cycles)",
                        "Command latency of the MuJoCo plant (control cycles; overrides plant.command_latency); a "
                        "list 0,1,2,4 runs once per value into OUTPUT/latency_N with OUTPUT/sweep.json and sweep.png");
  o.whole = true;
  o.read = [](const std::string& item) {
    return static_cast<double>(wholeOption("--latency", item, 0, plant::kMaxLatencyCycles));
  };
  o.apply = [](Scenario& s, double cycles) {
    needMujoco(s, "--latency", "latency");
    s.plant_options.command_latency = static_cast<int>(cycles);
  };
  return o;
}

SweepOption velocityGainOption() {
  SweepOption o = named("--velocity-gain", "velocity_gain", "plant.velocity_gain", "velocity servo gain (1/s)",
                        "Gain of the MuJoCo plant's velocity servo (1/s; overrides plant.velocity_gain); a list "
                        "5,50,200 runs once per value into OUTPUT/velocity_gain_G with OUTPUT/sweep.json and sweep.png");
  o.log_axis = true;
  o.read = [](const std::string& item) { return rangedNumber("--velocity-gain", item, ranges::kPlantVelocityGain); };
  o.apply = [](Scenario& s, double gain) {
    needMujoco(s, "--velocity-gain", "servo");
    if (s.plant_options.actuation != plant::Actuation::kVelocity)
      throw InputError("--velocity-gain: the plant's actuation is " +
                       std::string(plant::to_string(s.plant_options.actuation)) + ", not velocity (plant.actuation in " +
                       s.file + "), so the velocity servo's gain would change nothing");
    s.plant_options.velocity_gain = gain;
  };
  return o;
}

SweepOption cameraRateOption() {
  SweepOption o = named("--camera-rate", "camera_rate", "camera.rate", "camera rate (frames/s)",
                        "Frame rate of the scenario's depth camera (Hz; overrides camera.rate, perception: camera "
                        "only); a list 5,15,30 runs once per value into OUTPUT/camera_rate_R with OUTPUT/sweep.json "
                        "and sweep.png");
  o.log_axis = true;
  o.read = [](const std::string& item) { return rangedNumber("--camera-rate", item, ranges::kCameraRate); };
  o.apply = [](Scenario& s, double rate) {
    if (!s.perception.isCamera())
      throw InputError("--camera-rate: " + s.file + " has no camera (perception: camera), so its rate would change nothing");
    s.perception.camera.rate = rate;
  };
  return o;
}

// The value as sweep.json writes it: a whole one as an integer.
nlohmann::json valueJson(const SweepOption& option, double value) {
  return option.whole ? nlohmann::json(static_cast<long long>(value)) : nlohmann::json(value);
}

// "latency_4", "velocity_gain_0.5": the run folder of one value.
std::string runFolderName(const SweepOption& option, double value) { return option.name + "_" + formatNumber(value); }

nlohmann::json readJson(const fs::path& path) {
  std::ifstream f(path);
  nlohmann::json j = nlohmann::json::parse(f, nullptr, false);
  if (j.is_discarded()) throw std::runtime_error(path.string() + ": cannot be read back");
  return j;
}

void writeText(const fs::path& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
  f.flush();
  if (!f) throw std::runtime_error(path.string() + ": cannot write (disk full?)");
}

}  // namespace

const std::vector<SweepOption>& sweepOptions() {
  static const std::vector<SweepOption> options = {latencyOption(), velocityGainOption(), cameraRateOption()};
  return options;
}

std::vector<double> readSweepList(const SweepOption& option, const std::string& text) {
  std::vector<double> values;
  std::vector<std::string> items;
  std::size_t start = 0;
  for (std::size_t comma = text.find(','); ; comma = text.find(',', start)) {
    items.push_back(text.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  const std::string said = option.option + " '" + text + "'";
  for (std::size_t k = 0; k < items.size(); ++k) {
    if (items[k].empty() && items.size() > 1)
      throw InputError(said + ": item " + std::to_string(k + 1) + " is empty (expected values v1,v2,...)");
    const double value = option.read(items[k]);
    if (std::find(values.begin(), values.end(), value) != values.end())
      throw InputError(said + ": " + items[k] + " is given twice (each value is one run)");
    values.push_back(value == 0.0 ? 0.0 : value);  // -0 is 0 (and its folder latency_0)
  }
  return values;
}

Sweep applySweepLists(Scenario& s, const SweepLists& lists) {
  Sweep sweep;
  const std::vector<SweepOption>& options = sweepOptions();
  for (std::size_t k = 0; k < options.size() && k < lists.size(); ++k) {
    if (lists[k].empty()) continue;
    for (double value : lists[k]) options[k].apply(s, value);  // each value the scenario takes, before any run
    if (lists[k].size() == 1) continue;
    if (sweep)
      throw InputError(sweep.option->option + " and " + options[k].option +
                       " are both lists: irk run sweeps one value at a time (give the other one value)");
    sweep.option = &options[k];
    sweep.values = lists[k];
  }
  return sweep;
}

RunSize checkSweepSize(const Scenario& s, const Sweep& sweep, std::int64_t max_steps) {
  RunSize size = checkRunSize(s, max_steps);
  const auto runs = static_cast<double>(sweep.values.size());
  const double total = runs * static_cast<double>(size.steps_per_method) * static_cast<double>(s.methods.size());
  if (total > static_cast<double>(max_steps)) {
    throw InputError(sweep.option->option + ": " + formatNumber(runs) + " runs x " +
                     formatNumber(static_cast<double>(size.steps_per_method)) + " steps x " +
                     std::to_string(s.methods.size()) + " methods = " + formatNumber(total) +
                     " steps, over the limit of " + std::to_string(max_steps) + " (--max-steps raises it)");
  }
  size.csv_bytes = static_cast<std::uintmax_t>(runs * static_cast<double>(size.csv_bytes));
  size.bytes = static_cast<std::uintmax_t>(runs * static_cast<double>(size.bytes));
  return size;
}

void runSweep(Scenario& s, const Sweep& sweep, OutputFolder& folder, const FigureFormats& formats,
              const std::function<void(Scenario&, OutputFolder&)>& run_into, std::ostream& out) {
  const SweepOption& option = *sweep.option;
  std::vector<nlohmann::json> summaries;
  // A signal between two runs (when no run's own scope lives) stops the sweep before the next one.
  InterruptScope between;
  const auto kept = [&] {
    return "kept " + folder.partial().string() + " (" + std::to_string(summaries.size()) + " of " +
           std::to_string(sweep.values.size()) + " runs whole; it holds INCOMPLETE)";
  };
  for (double value : sweep.values) {
    const std::string name = runFolderName(option, value);
    if (InterruptScope::requested()) throw Interrupted("interrupted: " + kept());
    out << "\n" << option.option << " " << formatNumber(value) << ": " << name << "\n";
    option.apply(s, value);
    const fs::path run_path = folder.partial() / name;
    try {
      OutputFolder run_folder(run_path.string(), "run", false, s.inputs, 0);
      run_into(s, run_folder);
    } catch (const Interrupted& e) {
      throw Interrupted(std::string(e.what()) + "; the sweep " + kept());
    }
    summaries.push_back(readJson(run_path / "summary.json"));
  }
  const nlohmann::json table = sweepJson(s, sweep, summaries);
  writeText(folder.partial() / "sweep.json", jsonText(table));
  const std::vector<std::string> figures = writeSweepFigure(table, option, folder.partial(), formats);
  folder.commit();
  out << "\nwrote " << folder.target().string() << " (" << sweep.values.size() << " runs, sweep.json";
  for (const std::string& f : figures) out << ", " << f;
  out << ")\n";
}

nlohmann::json sweepJson(const Scenario& s, const Sweep& sweep, const std::vector<nlohmann::json>& summaries) {
  const SweepOption& option = *sweep.option;
  nlohmann::json j;
  j["scenario"] = s.name;
  j["swept"] = option.name;
  j["key"] = option.key;
  j["option"] = option.option;
  j["values"] = nlohmann::json::array();
  for (double v : sweep.values) j["values"].push_back(valueJson(option, v));
  j["methods"] = s.methods;
  j["dt"] = s.controller.dt;
  j["safety_distance"] = s.controller.vpcm.safety_distance;
  j["runs"] = nlohmann::json::array();
  for (std::size_t k = 0; k < summaries.size() && k < sweep.values.size(); ++k) {
    nlohmann::json run;
    run["value"] = valueJson(option, sweep.values[k]);
    run["folder"] = runFolderName(option, sweep.values[k]);
    for (const auto& [method, metrics] : summaries[k].at("methods").items()) {
      nlohmann::json m = metrics.contains("physics") ? metrics["physics"] : nlohmann::json::object();
      m["model_min_clearance"] = metrics.at("min_clearance");  // irk's own model's, for comparison
      m["position_error_max"] = metrics.at("position_error_max");
      run["methods"][method] = m;
    }
    j["runs"].push_back(run);
  }
  return j;
}

std::vector<std::string> writeSweepFigure(const nlohmann::json& sweep, const SweepOption& option,
                                          const fs::path& folder, const FigureFormats& formats) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto x_of = [&](double v) { return option.log_axis ? std::log10(v) : v; };
  Chart chart{sweep.value("scenario", std::string()) + ": MuJoCo's clearance and contacts against the " + option.name +
                  " (dt " + formatNumber(sweep.at("dt").get<double>()) + " s; dashed: d_S)",
              option.label + (option.log_axis ? ", in decades" : ""),
              {}};
  for (const double v : sweep.at("values")) chart.xticks.emplace_back(x_of(v), formatNumber(v));
  Panel clearance, contacts, steps;
  clearance.ylabel = "clearance m";
  contacts.ylabel = "contacts";
  steps.ylabel = "steps in contact";
  const std::vector<std::string> methods = sweep.at("methods").get<std::vector<std::string>>();  // irk first
  for (std::size_t k = 0; k < methods.size(); ++k) {
    Series c, n, t;
    c.label = methods[k];
    c.color = methodColour(k);
    methodPattern(k, c);
    c.marker = 4.0;
    n = t = c;
    for (const auto& run : sweep.at("runs")) {
      const double x = x_of(run.at("value").get<double>());
      const nlohmann::json& m = run.at("methods").value(methods[k], nlohmann::json::object());
      auto number = [&](const char* key) {
        return m.contains(key) && m[key].is_number() ? m[key].get<double>() : nan;
      };
      c.x.push_back(x), c.y.push_back(number("min_clearance"));
      n.x.push_back(x), n.y.push_back(number("contacts"));
      t.x.push_back(x), t.y.push_back(number("contact_steps"));
    }
    clearance.series.push_back(std::move(c));
    contacts.series.push_back(std::move(n));
    steps.series.push_back(std::move(t));
  }
  if (!chart.xticks.empty()) {
    Series d_s;
    d_s.color = {90, 90, 90};
    d_s.dashed = true;
    d_s.width = 1.2;
    d_s.x = {chart.xticks.front().first, chart.xticks.back().first};
    const double d = sweep.at("safety_distance").get<double>();
    d_s.y = {d, d};
    clearance.series.push_back(std::move(d_s));
  }
  chart.panels = {std::move(clearance), std::move(contacts), std::move(steps)};
  chart.panel_height = 220;
  const Image image = renderChart(chart);
  std::vector<std::string> written;
  if (formats.png) image.writePng((folder / "sweep.png").string()), written.push_back("sweep.png");
  if (formats.svg) image.writeSvg((folder / "sweep.svg").string()), written.push_back("sweep.svg");
  return written;
}

}  // namespace irk::apps
