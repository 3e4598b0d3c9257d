#include "irk/sim.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "irk/errors.hpp"
#include "irk/rotation.hpp"

namespace irk {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}

void paperTaskGains(TaskOptions& task, double dt) {
  task.position_gain = 1.0 / dt;
  task.orientation_gain = 1.0 / dt;
}

std::size_t TimeHistogram::binOf(double us) {
  const double b = std::log(std::max(us, kLow) / kLow) / std::log(kRatio);
  return static_cast<std::size_t>(std::min(b, static_cast<double>(kBins - 1)));
}

void TimeHistogram::add(double us) {
  ++count_;
  max_ = std::max(max_, us);
  ++bins_[binOf(us)];
}

double TimeHistogram::percentile(double p) const {
  if (count_ == 0) return 0.0;
  if (p >= 1.0) return max_;
  const auto want = static_cast<std::int64_t>(p * static_cast<double>(count_ - 1)) + 1;
  std::int64_t seen = 0;
  for (std::size_t b = 0; b < kBins; ++b) {
    seen += bins_[b];
    if (seen >= want) return std::min(max_, kLow * std::pow(kRatio, static_cast<double>(b) + 0.5));
  }
  return max_;
}

std::int64_t TimeHistogram::countAbove(double us) const {
  std::int64_t n = 0;
  for (std::size_t k = binOf(us) + 1; k < kBins; ++k) n += bins_[k];
  return n;
}

void KinematicPlant::reset(const Eigen::VectorXd& q0, double dt) {
  q_ = q0;
  qdot_ = Eigen::VectorXd::Zero(q0.size());
  dt_ = dt;
}

void KinematicPlant::apply(const Eigen::Ref<const Eigen::VectorXd>& qdot_command, double /*t*/) {
  checkSize(qdot_command.size(), q_.size(), "KinematicPlant: the command");
  qdot_ = qdot_command;
  q_ += qdot_ * dt_;
}

std::int64_t stepCount(double duration, double dt) {
  requirePositive(dt, "dt");
  requirePositive(duration, "duration");
  const double n = std::round(duration / dt);
  if (!(n < 4.6e18)) {
    throw InputError("duration " + formatNumber(duration) + " s at dt " + formatNumber(dt) + " s: " + formatNumber(n) +
                     " steps do not fit a 64-bit count");
  }
  return static_cast<std::int64_t>(n);
}

void SimulationOptions::validate() const {
  requirePositive(dt, "SimulationOptions.dt");
  if (!(duration >= 0.0 && std::isfinite(duration))) {
    throw InputError("SimulationOptions.duration: expected a finite value >= 0, got " +
                     formatNumber(duration));
  }
}

MetricsAccumulator::MetricsAccumulator(const RobotModel& model, double dt, double safety_distance, double settle_time)
    : model_(model), dt_(dt), safety_distance_(safety_distance), settle_time_(settle_time) {
  const std::size_t num_links = model.links().size();
  m_.min_clearance = kInf;
  m_.min_clearance_per_link.assign(num_links, kInf);
  m_.min_self_clearance = kInf;
  m_.min_joint_range_margin = kInf;
  m_.sigma_min = kInf;
  m_.max_velocity_excess = -kInf;
  m_.max_acceleration_excess = -kInf;
  m_.max_jerk_excess = -kInf;
  link_clearance_.assign(num_links, kInf);
}

