// The controller step: hard task, bounds, VPCM rows, the fallback ladder, bad input, no allocation.

#include "irk/controller.hpp"

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>
#include <random>

#include "irk/baselines.hpp"
#include "irk/errors.hpp"
#include "irk/sim.hpp"
#include "irk/scenario/joint_limits_file.hpp"
#include "robots.hpp"
#include "support/planar_scene.hpp"

namespace irk {
namespace {

using test::CompareMatrices;

// The reference: the current pose displaced, with a feedforward twist.
TaskReference referenceNear(const RobotModel& model, const Eigen::VectorXd& q,
                            const Eigen::Vector3d& dp, const Vector6d& twist) {
  KinematicsData data(model);
  forwardKinematics(model, data, q);
  TaskReference ref;
  ref.pose = linkPose(data, model.tipLink());
  ref.pose.translation() += dp;
  ref.twist = twist;
  return ref;
}

TEST(Controller, HardTaskIsMetExactlyWithTheMinimumNormVelocity) {
  const RobotModel model = test::loadIrk7();
  ControllerOptions o;
  Controller controller(model, o);
  const Eigen::VectorXd q = test::irk7SampleQ();
  Vector6d twist;
  twist << 0.05, -0.02, 0.03, 0.1, 0.0, -0.05;
  const TaskReference ref = referenceNear(model, q, {0.001, 0, 0}, twist);
  // ẋ = ẋ_d + K e; start from the velocity that already tracks it, so the acceleration bounds
  // (8 rad/s² · 1 ms) do not bind.
  Vector6d expected = twist;
  expected.head<3>() += o.task.position_gain * Eigen::Vector3d(0.001, 0, 0);
  KinematicsData data(model);
  forwardKinematics(model, data, q);
  Eigen::MatrixXd J(6, 7);
  frameJacobian(model, data, model.tipLink(), Eigen::Vector3d::Zero(), J);
  const Eigen::VectorXd pinv = J.jacobiSvd(Eigen::ComputeThinU | Eigen::ComputeThinV).solve(expected);
  const StepResult& r = controller.step(q, pinv, ref, {});
  ASSERT_EQ(r.status, StepStatus::kOk);
  ASSERT_EQ(r.rung, Rung::kHard);
  EXPECT_LT(r.task_residual, 1e-9);
  // No bound binds here: the solution is the pseudoinverse (the paper's minimum 2-norm).
  ASSERT_EQ(r.binding, 0u);
  EXPECT_TRUE(CompareMatrices(r.task_velocity, expected, 1e-9));
  EXPECT_TRUE(CompareMatrices(r.task_velocity_modified, expected, 1e-12));  // σ_min > σ_s
  EXPECT_TRUE(CompareMatrices(r.qdot, pinv, 1e-9));
  // From rest the same step is infeasible as a hard task (acceleration limits): the ladder says so.
  EXPECT_EQ(controller.step(q, Eigen::VectorXd::Zero(7), ref, {}).rung, Rung::kTaskRelaxed);
}

TEST(Controller, RandomTargetsTrackedWithinEveryJointLimitAfterIntegration) {
  const RobotModel model = test::loadIrk7();
  ControllerOptions o;
  o.dt = 0.002;
  Controller controller(model, o);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const int m = 7;
  Eigen::VectorXd q = test::irk7SampleQ(), qdot = Eigen::VectorXd::Zero(m);
  int converged = 0;
  for (int target = 0; target < 15; ++target) {
    // A reachable target: the pose at a random configuration inside the limits.
    Eigen::VectorXd q_goal(m);
    for (int i = 0; i < m; ++i) {
      const JointLimits& l = model.joints()[i].limits;
      q_goal[i] = 0.5 * (l.lower + l.upper) + 0.7 * 0.5 * (l.upper - l.lower) * U(rng);
    }
    const TaskReference ref = referenceNear(model, q_goal, Eigen::Vector3d::Zero(), Vector6d::Zero());
    for (int k = 0; k < 2500; ++k) {
      const StepResult& r = controller.step(q, qdot, ref, {});
      ASSERT_TRUE(r.qdot.allFinite());
      for (int i = 0; i < m; ++i) {
        const JointLimits& l = model.joints()[i].limits;
        ASSERT_LE(std::abs(r.qdot[i]), l.velocity + 1e-9);
        ASSERT_LE(std::abs(r.qdot[i] - qdot[i]), o.dt * l.acceleration + 1e-9);
        ASSERT_GE(q[i] + o.dt * r.qdot[i], l.lower - 1e-9);
        ASSERT_LE(q[i] + o.dt * r.qdot[i], l.upper + 1e-9);
      }
      qdot = r.qdot;
      q += o.dt * qdot;
      if (k == 2499) converged += r.position_error < 1e-3 && r.orientation_error < 1e-3;
    }
  }
  // A target can be cut off by a joint limit on the way; most are reached within 5 s.
  EXPECT_GE(converged, 12) << converged;
}

// Spheres near the arm of irk7, with closed-form witnesses (sphere vs link capsule).
TEST(Controller, ObstacleRowsHoldAtEveryStepAndKeepTheSafetyDistance) {
  const RobotModel model = test::loadIrk7();
  ControllerOptions o;
  o.dt = 0.002;
  o.vpcm.safety_distance = 0.05;
  o.vpcm.sigma1 = 0.1;
  o.vpcm.sigma2 = 0.2;
  Controller controller(model, o);
  const Eigen::VectorXd q0 = test::irk7SampleQ();
  KinematicsData data(model);
  forwardKinematics(model, data, q0);
  // The tip moves 0.3 m along +y; a sphere sweeps through the arm's elbow region.
  Eigen::Isometry3d A = linkPose(data, model.tipLink()), B = A;
  B.translation() += Eigen::Vector3d(0, 0.3, 0);
  const WaypointTrajectory line({0.0, 4.0}, {A, B});
  test::MovingSphere sphere;
  sphere.center0 = linkPose(data, model.requireLink("irk7_link4")).translation() + Eigen::Vector3d(0.5, 0.3, 0);
  sphere.velocity = Eigen::Vector3d(-0.25, -0.1, 0.0);
  sphere.radius = 0.08;
  const WitnessProvider provider = test::sphereWitnesses({sphere});
  Eigen::VectorXd q = q0, qdot = Eigen::VectorXd::Zero(7);
  std::vector<Witness> witnesses;
  double min_distance = 1e9;
  for (int k = 0; k < 2000; ++k) {
    const double t = k * o.dt;
    forwardKinematics(model, data, q);
    witnesses.clear();
    provider(t, model, data, witnesses);
    const StepResult& r = controller.step(q, qdot, line.sample(t), witnesses);
    ASSERT_NE(r.rung, Rung::kBrake);
    if (r.rung == Rung::kHard || r.rung == Rung::kTaskRelaxed) {
      // On the rungs that keep the obstacle rows hard, no pair inside d_S closes in.
      const VpcmOptions& vo = o.vpcm;
      for (const Witness& w : witnesses) {
        if (w.distance > vo.reach()) continue;
        Eigen::MatrixXd J(3, 7);
        pointJacobianWorld(model, data, w.link, w.p_link_W, J);
        // At d ≤ d_S the paper's law asks ḋ ≥ 0.
        if (w.distance <= vo.safety_distance) {
          EXPECT_GE(w.normal_W.dot(J * r.qdot - w.obstacle_velocity_W), -1e-9) << "t " << t;
        }
      }
    }
    for (const Witness& w : witnesses) min_distance = std::min(min_distance, w.distance);
    qdot = r.qdot;
    q += o.dt * qdot;
  }
  EXPECT_LT(min_distance, o.vpcm.safety_distance + o.vpcm.sigma1);  // the sphere did come close
  EXPECT_GE(min_distance, o.vpcm.safety_distance - 1e-3);
}

TEST(Controller, TheLadderRelaxesTheTaskThenSoftensObstaclesNeverNaN) {
  const RobotModel model = test::loadIrk7();
  ControllerOptions o;
  Controller controller(model, o);
  const Eigen::VectorXd q = test::irk7SampleQ();
  KinematicsData data(model);
  forwardKinematics(model, data, q);
  // A task velocity far beyond the joint limits: the hard equality is infeasible.
  Vector6d huge = Vector6d::Zero();
  huge[0] = 50.0;
  TaskReference ref = referenceNear(model, q, Eigen::Vector3d::Zero(), huge);
  const StepResult& relaxed = controller.step(q, Eigen::VectorXd::Zero(7), ref, {});
  EXPECT_EQ(relaxed.rung, Rung::kTaskRelaxed);
  // The relaxed step moves toward the task (a damped step within the acceleration box).
  EXPECT_LT(relaxed.task_residual, 50.0);
  const Eigen::VectorXd a_max = model.accelerationLimits();
  EXPECT_GT((relaxed.qdot.array().abs() / (o.dt * a_max.array())).maxCoeff(), 0.1);
  EXPECT_LE((relaxed.qdot.array().abs() / (o.dt * a_max.array())).maxCoeff(), 1.0 + 1e-9);
  EXPECT_TRUE(relaxed.qdot.allFinite());
  // An obstacle row no box velocity can satisfy: inside d_S with recovery demanding 10 m/s.
  ControllerOptions o2 = o;
  o2.vpcm.law = SmoothingLaw::kPaperWithRecovery;
  o2.vpcm.recovery_gain = 1000.0;
  Controller controller2(model, o2);
  Witness w;
  w.link = model.requireLink("irk7_link4");
  w.p_link_W = linkPose(data, w.link).translation();
  w.normal_W = Eigen::Vector3d::UnitX();
  w.p_obstacle_W = w.p_link_W - 0.19 * w.normal_W;
  w.distance = 0.19;
  w.pair_id = 1;
  ref = referenceNear(model, q, Eigen::Vector3d::Zero(), Vector6d::Zero());
  const StepResult& softened = controller2.step(q, Eigen::VectorXd::Zero(7), ref, {w});
  EXPECT_EQ(softened.rung, Rung::kObstaclesSoftened);
  EXPECT_TRUE(softened.qdot.allFinite());
  // It still moves away as fast as the box lets it.
  Eigen::MatrixXd J(3, 7);
  pointJacobianWorld(model, data, w.link, w.p_link_W, J);
  EXPECT_GT(w.normal_W.dot(J * softened.qdot), 0.0);
}

TEST(Controller, NaNOrInfAnywhereGivesInvalidInputAndAFiniteBrake) {
  const RobotModel model = test::loadIrk7();
  ControllerOptions o;
  Controller controller(model, o);
  const Eigen::VectorXd q = test::irk7SampleQ();
  Eigen::VectorXd qdot = Eigen::VectorXd::Constant(7, 0.5);
  const TaskReference ref = referenceNear(model, q, Eigen::Vector3d::Zero(), Vector6d::Zero());
  auto expectBrake = [&](const StepResult& r, const Eigen::VectorXd& from) {
    EXPECT_EQ(r.status, StepStatus::kInvalidInput);
    EXPECT_EQ(r.rung, Rung::kBrake);
    ASSERT_TRUE(r.qdot.allFinite());
    for (int i = 0; i < 7; ++i) {
      const double v = std::isfinite(from[i]) ? from[i] : 0.0;
      EXPECT_LE(std::abs(r.qdot[i]), std::abs(v) + 1e-12);
      EXPECT_LE(std::abs(r.qdot[i] - v), o.dt * model.joints()[i].limits.acceleration + 1e-12);
    }
  };
  Eigen::VectorXd bad_q = q;
  bad_q[2] = NAN;
  expectBrake(controller.step(bad_q, qdot, ref, {}), qdot);
  Eigen::VectorXd bad_qdot = qdot;
  bad_qdot[4] = INFINITY;
  expectBrake(controller.step(q, bad_qdot, ref, {}), bad_qdot);
  TaskReference bad_ref = ref;
  bad_ref.pose.translation().x() = NAN;
  expectBrake(controller.step(q, qdot, bad_ref, {}), qdot);
  bad_ref = ref;
  bad_ref.twist[5] = -INFINITY;
  expectBrake(controller.step(q, qdot, bad_ref, {}), qdot);
  Witness w;
  w.link = 3;
  w.distance = NAN;
  expectBrake(controller.step(q, qdot, ref, {w}), qdot);
  // Wrong sizes are a usage error.
  EXPECT_THROW(controller.step(Eigen::VectorXd::Zero(6), qdot, ref, {}), InputError);
}

TEST(Controller, SecondaryObjectiveCentresTheJointsWithoutTouchingTheTask) {
  const RobotModel model = test::loadIrk7();
  ControllerOptions o;
  o.joint_centering_gain = 5.0;
  Controller centring(model, o);
  Eigen::VectorXd q = test::irk7SampleQ();
  const TaskReference ref = referenceNear(model, q, Eigen::Vector3d::Zero(), Vector6d::Zero());
  const StepResult& r = centring.step(q, Eigen::VectorXd::Zero(7), ref, {});
  ASSERT_EQ(r.rung, Rung::kHard);
  EXPECT_LT(r.task_residual, 1e-9);
  // With a still task, the motion is pure self-motion that lowers Σ (q − q_mid)²/range².
  double rate = 0;
  for (int i = 0; i < 7; ++i) {
    const JointLimits& l = model.joints()[i].limits;
    rate += (q[i] - 0.5 * (l.lower + l.upper)) / std::pow(l.upper - l.lower, 2) * r.qdot[i];
  }
  EXPECT_LT(rate, 0.0);
  EXPECT_GT(r.qdot.norm(), 1e-6);
}

TEST(Controller, EscapableSingularityRowsHold) {
  const RobotModel model = test::loadIrk7();
  ControllerOptions o;
  const Eigen::VectorXd q = test::irk7SampleQ();
  Eigen::VectorXd q_es = q;
  q_es[3] += 0.05;  // just "ahead" along joint 4
  o.escapable_singularities = {q_es};
  Controller controller(model, o);
  // Ask for the motion that would go toward q_es.
  Vector6d twist = Vector6d::Zero();
  KinematicsData data(model);
  forwardKinematics(model, data, q);
  Eigen::MatrixXd J(6, 7);
  frameJacobian(model, data, model.tipLink(), Eigen::Vector3d::Zero(), J);
  twist = J * (q_es - q) * 2.0;
  const StepResult& r = controller.step(q, Eigen::VectorXd::Zero(7), referenceNear(model, q, Eigen::Vector3d::Zero(), twist), {});
  EXPECT_GE((q - q_es).dot(r.qdot), -1e-9);
  EXPECT_TRUE(r.binding & kBindEscape);
}

TEST(Controller, StepDoesNotAllocateAfterTheFirstCycle) {
  IRK_REQUIRE_ALLOCATION_COUNTER();
  const RobotModel model = test::loadIrk7();
  ControllerOptions o;
  o.vpcm.safety_distance = 0.05;
  o.joint_centering_gain = 1.0;
  Controller controller(model, o);
  Eigen::VectorXd q = test::irk7SampleQ(), qdot = Eigen::VectorXd::Zero(7);
  KinematicsData data(model);
  forwardKinematics(model, data, q);
  std::vector<test::MovingSphere> spheres;
  for (int k = 0; k < 8; ++k) {
    test::MovingSphere s;
    s.center0 = linkPose(data, model.tipLink()).translation() + Eigen::Vector3d(0.2 * std::cos(k), 0.2 * std::sin(k), 0.1 * k - 0.4);
    s.radius = 0.05;
    spheres.push_back(s);
  }
  const WitnessProvider provider = test::sphereWitnesses(spheres);
  std::vector<Witness> witnesses;
  witnesses.reserve(256);
  provider(0.0, model, data, witnesses);
  TaskReference ref = referenceNear(model, q, {0.01, 0.0, 0.0}, Vector6d::Zero());
  // The first cycles may allocate (warm-start bookkeeping); then nothing, whatever the rung.
  for (int k = 0; k < 3; ++k) qdot = controller.step(q, qdot, ref, witnesses).qdot;
  Eigen::VectorXd bad = q;
  bad[0] = NAN;
  Vector6d huge = Vector6d::Zero();
  huge[0] = 50.0;  // infeasible: exercises the lower rungs
  test::beginCountingAllocations();
  int rows = 0;
  for (int k = 0; k < 200; ++k) {
    const StepResult& r = controller.step(q, qdot, ref, witnesses);
    rows = std::max(rows, r.obstacle_rows);
    qdot = r.qdot;
    q += o.dt * qdot;
  }
  const long in_hard = test::endCountingAllocations();
  test::beginCountingAllocations();
  ref.twist = huge;
  for (int k = 0; k < 20; ++k) controller.step(q, qdot, ref, witnesses);
  controller.step(bad, qdot, ref, witnesses);
  EXPECT_EQ(in_hard, 0);
  EXPECT_EQ(test::endCountingAllocations(), 0);
  EXPECT_GT(rows, 0);
}

TEST(Controller, OptionsAreValidatedWithTheFieldName) {
  const RobotModel model = test::loadIrk7();
  auto message = [&](const ControllerOptions& o) {
    try {
      Controller c(model, o);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  ControllerOptions o;
  o.vpcm.sigma2 = 0.1;
  EXPECT_NE(message(o).find("sigma2"), std::string::npos);
  o = {};
  o.dt = 0;
  EXPECT_NE(message(o).find("dt"), std::string::npos);
  o = {};
  o.weights = Eigen::VectorXd::Ones(3);
  EXPECT_NE(message(o).find("weights"), std::string::npos);
  o = {};
  o.bounds.velocity_factor = 2;
  EXPECT_NE(message(o).find("velocity_factor"), std::string::npos);
  o = {};
  o.otmm.kappa = 0;
  EXPECT_NE(message(o).find("kappa"), std::string::npos);
  o = {};
  o.obstacle_softening_weight = 1.0;
  EXPECT_NE(message(o).find("obstacle_softening_weight"), std::string::npos);
}

TEST(Baselines, PseudoinverseDlsAndGradientProjectionFollowTheirFormulas) {
  const RobotModel model = test::loadIrk7();
  BaselineOptions b;
  b.clip_to_bounds = false;
  const Eigen::VectorXd q = test::irk7SampleQ();
  Vector6d twist;
  twist << 0.05, -0.02, 0.03, 0.1, 0.0, -0.05;
  const TaskReference ref = referenceNear(model, q, Eigen::Vector3d::Zero(), twist);
  KinematicsData data(model);
  forwardKinematics(model, data, q);
  Eigen::MatrixXd J(6, 7);
  frameJacobian(model, data, model.tipLink(), Eigen::Vector3d::Zero(), J);
  const Eigen::VectorXd pinv = J.jacobiSvd(Eigen::ComputeThinU | Eigen::ComputeThinV).solve(twist);
  BaselineController p(model, BaselineKind::kPseudoinverse, {}, b);
  EXPECT_TRUE(CompareMatrices(p.step(q, Eigen::VectorXd::Zero(7), ref, {}).qdot, pinv, 1e-9));
  BaselineController d(model, BaselineKind::kDampedLeastSquares, {}, b);
  const Eigen::VectorXd dls =
      J.transpose() * (J * J.transpose() + b.damping * Eigen::MatrixXd::Identity(6, 6)).inverse() * twist;
  EXPECT_TRUE(CompareMatrices(d.step(q, Eigen::VectorXd::Zero(7), ref, {}).qdot, dls, 1e-9));
  // Gradient projection keeps the task exactly and moves the null space.
  for (const auto criterion : {GpmCriterion::kObstacleDistance, GpmCriterion::kManipulability}) {
    b.gpm_criterion = criterion;
    BaselineController g(model, BaselineKind::kGradientProjection, {}, b);
    Witness w;
    w.link = model.requireLink("irk7_link4");
    w.p_link_W = linkPose(data, w.link).translation();
    w.normal_W = Eigen::Vector3d::UnitY();
    w.distance = 0.1;
    const StepResult& r = g.step(q, Eigen::VectorXd::Zero(7), ref, {w});
    EXPECT_LT((J * r.qdot - twist).norm(), 1e-8);
    EXPECT_GT((r.qdot - pinv).norm(), 1e-6) << g.name();
  }
  BaselineController ws(model, BaselineKind::kWeightedSumQp, {}, b);
  EXPECT_TRUE(ws.step(q, Eigen::VectorXd::Zero(7), ref, {}).qdot.allFinite());
  EXPECT_THROW(makeController(model, "magic", {}, b), InputError);
  EXPECT_EQ(makeController(model, "irk_plain", {}, b)->name(), "irk_plain");
}

TEST(Baselines, ClippingKeepsTheCommandInTheJointBox) {
  const RobotModel model = test::loadIrk7();
  BaselineOptions b;
  BaselineController p(model, BaselineKind::kPseudoinverse, {}, b);
  Vector6d huge = Vector6d::Zero();
  huge[2] = 30.0;
  const Eigen::VectorXd q = test::irk7SampleQ();
  const StepResult& r = p.step(q, Eigen::VectorXd::Zero(7), referenceNear(model, q, Eigen::Vector3d::Zero(), huge), {});
  for (int i = 0; i < 7; ++i) {
    EXPECT_LE(std::abs(r.qdot[i]), ControllerOptions{}.dt * model.joints()[i].limits.acceleration + 1e-12);
  }
  EXPECT_NE(r.binding, 0u);
}

}  // namespace
}  // namespace irk
