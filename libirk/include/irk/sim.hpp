#pragma once
/// @file
/// Closed-loop simulation of a plant (by default perfect velocity tracking, as in the paper), a
/// per-step log and the metrics of docs/method.md.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "irk/controller.hpp"

namespace irk {

/// Fills the witnesses for time t from the kinematics at the current q (all pairs the geometry
/// knows of, near or far; the controller keeps those within reach).
using WitnessProvider = std::function<void(double t, const RobotModel& model,
                                           const KinematicsData& data, std::vector<Witness>& out)>;

/// How the task velocity is formed from the trajectory.
enum class TaskVelocityForm {
  /// ẋ = ẋ_d(t) + K (x_d(t) − x(t)), with the controller's gains K.
  kFeedforwardGain,
  /// The paper's ẋ = (x_d(t+Δt) − x(t))/Δt: the controller gets the pose at t+Δt and no feedforward,
  /// and must have gains 1/Δt (paperTaskGains).
  kPaperFiniteDifference,
};

/// Sets the task gains to 1/dt, for kPaperFiniteDifference.
void paperTaskGains(TaskOptions& task, double dt);

/// Times (µs) in fixed memory, for percentiles over runs of any length: logarithmic bins from
/// 0.1 µs to 1 s, 0.5 % wide (a percentile is good to 0.25 %); the maximum is kept exactly.
class TimeHistogram {
 public:
  void add(double us);
  /// The p-quantile (p in [0, 1]; 1 is the maximum); 0 when empty.
  double percentile(double p) const;
  /// How many times were above `us` (to the bin width: a time within 0.5 % of it may count).
  std::int64_t countAbove(double us) const;
  std::int64_t count() const { return count_; }

 private:
  static constexpr double kLow = 0.1, kRatio = 1.005;
  static constexpr std::size_t kBins = 3300;  // 0.1 µs · 1.005^3300 > 1 s
  static std::size_t binOf(double us);
  std::array<std::int64_t, kBins> bins_{};
  std::int64_t count_ = 0;
  double max_ = 0.0;
};

struct LogRow;

/// What the commands drive: the arm as simulate() sees it. Each control cycle the controller's
/// command q̇ for [t, t + Δt] is applied, and the next cycle reads the measured state. Apply allocates
/// nothing after its first call (the control loop's test covers the plant too).
class Plant {
 public:
  virtual ~Plant() = default;
  /// Starts a run at q0, at rest, at t = 0, with Δt the control period (s).
  virtual void reset(const Eigen::VectorXd& q0, double dt) = 0;
  /// Applies the command q̇ (rad/s or m/s) over [t, t + Δt].
  virtual void apply(const Eigen::Ref<const Eigen::VectorXd>& qdot_command, double t) = 0;
  /// The measured configuration the next cycle sees.
  virtual const Eigen::VectorXd& q() const = 0;
  /// The measured joint velocity the next cycle sees.
  virtual const Eigen::VectorXd& qdot() const = 0;
};

/// The plant of the paper: the command is tracked perfectly, q ← q + q̇ Δt.
class KinematicPlant final : public Plant {
 public:
  void reset(const Eigen::VectorXd& q0, double dt) override;
  void apply(const Eigen::Ref<const Eigen::VectorXd>& qdot_command, double t) override;
  const Eigen::VectorXd& q() const override { return q_; }
  const Eigen::VectorXd& qdot() const override { return qdot_; }

