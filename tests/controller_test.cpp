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
  const ControllerOptions o = test::sphereSceneOptions();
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

// A witness of irk7_link4 at q, the obstacle `distance` away along x.
Witness closeWitness(const RobotModel& model, const Eigen::VectorXd& q, double distance = 0.01, std::int64_t pair_id = 7) {
  KinematicsData data(model);
  forwardKinematics(model, data, q);
  Witness w;
  w.link = model.requireLink("irk7_link4");
  w.p_link_W = linkPose(data, w.link).translation();
  w.normal_W = Eigen::Vector3d::UnitX();
  w.p_obstacle_W = w.p_link_W - distance * w.normal_W;
  w.distance = distance;
  w.pair_id = pair_id;
  return w;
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
  const Witness w = closeWitness(model, q, 0.19, 1);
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

TEST(Controller, AWitnessNormalThatIsNotAUnitVectorIsRefusedNamingTheWitness) {
  // A zero normal makes its safety row 0 ≥ t: it never binds, and the arm would drive into the
  // obstacle with status OK. A short one scales the row down the same way.
  const RobotModel model = test::loadIrk7();
  const Eigen::VectorXd q = test::irk7SampleQ();
  const TaskReference ref = referenceNear(model, q, Eigen::Vector3d::Zero(), Vector6d::Zero());
  const Eigen::VectorXd qdot = Eigen::VectorXd::Constant(7, 0.2);
  const Witness good = closeWitness(model, q);
  for (const Eigen::Vector3d& normal : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.5, 0, 0), Eigen::Vector3d(2, 0, 0),
                                        Eigen::Vector3d(NAN, 0, 0), Eigen::Vector3d(0, INFINITY, 0)}) {
    for (const char* method : {"irk", "dls", "gpm_obstacle"}) {
      const auto controller = makeController(model, method, ControllerOptions{}, BaselineOptions{});
      Witness bad = good;
      bad.normal_W = normal;
      bad.pair_id = 8;
      const StepResult& r = controller->step(q, qdot, ref, {good, bad});
      EXPECT_EQ(r.status, StepStatus::kInvalidInput) << method << " normal " << normal.transpose();
      EXPECT_EQ(r.invalid_input, StepInput::kWitnessNormal) << method;
      EXPECT_EQ(r.invalid_index, 1) << method;
      EXPECT_EQ(r.rung, Rung::kBrake) << method;
      EXPECT_TRUE(r.qdot.allFinite());
      EXPECT_EQ(describeInvalidInput(r.invalid_input, r.invalid_index),
                "witnesses[1].normal_W: expected a finite unit vector (||n| - 1| <= 0.001)");
    }
  }
  // A unit normal within the tolerance passes, and the step names nothing.
  Controller controller(model, ControllerOptions{});
  Witness unit = good;
  unit.normal_W = Eigen::Vector3d(0.6, 0.8, 0.0) * (1.0 + 0.5 * kUnitTolerance);
  const StepResult& r = controller.step(q, qdot, ref, {good, unit});
  EXPECT_EQ(r.status, StepStatus::kOk);
  EXPECT_EQ(r.invalid_input, StepInput::kNone);
  EXPECT_EQ(r.invalid_index, -1);
  EXPECT_EQ(describeInvalidInput(r.invalid_input, r.invalid_index), "");
}

