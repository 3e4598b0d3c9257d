#pragma once
// `irk soak`: many control cycles of the method on a scenario's robot with random reachable
// targets and random moving obstacles (spheres, a box, a point cloud that changes), checking every
// cycle: finite commands, joint limits after integration, clearance below d_S only where the step
// says so, resident memory after warm-up, and the step-time distribution.

#include <nlohmann/json.hpp>

#include <array>
#include <ostream>
#include <optional>
#include <string>

#include "irk/controller.hpp"

namespace irk::apps {

/// The range of --cycles.
inline constexpr long kMinSoakCycles = 100, kMaxSoakCycles = 100000000;

struct SoakArgs {
  std::string scenario;           ///< Robot, initial q and controller parameters come from it.
  long cycles = 1000000;
  unsigned seed = 1;
  double acceleration = 10.0;     ///< For joints without an acceleration limit (rad/s², m/s²).
  std::optional<double> jerk;     ///< A jerk limit for joints without one (rad/s³, m/s³).
  std::string json;               ///< Write the report here too.
  bool force = false;             ///< Replace an existing report that irk soak wrote.
};

/// The soak's clearance rule for one cycle whose clearance d is inside d_S by more than 1 mm: the
/// step must say so. It does when its result carries that clearance (min_distance ≤ d) and it, or
/// the step before, used the softened or brake rung, or an obstacle row bound the command, or the
/// clearance is held (it did not shrink by more than 10 µm since the last cycle, the linearisation
/// error of one row over one step).
bool clearanceDropIsReported(const StepResult& step, Rung previous_rung, double d, double previous_d);

/// What a soak found: counts, limit excesses after integration, clearance, memory and times.
struct SoakReport {
  std::string scenario, robot;
  long cycles = 0;
  unsigned seed = 1;
  double simulated_s = 0.0, wall_s = 0.0;
  long targets = 0;
  bool acceleration_limit_added = false;
  long nan_commands = 0;
  bool jerk_limit_added = false;
  double max_position_excess = 0.0, max_velocity_excess = 0.0, max_acceleration_excess = 0.0;
  /// max (|q⃛| − q⃛_max) over the cycles (0 without jerk limits), and the smoothness measures.
  double max_jerk_excess = 0.0, jerk_rms = 0.0, jerk_max = 0.0;
  long acceleration_reversals = 0, acceleration_reversals_unforced = 0;
  double min_clearance = 0.0;  ///< Over all cycles (inf without a witness).
  double safety_distance = 0.0;
  /// d_S + σ2, and a lower bound of the clearance between the arm at its start and the moving
  /// obstacles at t = 0 (each as its bounding sphere): the scene starts them beyond that reach.
  double obstacle_reach = 0.0, start_clearance = 0.0;
  long steps_inside_safety = 0, steps_inside_safety_reported = 0, steps_inside_safety_unreported = 0;
  std::array<long, 4> steps_per_rung{{0, 0, 0, 0}};  ///< Indexed by Rung.
  double resident_mib_after_warmup = 0.0, resident_mib_max = 0.0;
  double step_us_median = 0.0, step_us_p99 = 0.0, step_us_max = 0.0;
  /// The step's time by the rung it ended on (Rung's order): each rung solves one more QP.
  std::array<double, 4> step_us_median_by_rung{}, step_us_p99_by_rung{};
  /// Steps over 20× the median step: the far tail (preemption of the process, page faults).
  long steps_over_20x_median = 0;
  double cycle_us_median = 0.0, cycle_us_p99 = 0.0, cycle_us_max = 0.0;

  /// The pass rule: no NaN command, every limit kept after integration (to 1e-9; jerk to 1e-6
  /// relative, the rounding of a second difference), and every cycle
  /// inside d_S reported by its step (clearanceDropIsReported).
  bool passed() const;
  nlohmann::json toJson() const;
  void print(std::ostream& out) const;
};

/// Runs the soak, prints the report (and writes --json) and returns it; the tool exits with code 1
/// when !passed().
SoakReport runSoak(const SoakArgs& args, std::ostream& out);

}  // namespace irk::apps
