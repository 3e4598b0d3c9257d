#include "irk/controller.hpp"

#include <Eigen/Cholesky>
#include <chrono>
#include <cmath>
#include <limits>

#include "irk/errors.hpp"
#include "irk/option_ranges.hpp"
#include "step_common.hpp"

namespace irk {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDampingShare = 0.5;

}  // namespace

const char* to_string(Rung rung) {
  switch (rung) {
    case Rung::kHard:
      return "hard";
    case Rung::kTaskRelaxed:
      return "task_relaxed";
    case Rung::kObstaclesSoftened:
      return "obstacles_softened";
    case Rung::kBrake:
      return "brake";
  }
  return "unknown";
}

const char* to_string(StepStatus status) {
  switch (status) {
    case StepStatus::kOk:
      return "ok";
    case StepStatus::kInvalidInput:
      return "invalid_input";
  }
  return "unknown";
}

const char* to_string(StepInput input) {
  switch (input) {
    case StepInput::kNone:
      return "none";
    case StepInput::kQ:
      return "q";
    case StepInput::kQdotPrev:
      return "qdot_prev";
    case StepInput::kReferencePose:
      return "reference.pose";
    case StepInput::kReferenceTwist:
      return "reference.twist";
    case StepInput::kWitnessPoint:
      return "witness_point";
    case StepInput::kWitnessNormal:
      return "witness_normal";
    case StepInput::kWitnessDistance:
      return "witness_distance";
    case StepInput::kWitnessVelocity:
      return "witness_velocity";
    case StepInput::kWitnessOtherLink:
      return "witness_other_link";
    case StepInput::kWitnessLink:
      return "witness_link";
  }
  return "unknown";
}

std::string describeInvalidInput(StepInput input, int index) {
  const std::string at = "[" + std::to_string(index) + "]";
  const std::string witness = "witnesses" + at;
  switch (input) {
    case StepInput::kNone:
      return "";
    case StepInput::kQ:
      return "q" + at + ": expected a finite number";
    case StepInput::kQdotPrev:
      return "qdot_prev" + at + ": expected a finite velocity within " + formatNumber(kMaxVelocityPerLimit) +
             " times the joint's velocity limit (" + formatNumber(kMaxUnlimitedVelocity) + " without one)";
    case StepInput::kReferencePose:
      return "reference.pose: expected finite numbers (entry " + std::to_string(index) + " is not)";
    case StepInput::kReferenceTwist:
      return "reference.twist" + at + ": expected a finite number";
    case StepInput::kWitnessPoint:
      return witness + ".p_link_W, p_obstacle_W: expected finite points";
    case StepInput::kWitnessNormal:
      return witness + ".normal_W: expected a finite unit vector (||n| - 1| <= " + formatNumber(kUnitTolerance) + ")";
    case StepInput::kWitnessDistance:
      return witness + ".distance: expected a finite number";
    case StepInput::kWitnessVelocity:
      return witness + ".obstacle_velocity_W: expected a finite velocity";
    case StepInput::kWitnessOtherLink:
      return witness + ".other_link: expected -1 (an obstacle) or a link of the model other than its link";
    case StepInput::kWitnessLink:
      return witness + ".link: expected a link of the model (an index into its links)";
  }
  return "unknown input";
}

std::string bindingToString(unsigned binding) {
  static const char* names[] = {"position", "velocity", "acceleration", "obstacle", "escape", "jerk"};
  std::string out;
  for (int k = 0; k < 6; ++k) {
    if (binding & (1u << k)) out += (out.empty() ? "" : "+") + std::string(names[k]);
  }
  return out.empty() ? "none" : out;
}

unsigned bindingFlag(BoundSource source) {
  switch (source) {
    case BoundSource::kPosition:
      return kBindPosition;
    case BoundSource::kVelocity:
      return kBindVelocity;
    case BoundSource::kAcceleration:
      return kBindAcceleration;
    case BoundSource::kJerk:
      return kBindJerk;
    case BoundSource::kNone:
      return 0;
  }
  return 0;
}

