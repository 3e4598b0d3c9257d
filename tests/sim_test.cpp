// The closed-loop simulation and its metrics, checked against the log it writes.

#include "irk/sim.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "irk/baselines.hpp"
#include "irk/errors.hpp"
#include "irk/rotation.hpp"
#include "irk/scenario/joint_limits_file.hpp"
#include "robots.hpp"
#include "support/planar_scene.hpp"

namespace irk {
namespace {

TEST(Simulation, PoseWaypointsAreTrackedWithinTheLimitsAndTheMetricsMatchTheLog) {
  const RobotModel model = test::loadIrk7();
  const Eigen::VectorXd q0 = test::irk7SampleQ();
  KinematicsData data(model);
  forwardKinematics(model, data, q0);
  const Eigen::Isometry3d A = linkPose(data, model.tipLink());
  Eigen::Isometry3d B = A, C = A;
  B.translation() += Eigen::Vector3d(0.1, 0.15, -0.1);
  B.linear() = expSO3(Eigen::Vector3d(0.0, 0.3, 0.4)) * A.linear();
  C.translation() += Eigen::Vector3d(-0.1, 0.2, 0.05);
  C.linear() = expSO3(Eigen::Vector3d(0.3, 0.0, -0.2)) * A.linear();
  const WaypointTrajectory path({0.0, 2.0, 4.0}, {A, B, C});
  ControllerOptions o;
  o.dt = 0.002;
  Controller controller(model, o);
  test::MovingSphere sphere;
  sphere.center0 = A.translation() + Eigen::Vector3d(0.0, 0.0, 0.5);
  SimulationOptions sim;
  sim.dt = o.dt;
  sim.settle_time = 0.2;
  sim.safety_distance = o.vpcm.safety_distance;
  const SimulationResult r = simulate(model, controller, path, test::sphereWitnesses({sphere}), q0, sim);
  const Metrics& m = r.metrics;
  ASSERT_EQ(m.steps, 2000);
  ASSERT_EQ(r.log.size(), 2000u);
  EXPECT_EQ(r.method, "irk");
  EXPECT_LT(m.position_error_max, 1e-3);
  EXPECT_LT(m.orientation_error_max, 1e-3);
  EXPECT_LE(m.max_position_violation, 1e-9);
  EXPECT_LE(m.max_velocity_ratio, 1.0 + 1e-9);
  EXPECT_LE(m.max_acceleration_ratio, 1.0 + 1e-6);
  EXPECT_EQ(m.steps_per_rung[0] + m.steps_per_rung[1] + m.steps_per_rung[2] + m.steps_per_rung[3], 2000);
  // Metrics from the log.
  double pos_max = 0, clearance = 1e9, vel = 0;
  for (const LogRow& row : r.log) {
    pos_max = std::max(pos_max, row.position_error);
    clearance = std::min(clearance, row.min_distance);
    for (int i = 0; i < 7; ++i) vel = std::max(vel, std::abs(row.qdot[i]) / model.joints()[i].limits.velocity);
    EXPECT_NEAR((row.p_desired - path.sample(row.t).pose.translation()).norm(), 0.0, 1e-12);
    EXPECT_NEAR((row.p_desired - row.p_actual).norm(), row.position_error, 1e-12);
  }
  EXPECT_DOUBLE_EQ(pos_max, m.position_error_max);
  EXPECT_DOUBLE_EQ(clearance, m.min_clearance);
  EXPECT_DOUBLE_EQ(vel, m.max_velocity_ratio);
  EXPECT_LE(m.solve_time_p50_us, m.solve_time_p99_us);
  EXPECT_LE(m.solve_time_p99_us, m.solve_time_max_us);
  // The final pose is the last waypoint.
  forwardKinematics(model, data, r.final_q);
  EXPECT_LT((linkPose(data, model.tipLink()).translation() - C.translation()).norm(), 1e-3);
}

TEST(Simulation, EveryMethodRunsTheSameScenarioWithoutNaN) {
  const RobotModel model = test::loadIrk7();
  const Eigen::VectorXd q0 = test::irk7SampleQ();
  KinematicsData data(model);
  forwardKinematics(model, data, q0);
  const Eigen::Isometry3d A = linkPose(data, model.tipLink());
  const CircleTrajectory circle(A.translation() - Eigen::Vector3d(0.1, 0, 0), 0.1, 4.0,
                                Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX(), 0.0, true,
                                A.linear(), 4.0);
  ControllerOptions o;
  o.dt = 0.002;
  BaselineOptions b;
  SimulationOptions sim;
  sim.dt = o.dt;
  sim.settle_time = 0.5;
  for (const char* name : {"irk", "irk_plain", "pinv", "dls", "adaptive_dls", "gpm_obstacle",
                           "gpm_manipulability", "weighted_sum"}) {
    auto controller = makeController(model, name, o, b);
    const SimulationResult r = simulate(model, *controller, circle, nullptr, q0, sim);
    EXPECT_EQ(r.method, name);
    EXPECT_TRUE(r.final_q.allFinite()) << name;
    EXPECT_LE(r.metrics.max_velocity_ratio, 1.0 + 1e-9) << name;
    EXPECT_EQ(r.metrics.steps_per_rung[static_cast<int>(Rung::kBrake)], 0) << name;
    // The method tracks; the baselines only have to run (their clipping costs them accuracy).
    if (std::string(name) == "irk") EXPECT_LT(r.metrics.position_error_max_after_settle, 1e-3);
  }
}

TEST(Simulation, BadOptionsAreErrors) {
  const RobotModel model = test::loadIrk7();
  Controller controller(model, {});
  const WaypointTrajectory path({0.0, 1.0}, {Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity()});
  SimulationOptions sim;
  sim.dt = -1;
  EXPECT_THROW(simulate(model, controller, path, nullptr, Eigen::VectorXd::Zero(7), sim), InputError);
  sim.dt = 0.001;
  EXPECT_THROW(simulate(model, controller, path, nullptr, Eigen::VectorXd::Zero(3), sim), InputError);
}

// The fixed-memory histogram of step times against the sorted times themselves: its percentiles
// are good to its bin width, its maximum exact, its counts above a time exact away from a bin edge.
TEST(TimeHistogram, PercentilesAndCountsAgreeWithTheSortedTimes) {
  TimeHistogram h;
  std::vector<double> times;
  for (int i = 0; i < 20000; ++i) {
    const double t = 3.0 + 4.0 * std::abs(std::sin(0.37 * i)) + (i % 997 == 0 ? 400.0 + i * 0.01 : 0.0);
    h.add(t);
    times.push_back(t);
  }
  std::sort(times.begin(), times.end());
  for (const double p : {0.5, 0.9, 0.99}) {
    const double exact = times[static_cast<std::size_t>(p * (times.size() - 1))];
    EXPECT_NEAR(h.percentile(p), exact, 0.006 * exact) << p;
  }
  EXPECT_DOUBLE_EQ(h.percentile(1.0), times.back());
  const auto above = [&](double us) { return static_cast<std::int64_t>(times.end() - std::upper_bound(times.begin(), times.end(), us)); };
  EXPECT_EQ(h.countAbove(100.0), above(100.0));
  EXPECT_EQ(h.countAbove(100.0), 21);
  EXPECT_EQ(h.countAbove(1e7), 0);
  EXPECT_EQ(h.countAbove(0.0), h.count());
}

}  // namespace
}  // namespace irk
