#pragma once
/// @file
/// One control step: assemble the QP of the method, solve it, fall back along an ordered ladder,
/// and report what happened. Baselines implement the same interface (baselines.hpp).

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "irk/kinematics.hpp"
#include "irk/limits.hpp"
#include "irk/otmm.hpp"
#include "irk/qp.hpp"
#include "irk/task.hpp"
#include "irk/vpcm.hpp"

namespace irk {

/// The rung of the fallback ladder that produced the command (docs/method.md, step 8).
enum class Rung : std::uint8_t {
  kHard,               ///< The QP with the task as a hard equality.
  kTaskRelaxed,        ///< Task as a heavily weighted least-squares term; safety rows and bounds hard.
  kObstaclesSoftened,  ///< Obstacle rows softened (one shared slack, much heavier); bounds hard.
  kBrake,              ///< Every joint decelerates toward 0 within its acceleration limit.
};
const char* to_string(Rung rung);

/// Outcome of a step. Numerical trouble is reported through the rung, not here.
enum class StepStatus : std::uint8_t {
  kOk,            ///< A command from the QP ladder (or from the baseline's formula).
  /// An input the step refuses (StepResult::invalid_input and invalid_index name it): the brake
  /// command, from q̇_prev with each refused entry replaced by 0 (not finite) or by the joint's
  /// velocity limit (finite but beyond kMaxVelocityPerLimit times it).
  kInvalidInput,
};
const char* to_string(StepStatus status);

/// The input a kInvalidInput step refused; StepResult::invalid_index says which entry. The checks
/// allocate nothing; describeInvalidInput() turns the pair into text for a message.
enum class StepInput : std::uint8_t {
  kNone,             ///< Nothing refused (status kOk).
  kQ,                ///< q[index] is NaN or infinite.
  kQdotPrev,         ///< q̇_prev[index] is NaN, infinite or beyond kMaxVelocityPerLimit × its limit.
  kReferencePose,    ///< The reference pose holds a NaN or an infinity (index: its entry, column-major).
  kReferenceTwist,   ///< The reference twist[index] is NaN or infinite.
  kWitnessPoint,     ///< witnesses[index]: p_link_W or p_obstacle_W is not finite.
  kWitnessNormal,    ///< witnesses[index].normal_W is not finite or not a unit vector (to kUnitTolerance).
  kWitnessDistance,  ///< witnesses[index].distance is NaN or infinite.
  kWitnessVelocity,  ///< witnesses[index].obstacle_velocity_W is not finite.
  /// witnesses[index].other_link is its link (two points of one rigid body keep their distance, so
  /// the pair's row would be zero, never binding), or neither −1 nor a link of the model.
  kWitnessOtherLink,
  kWitnessLink,  ///< witnesses[index].link is not a link of the model (every method refuses it, used or not).
};
const char* to_string(StepInput input);

/// A previous command beyond this many times its joint's velocity limit is refused (kQdotPrev),
/// not braked from: no arm moves that fast, the value is garbage (a unit error, an uninitialised
/// buffer, 1e308). Between 1 and this factor the joint bounds bring the joint back (TOO_FAST).
inline constexpr double kMaxVelocityPerLimit = 10.0;
/// The same refusal for a joint without a velocity limit (rad/s or m/s).
inline constexpr double kMaxUnlimitedVelocity = 1e6;
/// A witness normal is refused unless ||n| − 1| ≤ this: a zero or short normal would scale its
/// safety row down to nothing (the row would never bind).
inline constexpr double kUnitTolerance = 1e-3;

/// True when |v| is a velocity joint `limits` can have come from: finite and at most
/// kMaxVelocityPerLimit × the velocity limit (kMaxUnlimitedVelocity without one).
bool plausibleVelocity(const JointLimits& limits, double v);

/// Constraint families that bound the solution (bit flags of StepResult::binding).
enum BindingFamily : unsigned {
  kBindPosition = 1u << 0,      ///< A joint's position (braking) bound.
  kBindVelocity = 1u << 1,      ///< A joint's velocity bound.
  kBindAcceleration = 1u << 2,  ///< A joint's acceleration bound.
  kBindObstacle = 1u << 3,      ///< A VPCM row.
  kBindEscape = 1u << 4,        ///< An escapable-singularity row.
  kBindJerk = 1u << 5,          ///< A joint's jerk bound.
};
/// The BindingFamily flag of a joint-bound side.
unsigned bindingFlag(BoundSource source);

/// "position+obstacle" etc.; "none" for 0.
std::string bindingToString(unsigned binding);

/// Everything a step reports, every cycle.
struct StepResult {
  StepStatus status = StepStatus::kOk;
  StepInput invalid_input = StepInput::kNone;  ///< With kInvalidInput: the input refused (the first found).
  int invalid_index = -1;                      ///< Its entry: the joint, the witness or the twist component.
  Rung rung = Rung::kHard;
  unsigned binding = 0;        ///< BindingFamily flags.
  /// Per model link: 1 while a safety row of that link (an obstacle row, or a self-collision row
  /// of either link of the pair) binds the command, else 0. Empty for methods without such rows.
  std::vector<std::uint8_t> binding_links;
  Eigen::VectorXd qdot;        ///< The command (m), always finite.
  Eigen::VectorXd task_velocity;           ///< ẋ before OTMM (n).
  Eigen::VectorXd task_velocity_modified;  ///< ẋ_R after OTMM (n).
  Vector6d pose_error = Vector6d::Zero();  ///< [p_d − p; log(R_d Rᵀ)] at the start of the step.
  double position_error = 0.0;             ///< |p_d − p| (m).
  double orientation_error = 0.0;          ///< |log(R_d Rᵀ)| (rad).
  double task_residual = 0.0;              ///< |J q̇ − ẋ_R|∞ of the command.
  double sigma_min = 0.0;                  ///< Smallest singular value of the scaled task Jacobian.
  int singular_directions = 0;             ///< Directions OTMM modified.
  int obstacle_rows = 0;
  int rows = 0;                            ///< Rows of the QP that was solved last.
  int qp_iterations = 0;                   ///< Over all rungs tried.
  QpStatus qp_status = QpStatus::kOptimal; ///< Of the last QP solved.
  double min_distance = 0.0;               ///< Smallest witness distance (+inf when none).
  bool limits_recovering = false;          ///< Some joint was outside its limits or too fast.
  double solve_time_us = 0.0;              ///< Wall time of the whole step.
};

/// The interface the method and every baseline share.
class VelocityController {
 public:
  virtual ~VelocityController() = default;
  /// One control step from the state (q, q̇_prev), the task reference at this instant and the
  /// obstacle witnesses. @pre q and q̇_prev have the model's size (else InputError).
  virtual const StepResult& step(const Eigen::Ref<const Eigen::VectorXd>& q,
                                 const Eigen::Ref<const Eigen::VectorXd>& qdot_prev,
                                 const TaskReference& reference,
                                 const std::vector<Witness>& witnesses) = 0;
  /// Forgets state carried between steps (latches, warm start).
  virtual void reset() = 0;
  virtual std::string name() const = 0;
  virtual const KinematicsData& kinematics() const = 0;
};

/// The task part shared by every method: which frame, which axes, which gains.
struct TaskOptions {
  int tip_link = -1;                                   ///< Index into links(); −1: model's tip.
  Eigen::Vector3d tip_offset = Eigen::Vector3d::Zero();  ///< Task point in the tip link frame.
  TaskAxes axes;                                       ///< Controlled axes.
  double position_gain = 10.0;     ///< K (1/s) on the position error: ẋ = ẋ_d + K e.
  double orientation_gain = 10.0;  ///< K (1/s) on the orientation error.
  /// @throws InputError naming the field when a value is out of range for `model`.
  void validate(const RobotModel& model) const;
};

/// Parameters of the method's step. Defaults are documented per field.
struct ControllerOptions {
  double dt = 0.001;  ///< Control period Δt (s) > 0.
  TaskOptions task;
  JointBoundOptions bounds;
  OtmmOptions otmm;
  VpcmOptions vpcm;
  /// W: diagonal weights of ½ q̇ᵀ W q̇ (> 0); empty: identity (the paper's minimum 2-norm).
  Eigen::VectorXd weights;
  /// φ: linear cost φᵀ q̇ (size m); empty: none.
  Eigen::VectorXd linear_cost;
  /// Secondary objective through φ: joint centring, φ += k (q − q_mid)/range² (k ≥ 0; 0: off).
  double joint_centering_gain = 0.0;
  /// Escapable singular configurations q_es: rows (q − q_es)ᵀ q̇ ≥ 0 while |q − q_es| < radius.
  std::vector<Eigen::VectorXd> escapable_singularities;
  double escape_radius = 0.3;
  double task_relaxation_weight = 1e4;     ///< ρ_task of the TaskRelaxed rung (≫ 1).
  double obstacle_softening_weight = 1e8;  ///< Weight of the obstacle slack (≫ ρ_task).
  bool warm_start = true;
  /// The method's default jerk limit (docs/method.md, "Smooth commands and jerk limits"): a joint
  /// with an acceleration limit and no jerk limit of its own gets q⃛ = kDefaultJerkShare · γ q̈_max / Δt,
  /// so that its acceleration changes by at most half its limit a step and never reverses from one
  /// step to the next. It applies on the first step after reset() and while the step's q̇_prev is
  /// the controller's own last command (to 1e-12), not to a measured q̇_prev, whose differences are
  /// its noise over Δt. false: none (a joint's own jerk limit still applies).
  bool default_jerk_limit = true;
  /// The share of the acceleration limit by which the default jerk limit lets the acceleration
  /// change a step.
  static constexpr double kDefaultJerkShare = 0.5;
  QpSettings qp;
  /// @throws InputError naming the field ("ControllerOptions.vpcm.sigma2: ...") when a value is out
  ///         of range or does not fit `model`.
  void validate(const RobotModel& model) const;
};

/// "witnesses[3].normal_W: expected a finite unit vector (||n| - 1| <= 0.001)": the input a
/// kInvalidInput result refused and what it should be; "" when nothing was refused. Allocates: for
/// messages and logs, not for the control loop.
std::string describeInvalidInput(StepInput input, int index);

/// The brake command: each joint decelerates toward 0 by at most γ q̈_max Δt from q̇_prev, an entry
/// that is not finite taken as 0 and one beyond plausibleVelocity() as the joint's velocity limit
/// (so the command never echoes a garbage velocity), then is clamped into the box when the box is valid.
void brakeCommand(const RobotModel& model, const JointBoundOptions& options, double dt,
                  const Eigen::Ref<const Eigen::VectorXd>& qdot_prev, const JointBounds* bounds,
                  Eigen::Ref<Eigen::VectorXd> qdot);

/// The method: hard task equality with OTMM, joint bounds, VPCM rows, escape rows, in one QP;
/// the fallback ladder kHard → kTaskRelaxed → kObstaclesSoftened → kBrake.
///
/// The QP of the kHard rung:
/// @code
///   minimize    ½ q̇ᵀ W q̇ + φᵀ q̇
///   subject to  J q̇ = ẋ_R                         (task, after OTMM)
///               rᵢᵀ J(p_cᵢ) q̇ ≥ tᵢ + rᵢᵀ v_oᵢ      (VPCM rows, eq. 19)
///               (q − q_es)ᵀ q̇ ≥ 0                 (escapable singularities)
///               lb ≤ q̇ ≤ ub                       (joint bounds, eq. 9–13 + braking)
/// @endcode
/// kTaskRelaxed replaces the equality by ½ ρ_task |J q̇ − ẋ_R|²; kObstaclesSoftened adds one slack
/// s ≥ 0 to every VPCM row with cost ½ ρ_obs s². After the first step, step() allocates nothing.
///
/// `model` must outlive the controller (it is kept by reference), as it must outlive the
/// baselines (baselines.hpp) and a geometry::Proximity.
class Controller : public VelocityController {
 public:
  /// @throws InputError when options.validate(model) fails.
  Controller(const RobotModel& model, const ControllerOptions& options);
  ~Controller() override;
  Controller(Controller&&) noexcept;

  const StepResult& step(const Eigen::Ref<const Eigen::VectorXd>& q,
                         const Eigen::Ref<const Eigen::VectorXd>& qdot_prev,
                         const TaskReference& reference,
                         const std::vector<Witness>& witnesses) override;
  void reset() override;
  std::string name() const override { return name_; }
  void setName(std::string name) { name_ = std::move(name); }
  const KinematicsData& kinematics() const override;
  const ControllerOptions& options() const;
  const JointBounds& jointBounds() const;
  /// The hard rung's QP as the last step assembled it (for benchmarks and diagnostics).
  const QpProblem& hardProblem() const;

 private:
  struct Impl;  // the rungs' problems and solvers, sized once (controller.cpp)
  std::unique_ptr<Impl> impl_;
  std::string name_ = "irk";
};

}  // namespace irk
