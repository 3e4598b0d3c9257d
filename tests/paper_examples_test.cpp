// The paper's two planar examples (Section 5), with closed-form witnesses.

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <memory>

#include "irk/baselines.hpp"
#include "irk/sim.hpp"
#include "irk/scenario/joint_limits_file.hpp"
#include "support/planar_scene.hpp"
#include "support/test_support.hpp"

namespace irk {
namespace {

RobotModel loadPlanar(const std::string& name) {
  ModelOptions options;
  options.tip_link = "tip";
  const std::string dir = test::projectDir() + "/robots/" + name + "/";
  readJointLimitsFile(dir + "joint_limits.yaml", options);
  return RobotModel::fromUrdfFile(dir + name + ".urdf", options);
}

ControllerOptions planarOptions(double d_s, double sigma1, double sigma_s) {
  ControllerOptions o;
  o.dt = 0.001;
  o.task.axes = TaskAxes::planarPosition();
  o.task.position_gain = 5.0;
  o.vpcm.safety_distance = d_s;
  o.vpcm.sigma1 = sigma1;
  o.vpcm.sigma2 = 2 * sigma1;
  o.otmm.sigma_s = sigma_s;
  return o;
}

void print(const SimulationResult& r) {
  const Metrics& m = r.metrics;
  std::cout << r.method << ": clearance " << m.min_clearance << " pos err rms " << m.position_error_rms
            << " max " << m.position_error_max << " after settle " << m.position_error_max_after_settle
            << " vel ratio " << m.max_velocity_ratio << " acc ratio " << m.max_acceleration_ratio
            << " pos viol " << m.max_position_violation << " rungs " << m.steps_per_rung[0] << "/"
            << m.steps_per_rung[1] << "/" << m.steps_per_rung[2] << "/" << m.steps_per_rung[3]
            << " sigma_min " << m.sigma_min << " p50 " << m.solve_time_p50_us << "us\n";
}

// Example 1: 4-link arm, circle r = 0.6 m about (1.8, 0) counter-clockwise in 12 s, a disc of
// radius 0.1 m moving from (3.1, −0.65) toward (0.7, −0.65) at 0.175 m/s.
TEST(PaperExample1, VpcmAndOtmmKeepTheSafetyDistanceWhilePlainQpCollides) {
  const RobotModel model = loadPlanar("planar4");
  const ControllerOptions options = planarOptions(0.2, 0.2, 0.05);
  Eigen::Vector4d q0(-1.2763, 1.1927, 0.7517, 0.4086);
  const CircleTrajectory circle({1.8, 0, 0}, 0.6, 12.0, Eigen::Vector3d::UnitZ(),
                                Eigen::Vector3d::UnitX(), 0.0, true, Eigen::Matrix3d::Identity(),
                                12.0);
  test::PlanarObstacle disc;
  disc.center0 = {3.1, -0.65};
  disc.velocity = {-0.175, 0.0};
  disc.radius = 0.1;
  const WitnessProvider witnesses = test::planarWitnesses({disc});
  SimulationOptions sim;
  sim.dt = options.dt;
  sim.settle_time = 2.0;
  sim.safety_distance = 0.2;

  Controller irk(model, options);
  const SimulationResult with = simulate(model, irk, circle, witnesses, q0, sim);
  auto plain = makeController(model, "irk_plain", options, BaselineOptions{});
  const SimulationResult without = simulate(model, *plain, circle, witnesses, q0, sim);
  print(with);
  print(without);
  EXPECT_GE(with.metrics.min_clearance, 0.2 - 1e-3);
  EXPECT_LE(with.metrics.max_position_violation, 1e-9);
  EXPECT_LE(with.metrics.max_velocity_ratio, 1.0 + 1e-9);
  EXPECT_LE(with.metrics.max_acceleration_ratio, 1.0 + 1e-6);
  EXPECT_LT(without.metrics.min_clearance, 0.0);
  EXPECT_EQ(with.metrics.steps_per_rung[static_cast<int>(Rung::kBrake)], 0);
  // Where the task gives way to safety, the rung says so: every step after the start transient
  // whose tracking error grows by more than 0.1 mm is not on the hard rung.
  int relaxed = 0;
  for (std::size_t k = 1; k < with.log.size(); ++k) {
    const LogRow& row = with.log[k];
    if (row.t < sim.settle_time) continue;
    if (row.rung != Rung::kHard) ++relaxed;
    if (row.position_error > with.log[k - 1].position_error + 1e-4) {
      EXPECT_NE(with.log[k - 1].rung, Rung::kHard) << "t = " << row.t;
    }
  }
  EXPECT_GT(relaxed, 100);

  // The paper's own task velocity, ẋ = (x_d(t+Δt) − x(t))/Δt, keeps the safety distance too.
  ControllerOptions paper = options;
  paperTaskGains(paper.task, paper.dt);
  Controller irk_paper(model, paper);
  SimulationOptions paper_sim = sim;
  paper_sim.form = TaskVelocityForm::kPaperFiniteDifference;
  const SimulationResult finite_difference = simulate(model, irk_paper, circle, witnesses, q0, paper_sim);
  print(finite_difference);
  EXPECT_GE(finite_difference.metrics.min_clearance, 0.2 - 1e-3);
  EXPECT_LE(finite_difference.metrics.max_position_violation, 1e-9);
  EXPECT_LE(finite_difference.metrics.max_velocity_ratio, 1.0 + 1e-9);
  EXPECT_LE(finite_difference.metrics.max_acceleration_ratio, 1.0 + 1e-6);
}

// Example 2: 6-link arm from the singular q = 0 (stretched along x), straight line from (6, 0) to
// (0, −3) in 12 s with minimum-jerk timing (bell-shaped velocity), a point obstacle and a triangle.
// The paper gives no obstacle positions: ours are a point at (1.5, 0.4) and a triangle centred near
// (3.0, 0.4), both in the region the unconstrained arm sweeps through.
class PaperExample2 : public ::testing::Test {
 protected:
  PaperExample2() : model(loadPlanar("planar6")), options(planarOptions(0.2, 0.2, 0.06)) {
    Eigen::Isometry3d A = Eigen::Isometry3d::Identity(), B = A;
    A.translation() << 6, 0, 0;
    B.translation() << 0, -3, 0;
    line = std::make_unique<WaypointTrajectory>(std::vector<double>{0.0, 12.0},
                                                std::vector<Eigen::Isometry3d>{A, B});
    test::PlanarObstacle point;
    point.center0 = {1.5, 0.4};
    test::PlanarObstacle triangle;
    triangle.kind = test::PlanarObstacle::kTriangle;
    triangle.vertices = {{2.75, 0.2}, {3.25, 0.2}, {3.0, 0.65}};
    witnesses = test::planarWitnesses({point, triangle});
    sim.dt = options.dt;
    sim.settle_time = 1.0;
    sim.safety_distance = 0.2;
  }
  RobotModel model;
  ControllerOptions options;
  std::unique_ptr<WaypointTrajectory> line;
  WitnessProvider witnesses;
  SimulationOptions sim;
};

TEST_F(PaperExample2, FromTheSingularStartTheLimitsAndSafetyHold) {
  const Eigen::VectorXd q0 = Eigen::VectorXd::Zero(6);
  Controller irk(model, options);  // κ = 3, the paper's cube root
  const SimulationResult r = simulate(model, irk, *line, witnesses, q0, sim);
  print(r);
  const Metrics& m = r.metrics;
  EXPECT_NEAR(m.sigma_min, 0.0, 1e-12);  // it does start at a singularity
  EXPECT_EQ(m.steps_per_rung[static_cast<int>(Rung::kBrake)], 0);
  EXPECT_EQ(m.invalid_input_steps, 0);
  EXPECT_LE(m.max_velocity_ratio, 1.0 + 1e-9);
  EXPECT_LE(m.max_acceleration_ratio, 1.0 + 1e-6);
  EXPECT_LE(m.max_position_violation, 1e-9);
  EXPECT_GE(m.min_clearance, 0.2 - 1e-3);
  // Tracking error after the first second: below 1 mm (measured: 0.2 mm).
  EXPECT_LT(m.position_error_max_after_settle, 1e-3);
  // Without VPCM the same arm runs through both obstacles.
  auto plain = makeController(model, "irk_plain", options, BaselineOptions{});
  EXPECT_LT(simulate(model, *plain, *line, witnesses, q0, sim).metrics.min_clearance, 0.05);
}

TEST_F(PaperExample2, WithKappaOneTheTaskStaysHardFromTheSingularStart) {
  // With p(σ) = (σ/σ_s)^(1/κ), the joint speed along a singular direction grows like σ^(1/κ − 1):
  // unbounded for the paper's κ = 3, so near σ = 0 the acceleration limits force the TaskRelaxed
  // rung for a moment (the test above). κ = 1 bounds it by |uᵀẋ|/σ_s: the hard rung throughout.
  options.otmm.kappa = 1.0;
  Controller irk(model, options);
  const SimulationResult r = simulate(model, irk, *line, witnesses, Eigen::VectorXd::Zero(6), sim);
  print(r);
  EXPECT_EQ(r.metrics.steps_per_rung[static_cast<int>(Rung::kHard)], r.metrics.steps);
  EXPECT_GE(r.metrics.min_clearance, 0.2 - 1e-3);
  EXPECT_LT(r.metrics.position_error_max, 1e-3);
  EXPECT_LE(r.metrics.max_acceleration_ratio, 1.0 + 1e-6);
}

}  // namespace
}  // namespace irk
