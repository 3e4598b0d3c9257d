#pragma once
/// @file
/// Joint bounds on q̇ for one control step (paper eq. 9–13) with the braking-distance bound.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "irk/model.hpp"

namespace irk {

/// Factors and policies of the joint bounds. Defaults: the paper's factors all 1.
struct JointBoundOptions {
  /// ℓ, h ∈ (0, 1]: the lower / upper position limit used is mid + ℓ·(q_l − mid) / mid + h·(q_u −
  /// mid), with mid the middle of the range (for symmetric limits: the paper's ℓ q_l and h q_u).
  double position_factor_lower = 1.0;
  double position_factor_upper = 1.0;
  double velocity_factor = 1.0;      ///< β ∈ (0, 1]: |q̇| ≤ β q̇_max.
  double acceleration_factor = 1.0;  ///< γ ∈ (0, 1]: |q̈| ≤ γ q̈_max.
  /// When true (default), the position bound is the braking bound: moving at q̇ toward a limit,
  /// the joint can still stop before it at deceleration γ q̈_max. When false, the paper's eq. 9.
  bool braking = true;
  /// Outside a position limit, the joint is sent back at (distance outside) / recovery_time, s.
  double recovery_time = 0.2;
  /// @throws InputError naming the field when a value is out of range.
  void validate() const;
};

/// Which limit defines one side of a joint's velocity box.
enum class BoundSource : std::uint8_t { kNone, kPosition, kVelocity, kAcceleration, kJerk };
const char* to_string(BoundSource source);

/// State of one joint with respect to its limits, as seen by the bounds.
enum class JointLimitState : std::uint8_t {
  kInside,          ///< Inside its position range, able to brake: the box holds every limit.
  kOutsidePosition, ///< Outside its (factored) position range: the box moves it back.
  kTooFast,         ///< |q̇_prev| above its velocity limit or unable to brake in time: the box
                    ///< decelerates at the acceleration limit (acceleration wins).
};
const char* to_string(JointLimitState state);

/// The box lower ≤ q̇ ≤ upper for one step, and where each side comes from.
struct JointBounds {
  explicit JointBounds(int joints = 0);
  Eigen::VectorXd lower, upper;
  std::vector<BoundSource> lower_source, upper_source;
  std::vector<JointLimitState> state;
  /// True when every joint is kInside.
  bool allInside() const;
};

/// Builds the box for one step of length dt from the state (q, q̇_prev).
///
/// From a state inside the limits that the previous boxes produced, the box is never empty and any
/// q̇ in it keeps q + q̇·dt within the position limits, |q̇| within the velocity limits and
/// |q̇ − q̇_prev| within dt·q̈_max, for this step and every later one. Other states get a non-empty
/// box that moves them back (see JointLimitState). Infinite acceleration limits disable the
/// acceleration and braking terms; continuous joints have no position term.
/// @param[out] bounds sized for the model. @throws InputError on wrong sizes or dt ≤ 0.
void computeJointBounds(const RobotModel& model, const JointBoundOptions& options, double dt,
                        const Eigen::Ref<const Eigen::VectorXd>& q,
                        const Eigen::Ref<const Eigen::VectorXd>& qdot_prev, JointBounds& bounds);

/// The same with the acceleration of the previous command, q̈_prev = (q̇_prev − q̇_prev2)/Δt, for
/// joints with a jerk limit q⃛_max (the 6-argument form takes q̈_prev = 0). For such a joint the new
/// acceleration a = (q̇ − q̇_prev)/Δt lies in [q̈_prev − q⃛_max Δt, q̈_prev + q⃛_max Δt] ∩ [−γ q̈_max,
/// γ q̈_max], and in the part of it from which the jerk-limited stop stays inside the limits: the
/// stop toward the upper side lowers the acceleration by q⃛_max Δt a step down to −γ q̈_max and
/// holds it there; from the state after this step it must neither pass β q̇_max nor the upper
/// position limit (and likewise toward the lower side). That stop's own next state passes the same
/// test (it is the rest of the same stop), so a box built from a state the boxes produced always
/// holds the command that continues the stop: the box is never empty and stopping stays possible.
/// From a state inside the limits that the jerk boxes did not produce (steps before it without a
/// jerk limit, as when the default jerk share switches on, or an acceleration past the limit), no
/// jerk-limited continuation may keep the limits; and for a range narrower than the two stops'
/// excursions both sides fail at once. Such a joint is reported kTooFast and gets the box without
/// the jerk limit: the velocity, acceleration and position limits win over the jerk limit.
///
/// `default_jerk_share` > 0 gives every joint that has an acceleration limit but no jerk limit the
/// jerk limit default_jerk_share · γ q̈_max / Δt (see defaultJerk): its acceleration changes by at
/// most that share of its limit a step. A joint's own jerk limit wins. 0 (the default): none.
void computeJointBounds(const RobotModel& model, const JointBoundOptions& options, double dt,
                        const Eigen::Ref<const Eigen::VectorXd>& q,
                        const Eigen::Ref<const Eigen::VectorXd>& qdot_prev,
                        const Eigen::Ref<const Eigen::VectorXd>& qddot_prev, JointBounds& bounds,
                        double default_jerk_share = 0.0);

/// The jerk limit a joint's box uses: its own when finite; else, with `share` > 0 and a finite
/// acceleration limit, share · γ q̈_max / Δt; else infinity (no jerk limit).
double effectiveJerk(const JointLimits& limits, const JointBoundOptions& options, double dt, double share);

/// Where the jerk-limited stop toward the upper side goes, from velocity v0 and acceleration a0
/// (after a step): the acceleration falls by `jerk_step` (= q⃛_max Δt) a step until
/// −`deceleration`, then stays; v_k = v_{k−1} + a_k Δt, x_k = x_{k−1} + v_k Δt.
struct StopExcursion {
  double peak_velocity = 0.0;  ///< max_k v_k (k ≥ 0).
  double peak_distance = 0.0;  ///< max_k x_k − x_0 ≥ 0.
};
StopExcursion jerkLimitedStop(double v0, double a0, double deceleration, double jerk_step, double dt);

/// True when every jerk-limited stop toward the upper side after an acceleration a ≤ `a_max_step`
/// of this step, from velocity `v` (the stop from v + a Δt and a, as jerkLimitedStop), surely keeps
/// its peak velocity ≤ `v_max` and its peak excursion + (v + a Δt) Δt ≤ `room` (the distance to
/// the limit; +inf for none), with a margin far beyond round-off. A bound without square roots,
/// from the peak velocity ≤ v + a Δt + Δt a²/(2 jerk_step) and the number of steps it moves:
/// false decides nothing (the exact stop is then evaluated).
bool jerkStopSurelyClear(double v, double a_max_step, double v_max, double room, double deceleration, double jerk_step,
                         double dt);

/// The largest speed toward a limit at distance `distance` ≥ 0 from which a joint braking at
/// `deceleration` per second (applied in steps of dt) stops before the limit, after this step.
double brakingSpeed(double distance, double deceleration, double dt);

}  // namespace irk
