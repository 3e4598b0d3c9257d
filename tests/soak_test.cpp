// The soak's pass rule, alone: when a cycle inside the safety distance counts as reported by its
// step, and what makes a report pass.

#include "soak.hpp"

#include <gtest/gtest.h>

#include <limits>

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

}  // namespace
}  // namespace irk::apps
