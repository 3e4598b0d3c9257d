// Joint bounds (eq. 9–13 + braking): property tests on random states and long random runs.

#include "irk/limits.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "irk/errors.hpp"
#include "irk/scenario/joint_limits_file.hpp"
#include "robots.hpp"

namespace irk {
namespace {

// A random state that the boxes could have produced: q inside the (factored) range, |q̇| within
// the velocity limit and slow enough to stop before either limit.
void randomViableState(const RobotModel& model, const JointBoundOptions& o, std::mt19937& rng,
                       Eigen::VectorXd& q, Eigen::VectorXd& qdot) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (int i = 0; i < model.numJoints(); ++i) {
    const JointLimits& l = model.joints()[i].limits;
    const double mid = 0.5 * (l.lower + l.upper);
    const double lo = mid + o.position_factor_lower * (l.lower - mid);
    const double hi = mid + o.position_factor_upper * (l.upper - mid);
    // Bias toward the limits, where the bounds matter.
    const double u = U(rng);
    const double s = u < 0.3 ? 0.02 * U(rng) : (u < 0.6 ? 1.0 - 0.02 * U(rng) : U(rng));
    q[i] = lo + s * (hi - lo);
    const double a = o.acceleration_factor * l.acceleration;
    const double v = o.velocity_factor * l.velocity;
    const double up = std::min(v, std::sqrt(2 * a * (hi - q[i])));
    const double down = std::min(v, std::sqrt(2 * a * (q[i] - lo)));
    qdot[i] = -down + U(rng) * (up + down);
  }
}

void expectStepKeepsEveryLimit(const RobotModel& model, const JointBoundOptions& o, double dt,
                               const Eigen::VectorXd& q, const Eigen::VectorXd& qdot_prev,
                               const Eigen::VectorXd& qdot) {
  for (int i = 0; i < model.numJoints(); ++i) {
    const JointLimits& l = model.joints()[i].limits;
    const double next = q[i] + dt * qdot[i];
    ASSERT_GE(next, l.lower - 1e-9) << "joint " << i;
    ASSERT_LE(next, l.upper + 1e-9) << "joint " << i;
    ASSERT_LE(std::abs(qdot[i]), o.velocity_factor * l.velocity + 1e-9) << "joint " << i;
    ASSERT_LE(std::abs(qdot[i] - qdot_prev[i]), dt * o.acceleration_factor * l.acceleration + 1e-9)
        << "joint " << i;
  }
}

TEST(JointBounds, RandomViableStatesGiveANonEmptyBoxThatKeepsEveryLimit) {
  const RobotModel model = test::loadIrk7();
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const int m = model.numJoints();
  JointBounds bounds(m);
  Eigen::VectorXd q(m), qdot_prev(m), qdot(m);
  for (const double dt : {0.001, 0.004, 0.02}) {
    for (const double factor : {1.0, 0.8}) {
      JointBoundOptions o;
      o.position_factor_lower = o.position_factor_upper = factor;
      o.velocity_factor = o.acceleration_factor = factor;
      for (int trial = 0; trial < 3000; ++trial) {
        randomViableState(model, o, rng, q, qdot_prev);
        computeJointBounds(model, o, dt, q, qdot_prev, bounds);
        ASSERT_TRUE(bounds.allInside());
        for (int i = 0; i < m; ++i) ASSERT_LE(bounds.lower[i], bounds.upper[i]) << "joint " << i;
        // Any q̇ in the box: corners and random interior points.
        for (int pick = 0; pick < 4; ++pick) {
          for (int i = 0; i < m; ++i) {
            const double s = pick == 0 ? 0.0 : pick == 1 ? 1.0 : U(rng);
            qdot[i] = bounds.lower[i] + s * (bounds.upper[i] - bounds.lower[i]);
          }
          expectStepKeepsEveryLimit(model, o, dt, q, qdot_prev, qdot);
        }
      }
    }
  }
}

TEST(JointBounds, LongRandomRunsStayInsideForever) {
  // Random q̇ in each box, integrated: the state never leaves the limits and stays viable.
  const RobotModel model = test::loadIrk7();
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const int m = model.numJoints();
  JointBoundOptions o;
  JointBounds bounds(m);
  const double dt = 0.002;
  for (int run = 0; run < 20; ++run) {
    Eigen::VectorXd q = model.neutralConfiguration(), qdot_prev = Eigen::VectorXd::Zero(m), qdot(m);
    for (int k = 0; k < 5000; ++k) {
      computeJointBounds(model, o, dt, q, qdot_prev, bounds);
      ASSERT_TRUE(bounds.allInside()) << "run " << run << " step " << k;
      for (int i = 0; i < m; ++i) {
        // Mostly push at a side of the box, to drive joints into their limits.
        const double s = U(rng) < 0.45 ? 1.0 : U(rng) < 0.8 ? 0.0 : U(rng);
        qdot[i] = bounds.lower[i] + ((run + i) % 2 ? s : 1.0 - s) * (bounds.upper[i] - bounds.lower[i]);
      }
      expectStepKeepsEveryLimit(model, o, dt, q, qdot_prev, qdot);
      q += dt * qdot;
      qdot_prev = qdot;
    }
  }
}

// irk7 with jerk limits on every joint (rad/s³), besides its acceleration limits.
RobotModel irk7WithJerkLimits(double jerk) {
  ModelOptions options;
  readJointLimitsFile(test::projectDir() + "/robots/irk7/joint_limits.yaml", options);
  for (const auto& [name, a] : options.acceleration_limits) options.jerk_limits[name] = jerk;
  return RobotModel::fromUrdfFile(test::projectDir() + "/robots/irk7/irk7.urdf", options);
}

TEST(JointBounds, TheJerkLimitedStopMatchesItsStepByStepSimulation) {
  // jerkLimitedStop's closed forms against the stop simulated one step at a time.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (int trial = 0; trial < 20000; ++trial) {
    const double dt = trial % 3 == 0 ? 0.001 : trial % 3 == 1 ? 0.004 : 0.0005;
    const double A = 1.0 + 20.0 * U(rng);
    const double jerk_step = A * (0.01 + 1.5 * U(rng));  // from 100 steps to under one for a full ramp
    const double a0 = (2.0 * U(rng) - 1.0) * A;
    const double v0 = (2.0 * U(rng) - 1.0) * 3.0;
    double v = v0, a = a0, x = 0.0, peak_v = v0, peak_x = 0.0;
    for (int k = 0; k < 100000 && (v > 0.0 || a > 0.0); ++k) {
      a = std::max(a - jerk_step, -A);
      v += a * dt;
      x += v * dt;
      peak_v = std::max(peak_v, v);
      peak_x = std::max(peak_x, x);
    }
    const StopExcursion e = jerkLimitedStop(v0, a0, A, jerk_step, dt);
    ASSERT_NEAR(e.peak_velocity, peak_v, 1e-9 * (1.0 + std::abs(peak_v))) << "trial " << trial;
    ASSERT_NEAR(e.peak_distance, peak_x, 1e-9 * (1.0 + peak_x)) << "trial " << trial;
  }
}