 private:
  Eigen::VectorXd q_, qdot_;
  double dt_ = 0.0;
};

/// The number of control steps of a run of `duration` at `dt` (round to nearest).
/// @throws InputError when dt or duration is not finite and > 0, or the count does not fit 62 bits.
std::int64_t stepCount(double duration, double dt);

struct SimulationOptions {
  double dt = 0.001;                 ///< Must match the controller's dt.
  double duration = 0.0;             ///< 0: the trajectory's duration.
  TaskVelocityForm form = TaskVelocityForm::kFeedforwardGain;
  double settle_time = 0.0;          ///< Tracking metrics "after settle" count from this time.
  double safety_distance = 0.0;      ///< d_S, for the penetration metric.
  bool keep_log = true;               ///< Keep every row in SimulationResult::log (memory grows with the run).
  /// Called with every row as it is computed (a CSV writer streams them; the log may be off).
  std::function<void(const LogRow&)> on_row;
  /// Polled every step; when it returns true the run stops there (SimulationResult::interrupted).
  std::function<bool()> cancelled;
  /// What the commands drive; null: a KinematicPlant (q ← q + q̇ Δt). Reset at the start of the run.
  std::shared_ptr<Plant> plant;
  void validate() const;
};

/// One logged control step.
struct LogRow {
  double t = 0.0;
  Eigen::VectorXd q, qdot;
  Eigen::Vector3d p_desired, p_actual;
  double position_error = 0.0, orientation_error = 0.0;
  double sigma_min = 0.0;
  double min_distance = 0.0;              ///< Over all witnesses (inf when none).
  std::vector<double> link_clearance;     ///< Per model link, to the obstacles (inf when none).
  double self_clearance = 0.0;            ///< Nearest pair of links (self-collision; inf when none).
  Rung rung = Rung::kHard;
  StepStatus status = StepStatus::kOk;
  unsigned binding = 0;
  std::vector<std::uint8_t> binding_links;  ///< StepResult::binding_links (not in the CSV).
  int rows = 0, obstacle_rows = 0, singular_directions = 0;
  double solve_time_us = 0.0;
};

/// The metrics of docs/method.md over one run.
struct Metrics {
  double position_error_rms = 0, position_error_max = 0;
  double orientation_error_rms = 0, orientation_error_max = 0;
  double position_error_max_after_settle = 0, orientation_error_max_after_settle = 0;
  double position_error_rms_after_settle = 0, orientation_error_rms_after_settle = 0;
  std::int64_t steps_after_settle = 0;      ///< Steps at t >= settle_time (the maxima above are over these).
  double min_clearance = 0;                 ///< Link to obstacle, over the run (inf without obstacles).
  std::vector<double> min_clearance_per_link;
  /// Link to link (self-collision pairs), over the run (inf without one within reach), and the
  /// pair's model links where it was smallest (−1 without one).
  double min_self_clearance = 0;
  int min_self_clearance_link = -1, min_self_clearance_other = -1;
  double max_penetration_of_safety = 0;     ///< max(d_S − d, 0).
  double max_velocity_ratio = 0;            ///< max |q̇_i| / q̇_max_i.
  double max_acceleration_ratio = 0;        ///< max |q̈_i| / q̈_max_i (finite limits only).
  double max_velocity_excess = 0;           ///< max (|q̇_i| − q̇_max_i), ≤ 0 when the limits hold.
  double max_acceleration_excess = 0;       ///< max (|q̈_i| − q̈_max_i) (finite limits only).
  double max_position_violation = 0;        ///< max distance outside [q_l, q_u] (rad or m).
  double min_joint_range_margin = 0;        ///< min distance to a position limit / range.
  double jerk_rms = 0;                      ///< RMS over the run of |q⃛| (third difference of q / Δt³; rad/s³).
  double jerk_rms_after_settle = 0;         ///< The same over the steps at t >= settle_time.
  double jerk_max_after_settle = 0;         ///< max_i |q⃛_i| over the steps at t >= settle_time.
  double max_jerk_ratio = 0;                ///< max |q⃛_i| / q⃛_max_i over the run (finite jerk limits only).
  double max_jerk_excess = 0;               ///< max (|q⃛_i| − q⃛_max_i) (finite jerk limits only; ≤ 0 when kept).
  /// Steps at which some joint's acceleration reverses: q̈ of this step and of the step before have
  /// opposite signs and both exceed 50 % of q̈_max (finite acceleration limits only).
  std::int64_t acceleration_reversals = 0;
  /// Of those, the steps whose command was bound by neither a position bound nor a safety row
  /// (obstacle or escape): a reversal nothing forced.
  std::int64_t acceleration_reversals_unforced = 0;
  double first_reversal_time = -1;          ///< t of the first reversal (s); −1 when none.
  double sigma_min = 0;                     ///< Smallest σ_min seen.
  std::array<std::int64_t, 4> steps_per_rung{{0, 0, 0, 0}};  ///< Indexed by Rung.
  std::int64_t invalid_input_steps = 0;
  std::int64_t limit_recovery_steps = 0;
  /// From a TimeHistogram (0.25 % bins); the maximum is exact.
  double solve_time_p50_us = 0, solve_time_p99_us = 0, solve_time_max_us = 0;
  std::int64_t steps = 0;
};

/// The metrics accumulated step by step in fixed memory, for runs of any length: the one place
/// they are computed (simulate() and irk soak). Per step, in any order: addCommand, addTracking
/// (when there is a trajectory to compare with), addState (after integrating); then finish().
class MetricsAccumulator {
 public:
  MetricsAccumulator(const RobotModel& model, double dt, double safety_distance, double settle_time);
  /// The command `r` of a step from (q̇_prev, q̇_prev2, the commands of the two steps before; the
  /// jerk counts from the third step), with the witnesses it saw: clearances, rung, status, σ_min,
  /// velocity, acceleration and jerk use, acceleration reversals and solve time. The k-th command
  /// (from 0) is at t = k Δt.
  void addCommand(const StepResult& r, const Eigen::Ref<const Eigen::VectorXd>& qdot_prev,
                  const Eigen::Ref<const Eigen::VectorXd>& qdot_prev2, const std::vector<Witness>& witnesses);
  /// The tracking errors at time t against the trajectory.
  void addTracking(double t, double position_error, double orientation_error);
  /// The configuration after integrating the command: position limits and range margins.
  void addState(const Eigen::Ref<const Eigen::VectorXd>& q);
  /// Per model link, the obstacle clearance of the last addCommand (inf without a witness).
  const std::vector<double>& linkClearance() const { return link_clearance_; }
  /// The nearest self-collision pair's distance at the last addCommand (inf without one).
  double selfClearance() const { return self_clearance_; }
  /// The metrics over the steps added so far.
  Metrics finish() const;

 private:
  const RobotModel& model_;
  double dt_, safety_distance_, settle_time_;
  Metrics m_;
  std::vector<double> link_clearance_;
  double self_clearance_ = 0.0;
  TimeHistogram solve_times_;
  double pos_sq_ = 0, ori_sq_ = 0, pos_sq_settled_ = 0, ori_sq_settled_ = 0, jerk_sq_ = 0, jerk_sq_settled_ = 0;
  std::int64_t commands_ = 0, tracked_ = 0, jerk_count_ = 0, jerk_count_settled_ = 0;
};

struct SimulationResult {
  std::string method;
  std::vector<LogRow> log;  ///< Every row when SimulationOptions::keep_log.
  Metrics metrics;
  Eigen::VectorXd final_q;
  bool interrupted = false;  ///< Stopped early by SimulationOptions::cancelled.
};

/// Runs `controller` from q0 at rest along `trajectory`, driving options.plant (by default
/// integrating q ← q + q̇ Δt). The controller sees the plant's measured q and its own previous command.
/// @throws InputError when sizes or options do not fit.
SimulationResult simulate(const RobotModel& model, VelocityController& controller,
                          const Trajectory& trajectory, const WitnessProvider& witnesses,
                          const Eigen::VectorXd& q0, const SimulationOptions& options);

}  // namespace irk
