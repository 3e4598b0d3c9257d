#pragma once
// `irk run` over a list of one scenario value (--latency 0,1,2,4 or --velocity-gain 5,50,200): an
// ordinary run folder per value, DIR/NAME_VALUE/, beside DIR/sweep.json (what the physics said of
// each method at each value) and DIR/sweep.png (clearance and contacts against the value). The
// sweep folder is one output: written whole (its runs inside it) or not at all.

#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "irk/geometry/proximity.hpp"
#include "irk/scenario/figures.hpp"
#include "irk/scenario/output.hpp"
#include "irk/scenario/run.hpp"
#include "irk/scenario/scenario.hpp"

namespace irk::apps {

/// A scenario value `irk run` takes as a list. One table of them (sweepOptions()): sweeping another
/// value (the camera's rate) is one entry there, its folders' stem in kSweepRunStems (output.hpp),
/// and its option's name in the README.
struct SweepOption {
  std::string option;  ///< "--latency"
  std::string name;    ///< The runs' folders' stem (one of kSweepRunStems) and sweep.json's "swept".
  std::string key;     ///< What it sets in the scenario, as summary.json names it: "plant.command_latency".
  std::string label;   ///< The figure's x axis.
  bool log_axis = false;  ///< The figure's x axis in decades (a gain).
  bool whole = false;     ///< Its values are whole numbers (sweep.json writes them so).
  std::string help;
  /// One item of the list, validated: @throws InputError naming the option and the item.
  std::function<double(const std::string& item)> read;
  /// Sets the value in the scenario: @throws InputError when the scenario cannot take it.
  std::function<void(Scenario& s, double value)> apply;
};

/// --latency, --velocity-gain (in the order `irk run --help` lists them).
const std::vector<SweepOption>& sweepOptions();

/// The values of a list "v1,v2,...", each read by `option.read`, refused (one line naming the option,
/// the list and the item) when an item is empty or given twice.
std::vector<double> readSweepList(const SweepOption& option, const std::string& text);

/// The lists given to `irk run`, an entry per option of sweepOptions() (empty: not given).
using SweepLists = std::vector<std::vector<double>>;

/// What `irk run` sweeps: the option whose list has more than one value (null: none, an ordinary
/// run), after each option given one value has set it in `s`.
/// @throws InputError when two options are given lists, or the scenario cannot take a value.
struct Sweep {
  const SweepOption* option = nullptr;
  std::vector<double> values;
  explicit operator bool() const { return option != nullptr; }
};
Sweep applySweepLists(Scenario& s, const SweepLists& lists);

/// The sweep's size: one run's (checkRunSize) times its values.
/// @throws InputError as checkRunSize, and when all the runs together have more than `max_steps`.
RunSize checkSweepSize(const Scenario& s, const Sweep& sweep, std::int64_t max_steps);

/// Runs `s` once per value into `folder` (its runs as sub-folders), then writes sweep.json and the
/// figure and commits it. `run_into` runs one value's methods into an output folder.
void runSweep(Scenario& s, const Sweep& sweep, OutputFolder& folder, const FigureFormats& formats,
              const std::function<void(Scenario&, OutputFolder&)>& run_into, std::ostream& out);

/// sweep.json of the summaries of the runs (one per value, in order).
nlohmann::json sweepJson(const Scenario& s, const Sweep& sweep, const std::vector<nlohmann::json>& summaries);

/// The figure of sweep.json: MuJoCo's clearance (d_S dashed) and the contacts against the value, a
/// line a method; returns the file names written into `folder`.
std::vector<std::string> writeSweepFigure(const nlohmann::json& sweep, const SweepOption& option,
                                          const std::filesystem::path& folder, const FigureFormats& formats);

}  // namespace irk::apps
