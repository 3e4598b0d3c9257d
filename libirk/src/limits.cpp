#include "irk/limits.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "irk/errors.hpp"
#include "irk/option_ranges.hpp"

namespace irk {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

void JointBoundOptions::validate() const {
  ranges::kPositionFactorLower.check(position_factor_lower);
  ranges::kPositionFactorUpper.check(position_factor_upper);
  ranges::kVelocityFactor.check(velocity_factor);
  ranges::kAccelerationFactor.check(acceleration_factor);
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
    case BoundSource::kJerk:
      return "jerk";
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

StopExcursion jerkLimitedStop(double v0, double a0, double deceleration, double jerk_step, double dt) {
  // Phase 1 (k = 1..K1): a_k = a0 − k δ; phase 2 (k > K1): a_k = −A. In phase 1
  // v_k = v0 + Δt (k a0 − δ k(k+1)/2), concave in k; in phase 2 v falls by A Δt a step.
  const double d = jerk_step;
  const double K1 = std::isfinite(deceleration) ? std::max(0.0, std::floor((a0 + deceleration) / d)) : kInf;
  auto v1 = [&](double k) { return v0 + dt * (k * a0 - 0.5 * d * k * (k + 1.0)); };
  auto s1 = [&](double n) {  // Σ_{k=1..n} v_k Δt in phase 1
    return dt * (n * v0 + dt * (a0 * n * (n + 1.0) / 2.0 - d * n * (n + 1.0) * (n + 2.0) / 6.0));
  };
  StopExcursion out;
  // The velocity peaks where a_k last is ≥ 0: k* = floor(a0/δ) (phase 1 only; phase 2 falls).
  const double k_peak = std::min(K1, std::max(0.0, std::floor(a0 / d)));
  out.peak_velocity = std::max(v0, v1(k_peak));
  if (out.peak_velocity <= 0.0) return out;  // never moves up: x stays at or below x_0
  // N1: the last phase-1 step with v_k > 0 (at or after the peak): the larger root of v1(k) = 0.
  const double b = a0 - 0.5 * d;  // v1(k) = v0 + Δt (b k − δ k²/2)
  const double root = (b + std::sqrt(std::max(0.0, b * b + 2.0 * d * v0 / dt))) / d;
  double n1 = std::min(K1, std::max(k_peak, std::floor(root)));
  while (n1 > k_peak && v1(n1) <= 0.0) n1 -= 1.0;  // rounding of the root
  while (n1 < K1 && v1(n1 + 1.0) > 0.0) n1 += 1.0;
  double distance = s1(n1);
  if (n1 == K1 && std::isfinite(K1)) {
    // Phase 2 from v_{K1} > 0: v_{K1+j} = v_{K1} − j A Δt > 0 for j ≤ J2.
    const double vk = v1(K1);
    if (vk > 0.0) {
      const double step = deceleration * dt;
      double j2 = std::ceil(vk / step) - 1.0;
      while (j2 > 0.0 && vk - j2 * step <= 0.0) j2 -= 1.0;
      while (vk - (j2 + 1.0) * step > 0.0) j2 += 1.0;
      distance += dt * (j2 * vk - step * j2 * (j2 + 1.0) / 2.0);
    }
  }
  // With v0 < 0 the first steps move down: the largest excursion is max(0, the sum to the last
  // positive step), as v_k rises then falls.
  out.peak_distance = std::max(0.0, distance);
  return out;
}

bool jerkStopSurelyClear(double v, double a_max_step, double v_max, double room, double deceleration, double jerk_step,
                         double dt) {
  const double A = deceleration, d = jerk_step;
  if (!(A > 0.0 && A < kInf && d > 0.0 && d < kInf && dt > 0.0 && dt < kInf)) return false;
  if (!(std::abs(v) < kInf && std::abs(a_max_step) < kInf)) return false;
  // Every v_k = v_0 + Δt (k a − δ k(k+1)/2) ≤ v_0 + Δt a²/(2δ) (a > 0), v_0 = v + a Δt; phase 2 falls.
  const double a = std::max(a_max_step, 0.0);
  const double u = v + a * dt;
  const double peak = std::max(u + dt * a * a / (2.0 * d), 0.0);
  constexpr double kMargin = 1e-9;  // relative to every term's size: ~10⁷ ulps
  if (!(peak + kMargin * (1.0 + std::abs(v) + a * dt + peak + v_max) <= v_max)) return false;
  if (room == kInf) return true;
  // At most K1 ≤ (a + A)/δ steps of phase 1 and v_{K1}/(A Δt) ≤ peak/(A Δt) of phase 2 move up
  // (+2 for the floors), each by at most peak Δt.
  const double steps = (a + A) / d + peak / (A * dt) + 2.0;
  const double excursion = peak * steps * dt + std::max(u, 0.0) * dt;
  const double size =
      1.0 + std::abs(room) + steps * dt * (std::abs(v) + a * dt + peak) + steps * steps * dt * dt * (a + A + d * steps);
  return excursion + kMargin * size <= room;
}

namespace {

// The (factored) position range used: mid + ℓ (q_l − mid) .. mid + h (q_u − mid); ±inf for a
// joint without position limits.
void factoredRange(const Joint& joint, const JointBoundOptions& options, double& q_lo, double& q_hi) {
  if (!joint.hasPositionLimits()) {
    q_lo = -kInf;
    q_hi = kInf;
    return;
  }
  const JointLimits& limits = joint.limits;
  const double mid = 0.5 * (limits.lower + limits.upper);
  q_lo = mid + options.position_factor_lower * (limits.lower - mid);
  q_hi = mid + options.position_factor_upper * (limits.upper - mid);
}

// One side of a jerk-limited joint: is the state after an acceleration a' of this step safe on the
// upper side (the stop toward it keeps v ≤ v_max and q ≤ q_hi)? Mirrored for the lower side.
struct JerkSide {
  double v, q_hi, v_max, a_max, jerk_step, dt;
  // 0: safe; 1: the velocity limit fails; 2: the position limit fails.
  // `slack` forgives rounding: the state a box produced passes at its own continuation.
  int failure(double a_next, double slack = 0.0) const {
    const double v_next = v + a_next * dt;
    const StopExcursion e = jerkLimitedStop(v_next, a_next, a_max, jerk_step, dt);
    if (e.peak_velocity > v_max + slack * (1.0 + v_max)) return 1;
    if (std::isfinite(q_hi) && e.peak_distance + v_next * dt > q_hi + slack * (1.0 + std::abs(q_hi))) return 2;
    return 0;
  }
  // The largest a' in [lo, hi] that is safe (lo itself when none is: the caller checks), and what
  // fails above it.
  double largestSafe(double lo, double hi, BoundSource& source) const {
    const int at_hi = failure(hi);
    if (at_hi == 0) return hi;
    source = at_hi == 1 ? BoundSource::kVelocity : BoundSource::kPosition;
    if (failure(lo) != 0) return lo;
    for (int it = 0; it < 60 && hi - lo > 1e-12 * (1.0 + std::abs(lo)); ++it) {
      const double mid = 0.5 * (lo + hi);
      if (failure(mid) == 0) {
        lo = mid;
      } else {
        hi = mid;
      }
    }
    return lo;
  }
};

// The box of a joint with a finite jerk limit `jerk`, from inside its position range (see
// limits.hpp): false, and `bounds` untouched, when no acceleration within the jerk step keeps the
// stops toward both sides inside the velocity and position limits.
bool jerkLimitedBox(const JointLimits& limits, double jerk, const JointBoundOptions& options, double dt, double q_lo,
                    double q_hi, double q, double v, double a, int i, JointBounds& bounds) {
  const double v_max = options.velocity_factor * limits.velocity;
  const double a_max = options.acceleration_factor * limits.acceleration;
  const double jerk_step = jerk * dt;
  // The acceleration a' of this step: jerk and acceleration limits.
  double lo = a - jerk_step, hi = a + jerk_step;
  BoundSource lo_src = BoundSource::kJerk, hi_src = BoundSource::kJerk;
  if (-a_max > lo) {
    lo = -a_max;
    lo_src = BoundSource::kAcceleration;
  }
  if (a_max < hi) {
    hi = a_max;
    hi_src = BoundSource::kAcceleration;
  }
  if (lo > hi) return false;  // |q̈_prev| beyond the limit by more than a jerk step
  // Upper side in the joint's own sense; lower side mirrored (v → −v, a → −a, q → −q).
  const JerkSide upper{v, q_hi - q, v_max, a_max, jerk_step, dt};
  const JerkSide lower{-v, q - q_lo, v_max, a_max, jerk_step, dt};
  // Far from the limits every a' of [lo, hi] is safe on a side (the usual case): its two stops
  // need not be evaluated, and the results are theirs (failure 0, the side's end of [lo, hi]).
  const bool upper_clear = jerkStopSurelyClear(v, hi, v_max, q_hi - q, a_max, jerk_step, dt);
  const bool lower_clear = jerkStopSurelyClear(-v, -lo, v_max, q - q_lo, a_max, jerk_step, dt);
  constexpr double kRounding = 1e-9;
  if (!upper_clear && upper.failure(lo, kRounding) != 0) return false;   // not even the upward stop from lo holds
  if (!lower_clear && lower.failure(-hi, kRounding) != 0) return false;  // nor the downward stop from hi
  const double top = upper_clear ? hi : upper.largestSafe(lo, hi, hi_src);
  const double bottom = lower_clear ? lo : -lower.largestSafe(-hi, -lo, lo_src);
  if (bottom > top) return false;  // a range narrower than the two stops need
  bounds.lower[i] = v + bottom * dt;
  bounds.upper[i] = v + top * dt;
  bounds.lower_source[i] = lo_src;
  bounds.upper_source[i] = hi_src;
  bounds.state[i] = JointLimitState::kInside;
  return true;
}

// The box of eq. 10–13 with the braking bound: velocity, acceleration and position limits, no jerk.
// From a state inside the limits it keeps all three (see limits.hpp).
void accelerationLimitedBox(const Joint& joint, const JointBoundOptions& options, double dt, double q_lo, double q_hi,
                            double q, double v_prev, int i, JointBounds& bounds) {
  const JointLimits& limits = joint.limits;
  const double v_max = options.velocity_factor * limits.velocity;
  const double a_max = options.acceleration_factor * limits.acceleration;
  const double step = std::isfinite(a_max) ? a_max * dt : kInf;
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
  if (joint.hasPositionLimits()) {
    const double to_upper = q_hi - q;
    const double to_lower = q - q_lo;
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

}  // namespace

double effectiveJerk(const JointLimits& limits, const JointBoundOptions& options, double dt, double share) {
  if (std::isfinite(limits.jerk)) return limits.jerk;
  const double a_max = options.acceleration_factor * limits.acceleration;
  if (!(share > 0.0) || !std::isfinite(a_max) || !(dt > 0.0)) return kInf;
  return share * a_max / dt;
}

void computeJointBounds(const RobotModel& model, const JointBoundOptions& options, double dt,
                        const Eigen::Ref<const Eigen::VectorXd>& q,
                        const Eigen::Ref<const Eigen::VectorXd>& qdot_prev, JointBounds& bounds) {
  computeJointBounds(model, options, dt, q, qdot_prev, Eigen::VectorXd::Zero(model.numJoints()), bounds);
}

void computeJointBounds(const RobotModel& model, const JointBoundOptions& options, double dt,
                        const Eigen::Ref<const Eigen::VectorXd>& q,
                        const Eigen::Ref<const Eigen::VectorXd>& qdot_prev,
                        const Eigen::Ref<const Eigen::VectorXd>& qddot_prev, JointBounds& bounds,
                        double default_jerk_share) {
  const int m = model.numJoints();
  checkSize(q.size(), m, "computeJointBounds: q");
  checkSize(qdot_prev.size(), m, "computeJointBounds: qdot_prev");
  checkSize(qddot_prev.size(), m, "computeJointBounds: qddot_prev");
  checkSize(bounds.lower.size(), m, "computeJointBounds: bounds");
  requirePositive(dt, "computeJointBounds: dt");
  for (int i = 0; i < m; ++i) {
    const Joint& joint = model.joints()[i];
    double q_lo, q_hi;
    factoredRange(joint, options, q_lo, q_hi);
    if (const double jerk = effectiveJerk(joint.limits, options, dt, default_jerk_share); std::isfinite(jerk)) {
      // A state the boxes produced may sit past a limit by rounding (q + q̇ Δt): still inside.
      const double rounding = 1e-12 * (1.0 + std::abs(q[i]));
      if (q[i] >= q_lo - rounding && q[i] <= q_hi + rounding) {
        if (jerkLimitedBox(joint.limits, jerk, options, dt, q_lo, q_hi, q[i], qdot_prev[i], qddot_prev[i], i,
                           bounds)) {
          continue;
        }
        // No jerk-limited continuation keeps this state within its velocity and position limits (a
        // state the jerk boxes did not produce: the default jerk share switching on after steps
        // without it, an acceleration beyond the limit). Those limits win over the jerk limit.
        accelerationLimitedBox(joint, options, dt, q_lo, q_hi, q[i], qdot_prev[i], i, bounds);
        bounds.state[i] = JointLimitState::kTooFast;
        continue;
      }
      // Outside its range: the way back below (acceleration-limited), as without a jerk limit.
    }
    accelerationLimitedBox(joint, options, dt, q_lo, q_hi, q[i], qdot_prev[i], i, bounds);
  }
}

}  // namespace irk
