#pragma once
// `irk tune`: fits the smoothing, singularity and gain parameters of the method to one or more
// scenarios (the scenario library's TunePlan, irk/scenario/tune.hpp), writes a parameter file that
// `irk run --params` accepts and prints the metrics before and after, on the training scenarios and
// on held-out ones.

#include <ostream>
#include <string>

#include "irk/scenario/tune.hpp"

namespace irk::apps {

struct TuneArgs {
  TuneOptions options;  ///< What to fit, to what.
  std::string output;   ///< The parameter file to write.
  bool force = false;   ///< Replace an existing parameter file that irk tune wrote.
};

/// @throws InputError on bad input (nothing written); Interrupted (interrupt.hpp) after Ctrl-C.
void tuneScenarios(const TuneArgs& args, std::ostream& out);

}  // namespace irk::apps