TEST(JointBounds, AStopSurelyClearIsClearAtEveryAccelerationBelowItsBound) {
  // jerkStopSurelyClear lets the jerk box skip its stops: wherever it says clear, the exact stop
  // (jerkLimitedStop) from every a' up to its bound keeps the velocity and the position limit. The
  // states are drawn near both, so that it says clear in some and not in others.
  std::mt19937 rng(29);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  int clear = 0, not_clear = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const double dt = trial % 3 == 0 ? 0.001 : trial % 3 == 1 ? 0.004 : 0.0005;
    const double A = 1.0 + 20.0 * U(rng);
    const double jerk_step = A * (0.01 + 1.5 * U(rng));
    const double v_max = 0.5 + 3.0 * U(rng);
    const double v = (2.0 * U(rng) - 1.0) * v_max;
    const double a_hi = (2.0 * U(rng) - 1.0) * A;
    const double a_lo = a_hi - 2.0 * jerk_step * U(rng);
    const double room = trial % 4 == 0 ? std::numeric_limits<double>::infinity() : 0.2 * U(rng) * U(rng);
    if (!jerkStopSurelyClear(v, a_hi, v_max, room, A, jerk_step, dt)) {
      ++not_clear;
      continue;
    }
    ++clear;
    for (int k = 0; k <= 16; ++k) {
      const double a = a_lo + (a_hi - a_lo) * k / 16.0;
      const double v_next = v + a * dt;
      const StopExcursion e = jerkLimitedStop(v_next, a, A, jerk_step, dt);
      ASSERT_LE(e.peak_velocity, v_max) << "trial " << trial << " a' " << a;
      ASSERT_LE(e.peak_distance + v_next * dt, room) << "trial " << trial << " a' " << a;
    }
  }
  EXPECT_GT(clear, 2000);
  EXPECT_GT(not_clear, 2000);
  // What it cannot bound it never calls clear: no deceleration or jerk limit, NaN.
  const double inf = std::numeric_limits<double>::infinity(), nan = std::nan("");
  EXPECT_FALSE(jerkStopSurelyClear(0.0, 0.0, 1.0, 1.0, inf, 1.0, 0.001));
  EXPECT_FALSE(jerkStopSurelyClear(0.0, 0.0, 1.0, 1.0, 10.0, inf, 0.001));
  EXPECT_FALSE(jerkStopSurelyClear(nan, 0.0, 1.0, 1.0, 10.0, 5.0, 0.001));
  EXPECT_FALSE(jerkStopSurelyClear(0.0, 0.0, 1.0, nan, 10.0, 5.0, 0.001));
  EXPECT_FALSE(jerkStopSurelyClear(0.0, 0.0, 1.0, -1e-6, 10.0, 5.0, 0.001));  // past the limit
  EXPECT_TRUE(jerkStopSurelyClear(0.0, 0.0, 1.0, 1.0, 10.0, 5.0, 0.001));
}

