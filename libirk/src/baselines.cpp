#include "irk/baselines.hpp"

#include <Eigen/SVD>

#include <chrono>
#include <cmath>

#include "irk/errors.hpp"
#include "irk/option_ranges.hpp"
#include "step_common.hpp"

namespace irk {

const char* to_string(BaselineKind kind) {
  switch (kind) {
    case BaselineKind::kPseudoinverse:
      return "pinv";
    case BaselineKind::kDampedLeastSquares:
      return "dls";
    case BaselineKind::kAdaptiveDls:
      return "adaptive_dls";
    case BaselineKind::kGradientProjection:
      return "gpm";
    case BaselineKind::kWeightedSumQp:
      return "weighted_sum";
  }
  return "unknown";
}

void BaselineOptions::validate() const {
  ranges::kPinvTolerance.check(pinv_tolerance);
  ranges::kDamping.check(damping);
  ranges::kMaxDamping.check(max_damping);
  ranges::kBaselineSigmaS.check(sigma_s);
  ranges::kTaskWeight.check(task_weight);
  ranges::kVelocityWeight.check(velocity_weight);
  ranges::kInfluenceDistance.check(influence_distance);
  ranges::kGpmGain.check(gpm_gain);
  ranges::kObstacleWeight.check(obstacle_weight);
}

namespace {
const ControllerOptions& validatedCommon(const RobotModel& model, const ControllerOptions& common) {
  ranges::kDt.check(common.dt);
  common.task.validate(model);
  common.bounds.validate();
  return common;
}
}  // namespace

struct BaselineController::Impl {
  Impl(const RobotModel& model, BaselineKind kind, const ControllerOptions& common, const BaselineOptions& options);
  const StepResult& step(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qdot_prev,
                         const TaskReference& reference, const std::vector<Witness>& witnesses);
  /// J⁺ rhs with the SVD of task_.J that step() computed this cycle.
  void pseudoinverseSolve(const Eigen::VectorXd& rhs, Eigen::VectorXd& out);
  void obstacleGradient(const std::vector<Witness>& witnesses, Eigen::VectorXd& grad);
  void manipulabilityGradient(const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::VectorXd& grad);

