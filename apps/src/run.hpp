#pragma once
// `irk run`: every requested method on one scenario; per-step CSV, summary.json, a comparison table.

#include <ostream>
#include <string>

namespace irk::apps {

struct RunArgs {
  std::string scenario;
  std::string output;      ///< Output folder; written whole, or not at all.
  std::string methods;     ///< "a,b": overrides the scenario's list.
  double duration = 0.0;   ///< > 0: overrides the scenario's duration.
  bool force = false;      ///< Replace an existing output folder.
};

/// @throws InputError on bad input (nothing is written then).
void runScenario(const RunArgs& args, std::ostream& out);

}  // namespace irk::apps
