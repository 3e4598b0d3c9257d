#pragma once
// Parameter files: the controller and task parameters `irk tune` fits, written as a subset of the
// scenario format (controller: {sigma1: ..}, task: {position_gain: ..}) that `irk run --params`
// and `irk replay --params` lay over a scenario.

#include <map>
#include <string>
#include <vector>

#include "irk/controller.hpp"

namespace irk {

struct Scenario;

/// One parameter that can be fitted and laid over a scenario: the one table of their names,
/// sections, ranges (which the scenario reader, parameter files and irk tune all use) and fields.
struct TunableParameter {
  std::string name;     ///< Key in its section, as in scenario files ("sigma1").
  std::string section;  ///< "controller" or "task".
  double lo, hi;        ///< Valid range, in scenario files and parameter files alike.
  std::string meaning;
  double& (*field)(ControllerOptions&);  ///< Where the value lives.
};

/// Every parameter a parameter file may hold, in a fixed order.
const std::vector<TunableParameter>& tunableParameters();

/// The parameter of that name. @throws InputError listing the known ones.
const TunableParameter& tunableParameter(const std::string& name);

/// Parameter name → value.
using ParameterSet = std::map<std::string, double>;

/// The scenario's current value of each parameter.
ParameterSet currentParameters(const Scenario& scenario);

/// True when `name` changes what the scenario's irk controller does (sigma1 is unused by the
/// velocity damper law, the gains by the paper's finite-difference task velocity, and so on).
bool parameterMatters(const Scenario& scenario, const std::string& name);

/// Sets the values and what follows from them (the proximity reach d_S + sigma2), then validates. @throws InputError naming `origin` and the parameter when a value is
/// out of range or breaks a rule (sigma1 < sigma2), or a gain is set on a paper-velocity scenario.
void applyParameters(Scenario& scenario, const ParameterSet& values, const std::string& origin);

/// Reads a parameter file. Unknown sections or keys, wrong types and out-of-range values are
/// errors naming the file, the key path, the line and the value.
ParameterSet readParameterFile(const std::string& path);

/// The text of a parameter file of `values`, with `comment` lines (each prefixed "# ") on top.
std::string parameterFileText(const ParameterSet& values, const std::vector<std::string>& comment);

}  // namespace irk
