#pragma once
/// @file
/// Closed-loop simulation with perfect velocity tracking (as in the paper), a per-step log and the
/// metrics of DESIGN.md.

#include <Eigen/Core>
#include <array>
#include <functional>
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

struct SimulationOptions {
  double dt = 0.001;                 ///< Must match the controller's dt.
  double duration = 0.0;             ///< 0: the trajectory's duration.
  TaskVelocityForm form = TaskVelocityForm::kFeedforwardGain;
  double settle_time = 0.0;          ///< Tracking metrics "after settle" count from this time.
  double safety_distance = 0.0;      ///< d_S, for the penetration metric.
  bool keep_log = true;
  /// Polled every step; when it returns true the run stops there (SimulationResult::interrupted).
  std::function<bool()> cancelled;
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
  std::vector<double> link_clearance;     ///< Per model link (inf when none).
  Rung rung = Rung::kHard;
  StepStatus status = StepStatus::kOk;
  unsigned binding = 0;
  int rows = 0, obstacle_rows = 0, singular_directions = 0;
  double solve_time_us = 0.0;
};

/// The metrics of DESIGN.md over one run.
struct Metrics {
  double position_error_rms = 0, position_error_max = 0;
  double orientation_error_rms = 0, orientation_error_max = 0;
  double position_error_max_after_settle = 0, orientation_error_max_after_settle = 0;
  double min_clearance = 0;                 ///< Over the run (inf without obstacles).
  std::vector<double> min_clearance_per_link;
  double max_penetration_of_safety = 0;     ///< max(d_S − d, 0).
  double max_velocity_ratio = 0;            ///< max |q̇_i| / q̇_max_i.
  double max_acceleration_ratio = 0;        ///< max |q̈_i| / q̈_max_i (finite limits only).
  double max_position_violation = 0;        ///< max distance outside [q_l, q_u] (rad or m).
  double min_joint_range_margin = 0;        ///< min distance to a position limit / range.
  double jerk_rms = 0;                      ///< RMS of the third difference of q / Δt³.
  double sigma_min = 0;                     ///< Smallest σ_min seen.
  std::array<int, 4> steps_per_rung{{0, 0, 0, 0}};  ///< Indexed by Rung.
  int invalid_input_steps = 0;
  int limit_recovery_steps = 0;
  double solve_time_p50_us = 0, solve_time_p99_us = 0, solve_time_max_us = 0;
  int steps = 0;
};

struct SimulationResult {
  std::string method;
  std::vector<LogRow> log;
  Metrics metrics;
  Eigen::VectorXd final_q;
  bool interrupted = false;  ///< Stopped early by SimulationOptions::cancelled.
};

/// Runs `controller` from q0 at rest along `trajectory`; integrates q ← q + q̇ Δt.
/// @throws InputError when sizes or options do not fit.
SimulationResult simulate(const RobotModel& model, VelocityController& controller,
                          const Trajectory& trajectory, const WitnessProvider& witnesses,
                          const Eigen::VectorXd& q0, const SimulationOptions& options);

}  // namespace irk