void TaskOptions::validate(const RobotModel& model) const {
  if (tip_link < -1 || tip_link >= static_cast<int>(model.links().size())) {
    throw InputError("TaskOptions.tip_link: expected -1 or a link index 0.." +
                     std::to_string(model.links().size() - 1) + ", got " +
                     std::to_string(tip_link));
  }
  if (!tip_offset.allFinite()) throw InputError("TaskOptions.tip_offset: expected finite values");
  if (axes.count() == 0) throw InputError("TaskOptions.axes: expected at least one axis, got none");
  ranges::kPositionGain.check(position_gain);
  ranges::kOrientationGain.check(orientation_gain);
}

void ControllerOptions::validate(const RobotModel& model) const {
  const int m = model.numJoints();
  ranges::kDt.check(dt);
  task.validate(model);
  bounds.validate();
  otmm.validate();
  vpcm.validate();
  if (weights.size() != 0) {
    checkSize(weights.size(), m, "ControllerOptions.weights");
    for (int i = 0; i < m; ++i) {
      if (!(weights[i] > 0.0 && std::isfinite(weights[i]))) {
        throw InputError("ControllerOptions.weights[" + std::to_string(i) +
                         "]: " + expectedPositive(weights[i]));
      }
    }
  }
  if (linear_cost.size() != 0) {
    checkSize(linear_cost.size(), m, "ControllerOptions.linear_cost");
    if (!linear_cost.allFinite()) throw InputError("ControllerOptions.linear_cost: expected finite values");
  }
  ranges::kJointCenteringGain.check(joint_centering_gain);
  for (std::size_t k = 0; k < escapable_singularities.size(); ++k) {
    const std::string what = "ControllerOptions.escapable_singularities[" + std::to_string(k) + "]";
    checkSize(escapable_singularities[k].size(), m, what.c_str());
    if (const std::string problem = model.configurationProblem(escapable_singularities[k]); !problem.empty()) {
      throw InputError(what + ": " + problem);
    }
  }
  requirePositive(escape_radius, "ControllerOptions.escape_radius");
  if (!(task_relaxation_weight > 1.0 && std::isfinite(task_relaxation_weight))) {
    throw InputError("ControllerOptions.task_relaxation_weight: expected a finite value > 1, got " +
                     formatNumber(task_relaxation_weight));
  }
  if (!(obstacle_softening_weight > task_relaxation_weight &&
        std::isfinite(obstacle_softening_weight))) {
    throw InputError(
        "ControllerOptions.obstacle_softening_weight: expected a finite value > "
        "task_relaxation_weight (" +
        formatNumber(task_relaxation_weight) + "), got " + formatNumber(obstacle_softening_weight));
  }
  qp.validate();
}

namespace {
int maxRows(const ControllerOptions& o) {
  return o.vpcm.max_rows + static_cast<int>(o.escapable_singularities.size());
}
const ControllerOptions& validated(const RobotModel& model, const ControllerOptions& options) {
  options.validate(model);
  return options;
}

// One rung of the ladder: its problem and its solver, sized once.
struct RungQp {
  RungQp(const QpDimensions& dims, const QpSettings& settings) : problem(dims), solver(dims, settings) {}
  QpProblem problem;
  QpSolver solver;
};
}  // namespace

using detail::TaskStage;

