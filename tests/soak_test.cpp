// The soak's pass rule, alone: when a cycle inside the safety distance counts as reported by its
// step, and what makes a report pass; and its smoothness counters against the finite differences
// of the commands it feeds them.

#include "soak.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "irk/sim.hpp"
#include "irk/scenario/joint_limits_file.hpp"
#include "support/test_support.hpp"
#include "support/log_smoothness.hpp"

namespace irk::apps {
namespace {

StepResult stepAt(double min_distance, Rung rung, unsigned binding = 0) {
  StepResult r;
  r.min_distance = min_distance;
  r.rung = rung;
  r.binding = binding;
  return r;
}

TEST(SoakRule, ACycleInsideTheSafetyDistanceIsReportedOnlyWhenTheStepSaysSo) {
  const double d = 0.03, shrinking = 0.031;  // 1 mm closer than the cycle before
  // Approaching on the hard rung with no obstacle row binding: not said.
  EXPECT_FALSE(clearanceDropIsReported(stepAt(d, Rung::kHard), Rung::kHard, d, shrinking));
  // An obstacle row binds, or the rows were softened (now or the cycle before), or it brakes: said.
  EXPECT_TRUE(clearanceDropIsReported(stepAt(d, Rung::kHard, kBindObstacle), Rung::kHard, d, shrinking));
  EXPECT_TRUE(clearanceDropIsReported(stepAt(d, Rung::kObstaclesSoftened), Rung::kHard, d, shrinking));
  EXPECT_TRUE(clearanceDropIsReported(stepAt(d, Rung::kHard), Rung::kObstaclesSoftened, d, shrinking));
  EXPECT_TRUE(clearanceDropIsReported(stepAt(d, Rung::kBrake), Rung::kHard, d, shrinking));
  // Holding the clearance (shrinking by less than 10 um in a cycle) counts as said.
  EXPECT_TRUE(clearanceDropIsReported(stepAt(d, Rung::kHard), Rung::kHard, d, d + 5e-6));
  EXPECT_FALSE(clearanceDropIsReported(stepAt(d, Rung::kHard), Rung::kHard, d, d + 2e-5));
  // A step whose result does not carry that clearance never says so.
  EXPECT_FALSE(clearanceDropIsReported(stepAt(d + 0.01, Rung::kBrake), Rung::kBrake, d, shrinking));
  EXPECT_FALSE(clearanceDropIsReported(stepAt(std::numeric_limits<double>::infinity(), Rung::kBrake), Rung::kBrake, d, d));
}

TEST(SoakRule, AReportPassesWithoutNaNLimitExcessOrUnreportedCycles) {
  SoakReport r;
  r.steps_inside_safety = 10, r.steps_inside_safety_reported = 10;
  EXPECT_TRUE(r.passed());
  EXPECT_TRUE(r.toJson()["passed"].get<bool>());
  for (auto breaks : std::vector<void (*)(SoakReport&)>{
           [](SoakReport& x) { x.nan_commands = 1; },
           [](SoakReport& x) { x.max_position_excess = 2e-9; },
           [](SoakReport& x) { x.max_velocity_excess = 2e-9; },
           [](SoakReport& x) { x.max_acceleration_excess = 2e-9; },
           [](SoakReport& x) { x.steps_inside_safety_unreported = 1; },
       }) {
    SoakReport bad = r;
    breaks(bad);
    EXPECT_FALSE(bad.passed());
    EXPECT_FALSE(bad.toJson()["passed"].get<bool>());
  }
  // Excesses of rounding pass (the limits hold to 1e-9 after integration).
  r.max_acceleration_excess = 1.2e-14;
  EXPECT_TRUE(r.passed());
  EXPECT_EQ(r.toJson()["steps_per_rung"]["obstacles_softened"].get<long>(), 0);
}

TEST(SoakCounters, JerkAndReversalsAreTheFiniteDifferencesOfTheCommands) {
  // The soak's report takes its jerk maximum and reversal counts from the MetricsAccumulator it
  // feeds each cycle (command, the two before it, from rest; settle time 0). Commands that reverse
  // on some joints every few steps, some bound by a safety row, against the same measures
  // recomputed from the commands alone.
  ModelOptions options;
  options.tip_link = "irk7_tool0";
  readJointLimitsFile(test::projectDir() + "/robots/irk7/joint_limits.yaml", options);
  for (int i = 1; i <= 7; ++i) options.jerk_limits["irk7_joint" + std::to_string(i)] = 400.0 * i;
  const RobotModel model = RobotModel::fromUrdfFile(test::projectDir() + "/robots/irk7/irk7.urdf", options);
  const double dt = 0.001;
  MetricsAccumulator metrics(model, dt, 0.03, 0.0);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int m = model.numJoints();
  Eigen::VectorXd qdot_prev = Eigen::VectorXd::Zero(m), qdot_prev2 = qdot_prev;
  std::vector<Eigen::VectorXd> commands;
  std::vector<unsigned> bindings;
  for (int k = 0; k < 3000; ++k) {
    StepResult r;
    r.qdot = qdot_prev;
    for (int i = 0; i < m; ++i) {
      const double limit = model.joints()[i].limits.acceleration;
      // q̈ flips sign every 3 + i steps, at 45 % to 95 % of the limit: some flips reverse beyond
      // half the limit on both sides, some do not.
      const double sign = ((k / (3 + i)) % 2) ? 1.0 : -1.0;
      r.qdot[i] += dt * limit * sign * (0.7 + 0.25 * u(rng));
    }
    r.binding = k % 5 == 0 ? kBindObstacle : (k % 11 == 0 ? kBindVelocity : 0u);
    metrics.addCommand(r, qdot_prev, qdot_prev2, {});
    commands.push_back(r.qdot);
    bindings.push_back(r.binding);
    qdot_prev2 = qdot_prev;
    qdot_prev = r.qdot;
  }
  const Metrics counted = metrics.finish();
  const test::LogSmoothness log = test::smoothnessOf(commands, bindings, model, dt, 0.0);
  ASSERT_GT(log.reversals, 10);
  ASSERT_GT(log.reversals, log.reversals_unforced);
  EXPECT_EQ(counted.acceleration_reversals, log.reversals);
  EXPECT_EQ(counted.acceleration_reversals_unforced, log.reversals_unforced);
  EXPECT_NEAR(counted.first_reversal_time, log.first_reversal_time, 1e-12);
  EXPECT_NEAR(counted.jerk_max_after_settle, log.jerk_max_after_settle, 1e-9 * log.jerk_max_after_settle);
  EXPECT_NEAR(counted.max_jerk_ratio, log.max_jerk_ratio, 1e-9 * log.max_jerk_ratio);
  EXPECT_GT(log.max_jerk_ratio, 0.0);
}

}  // namespace
}  // namespace irk::apps