TEST(JointBounds, WithJerkLimitsLongRandomRunsKeepEveryLimitAndTheBoxNeverEmpties) {
  // Random commands in each box, integrated, driven at the box's sides and so into the limits:
  // position, velocity, acceleration and jerk hold at every step and every state stays inside.
  for (const double jerk : {200.0, 2000.0, 50000.0}) {
    const RobotModel model = irk7WithJerkLimits(jerk);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    const int m = model.numJoints();
    JointBoundOptions o;
    JointBounds bounds(m);
    for (const double dt : {0.001, 0.004}) {
      for (int run = 0; run < 8; ++run) {
        Eigen::VectorXd q = model.neutralConfiguration(), qdot_prev = Eigen::VectorXd::Zero(m), qdot(m);
        Eigen::VectorXd qddot_prev = Eigen::VectorXd::Zero(m);
        for (int k = 0; k < 4000; ++k) {
          computeJointBounds(model, o, dt, q, qdot_prev, qddot_prev, bounds);
          ASSERT_TRUE(bounds.allInside()) << "jerk " << jerk << " run " << run << " step " << k;
          for (int i = 0; i < m; ++i) {
            ASSERT_LE(bounds.lower[i], bounds.upper[i]);
            const double s = U(rng) < 0.45 ? 1.0 : U(rng) < 0.8 ? 0.0 : U(rng);
            qdot[i] = bounds.lower[i] + ((run + i + k / 700) % 2 ? s : 1.0 - s) * (bounds.upper[i] - bounds.lower[i]);
          }
          expectStepKeepsEveryLimit(model, o, dt, q, qdot_prev, qdot);
          for (int i = 0; i < m; ++i) {
            const double a = (qdot[i] - qdot_prev[i]) / dt;
            ASSERT_LE(std::abs(a - qddot_prev[i]), jerk * dt * (1.0 + 1e-9) + 1e-9)
                << "jerk " << jerk << " joint " << i << " step " << k;
            qddot_prev[i] = a;
          }
          q += dt * qdot;
          qdot_prev = qdot;
        }
      }
    }
  }
}