  const RobotModel& model_;
  BaselineKind kind_;
  std::string name_;
  BaselineOptions options_;
  double dt_;
  JointBoundOptions bounds_options_;
  double influence_distance_;
  detail::TaskStage task_;
  detail::TaskStage probe_;  // for finite differences of manipulability
  JointBounds bounds_;
  detail::AccelerationHistory history_;
  StepResult result_;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd_;
  Eigen::MatrixXd J_point_;
  QpProblem qp_;
  QpSolver solver_;
};

BaselineController::Impl::Impl(const RobotModel& model, BaselineKind kind, const ControllerOptions& common,
                               const BaselineOptions& options)
    : model_(model),
      kind_(kind),
      options_(options),
      dt_(validatedCommon(model, common).dt),
      bounds_options_(common.bounds),
      influence_distance_(options.influence_distance > 0.0 ? options.influence_distance : common.vpcm.reach()),
      task_(model, common.task),
      probe_(model, common.task),
      bounds_(model.numJoints()),
      history_(model.numJoints()),
      svd_(common.task.axes.count(), model.numJoints(), Eigen::ComputeThinU | Eigen::ComputeThinV),
      J_point_(3, model.numJoints()),
      qp_({model.numJoints(), 0, 0}),
      solver_({model.numJoints(), 0, 0}) {
  options.validate();
  svd_.setThreshold(options.pinv_tolerance);
  name_ = to_string(kind);
  if (kind == BaselineKind::kGradientProjection) {
    name_ = options.gpm_criterion == GpmCriterion::kObstacleDistance ? "gpm_obstacle"
                                                                     : "gpm_manipulability";
  }
  result_.qdot.setZero(model.numJoints());
  result_.task_velocity.setZero(task_.n);
  result_.task_velocity_modified.setZero(task_.n);
}

void BaselineController::Impl::pseudoinverseSolve(const Eigen::VectorXd& rhs, Eigen::VectorXd& out) {
  out = svd_.solve(rhs);  // the decomposition of task_.J that step() made for σ_min
}

void BaselineController::Impl::obstacleGradient(const std::vector<Witness>& witnesses,
                                          Eigen::VectorXd& grad) {
  grad.setZero(model_.numJoints());
  for (const Witness& w : witnesses) {
    if (w.distance >= influence_distance_) continue;
    pointJacobianWorld(model_, task_.data, w.link, w.p_link_W, J_point_);
    const double weight = (influence_distance_ - w.distance) / influence_distance_;
    grad += weight * weight * (J_point_.transpose() * w.normal_W);  // ∇d = Jᵀ r
  }
}

void BaselineController::Impl::manipulabilityGradient(const Eigen::Ref<const Eigen::VectorXd>& q,
                                                Eigen::VectorXd& grad) {
  const int m = model_.numJoints();
  grad.setZero(m);
  const double h = 1e-6;
  Eigen::VectorXd qh = q;
  TaskReference unused;
  auto manipulability = [&](const Eigen::VectorXd& at) {
    probe_.update(model_, at, unused);
    return std::sqrt(std::max((probe_.J * probe_.J.transpose()).determinant(), 0.0));
  };
  for (int j = 0; j < m; ++j) {
    qh[j] = q[j] + h;
    const double plus = manipulability(qh);
    qh[j] = q[j] - h;
    const double minus = manipulability(qh);
    qh[j] = q[j];
    grad[j] = (plus - minus) / (2 * h);
  }
}

const StepResult& BaselineController::Impl::step(const Eigen::Ref<const Eigen::VectorXd>& q,
                                           const Eigen::Ref<const Eigen::VectorXd>& qdot_prev,
                                           const TaskReference& reference,
                                           const std::vector<Witness>& witnesses) {
  const auto start = std::chrono::steady_clock::now();
  const int m = model_.numJoints();
  checkSize(q.size(), m, "BaselineController::step: q");
  checkSize(qdot_prev.size(), m, "BaselineController::step: qdot_prev");
  StepResult& res = result_;
  if (!detail::beginStep(model_, bounds_options_, dt_, task_, q, qdot_prev, reference, witnesses, res)) {
    res.solve_time_us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
    return res;
  }
  res.task_velocity_modified = task_.xdot;
  svd_.compute(task_.J);
  const Eigen::VectorXd& sv = svd_.singularValues();
  res.sigma_min = sv.size() ? sv[std::min<Eigen::Index>(sv.size(), m) - 1] : 0.0;
  computeJointBounds(model_, bounds_options_, dt_, q, qdot_prev, history_.update(qdot_prev, dt_), bounds_);
  res.limits_recovering = !bounds_.allInside();

  Eigen::VectorXd qdot(m);
  switch (kind_) {
    case BaselineKind::kPseudoinverse:
      pseudoinverseSolve(task_.xdot, qdot);
      break;
    case BaselineKind::kDampedLeastSquares:
      dampedLeastSquares(task_.J, task_.xdot, options_.damping, qdot);
      break;
    case BaselineKind::kAdaptiveDls:
      dampedLeastSquares(task_.J, task_.xdot,
                         adaptiveDamping(res.sigma_min, options_.sigma_s, options_.max_damping),
                         qdot);
      break;
    case BaselineKind::kGradientProjection: {
      pseudoinverseSolve(task_.xdot, qdot);
      Eigen::VectorXd grad;
      if (options_.gpm_criterion == GpmCriterion::kObstacleDistance) {
        obstacleGradient(witnesses, grad);
      } else {
        manipulabilityGradient(q, grad);
      }
      // (I − J⁺J) ∇H = ∇H − J⁺ (J ∇H).
      Eigen::VectorXd range_part;
      pseudoinverseSolve(task_.J * grad, range_part);
      qdot += options_.gpm_gain * (grad - range_part);
      break;
    }
    case BaselineKind::kWeightedSumQp: {
      QpProblem& p = qp_;
      p.H = options_.task_weight * (task_.J.transpose() * task_.J);
      p.H.diagonal().array() += options_.velocity_weight;
      p.g = -options_.task_weight * (task_.J.transpose() * task_.xdot);
      Eigen::VectorXd grad;
      obstacleGradient(witnesses, grad);
      p.g -= options_.obstacle_weight * grad;
      p.lower = bounds_.lower;
      p.upper = bounds_.upper;
      const QpResult& r = solver_.solve(p, true);
      res.qp_iterations = r.iterations;
      res.qp_status = r.status;
      if (r.status == QpStatus::kOptimal) {
        // Projecting onto the box removes the solver's rounding; it is not a binding of its own.
        res.binding |= detail::boundBindings(r.bound_multipliers, bounds_);
        qdot = r.x.cwiseMax(bounds_.lower).cwiseMin(bounds_.upper);
      } else {
        res.rung = Rung::kBrake;
        brakeCommand(model_, bounds_options_, dt_, qdot_prev, &bounds_, qdot);
      }
      break;
    }
  }
  if (!qdot.allFinite()) {
    res.rung = Rung::kBrake;
    brakeCommand(model_, bounds_options_, dt_, qdot_prev, &bounds_, qdot);
  }
  if (options_.clip_to_bounds) {
    for (int i = 0; i < m; ++i) {
      if (qdot[i] < bounds_.lower[i]) {
        qdot[i] = bounds_.lower[i];
        res.binding |= bindingFlag(bounds_.lower_source[i]);
      } else if (qdot[i] > bounds_.upper[i]) {
        qdot[i] = bounds_.upper[i];
        res.binding |= bindingFlag(bounds_.upper_source[i]);
      }
    }
  }
  res.qdot = qdot;
  res.task_residual = (task_.J * qdot - task_.xdot).lpNorm<Eigen::Infinity>();
  res.solve_time_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  return res;
}

BaselineController::BaselineController(const RobotModel& model, BaselineKind kind, const ControllerOptions& common,
                                       const BaselineOptions& options)
    : impl_(std::make_unique<Impl>(model, kind, common, options)) {}
BaselineController::~BaselineController() = default;
BaselineController::BaselineController(BaselineController&&) noexcept = default;

const StepResult& BaselineController::step(const Eigen::Ref<const Eigen::VectorXd>& q,
                                           const Eigen::Ref<const Eigen::VectorXd>& qdot_prev,
                                           const TaskReference& reference, const std::vector<Witness>& witnesses) {
  return impl_->step(q, qdot_prev, reference, witnesses);
}
void BaselineController::reset() { impl_->history_.reset(); }
std::string BaselineController::name() const { return impl_->name_; }
const KinematicsData& BaselineController::kinematics() const { return impl_->task_.data; }

std::unique_ptr<VelocityController> makeController(const RobotModel& model, const std::string& name,
                                                   const ControllerOptions& options,
                                                   const BaselineOptions& baseline_options) {
  if (name == "irk") return std::make_unique<Controller>(model, options);
  if (name == "irk_plain") {
    // The plain minimum-norm QP: no OTMM, no VPCM (the paper's Fig. 2).
    ControllerOptions plain = options;
    plain.otmm.enabled = false;
    plain.vpcm.enabled = false;
    auto controller = std::make_unique<Controller>(model, plain);
    controller->setName("irk_plain");
    return controller;
  }
  BaselineOptions b = baseline_options;
  const auto make = [&](BaselineKind kind) { return std::make_unique<BaselineController>(model, kind, options, b); };
  if (name == "pinv") return make(BaselineKind::kPseudoinverse);
  if (name == "dls") return make(BaselineKind::kDampedLeastSquares);
  if (name == "adaptive_dls") return make(BaselineKind::kAdaptiveDls);
  if (name == "gpm_obstacle" || name == "gpm_manipulability") {
    b.gpm_criterion = name == "gpm_obstacle" ? GpmCriterion::kObstacleDistance
                                             : GpmCriterion::kManipulability;
    return make(BaselineKind::kGradientProjection);
  }
  if (name == "weighted_sum") return make(BaselineKind::kWeightedSumQp);
  std::string list;
  for (const std::string& known : methodNames()) list += (list.empty() ? "" : ", ") + known;
  throw InputError("method '" + name + "': expected one of " + list);
}

const std::vector<std::string>& methodNames() {
  static const std::vector<std::string> names = {"irk", "irk_plain", "pinv", "dls", "adaptive_dls",
                                                 "gpm_obstacle", "gpm_manipulability", "weighted_sum"};
  return names;
}

}  // namespace irk
