#pragma once
// `irk tune`: fits the smoothing, singularity and gain parameters of the method to one or more
// scenarios with Ceres (bounded Levenberg–Marquardt over whole closed-loop simulations), writes a
// parameter file that `irk run --params` accepts and prints the metrics before and after, on the
// training scenarios and on held-out ones.

#include <ostream>
#include <stdexcept>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace irk::apps {

struct TuneArgs {
  std::vector<std::string> scenarios;  ///< Training scenarios (at least one).
  std::vector<std::string> held_out;   ///< Evaluated before and after, never fitted.
  std::string output;                  ///< The parameter file to write.
  std::string params;                  ///< "a,b": the parameters to fit; empty: every one that matters.
  int iterations = 12;                 ///< Ceres iterations at most.
  std::optional<double> duration;      ///< Simulated time per scenario (default: each one's).
  bool force = false;                  ///< Replace an existing parameter file that irk tune wrote.
  std::int64_t max_steps = 20'000'000; ///< Refuse a scenario of more steps (all its methods).
};

/// The residuals of one scenario's run (the objective is half their sum of squares over the
/// training scenarios); see the README for the scales.
struct TuneTerms {
  double tracking_position = 0, tracking_orientation = 0, smoothness = 0, clearance = 0, modification = 0;
  double objective() const;
  // The metrics behind them, as measured.
  double position_rms = 0, orientation_rms = 0, jerk_rms = 0, min_clearance = 0, off_hard = 0;
  bool orientation_tracked = false;
};

/// @throws InputError on bad input (nothing written); Interrupted (interrupt.hpp) after Ctrl-C.
void tuneScenarios(const TuneArgs& args, std::ostream& out);

}  // namespace irk::apps