TEST(JointBounds, AJerkLimitedJointAtFullSpeedTowardALimitStillStops) {
  // At the velocity limit, full acceleration toward the upper limit, just far enough away: the
  // box turns the acceleration around in time, and the stop ends before the limit.
  const double jerk = 500.0;
  const RobotModel model = irk7WithJerkLimits(jerk);
  const int m = model.numJoints();
  JointBoundOptions o;
  JointBounds bounds(m);
  const double dt = 0.001;
  const JointLimits& l = model.joints()[0].limits;
  Eigen::VectorXd q = model.neutralConfiguration(), qdot_prev = Eigen::VectorXd::Zero(m), qddot_prev = qdot_prev;
  // Find the nearest start that the box accepts: full speed, zero acceleration.
  qdot_prev[0] = 0.9 * l.velocity;
  const StopExcursion e = jerkLimitedStop(qdot_prev[0], 0.0, l.acceleration, jerk * dt, dt);
  q[0] = l.upper - e.peak_distance - 1.5 * qdot_prev[0] * dt;
  double peak = q[0];
  for (int k = 0; k < 5000; ++k) {
    computeJointBounds(model, o, dt, q, qdot_prev, qddot_prev, bounds);
    ASSERT_TRUE(bounds.allInside()) << "step " << k;
    const double qd = bounds.upper[0];  // always the most toward the limit the box allows
    qddot_prev[0] = (qd - qdot_prev[0]) / dt;
    qdot_prev[0] = qd;
    q[0] += qd * dt;
    peak = std::max(peak, q[0]);
    ASSERT_LE(q[0], l.upper + 1e-9) << "step " << k;
  }
  EXPECT_GT(peak, l.upper - 0.05);  // it did go close
  EXPECT_LE(std::abs(qddot_prev[0]), l.acceleration + 1e-9);
}