TEST(Controller, AnAbsurdPreviousVelocityIsRefusedAndNeverEchoedAsTheCommand) {
  const RobotModel model = test::loadIrk7();
  const Eigen::VectorXd q = test::irk7SampleQ();
  const TaskReference ref = referenceNear(model, q, Eigen::Vector3d::Zero(), Vector6d::Zero());
  const Eigen::VectorXd v_max = model.velocityLimits();
  for (const double value : {1e308, -1e308, -(kMaxVelocityPerLimit + 1.0) * v_max[2]}) {
    for (const char* method : {"irk", "pinv", "weighted_sum"}) {
      const auto controller = makeController(model, method, ControllerOptions{}, BaselineOptions{});
      Eigen::VectorXd qdot = Eigen::VectorXd::Zero(7);
      qdot[2] = value;
      const StepResult& r = controller->step(q, qdot, ref, {});
      EXPECT_EQ(r.status, StepStatus::kInvalidInput) << method << " " << value;
      EXPECT_EQ(r.invalid_input, StepInput::kQdotPrev) << method;
      EXPECT_EQ(r.invalid_index, 2) << method;
      ASSERT_TRUE(r.qdot.allFinite()) << method;
      // Braked from the velocity limit, toward 0: within the limit, never the garbage.
      for (int i = 0; i < 7; ++i) EXPECT_LE(std::abs(r.qdot[i]), v_max[i] + 1e-12) << method << " joint " << i;
      EXPECT_GE(r.qdot[2] * std::copysign(1.0, value), 0.0) << method;  // slowing down, not reversing
    }
  }
  // Too fast within the factor is not garbage: the joint bounds bring it back (status OK).
  Controller controller(model, ControllerOptions{});
  Eigen::VectorXd fast = Eigen::VectorXd::Zero(7);
  fast[2] = 2.0 * v_max[2];
  const StepResult& r = controller.step(q, fast, ref, {});
  EXPECT_EQ(r.status, StepStatus::kOk);
  EXPECT_TRUE(r.limits_recovering);
  EXPECT_LT(std::abs(r.qdot[2]), 2.0 * v_max[2]);
}

TEST(Controller, EachRefusedInputIsNamedWithItsEntry) {
  const RobotModel model = test::loadIrk7();
  Controller controller(model, ControllerOptions{});
  const Eigen::VectorXd q = test::irk7SampleQ();
  const Eigen::VectorXd qdot = Eigen::VectorXd::Zero(7);
  const TaskReference ref = referenceNear(model, q, Eigen::Vector3d::Zero(), Vector6d::Zero());
  const Witness good = closeWitness(model, q);
  auto refused = [&](const Eigen::VectorXd& q_in, const Eigen::VectorXd& v_in, const TaskReference& r_in,
                     const std::vector<Witness>& w_in) {
    const StepResult& r = controller.step(q_in, v_in, r_in, w_in);
    EXPECT_EQ(r.status, StepStatus::kInvalidInput);
    return describeInvalidInput(r.invalid_input, r.invalid_index);
  };
  Eigen::VectorXd bad_q = q;
  bad_q[3] = NAN;
  EXPECT_EQ(refused(bad_q, qdot, ref, {}), "q[3]: expected a finite number");
  Eigen::VectorXd bad_v = qdot;
  bad_v[6] = -INFINITY;
  EXPECT_EQ(refused(q, bad_v, ref, {}).rfind("qdot_prev[6]: expected a finite velocity within 10 times", 0), 0u);
  TaskReference bad_ref = ref;
  bad_ref.pose.translation().y() = INFINITY;
  EXPECT_EQ(refused(q, qdot, bad_ref, {}), "reference.pose: expected finite numbers (entry 13 is not)");
  bad_ref = ref;
  bad_ref.twist[4] = NAN;
  EXPECT_EQ(refused(q, qdot, bad_ref, {}), "reference.twist[4]: expected a finite number");
  Witness w = good;
  w.p_obstacle_W.z() = NAN;
  EXPECT_EQ(refused(q, qdot, ref, {good, good, w}), "witnesses[2].p_link_W, p_obstacle_W: expected finite points");
  w = good;
  w.distance = INFINITY;
  EXPECT_EQ(refused(q, qdot, ref, {w}), "witnesses[0].distance: expected a finite number");
  w = good;
  w.obstacle_velocity_W.x() = NAN;
  EXPECT_EQ(refused(q, qdot, ref, {good, w}), "witnesses[1].obstacle_velocity_W: expected a finite velocity");
  // A self-collision pair of one link: its row rᵀ (J(p_link) − J(p_other)) is zero on a rigid body.
  w = good;
  w.other_link = w.link;
  EXPECT_EQ(refused(q, qdot, ref, {good, w}),
            "witnesses[1].other_link: expected -1 (an obstacle) or a link of the model other than its link");
  // A link the model does not have: refused by every method (a baseline that uses no witness
  // took it silently; the method threw from inside the step).
  for (const int link : {-1, static_cast<int>(model.links().size())}) {
    w = good;
    w.link = link;
    for (const char* method : {"irk", "pinv", "dls"}) {
      const auto c = makeController(model, method, ControllerOptions{}, BaselineOptions{});
      const StepResult& r = c->step(q, qdot, ref, {good, w});
      EXPECT_EQ(r.status, StepStatus::kInvalidInput) << method;
      EXPECT_EQ(describeInvalidInput(r.invalid_input, r.invalid_index),
                "witnesses[1].link: expected a link of the model (an index into its links)");
    }
    w = good;
    w.other_link = link == -1 ? -2 : link;
    EXPECT_EQ(refused(q, qdot, ref, {w}),
              "witnesses[0].other_link: expected -1 (an obstacle) or a link of the model other than its link");
  }
  // The next good step is OK again and names nothing.
  const StepResult& r = controller.step(q, qdot, ref, {good});
  EXPECT_EQ(r.status, StepStatus::kOk);
  EXPECT_EQ(r.invalid_input, StepInput::kNone);
}

