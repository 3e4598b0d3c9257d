#include "irk/controller.hpp"

#include <chrono>
#include <cmath>
#include <limits>

#include "irk/errors.hpp"

namespace irk {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

bool finite(const Eigen::Isometry3d& X) { return X.matrix().allFinite(); }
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

std::string bindingToString(unsigned binding) {
  static const char* names[] = {"position", "velocity", "acceleration", "obstacle", "escape"};
  std::string out;
  for (int k = 0; k < 5; ++k) {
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
  if (!(position_gain >= 0.0 && std::isfinite(position_gain))) {
    throw InputError("TaskOptions.position_gain: expected a finite value >= 0, got " +
                     formatNumber(position_gain));
  }
  if (!(orientation_gain >= 0.0 && std::isfinite(orientation_gain))) {
    throw InputError("TaskOptions.orientation_gain: expected a finite value >= 0, got " +
                     formatNumber(orientation_gain));
  }
}

void ControllerOptions::validate(const RobotModel& model) const {
  const int m = model.numJoints();
  requirePositive(dt, "ControllerOptions.dt");
  task.validate(model);
  bounds.validate();
  otmm.validate();
  vpcm.validate();
  if (weights.size() != 0) {
    checkSize(weights.size(), m, "ControllerOptions.weights");
    for (int i = 0; i < m; ++i) {
      if (!(weights[i] > 0.0 && std::isfinite(weights[i]))) {
        throw InputError("ControllerOptions.weights[" + std::to_string(i) +
                         "]: expected a finite value > 0, got " + formatNumber(weights[i]));
      }
    }
  }
  if (linear_cost.size() != 0) {
    checkSize(linear_cost.size(), m, "ControllerOptions.linear_cost");
    if (!linear_cost.allFinite()) throw InputError("ControllerOptions.linear_cost: expected finite values");
  }
  if (!(joint_centering_gain >= 0.0 && std::isfinite(joint_centering_gain))) {
    throw InputError("ControllerOptions.joint_centering_gain: expected a finite value >= 0, got " +
                     formatNumber(joint_centering_gain));
  }
  for (std::size_t k = 0; k < escapable_singularities.size(); ++k) {
    checkSize(escapable_singularities[k].size(), m,
              ("ControllerOptions.escapable_singularities[" + std::to_string(k) + "]").c_str());
  }
  if (!(escape_radius > 0.0)) {
    throw InputError("ControllerOptions.escape_radius: expected a value > 0, got " +
                     formatNumber(escape_radius));
  }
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

TaskStage::TaskStage(const RobotModel& model, const TaskOptions& options)
    : data(model), options_(options) {
  options.validate(model);
  tip = options.tip_link >= 0 ? options.tip_link : model.tipLink();
  n = options.axes.count();
  const int m = model.numJoints();
  J_full.setZero(6, m);
  J.setZero(n, m);
  xdot.setZero(n);
  for (int k = 0; k < n; ++k) angular[k] = options.axes.axis(k) >= 3;
}

void TaskStage::update(const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                       const TaskReference& reference) {
  forwardKinematics(model, data, q);
  Eigen::Isometry3d X = linkPose(data, tip);
  X.translation() += X.linear() * options_.tip_offset;
  error = poseError(reference.pose, X);
  frameJacobian(model, data, tip, options_.tip_offset, J_full);
  for (int k = 0; k < n; ++k) {
    const int axis = options_.axes.axis(k);
    const double gain = axis < 3 ? options_.position_gain : options_.orientation_gain;
    J.row(k) = J_full.row(axis);
    xdot[k] = reference.twist[axis] + gain * error[axis];
  }
}

bool finiteInputs(const Eigen::Ref<const Eigen::VectorXd>& q,
                  const Eigen::Ref<const Eigen::VectorXd>& qdot_prev,
                  const TaskReference& reference, const std::vector<Witness>& witnesses) {
  if (!q.allFinite() || !qdot_prev.allFinite() || !finite(reference.pose) ||
      !reference.twist.allFinite()) {
    return false;
  }
  for (const Witness& w : witnesses) {
    if (!w.p_link_W.allFinite() || !w.p_obstacle_W.allFinite() || !w.normal_W.allFinite() ||
        !std::isfinite(w.distance) || !w.obstacle_velocity_W.allFinite()) {
      return false;
    }
  }
  return true;
}

void brakeCommand(const RobotModel& model, const JointBoundOptions& options, double dt,
                  const Eigen::Ref<const Eigen::VectorXd>& qdot_prev, const JointBounds* bounds,
                  Eigen::Ref<Eigen::VectorXd> qdot) {
  for (int i = 0; i < model.numJoints(); ++i) {
    const double v = std::isfinite(qdot_prev[i]) ? qdot_prev[i] : 0.0;
    const double a = options.acceleration_factor * model.joints()[i].limits.acceleration;
    const double step = std::isfinite(a) ? a * dt : kInf;
    qdot[i] = v > 0 ? std::max(v - step, 0.0) : std::min(v + step, 0.0);
    if (bounds && bounds->lower[i] <= bounds->upper[i]) {
      qdot[i] = std::clamp(qdot[i], bounds->lower[i], bounds->upper[i]);
    }
  }
}

bool beginStep(const RobotModel& model, const JointBoundOptions& bounds, double dt, TaskStage& task,
               const Eigen::Ref<const Eigen::VectorXd>& q,
               const Eigen::Ref<const Eigen::VectorXd>& qdot_prev, const TaskReference& reference,
               const std::vector<Witness>& witnesses, StepResult& res) {
  res.binding = 0;
  res.rung = Rung::kHard;
  res.qp_iterations = 0;
  res.obstacle_rows = 0;
  res.rows = 0;
  res.singular_directions = 0;
  res.min_distance = kInf;
  for (const Witness& w : witnesses) res.min_distance = std::min(res.min_distance, w.distance);
  if (!finiteInputs(q, qdot_prev, reference, witnesses)) {
    res.status = StepStatus::kInvalidInput;
    res.rung = Rung::kBrake;
    brakeCommand(model, bounds, dt, qdot_prev, nullptr, res.qdot);
    return false;
  }
  res.status = StepStatus::kOk;
  task.update(model, q, reference);
  res.pose_error = task.error;
  res.position_error = task.error.head<3>().norm();
  res.orientation_error = task.error.tail<3>().norm();
  res.task_velocity = task.xdot;
  return true;
}

namespace {
QpDimensions hardDims(int m, int n, int rows) { return {m, n, rows}; }
QpDimensions relaxedDims(int m, int rows) { return {m, 0, rows}; }
QpDimensions softenedDims(int m, int rows) { return {m + 1, 0, rows}; }
int maxRows(const ControllerOptions& o) {
  return o.vpcm.max_rows + static_cast<int>(o.escapable_singularities.size());
}
const ControllerOptions& validated(const RobotModel& model, const ControllerOptions& options) {
  options.validate(model);
  return options;
}
}  // namespace

Controller::Controller(const RobotModel& model, const ControllerOptions& options)
    : model_(model),
      options_(validated(model, options)),
      task_(model, options.task),
      vpcm_(model, options.vpcm),
      bounds_(model.numJoints()),
      hard_(hardDims(model.numJoints(), options.task.axes.count(), maxRows(options))),
      relaxed_(relaxedDims(model.numJoints(), maxRows(options))),
      softened_(softenedDims(model.numJoints(), maxRows(options))),
      hard_solver_(hardDims(model.numJoints(), options.task.axes.count(), maxRows(options)),
                   options.qp),
      relaxed_solver_(relaxedDims(model.numJoints(), maxRows(options)), options.qp),
      softened_solver_(softenedDims(model.numJoints(), maxRows(options)), options.qp) {
  const int m = model.numJoints();
  const int n = task_.n;
  result_.qdot.setZero(m);
  result_.task_velocity.setZero(n);
  result_.task_velocity_modified.setZero(n);
  obstacle_rows_.setZero(options.vpcm.max_rows, m);
  obstacle_rhs_.setZero(options.vpcm.max_rows);
  phi_.setZero(m);
  weights_ = options.weights.size() ? options.weights : Eigen::VectorXd::Ones(m);
  q_mid_.setZero(m);
  inv_range2_.setZero(m);
  for (int i = 0; i < m; ++i) {
    const JointLimits& l = model.joints()[i].limits;
    if (model.joints()[i].hasPositionLimits() && l.upper > l.lower) {
      q_mid_[i] = 0.5 * (l.lower + l.upper);
      inv_range2_[i] = 1.0 / ((l.upper - l.lower) * (l.upper - l.lower));
    }
  }
  escape_dir_.setZero(m);
  residual_.setZero(n);
}

void Controller::reset() {
  vpcm_.reset();
  hard_solver_.clearWarmStart();
  relaxed_solver_.clearWarmStart();
  softened_solver_.clearWarmStart();
}

unsigned Controller::bindingOf(const QpResult& r, int obstacle_begin, int escape_begin,
                               int rows) const {
  constexpr double tol = 1e-9;
  unsigned flags = 0;
  for (int j = 0; j < model_.numJoints(); ++j) {
    const double w = r.bound_multipliers[j];
    if (w > tol) flags |= bindingFlag(bounds_.lower_source[j]);
    if (w < -tol) flags |= bindingFlag(bounds_.upper_source[j]);
  }
  for (int k = obstacle_begin; k < escape_begin; ++k) {
    if (std::abs(r.inequality_multipliers[k]) > tol) flags |= kBindObstacle;
  }
  for (int k = escape_begin; k < rows; ++k) {
    if (std::abs(r.inequality_multipliers[k]) > tol) flags |= kBindEscape;
  }
  return flags;
}

const StepResult& Controller::step(const Eigen::Ref<const Eigen::VectorXd>& q,
                                   const Eigen::Ref<const Eigen::VectorXd>& qdot_prev,
                                   const TaskReference& reference,
                                   const std::vector<Witness>& witnesses) {
  const auto start = std::chrono::steady_clock::now();
  const int m = model_.numJoints();
  const int n = task_.n;
  checkSize(q.size(), m, "Controller::step: q");
  checkSize(qdot_prev.size(), m, "Controller::step: qdot_prev");
  StepResult& res = result_;
  auto finishTiming = [&] {
    res.solve_time_us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  };
  if (!beginStep(model_, options_.bounds, options_.dt, task_, q, qdot_prev, reference, witnesses, res)) {
    finishTiming();
    return res;
  }
  otmm_.modify(options_.otmm, task_.J, task_.angular, task_.xdot, res.task_velocity_modified);
  res.sigma_min = otmm_.sigmaMin();
  res.singular_directions = otmm_.numModified();

  computeJointBounds(model_, options_.bounds, options_.dt, q, qdot_prev, bounds_);
  res.limits_recovering = !bounds_.allInside();

  // φ: the user's linear cost and the joint-centring term.
  if (options_.linear_cost.size()) {
    phi_ = options_.linear_cost;
  } else {
    phi_.setZero();
  }
  if (options_.joint_centering_gain > 0.0) {
    phi_.array() += options_.joint_centering_gain * (q - q_mid_).array() * inv_range2_.array();
  }

  const int obstacle_rows =
      options_.vpcm.enabled
          ? vpcm_.buildRows(model_, task_.data, witnesses, qdot_prev, obstacle_rows_, obstacle_rhs_)
          : 0;
  res.obstacle_rows = obstacle_rows;

  // Rows shared by every rung: obstacles, then escape rows (as [row] ≥ rhs).
  auto fillRows = [&](QpProblem& p, bool slack_column) {
    p.num_inequalities = 0;
    for (int k = 0; k < obstacle_rows; ++k) {
      const int i = p.num_inequalities++;
      p.C.row(i).head(m) = obstacle_rows_.row(k);
      if (slack_column) p.C(i, m) = 1.0;
      p.c_lower[i] = obstacle_rhs_[k];
      p.c_upper[i] = kInf;
    }
    for (const Eigen::VectorXd& q_es : options_.escapable_singularities) {
      escape_dir_ = q - q_es;
      if (escape_dir_.norm() >= options_.escape_radius || escape_dir_.norm() == 0.0) continue;
      const int i = p.num_inequalities++;
      p.C.row(i).head(m) = escape_dir_.transpose();
      if (slack_column) p.C(i, m) = 1.0;
      p.c_lower[i] = 0.0;
      p.c_upper[i] = kInf;
    }
    p.lower.head(m) = bounds_.lower;
    p.upper.head(m) = bounds_.upper;
  };

  // Solves one rung; on success its solution (the first m variables) becomes the command.
  auto trySolve = [&](QpSolver& solver, const QpProblem& p, Rung rung, int equality_rows) {
    const QpResult& r = solver.solve(p, options_.warm_start);
    res.qp_iterations += r.iterations;
    res.qp_status = r.status;
    res.rows = equality_rows + p.num_inequalities;
    if (r.status == QpStatus::kOptimal) {
      res.rung = rung;
      // The solver meets the bounds to its tolerance (~1e-11 in q̇, which is ~1e-8 in q̈ at 1 ms);
      // projecting onto the box makes the joint limits hold to rounding after integration.
      res.qdot = r.x.head(m).cwiseMax(bounds_.lower).cwiseMin(bounds_.upper);
      res.binding = bindingOf(r, 0, obstacle_rows, p.num_inequalities);
    }
  };

  // Rung a: the task as a hard equality.
  {
    QpProblem& p = hard_;
    p.H.setZero();
    p.H.diagonal() = weights_;
    p.g = phi_;
    p.num_equalities = n;
    p.A.topRows(n) = task_.J;
    p.b.head(n) = res.task_velocity_modified;
    fillRows(p, false);
    trySolve(hard_solver_, p, Rung::kHard, n);
  }
  // Rung b: task relaxed, safety hard.
  if (res.qp_status != QpStatus::kOptimal) {
    QpProblem& p = relaxed_;
    const double rho = options_.task_relaxation_weight;
    p.H.noalias() = rho * task_.J.transpose().lazyProduct(task_.J);
    p.H.diagonal() += weights_;
    p.g = phi_;
    p.g.noalias() -= rho * task_.J.transpose() * res.task_velocity_modified;
    fillRows(p, false);
    trySolve(relaxed_solver_, p, Rung::kTaskRelaxed, 0);
  }
  // Rung c: obstacle rows softened by one shared slack s ≥ 0; joint bounds hard.
  if (res.qp_status != QpStatus::kOptimal) {
    QpProblem& p = softened_;
    const double rho = options_.task_relaxation_weight;
    p.H.setZero();
    p.H.topLeftCorner(m, m).noalias() = rho * task_.J.transpose().lazyProduct(task_.J);
    p.H.diagonal().head(m) += weights_;
    p.H(m, m) = options_.obstacle_softening_weight;
    p.g.head(m) = phi_;
    p.g.head(m).noalias() -= rho * task_.J.transpose() * res.task_velocity_modified;
    p.g[m] = 0.0;
    fillRows(p, true);
    p.lower[m] = 0.0;
    p.upper[m] = kInf;
    trySolve(softened_solver_, p, Rung::kObstaclesSoftened, 0);
  }
  // Rung d: brake.
  if (res.qp_status != QpStatus::kOptimal || !res.qdot.allFinite()) {
    res.rung = Rung::kBrake;
    brakeCommand(model_, options_.bounds, options_.dt, qdot_prev, &bounds_, res.qdot);
  }
  residual_.noalias() = task_.J * res.qdot;
  residual_ -= res.task_velocity_modified;
  res.task_residual = residual_.lpNorm<Eigen::Infinity>();
  finishTiming();
  return res;
}

}  // namespace irk
