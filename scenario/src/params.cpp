#include "irk/scenario/params.hpp"

#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <sstream>

#include "irk/errors.hpp"
#include "irk/option_ranges.hpp"
#include "irk/scenario/checks.hpp"
#include "irk/scenario/scenario.hpp"
#include "yaml_reader.hpp"

namespace irk {

const TunableParameter& tunableParameter(const std::string& name) {
  for (const TunableParameter& p : tunableParameters()) {
    if (p.name == name) return p;
  }
  std::string known;
  for (const TunableParameter& p : tunableParameters()) known += (known.empty() ? "" : ", ") + p.name;
  throw InputError("unknown parameter '" + name + "' (known: " + known + ")");
}

namespace {
// A tunable parameter of the one range table (irk/option_ranges.hpp): its section and name are
// the range's file key.
TunableParameter tunable(const OptionRange& range, const char* meaning, double& (*field)(ControllerOptions&)) {
  const std::string key = range.file_key;
  return {range.key(), key.substr(0, key.find('.')), range.lo, range.hi, meaning, field};
}
}  // namespace

const std::vector<TunableParameter>& tunableParameters() {
  using O = ControllerOptions;
  using namespace ranges;
  static const std::vector<TunableParameter> all = {
      tunable(kSigma1, "VPCM buffer sigma1 (m): the bound on d-dot ramps to 0 within it",
              [](O& o) -> double& { return o.vpcm.sigma1; }),
      tunable(kSigma2, "VPCM reach sigma2 (m): pairs beyond d_S + sigma2 are ignored",
              [](O& o) -> double& { return o.vpcm.sigma2; }),
      tunable(kDamperSpeed, "xi (m/s) of the velocity damper law", [](O& o) -> double& { return o.vpcm.damper_speed; }),
      tunable(kRecoveryGain, "k_rec (1/s) of the paper-with-recovery law",
              [](O& o) -> double& { return o.vpcm.recovery_gain; }),
      tunable(kOtmmSigmaS, "OTMM threshold sigma_s on the singular values",
              [](O& o) -> double& { return o.otmm.sigma_s; }),
      tunable(kKappa, "OTMM exponent kappa", [](O& o) -> double& { return o.otmm.kappa; }),
      tunable(kCharacteristicLength, "OTMM length l scaling rotations against translations (m)",
              [](O& o) -> double& { return o.otmm.characteristic_length; }),
      tunable(kPositionGain, "task gain K on the position error (1/s)",
              [](O& o) -> double& { return o.task.position_gain; }),
      tunable(kOrientationGain, "task gain K on the orientation error (1/s)",
              [](O& o) -> double& { return o.task.orientation_gain; }),
  };
  return all;
}

ParameterSet currentParameters(const Scenario& s) {
  ParameterSet values;
  ControllerOptions copy = s.controller;
  for (const TunableParameter& p : tunableParameters()) values[p.name] = p.field(copy);
  return values;
}

bool parameterMatters(const Scenario& s, const std::string& name) {
  const ControllerOptions& o = s.controller;
  const bool vpcm = o.vpcm.enabled && !s.obstacles.empty();
  if (name == "sigma1") return vpcm && o.vpcm.law != SmoothingLaw::kVelocityDamper;
  if (name == "sigma2") return vpcm;
  if (name == "damper_speed") return vpcm && o.vpcm.law == SmoothingLaw::kVelocityDamper;
  if (name == "recovery_gain") return vpcm && o.vpcm.law == SmoothingLaw::kPaperWithRecovery;
  if (name == "sigma_s" || name == "kappa" || name == "characteristic_length") return o.otmm.enabled;
  const auto& axes = o.task.axes.enabled;
  const bool gains = s.simulation.form == TaskVelocityForm::kFeedforwardGain;
  if (name == "position_gain") return gains && (axes[0] || axes[1] || axes[2]);
  if (name == "orientation_gain") return gains && (axes[3] || axes[4] || axes[5]);
  tunableParameter(name);
  return false;
}

void applyParameters(Scenario& s, const ParameterSet& values, const std::string& origin) {
  for (const auto& [name, value] : values) {
    const TunableParameter& p = tunableParameter(name);
    // The scenario file's check of the key, in its words.
    if (const std::string problem = rangeProblem(value, p.lo, p.hi); !problem.empty()) {
      throw InputError(origin + ": " + p.section + "." + name + ": " + problem);
    }
    if (p.section == "task" && s.simulation.form == TaskVelocityForm::kPaperFiniteDifference) {
      throw InputError(origin + ": task." + name + ": the scenario " + s.file +
                       " uses the paper's task velocity, whose gains are 1/dt");
    }
    p.field(s.controller) = value;
  }
  s.proximity.query_distance = s.controller.vpcm.reach();
  try {
    s.controller.validate(*s.model);
  } catch (const InputError& e) {
    throw InputError(origin + " on " + s.file + ": " + e.what());
  }
}

static ParameterSet readParameterFileUnguarded(const std::string& path);

ParameterSet readParameterFile(const std::string& path) {
  return guardYaml(path, [&] { return readParameterFileUnguarded(path); });
}

static ParameterSet readParameterFileUnguarded(const std::string& path) {
  const YAML::Node root = loadYamlFile(path);
  const YamlMap top(root, path, "");
  ParameterSet values;
  for (const char* section : {"controller", "task"}) {
    if (!top.has(section)) continue;
    const YamlMap m = top.map(section);
    for (const TunableParameter& p : tunableParameters()) {
      if (p.section == section && m.has(p.name)) values[p.name] = m.number(p.name, 0.0, p.lo, p.hi);
    }
    m.rejectUnknown();
  }
  top.rejectUnknown();
  if (values.empty()) throw InputError(path + ": no parameters (expected controller: and/or task: keys)");
  return values;
}

std::string parameterFileText(const ParameterSet& values, const std::vector<std::string>& comment) {
  std::ostringstream out;
  for (const std::string& line : comment) out << "# " << line << "\n";
  for (const char* section : {"controller", "task"}) {
    bool opened = false;
    for (const TunableParameter& p : tunableParameters()) {
      const auto it = values.find(p.name);
      if (p.section != section || it == values.end()) continue;
      if (!opened) out << section << ":\n", opened = true;
      char number[64];
      std::snprintf(number, sizeof number, "%.10g", it->second);
      out << "  " << p.name << ": " << number << "  # " << p.meaning << "\n";
    }
  }
  return out.str();
}

}  // namespace irk