void MetricsAccumulator::addCommand(const StepResult& r, const Eigen::Ref<const Eigen::VectorXd>& qdot_prev,
                                    const Eigen::Ref<const Eigen::VectorXd>& qdot_prev2,
                                    const std::vector<Witness>& witnesses) {
  const int num_links = static_cast<int>(link_clearance_.size());
  std::fill(link_clearance_.begin(), link_clearance_.end(), kInf);
  self_clearance_ = kInf;
  for (const Witness& w : witnesses) {
    if (w.other_link >= 0) {  // a pair of links: self clearance, not an obstacle's
      self_clearance_ = std::min(self_clearance_, w.distance);
      if (w.distance < m_.min_self_clearance) {
        m_.min_self_clearance = w.distance;
        m_.min_self_clearance_link = w.link, m_.min_self_clearance_other = w.other_link;
      }
    } else if (w.link >= 0 && w.link < num_links) {
      link_clearance_[w.link] = std::min(link_clearance_[w.link], w.distance);
    }
  }
  for (int l = 0; l < num_links; ++l) {
    m_.min_clearance_per_link[l] = std::min(m_.min_clearance_per_link[l], link_clearance_[l]);
    m_.min_clearance = std::min(m_.min_clearance, link_clearance_[l]);
  }
  if (r.min_distance < kInf) {
    m_.max_penetration_of_safety = std::max(m_.max_penetration_of_safety, safety_distance_ - r.min_distance);
  }
  m_.sigma_min = std::min(m_.sigma_min, r.sigma_min);
  m_.steps_per_rung[static_cast<int>(r.rung)]++;
  if (r.status == StepStatus::kInvalidInput) ++m_.invalid_input_steps;
  if (r.limits_recovering) ++m_.limit_recovery_steps;
  solve_times_.add(r.solve_time_us);
  const Eigen::VectorXd& qdot = r.qdot;
  const double t = static_cast<double>(commands_) * dt_;
  const bool settled = t >= settle_time_;
  bool reversal = false;
  double jerk_sq = 0.0;
  for (int i = 0; i < model_.numJoints(); ++i) {
    const JointLimits& l = model_.joints()[i].limits;
    m_.max_velocity_ratio = std::max(m_.max_velocity_ratio, std::abs(qdot[i]) / l.velocity);
    m_.max_velocity_excess = std::max(m_.max_velocity_excess, std::abs(qdot[i]) - l.velocity);
    if (std::isfinite(l.acceleration)) {
      const double acceleration = std::abs(qdot[i] - qdot_prev[i]) / dt_;
      m_.max_acceleration_ratio = std::max(m_.max_acceleration_ratio, acceleration / l.acceleration);
      m_.max_acceleration_excess = std::max(m_.max_acceleration_excess, acceleration - l.acceleration);
      if (commands_ >= 1) {
        const double a = (qdot[i] - qdot_prev[i]) / dt_, a_prev = (qdot_prev[i] - qdot_prev2[i]) / dt_;
        const double half = 0.5 * l.acceleration;
        if ((a > half && a_prev < -half) || (a < -half && a_prev > half)) reversal = true;
      }
    }
    if (commands_ >= 2) {
      // The third difference of q is the second difference of q̇.
      const double jerk = std::abs(qdot[i] - 2 * qdot_prev[i] + qdot_prev2[i]) / (dt_ * dt_);
      jerk_sq += jerk * jerk;
      if (settled) m_.jerk_max_after_settle = std::max(m_.jerk_max_after_settle, jerk);
      if (std::isfinite(l.jerk)) {
        m_.max_jerk_ratio = std::max(m_.max_jerk_ratio, jerk / l.jerk);
        m_.max_jerk_excess = std::max(m_.max_jerk_excess, jerk - l.jerk);
      }
    }
  }
  if (commands_ >= 2) {
    jerk_sq_ += jerk_sq;
    ++jerk_count_;
    if (settled) {
      jerk_sq_settled_ += jerk_sq;
      ++jerk_count_settled_;
    }
  }
  if (reversal) {
    if (m_.acceleration_reversals == 0) m_.first_reversal_time = t;
    ++m_.acceleration_reversals;
    if (!(r.binding & (kBindPosition | kBindObstacle | kBindEscape))) ++m_.acceleration_reversals_unforced;
  }
  ++commands_;
}

void MetricsAccumulator::addTracking(double t, double pe, double oe) {
  pos_sq_ += pe * pe;
  ori_sq_ += oe * oe;
  ++tracked_;
  m_.position_error_max = std::max(m_.position_error_max, pe);
  m_.orientation_error_max = std::max(m_.orientation_error_max, oe);
  if (t >= settle_time_) {
    ++m_.steps_after_settle;
    pos_sq_settled_ += pe * pe;
    ori_sq_settled_ += oe * oe;
    m_.position_error_max_after_settle = std::max(m_.position_error_max_after_settle, pe);
    m_.orientation_error_max_after_settle = std::max(m_.orientation_error_max_after_settle, oe);
  }
}

void MetricsAccumulator::addState(const Eigen::Ref<const Eigen::VectorXd>& q) {
  for (int i = 0; i < model_.numJoints(); ++i) {
    const JointLimits& l = model_.joints()[i].limits;
    if (!model_.joints()[i].hasPositionLimits()) continue;
    m_.max_position_violation = std::max({m_.max_position_violation, l.lower - q[i], q[i] - l.upper});
    if (l.upper > l.lower) {
      m_.min_joint_range_margin =
          std::min(m_.min_joint_range_margin, std::min(q[i] - l.lower, l.upper - q[i]) / (l.upper - l.lower));
    }
  }
}