// The method's step as named formulations (docs/method.md): one function forms each rung's QP,
// one adds the rows every rung shares; step() runs them in the ladder's order.
struct Controller::Impl {
  Impl(const RobotModel& m, const ControllerOptions& o)
      : model(m),
        options(validated(m, o)),
        task(m, o.task),
        vpcm(m, o.vpcm, o.dt),
        bounds(m.numJoints()),
        history(m.numJoints()),
        hard({m.numJoints(), o.task.axes.count(), maxRows(o)}, o.qp),
        relaxed({m.numJoints(), 0, maxRows(o)}, o.qp),
        softened({m.numJoints() + 1, 0, maxRows(o)}, o.qp) {
    const int joints = m.numJoints();
    result.qdot.setZero(joints);
    last_command.setZero(joints);
    result.binding_links.assign(m.links().size(), 0);
    result.task_velocity.setZero(task.n);
    result.task_velocity_modified.setZero(task.n);
    obstacle_rows.setZero(o.vpcm.max_rows, joints);
    obstacle_rhs.setZero(o.vpcm.max_rows);
    phi.setZero(joints);
    weights = o.weights.size() ? o.weights : Eigen::VectorXd::Ones(joints);
    unit_weights = (weights.array() == 1.0).all();
    phi_always_zero = o.linear_cost.size() == 0 && !(o.joint_centering_gain > 0.0);
    q_mid.setZero(joints);
    inv_range2.setZero(joints);
    for (int i = 0; i < joints; ++i) {
      const JointLimits& l = m.joints()[i].limits;
      if (m.joints()[i].hasPositionLimits() && l.upper > l.lower) {
        q_mid[i] = 0.5 * (l.lower + l.upper);
        inv_range2[i] = 1.0 / ((l.upper - l.lower) * (l.upper - l.lower));
      }
    }
    escape_dir.setZero(joints);
    residual.setZero(task.n);
    gradient.setZero(joints);
    step_size.setZero(joints);
    for (int i = 0; i < joints; ++i) {
      step_size[i] = o.bounds.acceleration_factor * m.joints()[i].limits.acceleration * o.dt;
      any_acceleration_limit = any_acceleration_limit || std::isfinite(step_size[i]);
    }
    JWinv.setZero(task.n, joints);
    gram.setZero(task.n, task.n);
    gram_ldlt.compute(Eigen::MatrixXd::Identity(task.n, task.n));
    multiplier.setZero(task.n);
    unconstrained.setZero(joints);
  }

  // φ (eq. 6's linear cost): the user's linear cost and the joint-centring term.
  void formLinearCost(const Eigen::Ref<const Eigen::VectorXd>& q) {
    if (options.linear_cost.size()) {
      phi = options.linear_cost;
    } else {
      phi.setZero();
    }
    if (options.joint_centering_gain > 0.0) {
      phi.array() += options.joint_centering_gain * (q - q_mid).array() * inv_range2.array();
    }
  }

  // The rows every rung shares, as [row] ≥ rhs: the VPCM rows (eq. 19), then the escape rows
  // (q − q_es)ᵀ q̇ ≥ 0; and the joint box (eq. 9–13 with the braking bound). With a slack column
  // (the softened rung) every row gets + s.
  void addSafetyRows(QpProblem& p, const Eigen::Ref<const Eigen::VectorXd>& q, int num_obstacle_rows,
                     bool slack_column) {
    const int m = model.numJoints();
    p.num_inequalities = 0;
    for (int k = 0; k < num_obstacle_rows; ++k) {
      const int i = p.num_inequalities++;
      p.C.row(i).head(m) = obstacle_rows.row(k);
      if (slack_column) p.C(i, m) = 1.0;
      p.c_lower[i] = obstacle_rhs[k];
      p.c_upper[i] = kInf;
    }
    for (const Eigen::VectorXd& q_es : options.escapable_singularities) {
      escape_dir = q - q_es;
      if (escape_dir.norm() >= options.escape_radius || escape_dir.norm() == 0.0) continue;
      const int i = p.num_inequalities++;
      p.C.row(i).head(m) = escape_dir.transpose();
      if (slack_column) p.C(i, m) = 1.0;
      p.c_lower[i] = 0.0;
      p.c_upper[i] = kInf;
    }
    p.lower.head(m) = bounds.lower;
    p.upper.head(m) = bounds.upper;
  }