TEST(JointBounds, TheDefaultJerkShareLimitsTheChangeOfAccelerationOfJointsWithoutAJerkLimitOnly) {
  // irk7 without jerk limits, and irk7 with a jerk limit on every joint; a random run near the
  // limits, each step at a random corner of the box: with share ½, an acceleration changes by at
  // most ½ γ q̈_max a step where the joint has no jerk limit, by its own q⃛_max Δt where it has one;
  // share 0 is the box without a jerk limit.
  const double dt = 0.001, own_jerk = 100.0;
  for (const RobotModel& model : {test::loadIrk7(), irk7WithJerkLimits(own_jerk)}) {
    const int m = model.numJoints();
    JointBoundOptions o;
    o.acceleration_factor = 0.8;
    JointBounds bounds(m), without(m);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    Eigen::VectorXd q(m), qdot_prev(m), qddot_prev = Eigen::VectorXd::Zero(m), qdot(m);
    randomViableState(model, o, rng, q, qdot_prev);
    qdot_prev *= 0.5;
    double largest_change = 0.0;
    for (int k = 0; k < 4000; ++k) {
      computeJointBounds(model, o, dt, q, qdot_prev, qddot_prev, bounds, 0.5);
      computeJointBounds(model, o, dt, q, qdot_prev, qddot_prev, without);  // share 0
      ASSERT_TRUE(bounds.allInside()) << "step " << k;
      for (int i = 0; i < m; ++i) {
        // A joint's own jerk limit: the default changes nothing.
        if (std::isfinite(model.joints()[i].limits.jerk)) {
          ASSERT_EQ(bounds.lower[i], without.lower[i]);
          ASSERT_EQ(bounds.upper[i], without.upper[i]);
        }
        const JointLimits& l = model.joints()[i].limits;
        const double jerk = std::isfinite(l.jerk) ? l.jerk : 0.5 * o.acceleration_factor * l.acceleration / dt;
        EXPECT_DOUBLE_EQ(effectiveJerk(l, o, dt, 0.5), jerk);
        EXPECT_EQ(effectiveJerk(l, o, dt, 0.0), l.jerk);
        qdot[i] = bounds.lower[i] + (U(rng) < 0.5 ? 0.0 : 1.0) * (bounds.upper[i] - bounds.lower[i]);
        const double a = (qdot[i] - qdot_prev[i]) / dt;
        ASSERT_LE(std::abs(a - qddot_prev[i]), jerk * dt * (1.0 + 1e-9)) << "step " << k << " joint " << i;
        ASSERT_LE(std::abs(a), o.acceleration_factor * l.acceleration * (1.0 + 1e-9)) << "step " << k;
        largest_change = std::max(largest_change, std::abs(a - qddot_prev[i]) / (jerk * dt));
      }
      qddot_prev = (qdot - qdot_prev) / dt;
      q += dt * qdot;
      qdot_prev = qdot;
    }
    EXPECT_GT(largest_change, 0.99);  // the corners reach the jerk bound
  }
  // Without an acceleration limit there is nothing to take a share of.
  JointLimits free_joint;
  free_joint.acceleration = std::numeric_limits<double>::infinity();
  EXPECT_EQ(effectiveJerk(free_joint, JointBoundOptions{}, dt, 0.5), std::numeric_limits<double>::infinity());
}

TEST(JointBounds, TheDefaultJerkShareSwitchingOnAtTheVelocityLimitDoesNotPassIt) {
  // Found by fuzz.controller: joint 7 reached its velocity limit at full acceleration in a step
  // without a jerk limit (q̇_prev was not the controller's last command); the next step, with the
  // default share, could lower the acceleration by only half its limit and commanded 2.36019 rad/s
  // against a limit of 2.356194. The velocity limit wins over the jerk limit.
  const RobotModel model = test::loadIrk7();
  const int m = model.numJoints();
  const double dt = 0.001;
  JointBoundOptions o;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(m), qdot_prev = Eigen::VectorXd::Zero(m);
  Eigen::VectorXd qddot_prev = Eigen::VectorXd::Zero(m);
  const JointLimits& l = model.joints()[6].limits;
  qdot_prev[6] = l.velocity;
  qddot_prev[6] = l.acceleration;
  JointBounds bounds(m);
  computeJointBounds(model, o, dt, q, qdot_prev, qddot_prev, bounds, 0.5);
  EXPECT_LE(bounds.upper[6], l.velocity);
  EXPECT_LE(bounds.lower[6], bounds.upper[6]);
  EXPECT_EQ(bounds.state[6], JointLimitState::kTooFast);
  expectStepKeepsEveryLimit(model, o, dt, q, qdot_prev, bounds.lower);
  expectStepKeepsEveryLimit(model, o, dt, q, qdot_prev, bounds.upper);
}

