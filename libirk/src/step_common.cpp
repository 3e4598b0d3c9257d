#include "step_common.hpp"

#include <cmath>
#include <limits>

#include "irk/errors.hpp"

namespace irk {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

bool plausibleVelocity(const JointLimits& limits, double v) {
  const double most = std::isfinite(limits.velocity) ? kMaxVelocityPerLimit * limits.velocity : kMaxUnlimitedVelocity;
  return std::abs(v) <= most;  // false for NaN
}

void brakeCommand(const RobotModel& model, const JointBoundOptions& options, double dt,
                  const Eigen::Ref<const Eigen::VectorXd>& qdot_prev, const JointBounds* bounds,
                  Eigen::Ref<Eigen::VectorXd> qdot) {
  for (int i = 0; i < model.numJoints(); ++i) {
    const JointLimits& limits = model.joints()[i].limits;
    double v = qdot_prev[i];
    if (!std::isfinite(v)) {
      v = 0.0;
    } else if (!plausibleVelocity(limits, v)) {
      const double most = std::isfinite(limits.velocity) ? limits.velocity : kMaxUnlimitedVelocity;
      v = std::copysign(most, v);
    }
    const double a = options.acceleration_factor * limits.acceleration;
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

namespace {

// The first entry of v that is not finite, or −1.
template <class V>
int firstNonFinite(const V& v) {
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v.data()[i])) return static_cast<int>(i);
  }
  return -1;
}

// The input refused in a witness of a model of `links` links, or kNone.
StepInput witnessFault(const Witness& w, int links) {
  if (w.link < 0 || w.link >= links) return StepInput::kWitnessLink;
  if (w.other_link < -1 || w.other_link >= links || w.other_link == w.link) return StepInput::kWitnessOtherLink;
  if (!w.p_link_W.allFinite() || !w.p_obstacle_W.allFinite()) return StepInput::kWitnessPoint;
  if (!(std::abs(w.normal_W.norm() - 1.0) <= kUnitTolerance)) return StepInput::kWitnessNormal;  // NaN too
  if (!std::isfinite(w.distance)) return StepInput::kWitnessDistance;
  if (!w.obstacle_velocity_W.allFinite()) return StepInput::kWitnessVelocity;
  return StepInput::kNone;
}

}  // namespace

InputFault checkInputs(const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                       const Eigen::Ref<const Eigen::VectorXd>& qdot_prev, const TaskReference& reference,
                       const std::vector<Witness>& witnesses) {
  if (const int i = firstNonFinite(q); i >= 0) return {StepInput::kQ, i};
  for (int i = 0; i < model.numJoints(); ++i) {
    if (!plausibleVelocity(model.joints()[i].limits, qdot_prev[i])) return {StepInput::kQdotPrev, i};
  }
  if (const int i = firstNonFinite(reference.pose.matrix()); i >= 0) return {StepInput::kReferencePose, i};
  if (const int i = firstNonFinite(reference.twist); i >= 0) return {StepInput::kReferenceTwist, i};
  for (std::size_t k = 0; k < witnesses.size(); ++k) {
    const StepInput fault = witnessFault(witnesses[k], static_cast<int>(model.links().size()));
    if (fault != StepInput::kNone) return {fault, static_cast<int>(k)};
  }
  return {};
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
  const InputFault fault = checkInputs(model, q, qdot_prev, reference, witnesses);
  res.invalid_input = fault.input;
  res.invalid_index = fault.index;
  if (fault.input != StepInput::kNone) {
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
