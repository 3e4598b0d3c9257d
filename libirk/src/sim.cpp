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

void TimeHistogram::add(double us) {
  ++count_;
  max_ = std::max(max_, us);
  const double b = std::log(std::max(us, kLow) / kLow) / std::log(kRatio);
  ++bins_[static_cast<std::size_t>(std::min(b, static_cast<double>(kBins - 1)))];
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

SimulationResult simulate(const RobotModel& model, VelocityController& controller,
                          const Trajectory& trajectory, const WitnessProvider& provider,
                          const Eigen::VectorXd& q0, const SimulationOptions& options) {
  options.validate();
  const int m = model.numJoints();
  checkSize(q0.size(), m, "simulate: q0");
  const double dt = options.dt;
  const double duration = options.duration > 0.0 ? options.duration : trajectory.duration();
  const std::int64_t steps = stepCount(duration, dt);
  const int num_links = static_cast<int>(model.links().size());

  SimulationResult out;
  out.method = controller.name();
  Metrics& mt = out.metrics;
  mt.min_clearance = kInf;
  mt.min_clearance_per_link.assign(num_links, kInf);
  mt.min_joint_range_margin = kInf;
  mt.sigma_min = kInf;
  if (options.keep_log) out.log.reserve(static_cast<std::size_t>(std::min<std::int64_t>(steps, 1 << 20)));

  Eigen::VectorXd q = q0, qdot = Eigen::VectorXd::Zero(m), qdot_prev = qdot;
  Eigen::VectorXd qdot_prev2 = qdot;
  std::vector<Witness> witnesses;
  TimeHistogram solve_times;  // fixed memory, whatever the length of the run
  std::vector<double> link_clearance(num_links);
  KinematicsData probe(model);
  double pos_sq = 0, ori_sq = 0, jerk_sq = 0;
  std::int64_t jerk_count = 0;
  controller.reset();

  std::int64_t done = 0;
  for (std::int64_t k = 0; k < steps; ++k, ++done) {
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

    // Metrics at this step's state.
    const TaskReference now = trajectory.sample(t);
    std::fill(link_clearance.begin(), link_clearance.end(), kInf);
    for (const Witness& w : witnesses) {
      if (w.link >= 0 && w.link < num_links) {
        link_clearance[w.link] = std::min(link_clearance[w.link], w.distance);
      }
    }
    for (int l = 0; l < num_links; ++l) {
      mt.min_clearance_per_link[l] = std::min(mt.min_clearance_per_link[l], link_clearance[l]);
      mt.min_clearance = std::min(mt.min_clearance, link_clearance[l]);
    }
    if (r.min_distance < kInf) {
      mt.max_penetration_of_safety =
          std::max(mt.max_penetration_of_safety, options.safety_distance - r.min_distance);
    }
    // Tracking error against the trajectory at t (for every form): the actual pose is the
    // reference the controller saw, less its error.
    const Eigen::Vector3d p_actual = reference.pose.translation() - r.pose_error.head<3>();
    const Eigen::Matrix3d R_actual =
        expSO3(-r.pose_error.tail<3>()) * reference.pose.linear();
    const double pe = (now.pose.translation() - p_actual).norm();
    const double oe = logSO3(now.pose.linear() * R_actual.transpose()).norm();
    pos_sq += pe * pe;
    ori_sq += oe * oe;
    mt.position_error_max = std::max(mt.position_error_max, pe);
    mt.orientation_error_max = std::max(mt.orientation_error_max, oe);
    if (t >= options.settle_time) {
      ++mt.steps_after_settle;
      mt.position_error_max_after_settle = std::max(mt.position_error_max_after_settle, pe);
      mt.orientation_error_max_after_settle = std::max(mt.orientation_error_max_after_settle, oe);
    }
    mt.sigma_min = std::min(mt.sigma_min, r.sigma_min);
    mt.steps_per_rung[static_cast<int>(r.rung)]++;
    if (r.status == StepStatus::kInvalidInput) ++mt.invalid_input_steps;
    if (r.limits_recovering) ++mt.limit_recovery_steps;
    solve_times.add(r.solve_time_us);
    for (int i = 0; i < m; ++i) {
      const JointLimits& l = model.joints()[i].limits;
      mt.max_velocity_ratio = std::max(mt.max_velocity_ratio, std::abs(qdot[i]) / l.velocity);
      if (std::isfinite(l.acceleration)) {
        mt.max_acceleration_ratio = std::max(
            mt.max_acceleration_ratio, std::abs(qdot[i] - qdot_prev[i]) / dt / l.acceleration);
      }
    }
    if (k >= 2) {
      // Third difference of q is the second difference of q̇.
      jerk_sq += (qdot - 2 * qdot_prev + qdot_prev2).squaredNorm() / (dt * dt * dt * dt);
      ++jerk_count;
    }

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
      row.link_clearance = link_clearance;
      row.rung = r.rung;
      row.status = r.status;
      row.binding = r.binding;
      row.rows = r.rows;
      row.obstacle_rows = r.obstacle_rows;
      row.singular_directions = r.singular_directions;
      row.solve_time_us = r.solve_time_us;
      if (options.on_row) options.on_row(row);
      if (options.keep_log) out.log.push_back(std::move(row));
    }

    // Integrate (perfect velocity tracking).
    q += qdot * dt;
    qdot_prev2 = qdot_prev;
    qdot_prev = qdot;
    for (int i = 0; i < m; ++i) {
      const JointLimits& l = model.joints()[i].limits;
      if (!model.joints()[i].hasPositionLimits()) continue;
      mt.max_position_violation =
          std::max({mt.max_position_violation, l.lower - q[i], q[i] - l.upper});
      if (l.upper > l.lower) {
        mt.min_joint_range_margin = std::min(
            mt.min_joint_range_margin, std::min(q[i] - l.lower, l.upper - q[i]) / (l.upper - l.lower));
      }
    }
  }
  mt.steps = done;
  if (done > 0) {
    mt.position_error_rms = std::sqrt(pos_sq / static_cast<double>(done));
    mt.orientation_error_rms = std::sqrt(ori_sq / static_cast<double>(done));
    mt.solve_time_p50_us = solve_times.percentile(0.5);
    mt.solve_time_p99_us = solve_times.percentile(0.99);
    mt.solve_time_max_us = solve_times.percentile(1.0);
  }
  if (jerk_count > 0) mt.jerk_rms = std::sqrt(jerk_sq / static_cast<double>(jerk_count));
  out.final_q = q;
  return out;
}

}  // namespace irk