TEST(JointBounds, WithAJerkLimitEveryViableStateKeepsTheLimitsWhateverTheLastAcceleration) {
  // States inside the limits (able to stop) with any previous acceleration, also ones no jerk box
  // produced: both corners of the box keep the position, velocity and acceleration limits, with the
  // default share and with the joints' own jerk limits.
  const double dt = 0.001;
  for (const RobotModel& model : {test::loadIrk7(), irk7WithJerkLimits(100.0)}) {
    const int m = model.numJoints();
    JointBoundOptions o;
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> U(-1.0, 1.0);
    JointBounds bounds(m);
    Eigen::VectorXd q(m), qdot_prev(m), qddot_prev(m);
    for (int trial = 0; trial < 3000; ++trial) {
      randomViableState(model, o, rng, q, qdot_prev);
      for (int i = 0; i < m; ++i) qddot_prev[i] = 1.5 * U(rng) * model.joints()[i].limits.acceleration;
      computeJointBounds(model, o, dt, q, qdot_prev, qddot_prev, bounds, 0.5);
      ASSERT_TRUE((bounds.lower.array() <= bounds.upper.array()).all()) << "trial " << trial;
      expectStepKeepsEveryLimit(model, o, dt, q, qdot_prev, bounds.lower);
      expectStepKeepsEveryLimit(model, o, dt, q, qdot_prev, bounds.upper);
      if (HasFatalFailure()) return;
    }
  }
}

TEST(JointBounds, AStartOutsideTheLimitsGetsAStatusAndAMotionBack) {
  const RobotModel model = test::loadIrk7();
  const int m = model.numJoints();
  JointBoundOptions o;
  JointBounds bounds(m);
  const double dt = 0.001;
  Eigen::VectorXd q = model.neutralConfiguration(), qdot = Eigen::VectorXd::Zero(m);
  q[1] = model.joints()[1].limits.upper + 0.2;  // 0.2 rad beyond
  q[3] = model.joints()[3].limits.lower - 0.1;
  bool back_inside = false;
  for (int k = 0; k < 5000 && !back_inside; ++k) {
    computeJointBounds(model, o, dt, q, qdot, bounds);
    for (int i = 0; i < m; ++i) ASSERT_LE(bounds.lower[i], bounds.upper[i]);
    if (k == 0) {
      EXPECT_EQ(bounds.state[1], JointLimitState::kOutsidePosition);
      EXPECT_EQ(bounds.state[3], JointLimitState::kOutsidePosition);
      EXPECT_EQ(bounds.state[0], JointLimitState::kInside);
      EXPECT_FALSE(bounds.allInside());
    }
    // The command in the middle of the box; velocity and acceleration limits still hold.
    Eigen::VectorXd next = 0.5 * (bounds.lower + bounds.upper);
    for (int i = 0; i < m; ++i) {
      const JointLimits& l = model.joints()[i].limits;
      ASSERT_LE(std::abs(next[i]), l.velocity + 1e-9);
      ASSERT_LE(std::abs(next[i] - qdot[i]), dt * l.acceleration + 1e-9);
    }
    q += dt * next;
    qdot = next;
    back_inside = model.jointsOutsideLimits(q).empty();
  }
  EXPECT_TRUE(back_inside);
}

TEST(JointBounds, TooFastMeansDecelerateAtTheAccelerationLimit) {
  const RobotModel model = test::loadIrk7();
  const int m = model.numJoints();
  JointBoundOptions o;
  JointBounds bounds(m);
  const double dt = 0.001;
  Eigen::VectorXd q = model.neutralConfiguration(), qdot = Eigen::VectorXd::Zero(m);
  qdot[0] = 3.0 * model.joints()[0].limits.velocity;
  // Joint 2 rushing toward its limit from just inside it.
  q[2] = model.joints()[2].limits.upper - 0.001;
  qdot[2] = model.joints()[2].limits.velocity;
  computeJointBounds(model, o, dt, q, qdot, bounds);
  EXPECT_EQ(bounds.state[0], JointLimitState::kTooFast);
  EXPECT_DOUBLE_EQ(bounds.upper[0], qdot[0] - dt * model.joints()[0].limits.acceleration);
  EXPECT_EQ(bounds.state[2], JointLimitState::kTooFast);
  EXPECT_DOUBLE_EQ(bounds.upper[2], qdot[2] - dt * model.joints()[2].limits.acceleration);
}

