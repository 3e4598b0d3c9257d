#pragma once
// `irk run`: every requested method on one scenario; per-step CSV, summary.json, a comparison table.

#include <ostream>
#include <stdexcept>
#include <string>

namespace irk::apps {

struct RunArgs {
  std::string scenario;
  std::string output;      ///< Output folder; written whole, or not at all.
  std::string methods;     ///< "a,b": overrides the scenario's list.
  double duration = 0.0;   ///< > 0: overrides the scenario's duration.
  bool force = false;      ///< Replace an existing output folder.
};

/// Thrown when Ctrl-C stopped a run; the message says what was kept.
class RunInterrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// @throws InputError on bad input (nothing is written then); RunInterrupted after Ctrl-C.
void runScenario(const RunArgs& args, std::ostream& out);

}  // namespace irk::apps