  // Rung kHard (eq. 6–8): min ½ q̇ᵀ W q̇ + φᵀ q̇ subject to J q̇ = ẋ_R (ẋ_R after OTMM, eq. 20–21).
  void formHard(const Eigen::Ref<const Eigen::VectorXd>& qdot_prev) {
    QpProblem& p = hard.problem;
    const int n = task.n;
    p.H.setZero();
    p.H.diagonal() = weights;
    p.g = phi;
    p.num_equalities = n;
    p.A.topRows(n) = task.J;
    p.b.head(n) = result.task_velocity_modified;
    // The same near-vertex switching happens here when the minimiser of the task manifold lies
    // beyond this step's acceleration reach: the damping fades in as that minimiser q̇* leaves the
    // reach (r = maxᵢ |q̇*ᵢ − q̇_prev,ᵢ| / (q̈_max,ᵢ Δt) from 1 to 2), and is 0 inside it, where the
    // command is the paper's minimum-norm solution.
    reach_ratio = reachRatio(qdot_prev);
    if (reach_ratio > 1.0) addAccelerationDamping(p.H, p.g, qdot_prev, std::min(reach_ratio - 1.0, 1.0));
  }

  // maxᵢ |q̇*ᵢ − q̇_prev,ᵢ| / (q̈_max,ᵢ Δt), q̇* = argmin ½ q̇ᵀ W q̇ + φᵀ q̇ subject to J q̇ = ẋ_R (no
  // bounds): q̇* = W⁻¹ (Jᵀ λ − φ) with (J W⁻¹ Jᵀ) λ = ẋ_R + J W⁻¹ φ. 0 without acceleration limits.
  double reachRatio(const Eigen::Ref<const Eigen::VectorXd>& qdot_prev) {
    if (!any_acceleration_limit) return 0.0;
    // With W = I, J W⁻¹ is J; with φ ≡ 0 its terms add zeros: both skipped, the same numbers.
    if (!unit_weights) JWinv = task.J * weights.cwiseInverse().asDiagonal();
    const Eigen::MatrixXd& JW = unit_weights ? task.J : JWinv;
    gram.noalias() = JW * task.J.transpose();
    gram.diagonal().array() += 1e-12 * (1.0 + gram.diagonal().maxCoeff());
    multiplier = result.task_velocity_modified;
    if (!phi_always_zero) multiplier.noalias() += JW * phi;
    gram_ldlt.compute(gram);
    gram_ldlt.solveInPlace(multiplier);
    unconstrained.noalias() = JW.transpose() * multiplier;
    if (!phi_always_zero) unconstrained -= phi.cwiseQuotient(weights);
    const double r = reachOf(unconstrained, qdot_prev);
    return std::isfinite(r) ? r : 2.0;
  }

  // maxᵢ |q̇ᵢ − q̇_prev,ᵢ| / (q̈_max,ᵢ Δt) over the joints with an acceleration limit: how much of
  // this step's acceleration reach the velocity q̇ uses (> 1: beyond it).
  double reachOf(const Eigen::Ref<const Eigen::VectorXd>& qdot, const Eigen::Ref<const Eigen::VectorXd>& qdot_prev) const {
    double r = 0.0;
    for (int i = 0; i < model.numJoints(); ++i) {
      if (std::isfinite(step_size[i])) r = std::max(r, std::abs(qdot[i] - qdot_prev[i]) / step_size[i]);
    }
    return r;
  }