TEST(JointBounds, PaperFormWithoutBrakingAndContinuousJoints) {
  const std::string urdf = R"(<robot name="two"><link name="a"/>
    <joint name="r" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
      <limit lower="-1" upper="1" velocity="2" effort="1"/></joint><link name="b"/>
    <joint name="c" type="continuous"><parent link="b"/><child link="c"/><axis xyz="0 0 1"/>
      <limit velocity="3" effort="1"/></joint><link name="c"/></robot>)";
  ModelOptions mo;
  mo.acceleration_limits = {{"r", 100.0}, {"c", 100.0}};
  const RobotModel model = RobotModel::fromUrdfString(urdf, mo);
  JointBoundOptions o;
  o.braking = false;
  o.position_factor_upper = 0.9;
  JointBounds bounds(2);
  const double dt = 0.01;
  Eigen::Vector2d q(0.895, 1000.0), qdot(0.0, 0.0);
  computeJointBounds(model, o, dt, q, qdot, bounds);
  // eq. 9: (h q_u − q)/Δt = (0.9 − 0.895)/0.01 = 0.5, tighter than β q̇_u = 2 and Δt γ q̈ = 1.
  EXPECT_NEAR(bounds.upper[0], 0.5, 1e-12);
  EXPECT_EQ(bounds.upper_source[0], BoundSource::kPosition);
  EXPECT_NEAR(bounds.lower[0], -1.0, 1e-12);  // acceleration: 0 − 0.01·100
  EXPECT_EQ(bounds.lower_source[0], BoundSource::kAcceleration);
  // The continuous joint has no position term, whatever its q.
  EXPECT_NEAR(bounds.upper[1], 1.0, 1e-12);
  EXPECT_EQ(bounds.upper_source[1], BoundSource::kAcceleration);
  EXPECT_TRUE(bounds.allInside());
  // The braking bound is tighter than eq. 9 near a limit.
  o.braking = true;
  computeJointBounds(model, o, dt, q, qdot, bounds);
  EXPECT_LT(bounds.upper[0], 0.5);
  EXPECT_NEAR(bounds.upper[0], brakingSpeed(0.005, 100.0, dt), 1e-12);
}

TEST(JointBounds, BrakingSpeedLetsTheJointStopInTime) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (int trial = 0; trial < 2000; ++trial) {
    const double D = U(rng), a = 0.5 + 20 * U(rng), dt = 0.0005 + 0.02 * U(rng);
    const double v = brakingSpeed(D, a, dt);
    // Move at v, then brake by a·dt per step: the distance covered never exceeds D.
    double travelled = v * dt, speed = v;
    while (speed > 0) {
      speed = std::max(0.0, speed - a * dt);
      travelled += speed * dt;
    }
    ASSERT_LE(travelled, D + 1e-12) << "D " << D << " a " << a << " dt " << dt;
    // And it is tight: 1 % faster no longer stops in time for the continuous bound.
    EXPECT_GT(v * dt + v * v / (2 * a), 0.99 * D);
  }
}

TEST(JointBounds, OptionsAndSizesAreChecked) {
  JointBoundOptions o;
  o.velocity_factor = 0.0;
  EXPECT_THROW(o.validate(), InputError);
  o = {};
  o.position_factor_upper = 1.5;
  EXPECT_THROW(o.validate(), InputError);
  o = {};
  o.recovery_time = -1;
  EXPECT_THROW(o.validate(), InputError);
  const RobotModel model = test::loadIrk7();
  JointBounds bounds(7);
  EXPECT_THROW(computeJointBounds(model, {}, 0.0, Eigen::VectorXd::Zero(7), Eigen::VectorXd::Zero(7), bounds),
               InputError);
  EXPECT_THROW(computeJointBounds(model, {}, 0.01, Eigen::VectorXd::Zero(6), Eigen::VectorXd::Zero(7), bounds),
               InputError);
}

}  // namespace
}  // namespace irk
