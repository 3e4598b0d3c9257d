#pragma once
// What every method's step shares (internal to libirk: the method in controller.cpp and the
// baselines in baselines.cpp): kinematics and the task velocity, the input check, the start of a step.

#include <Eigen/Core>
#include <vector>

#include "irk/controller.hpp"

namespace irk::detail {

/// Kinematics + task velocity for one step; shared by the method and the baselines.
class TaskStage {
 public:
  TaskStage(const RobotModel& model, const TaskOptions& options);
  /// FK at q, task Jacobian J (n×m), pose error and ẋ = ẋ_d + K e on the selected axes.
  void update(const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& q,
              const TaskReference& reference);
  const TaskOptions& options() const { return options_; }
  KinematicsData data;
  int tip = 0;
  int n = 0;                         ///< Task rows.
  Eigen::Matrix<double, 6, Eigen::Dynamic> J_full;  ///< 6×m.
  Eigen::MatrixXd J;                 ///< n×m, selected rows.
  Eigen::VectorXd xdot;              ///< n.
  Vector6d error = Vector6d::Zero();
  bool angular[6] = {false, false, false, false, false, false};  ///< per selected row

 private:
  TaskOptions options_;
};

/// The acceleration of the previous command, q̈_prev = (q̇_prev − the q̇_prev of the step before)/Δt,
/// for the jerk limits: 0 on the first step after reset() (a start from a steady velocity).
class AccelerationHistory {
 public:
  explicit AccelerationHistory(int joints) : last_(Eigen::VectorXd::Zero(joints)), acceleration_(last_) {}
  /// q̈_prev for this step; remembers q̇_prev for the next. Allocates nothing.
  const Eigen::VectorXd& update(const Eigen::Ref<const Eigen::VectorXd>& qdot_prev, double dt) {
    if (valid_) {
      acceleration_ = (qdot_prev - last_) / dt;
    } else {
      acceleration_.setZero();
    }
    last_ = qdot_prev;
    valid_ = true;
    return acceleration_;
  }
  void reset() { valid_ = false; }

 private:
  Eigen::VectorXd last_, acceleration_;
  bool valid_ = false;
};

/// An input a step refuses and its entry (StepResult::invalid_input, invalid_index).
struct InputFault {
  StepInput input = StepInput::kNone;
  int index = -1;
};

/// The first input of the step that is refused (StepInput's list, in its order): a NaN or an
/// infinity anywhere, an implausible q̇_prev (plausibleVelocity), a witness normal that is not a
/// unit vector. Allocates nothing.
InputFault checkInputs(const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                       const Eigen::Ref<const Eigen::VectorXd>& qdot_prev, const TaskReference& reference,
                       const std::vector<Witness>& witnesses);

/// The start every method's step shares: clears the per-step fields of `result`, records the
/// nearest witness distance, and either (an input checkInputs refuses) writes the brake command with
/// StepStatus::kInvalidInput and the input named and returns false, or updates `task` at q and fills the task error
/// and ẋ into `result` and returns true.
bool beginStep(const RobotModel& model, const JointBoundOptions& bounds, double dt, TaskStage& task,
               const Eigen::Ref<const Eigen::VectorXd>& q,
               const Eigen::Ref<const Eigen::VectorXd>& qdot_prev, const TaskReference& reference,
               const std::vector<Witness>& witnesses, StepResult& result);

/// A QP's multipliers count as non-zero (a row or bound binds) beyond this.
constexpr double kBindingTolerance = 1e-9;

/// The binding flags of the joint bounds at a QP solution whose first variables are the joints: a
/// bound binds where its multiplier is not zero (the solver meets a bound only to its tolerance,
/// so where q̇ sits is no test).
unsigned boundBindings(const Eigen::VectorXd& bound_multipliers, const JointBounds& bounds);

}  // namespace irk::detail
