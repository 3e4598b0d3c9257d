#pragma once
// The smoothness measures of a run recomputed from its per-step commands alone (the q̇ a log or
// CSV holds), to hold the simulator's own counters (MetricsAccumulator) against.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "irk/model.hpp"

namespace irk::test {

struct LogSmoothness {
  std::int64_t reversals = 0, reversals_unforced = 0;
  double first_reversal_time = -1.0;
  double max_jerk_ratio = 0.0, jerk_max_after_settle = 0.0;
};

/// From the commands q̇_k of steps k = 0, 1, ... (t = k dt, the run starting at rest) and each
/// step's binding bits: q̈_k = (q̇_k − q̇_{k−1}) / dt; a reversal at k ≥ 1 when some joint with an
/// acceleration limit has q̈_k and q̈_{k−1} of opposite signs, both beyond half its limit (unforced
/// when neither a position bound nor a safety row bound the step); the jerk at k ≥ 2 is
/// |q̇_k − 2 q̇_{k−1} + q̇_{k−2}| / dt².
LogSmoothness smoothnessOf(const std::vector<Eigen::VectorXd>& qdot, const std::vector<unsigned>& binding,
                           const RobotModel& model, double dt, double settle_time);

}  // namespace irk::test