  // The share of the default jerk limit for this step (ControllerOptions::default_jerk_limit): on
  // the first step after reset() and while q̇_prev is this controller's last command, whose change
  // from the command before is then the acceleration the last box allowed. A q̇_prev that is not
  // (a plant's measured velocity) makes (q̇_prev − the one before)/Δt its noise over Δt: no default
  // then, the box of eq. 11 and the joints' own jerk limits.
  double defaultJerkShare(const Eigen::Ref<const Eigen::VectorXd>& qdot_prev) const {
    if (!options.default_jerk_limit) return 0.0;
    if (has_last_command) {
      for (int i = 0; i < model.numJoints(); ++i) {
        if (!(std::abs(qdot_prev[i] - last_command[i]) <= 1e-12 * (1.0 + std::abs(last_command[i])))) return 0.0;
      }
    }
    return ControllerOptions::kDefaultJerkShare;
  }

  // Rung kTaskRelaxed: the equality becomes ½ ρ_task |J q̇ − ẋ_R|²; safety rows and bounds hard.
  void formTaskRelaxed(const Eigen::Ref<const Eigen::VectorXd>& qdot_prev) {
    QpProblem& p = relaxed.problem;
    const double rho = options.task_relaxation_weight;
    p.H.noalias() = rho * task.J.transpose().lazyProduct(task.J);
    p.H.diagonal() += weights;
    p.g = phi;
    p.g.noalias() -= rho * task.J.transpose() * result.task_velocity_modified;
    addAccelerationDamping(p.H.topLeftCorner(model.numJoints(), model.numJoints()), p.g.head(model.numJoints()),
                           qdot_prev);
  }

  // The relaxed rungs run when the task cannot be met within this step's box. Then the task's
  // velocity error is usually larger than one step of acceleration can close, the objective is
  // nearly linear across the box and its minimiser is a vertex: each joint at ±q̈_max by the sign
  // of its gradient, flipping from −q̈_max to +q̈_max in one step when that sign changes (the
  // acceleration reversals of docs/method.md). The term ½ μ Σᵢ ((q̇ᵢ − q̇_prev,ᵢ)/(q̈_max,ᵢ Δt))²,
  // with μ = kDampingShare · maxᵢ |gᵢ| q̈_max,ᵢ Δt from the gradient g at q̇_prev (times `scale`),
  // is of the linear part's size at the box's edge: the command becomes a damped gradient step,
  // continuous in the data. Joints without an acceleration limit get none.
  void addAccelerationDamping(Eigen::Ref<Eigen::MatrixXd> H, Eigen::Ref<Eigen::VectorXd> g,
                              const Eigen::Ref<const Eigen::VectorXd>& qdot_prev, double scale = 1.0) {
    const int m = model.numJoints();
    gradient.noalias() = H * qdot_prev;
    gradient += g;
    double mu = 0.0;
    for (int i = 0; i < m; ++i) {
      if (std::isfinite(step_size[i])) mu = std::max(mu, std::abs(gradient[i]) * step_size[i]);
    }
    mu *= scale * kDampingShare;
    if (!(mu > 0.0 && std::isfinite(mu))) return;
    for (int i = 0; i < m; ++i) {
      if (!std::isfinite(step_size[i])) continue;
      const double w = mu / (step_size[i] * step_size[i]);
      H(i, i) += w;
      g[i] -= w * qdot_prev[i];
    }
  }

  // Rung kObstaclesSoftened: as kTaskRelaxed, and one shared slack s ≥ 0 on every safety row with
  // cost ½ ρ_obs s² (the slack's bound is set after the shared rows); joint bounds hard.
  void formObstaclesSoftened(const Eigen::Ref<const Eigen::VectorXd>& qdot_prev) {
    QpProblem& p = softened.problem;
    const int m = model.numJoints();
    const double rho = options.task_relaxation_weight;
    p.H.setZero();
    p.H.topLeftCorner(m, m).noalias() = rho * task.J.transpose().lazyProduct(task.J);
    p.H.diagonal().head(m) += weights;
    p.H(m, m) = options.obstacle_softening_weight;
    p.g.head(m) = phi;
    p.g.head(m).noalias() -= rho * task.J.transpose() * result.task_velocity_modified;
    p.g[m] = 0.0;
    addAccelerationDamping(p.H.topLeftCorner(m, m), p.g.head(m), qdot_prev);
  }