Metrics MetricsAccumulator::finish() const {
  Metrics out = m_;
  out.steps = commands_;
  if (tracked_ > 0) {
    out.position_error_rms = std::sqrt(pos_sq_ / static_cast<double>(tracked_));
    out.orientation_error_rms = std::sqrt(ori_sq_ / static_cast<double>(tracked_));
  }
  if (m_.steps_after_settle > 0) {
    const auto n = static_cast<double>(m_.steps_after_settle);
    out.position_error_rms_after_settle = std::sqrt(pos_sq_settled_ / n);
    out.orientation_error_rms_after_settle = std::sqrt(ori_sq_settled_ / n);
  }
  if (commands_ > 0) {
    out.solve_time_p50_us = solve_times_.percentile(0.5);
    out.solve_time_p99_us = solve_times_.percentile(0.99);
    out.solve_time_max_us = solve_times_.percentile(1.0);
  }
  if (jerk_count_ > 0) out.jerk_rms = std::sqrt(jerk_sq_ / static_cast<double>(jerk_count_));
  if (jerk_count_settled_ > 0) {
    out.jerk_rms_after_settle = std::sqrt(jerk_sq_settled_ / static_cast<double>(jerk_count_settled_));
  }
  return out;
}

SimulationResult simulate(const RobotModel& model, VelocityController& controller,
                          const Trajectory& trajectory, const WitnessProvider& provider,
                          const Eigen::VectorXd& q0, const SimulationOptions& options) {
  options.validate();
  const int m = model.numJoints();
  checkSize(q0.size(), m, "simulate: q0");
  const double dt = options.dt;
  const double duration = options.duration > 0.0 ? options.duration : trajectory.duration();
  const std::int64_t steps = stepCount(duration, dt);

  SimulationResult out;
  out.method = controller.name();
  MetricsAccumulator metrics(model, dt, options.safety_distance, options.settle_time);
  if (options.keep_log) out.log.reserve(static_cast<std::size_t>(std::min<std::int64_t>(steps, 1 << 20)));

  std::shared_ptr<Plant> plant = options.plant ? options.plant : std::make_shared<KinematicPlant>();
  plant->reset(q0, dt);
  Eigen::VectorXd q = q0, qdot = Eigen::VectorXd::Zero(m), qdot_prev = qdot;
  Eigen::VectorXd qdot_prev2 = qdot;
  std::vector<Witness> witnesses;
  KinematicsData probe(model);
  controller.reset();

  for (std::int64_t k = 0; k < steps; ++k) {
    if (options.cancelled && options.cancelled()) {
      out.interrupted = true;
      break;
    }
    const double t = static_cast<double>(k) * dt;
    TaskReference reference;
    if (options.form == TaskVelocityForm::kPaperFiniteDifference) {
      reference.pose = trajectory.sample(t + dt).pose;
      reference.twist.setZero();
    } else {
      reference = trajectory.sample(t);
    }
    forwardKinematics(model, probe, q);
    witnesses.clear();
    if (provider) provider(t, model, probe, witnesses);

    const StepResult& r = controller.step(q, qdot_prev, reference, witnesses);
    qdot = r.qdot;
    metrics.addCommand(r, qdot_prev, qdot_prev2, witnesses);
    // Tracking error against the trajectory at t (for every form): the actual pose is the
    // reference the controller saw, less its error.
    const TaskReference now = trajectory.sample(t);
    const Eigen::Vector3d p_actual = reference.pose.translation() - r.pose_error.head<3>();
    const Eigen::Matrix3d R_actual = expSO3(-r.pose_error.tail<3>()) * reference.pose.linear();
    const double pe = (now.pose.translation() - p_actual).norm();
    const double oe = logSO3(now.pose.linear() * R_actual.transpose()).norm();
    metrics.addTracking(t, pe, oe);

    if (options.keep_log || options.on_row) {
      LogRow row;
      row.t = t;
      row.q = q;
      row.qdot = qdot;
      row.p_desired = now.pose.translation();
      row.p_actual = p_actual;
      row.position_error = pe;
      row.orientation_error = oe;
      row.sigma_min = r.sigma_min;
      row.min_distance = r.min_distance;
      row.link_clearance = metrics.linkClearance();
      row.self_clearance = metrics.selfClearance();
      row.rung = r.rung;
      row.status = r.status;
      row.binding = r.binding;
      row.binding_links = r.binding_links;
      row.rows = r.rows;
      row.obstacle_rows = r.obstacle_rows;
      row.singular_directions = r.singular_directions;
      row.solve_time_us = r.solve_time_us;
      if (options.on_row) options.on_row(row);
      if (options.keep_log) out.log.push_back(std::move(row));
    }

    plant->apply(qdot, t);
    q = plant->q();
    qdot_prev2 = qdot_prev;
    qdot_prev = qdot;
    metrics.addState(q);
  }
  out.metrics = metrics.finish();
  out.final_q = q;
  return out;
}

}  // namespace irk
