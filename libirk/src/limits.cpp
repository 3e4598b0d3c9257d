#include "irk/limits.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "irk/errors.hpp"

namespace irk {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

void checkFactor(double value, const char* name) {
  if (!(value > 0.0 && value <= 1.0)) {
    throw InputError(std::string("JointBoundOptions.") + name + ": expected a value in (0, 1], got " +
                     formatNumber(value));
  }
}
}  // namespace

void JointBoundOptions::validate() const {
  checkFactor(position_factor_lower, "position_factor_lower");
  checkFactor(position_factor_upper, "position_factor_upper");
  checkFactor(velocity_factor, "velocity_factor");
  checkFactor(acceleration_factor, "acceleration_factor");
  requirePositive(recovery_time, "JointBoundOptions.recovery_time");
}

const char* to_string(BoundSource source) {
  switch (source) {
    case BoundSource::kNone:
      return "none";
    case BoundSource::kPosition:
      return "position";
    case BoundSource::kVelocity:
      return "velocity";
    case BoundSource::kAcceleration:
      return "acceleration";
  }
  return "unknown";
}

const char* to_string(JointLimitState state) {
  switch (state) {
    case JointLimitState::kInside:
      return "inside";
    case JointLimitState::kOutsidePosition:
      return "outside position limits";
    case JointLimitState::kTooFast:
      return "too fast";
  }
  return "unknown";
}

JointBounds::JointBounds(int joints)
    : lower(Eigen::VectorXd::Constant(joints, -kInf)),
      upper(Eigen::VectorXd::Constant(joints, kInf)),
      lower_source(joints, BoundSource::kNone),
      upper_source(joints, BoundSource::kNone),
      state(joints, JointLimitState::kInside) {}

bool JointBounds::allInside() const {
  for (JointLimitState s : state) {
    if (s != JointLimitState::kInside) return false;
  }
  return true;
}

double brakingSpeed(double distance, double deceleration, double dt) {
  if (distance <= 0.0) return 0.0;
  if (!std::isfinite(deceleration)) return distance / dt;
  // After this step the distance left is D − v·dt; braking from v in steps of a·dt covers at most
  // v²/(2a). So v²/(2a) + v·dt ≤ D.
  const double a_dt = deceleration * dt;
  return -a_dt + std::sqrt(a_dt * a_dt + 2.0 * deceleration * distance);
}

void computeJointBounds(const RobotModel& model, const JointBoundOptions& options, double dt,
                        const Eigen::Ref<const Eigen::VectorXd>& q,
                        const Eigen::Ref<const Eigen::VectorXd>& qdot_prev, JointBounds& bounds) {
  const int m = model.numJoints();
  checkSize(q.size(), m, "computeJointBounds: q");
  checkSize(qdot_prev.size(), m, "computeJointBounds: qdot_prev");
  checkSize(bounds.lower.size(), m, "computeJointBounds: bounds");
  requirePositive(dt, "computeJointBounds: dt");
  for (int i = 0; i < m; ++i) {
    const JointLimits& limits = model.joints()[i].limits;
    const double v_max = options.velocity_factor * limits.velocity;
    const double a_max = options.acceleration_factor * limits.acceleration;
    const double step = std::isfinite(a_max) ? a_max * dt : kInf;
    const double v_prev = qdot_prev[i];
    JointLimitState state = JointLimitState::kInside;

    // Velocity and acceleration: the hard part of the box.
    double hard_lo = -v_max, hard_hi = v_max;  // eq. 10: β q̇_l ≤ q̇ ≤ β q̇_u
    BoundSource hard_lo_src = BoundSource::kVelocity, hard_hi_src = BoundSource::kVelocity;
    if (v_prev - step > hard_lo) {  // eq. 11: q̇(t − Δt) + Δt γ q̈_l ≤ q̇ ≤ q̇(t − Δt) + Δt γ q̈_u
      hard_lo = v_prev - step;
      hard_lo_src = BoundSource::kAcceleration;
    }
    if (v_prev + step < hard_hi) {
      hard_hi = v_prev + step;
      hard_hi_src = BoundSource::kAcceleration;
    }
    if (hard_lo > hard_hi) {
      // |q̇_prev| exceeds the velocity limit by more than one step of acceleration: decelerate.
      state = JointLimitState::kTooFast;
      const double v = v_prev > 0 ? v_prev - step : v_prev + step;
      hard_lo = hard_hi = v;
      hard_lo_src = hard_hi_src = BoundSource::kAcceleration;
    }

    // Position: the braking bound (or the paper's eq. 9), or a way back from outside.
    double pos_lo = -kInf, pos_hi = kInf;
    if (model.joints()[i].hasPositionLimits()) {
      const double mid = 0.5 * (limits.lower + limits.upper);
      const double q_lo = mid + options.position_factor_lower * (limits.lower - mid);
      const double q_hi = mid + options.position_factor_upper * (limits.upper - mid);
      const double to_upper = q_hi - q[i];
      const double to_lower = q[i] - q_lo;
      const double recovery = std::max(options.recovery_time, dt);
      if (to_upper < 0.0) {
        pos_hi = to_upper / recovery;
        state = JointLimitState::kOutsidePosition;
      } else {
        pos_hi = options.braking ? brakingSpeed(to_upper, a_max, dt) : to_upper / dt;  // eq. 9 (h q_u − q)/Δt
      }
      if (to_lower < 0.0) {
        pos_lo = -to_lower / recovery;
        state = JointLimitState::kOutsidePosition;
      } else {
        pos_lo = options.braking ? -brakingSpeed(to_lower, a_max, dt) : -to_lower / dt;
      }
      if (pos_lo > pos_hi) pos_lo = pos_hi = 0.5 * (pos_lo + pos_hi);  // range narrower than 0
    }

    // eq. 12–13: the box is the max of the lower and the min of the upper bounds.
    double lo = hard_lo, hi = hard_hi;
    BoundSource lo_src = hard_lo_src, hi_src = hard_hi_src;
    if (pos_lo > lo) {
      lo = pos_lo;
      lo_src = BoundSource::kPosition;
    }
    if (pos_hi < hi) {
      hi = pos_hi;
      hi_src = BoundSource::kPosition;
    }
    if (lo > hi) {
      // The position part asks for more than the acceleration allows. Within rounding, a state the
      // boxes produced: keep the hard side. Otherwise the joint cannot brake in time.
      const double slack = 1e-12 * (1.0 + std::abs(lo) + std::abs(hi));
      if (lo - hi > slack && state == JointLimitState::kInside) state = JointLimitState::kTooFast;
      if (hi < hard_lo) {
        lo = hi = hard_lo;
        lo_src = hi_src = hard_lo_src;
      } else {
        lo = hi = hard_hi;
        lo_src = hi_src = hard_hi_src;
      }
    }
    bounds.lower[i] = lo;
    bounds.upper[i] = hi;
    bounds.lower_source[i] = lo_src;
    bounds.upper_source[i] = hi_src;
    bounds.state[i] = state;
  }
}

}  // namespace irk
