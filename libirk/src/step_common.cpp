#include "step_common.hpp"

#include <cmath>
#include <limits>

#include "irk/errors.hpp"

namespace irk {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
bool finite(const Eigen::Isometry3d& X) { return X.matrix().allFinite(); }
}  // namespace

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

namespace detail {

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

unsigned boundBindings(const Eigen::VectorXd& bound_multipliers, const JointBounds& bounds) {
  unsigned flags = 0;
  for (std::size_t j = 0; j < bounds.lower_source.size(); ++j) {
    const double w = bound_multipliers[static_cast<Eigen::Index>(j)];
    if (w > kBindingTolerance) flags |= bindingFlag(bounds.lower_source[j]);
    if (w < -kBindingTolerance) flags |= bindingFlag(bounds.upper_source[j]);
  }
  return flags;
}

}  // namespace detail
}  // namespace irk
