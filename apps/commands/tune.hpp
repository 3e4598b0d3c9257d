#pragma once
// `irk tune`: fits the smoothing, singularity and gain parameters of the method to one or more
// scenarios (the scenario library's TunePlan, irk/scenario/tune.hpp), writes a parameter file that
// `irk run --params` accepts and prints the metrics before and after, on the training scenarios and
// on held-out ones.

#include <cstdint>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "irk/scenario/run.hpp"

namespace irk::apps {

struct TuneArgs {
  std::vector<std::string> scenarios;  ///< Training scenarios (at least one).
  std::vector<std::string> held_out;   ///< Evaluated before and after, never fitted.
  std::string output;                  ///< The parameter file to write.
  std::string params;                  ///< "a,b": the parameters to fit; empty: every one that matters.
  int iterations = 12;                 ///< Ceres iterations at most.
  std::optional<double> duration;      ///< Simulated time per scenario (default: each one's).
  bool force = false;                  ///< Replace an existing parameter file that irk tune wrote.
  std::int64_t max_steps = kDefaultMaxSteps;  ///< Refuse a scenario of more steps (all its methods).
};

/// @throws InputError on bad input (nothing written); Interrupted (interrupt.hpp) after Ctrl-C.
void tuneScenarios(const TuneArgs& args, std::ostream& out);

}  // namespace irk::apps