TEST(Trajectories, TheCppDoorRefusesWhatTheOthersRefuse) {
  // Python checks poses and vectors before it builds a trajectory, a scenario file reads finite
  // numbers: the constructors check too, for C++ callers.
  Eigen::Isometry3d bad = Eigen::Isometry3d::Identity();
  bad.translation().x() = NAN;
  EXPECT_THROW(WaypointTrajectory({0.0, 1.0}, {Eigen::Isometry3d::Identity(), bad}), InputError);
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ(), x = Eigen::Vector3d::UnitX(), o = Eigen::Vector3d::Zero();
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  auto circleMessage = [&](const Eigen::Vector3d& centre, const Eigen::Vector3d& normal, const Eigen::Vector3d& x_axis,
                           double start, const Eigen::Matrix3d& R) {
    try {
      CircleTrajectory(centre, 0.1, 1.0, normal, x_axis, start, true, R, 1.0);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(circleMessage(o, o, x, 0.0, I), "circle normal: expected a direction, got the zero vector");
  EXPECT_EQ(circleMessage(o, z, o, 0.0, I), "circle x_axis: expected a direction, got the zero vector");
  EXPECT_EQ(circleMessage(Eigen::Vector3d(NAN, 0, 0), z, x, 0.0, I), "circle center: expected finite numbers");
  EXPECT_EQ(circleMessage(o, z, x, NAN, I), "circle start_angle: expected a finite number, got nan");
  EXPECT_EQ(circleMessage(o, z, x, 0.0, 2.0 * I).rfind("circle orientation: expected a rotation matrix", 0), 0u);
  EXPECT_EQ(circleMessage(o, z, x, 0.0, I), "accepted");
}

TEST(Kinematics, ANonFiniteConfigurationIsAnInputErrorNamingTheJoint) {
  const RobotModel model = test::loadIrk7();
  KinematicsData data(model);
  Eigen::VectorXd q = test::irk7SampleQ();
  q[4] = NAN;
  try {
    forwardKinematics(model, data, q);
    ADD_FAILURE() << "no error for a NaN q";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "q: item 5 (joint '" + model.joints()[4].name + "'): expected a finite number, got nan");
  }
  EXPECT_EQ(model.configurationProblem(Eigen::VectorXd::Zero(3)), "expected 7 numbers, got 3");
  EXPECT_EQ(model.configurationProblem(test::irk7SampleQ()), "");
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
  ASSERT_FALSE(witnesses.empty());
  std::vector<Witness> flat = witnesses;
  flat.back().normal_W.setZero();
  Eigen::VectorXd absurd = qdot;
  absurd[1] = 1e308;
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
  controller.step(q, absurd, ref, witnesses);  // refused inputs are named without a string
  controller.step(q, qdot, ref, flat);
  EXPECT_EQ(in_hard, 0);
  EXPECT_EQ(test::endCountingAllocations(), 0);
  EXPECT_GT(rows, 0);
}

TEST(Controller, TheDefaultJerkLimitShapesItsOwnCommandsAndLeavesAMeasuredVelocityToTheAccelerationBox) {
  // irk7 (acceleration limits, no jerk limits) pulled 5 cm off its pose, from rest. Fed its own
  // commands, each acceleration changes by at most ½ q̈_max a step (the default jerk limit), where
  // without it the first step takes the whole limit. Fed a measured velocity (its command plus
  // 0.01 rad/s of noise), whose differences over Δt are noise of ~10 rad/s², the default applies
  // on the first step only: from the second on the commands are those of default_jerk_limit false
  // from the same state (no joint is held "too fast" by a jerk box centred on noise).
  const RobotModel model = test::loadIrk7();
  const Eigen::VectorXd q0 = test::irk7SampleQ();
  const TaskReference ref = referenceNear(model, q0, {0.05, 0.0, 0.0}, Vector6d::Zero());
  auto run = [&](bool default_jerk, double noise, int recovering_expected = 0) {
    ControllerOptions o;
    o.default_jerk_limit = default_jerk;
    Controller controller(model, o);
    Controller without(model, [&] {
      ControllerOptions x = o;
      x.default_jerk_limit = false;
      return x;
    }());
    int recovering = 0;
    std::mt19937 rng(3);
    std::normal_distribution<double> N(0.0, noise > 0.0 ? noise : 1.0);
    Eigen::VectorXd q = q0, command = Eigen::VectorXd::Zero(7), measured = command;
    std::vector<Eigen::VectorXd> commands;
    for (int k = 0; k < 300; ++k) {
      const StepResult& r = controller.step(q, measured, ref, {});
      EXPECT_EQ(r.status, StepStatus::kOk);
      recovering += r.limits_recovering;
      if (noise > 0.0 && k > 0) {
        // The same state through a controller without the default (its own history is the same
        // measured velocities): the same command (to the QP's rounding: its warm start differs).
        EXPECT_LE((without.step(q, measured, ref, {}).qdot - r.qdot).cwiseAbs().maxCoeff(), 1e-12) << "step " << k;
      } else if (noise > 0.0) {
        without.step(q, measured, ref, {});
      }
      command = r.qdot;
      commands.push_back(command);
      q += o.dt * command;
      measured = command;
      if (noise > 0.0) {
        for (int i = 0; i < 7; ++i) measured[i] += N(rng);
      }
    }
    EXPECT_EQ(recovering, recovering_expected);
    return commands;
  };
  const double dt = ControllerOptions{}.dt;
  auto largestChangeOfAcceleration = [&](const std::vector<Eigen::VectorXd>& c) {
    double most = 0.0;  // in shares of each joint's acceleration limit, from rest
    Eigen::VectorXd before = Eigen::VectorXd::Zero(7), a_before = before;
    for (const Eigen::VectorXd& v : c) {
      const Eigen::VectorXd a = (v - before) / dt;
      for (int i = 0; i < 7; ++i) most = std::max(most, std::abs(a[i] - a_before[i]) / model.joints()[i].limits.acceleration);
      before = v, a_before = a;
    }
    return most;
  };
  EXPECT_LE(largestChangeOfAcceleration(run(true, 0.0)), 0.5 + 1e-9);
  EXPECT_GT(largestChangeOfAcceleration(run(false, 0.0)), 0.9);
  run(true, 0.01);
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
  // An infinite escape radius kept an escape row at every distance; a NaN escapable configuration
  // made a row of NaN.
  o = {};
  o.escape_radius = INFINITY;
  EXPECT_EQ(message(o), "ControllerOptions.escape_radius: expected a finite value > 0, got inf");
  o = {};
  o.escapable_singularities = {Eigen::VectorXd::Zero(7)};
  o.escapable_singularities[0][2] = NAN;
  EXPECT_EQ(message(o), "ControllerOptions.escapable_singularities[0]: item 3 (joint '" + model.joints()[2].name +
                            "'): expected a finite number, got nan");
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