  // Solves one rung; on success its solution (the first m variables) becomes the command.
  bool solve(RungQp& rung_qp, Rung rung, int equality_rows, int num_obstacle_rows) {
    const QpProblem& p = rung_qp.problem;
    const QpResult& r = rung_qp.solver.solve(p, options.warm_start);
    result.qp_iterations += r.iterations;
    result.qp_status = r.status;
    result.rows = equality_rows + p.num_inequalities;
    if (r.status != QpStatus::kOptimal) return false;
    result.rung = rung;
    // The solver meets the bounds to its tolerance (~1e-11 in q̇, which is ~1e-8 in q̈ at 1 ms);
    // projecting onto the box makes the joint limits hold to rounding after integration.
    result.qdot = r.x.head(model.numJoints()).cwiseMax(bounds.lower).cwiseMin(bounds.upper);
    result.binding = bindingOf(r, num_obstacle_rows, p.num_inequalities);
    return true;
  }

  // The binding families of solution r, and (into result.binding_links) the links whose safety
  // rows bind.
  unsigned bindingOf(const QpResult& r, int escape_begin, int rows) {
    constexpr double tol = detail::kBindingTolerance;
    unsigned flags = detail::boundBindings(r.bound_multipliers, bounds);
    std::fill(result.binding_links.begin(), result.binding_links.end(), std::uint8_t{0});
    for (int k = 0; k < escape_begin; ++k) {
      if (std::abs(r.inequality_multipliers[k]) <= tol) continue;
      flags |= kBindObstacle;
      const Witness& w = (*witnesses)[vpcm.witnessOfRow(k)];
      result.binding_links[w.link] = 1;
      if (w.other_link >= 0) result.binding_links[w.other_link] = 1;
    }
    for (int k = escape_begin; k < rows; ++k) {
      if (std::abs(r.inequality_multipliers[k]) > tol) flags |= kBindEscape;
    }
    return flags;
  }

  const RobotModel& model;
  ControllerOptions options;
  const std::vector<Witness>* witnesses = nullptr;  // This step's (for binding_links).
  TaskStage task;
  Otmm otmm;
  Vpcm vpcm;
  JointBounds bounds;
  detail::AccelerationHistory history;
  StepResult result;
  RungQp hard, relaxed, softened;
  Eigen::MatrixXd obstacle_rows;  // max_rows×m
  Eigen::VectorXd obstacle_rhs;
  Eigen::VectorXd phi, weights, q_mid, inv_range2, escape_dir, residual, gradient, step_size;
  bool any_acceleration_limit = false;
  bool unit_weights = false;     // W = I (the default)
  bool phi_always_zero = false;  // no linear cost and no joint centring: φ ≡ 0
  Eigen::VectorXd last_command;  // the last step's command (for defaultJerkShare)
  bool has_last_command = false;
  double reach_ratio = 0.0;
  Rung previous_rung = Rung::kHard;
  Eigen::MatrixXd JWinv, gram;  // for the unconstrained minimiser of the hard rung
  Eigen::LDLT<Eigen::MatrixXd> gram_ldlt;
  Eigen::VectorXd multiplier, unconstrained;
};

Controller::Controller(const RobotModel& model, const ControllerOptions& options)
    : impl_(std::make_unique<Impl>(model, options)) {}
Controller::~Controller() = default;
Controller::Controller(Controller&&) noexcept = default;

const KinematicsData& Controller::kinematics() const { return impl_->task.data; }
const ControllerOptions& Controller::options() const { return impl_->options; }
const JointBounds& Controller::jointBounds() const { return impl_->bounds; }
const QpProblem& Controller::hardProblem() const { return impl_->hard.problem; }

void Controller::reset() {
  impl_->vpcm.reset();
  impl_->otmm.clearWarmStart();
  impl_->previous_rung = Rung::kHard;
  impl_->has_last_command = false;
  impl_->history.reset();
  impl_->hard.solver.clearWarmStart();
  impl_->relaxed.solver.clearWarmStart();
  impl_->softened.solver.clearWarmStart();
}

// begin → OTMM → bounds → φ → VPCM rows → the first rung that solves → brake.
const StepResult& Controller::step(const Eigen::Ref<const Eigen::VectorXd>& q,
                                   const Eigen::Ref<const Eigen::VectorXd>& qdot_prev,
                                   const TaskReference& reference,
                                   const std::vector<Witness>& witnesses) {
  const auto start = std::chrono::steady_clock::now();
  Impl& s = *impl_;
  const int m = s.model.numJoints();
  checkSize(q.size(), m, "Controller::step: q");
  checkSize(qdot_prev.size(), m, "Controller::step: qdot_prev");
  StepResult& res = s.result;
  const ControllerOptions& o = s.options;
  s.witnesses = &witnesses;
  std::fill(res.binding_links.begin(), res.binding_links.end(), std::uint8_t{0});
  if (detail::beginStep(s.model, o.bounds, o.dt, s.task, q, qdot_prev, reference, witnesses, res)) {
    s.otmm.modify(o.otmm, s.task.J, s.task.angular, s.task.xdot, res.task_velocity_modified);  // eq. 20–21
    res.sigma_min = s.otmm.sigmaMin();
    res.singular_directions = s.otmm.numModified();
    computeJointBounds(s.model, o.bounds, o.dt, q, qdot_prev, s.history.update(qdot_prev, o.dt), s.bounds,
                       s.defaultJerkShare(qdot_prev));  // eq. 9–13 (+ jerk)
    res.limits_recovering = !s.bounds.allInside();
    s.formLinearCost(q);
    const int rows = o.vpcm.enabled ? s.vpcm.buildRows(s.model, s.task.data, witnesses, qdot_prev,
                                                       s.obstacle_rows, s.obstacle_rhs)  // eq. 16–19
                                    : 0;
    res.obstacle_rows = rows;
    s.formHard(qdot_prev);
    s.addSafetyRows(s.hard.problem, q, rows, false);
    // Back from a relaxed rung, while the hard rung's unconstrained minimiser is beyond this step's
    // reach, a hard solution that needs more than half of a joint's acceleration limit is not
    // taken: at the edge of feasibility it is a vertex of the box, far from the relaxed rung's
    // damped step, and a one-step visit would reverse accelerations.
    bool solved = s.solve(s.hard, Rung::kHard, s.task.n, rows);
    if (solved && s.previous_rung != Rung::kHard && s.reach_ratio > 1.0 && s.reachOf(res.qdot, qdot_prev) > 0.5) {
      solved = false;
    }
    if (!solved) {
      s.formTaskRelaxed(qdot_prev);
      s.addSafetyRows(s.relaxed.problem, q, rows, false);
      solved = s.solve(s.relaxed, Rung::kTaskRelaxed, 0, rows);
    }
    if (!solved) {
      s.formObstaclesSoftened(qdot_prev);
      s.addSafetyRows(s.softened.problem, q, rows, true);
      s.softened.problem.lower[m] = 0.0;
      s.softened.problem.upper[m] = kInf;
      solved = s.solve(s.softened, Rung::kObstaclesSoftened, 0, rows);
    }
    if (!solved || !res.qdot.allFinite()) {
      res.rung = Rung::kBrake;
      brakeCommand(s.model, o.bounds, o.dt, qdot_prev, &s.bounds, res.qdot);
    }
    s.previous_rung = res.rung;
    s.last_command = res.qdot;
    s.has_last_command = true;
    s.residual.noalias() = s.task.J * res.qdot;
    s.residual -= res.task_velocity_modified;
    res.task_residual = s.residual.lpNorm<Eigen::Infinity>();
  }
  res.solve_time_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  return res;
}

}  // namespace irk
