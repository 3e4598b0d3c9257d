// VPCM rows (eq. 17–19) and their smoothing laws.

#include "irk/vpcm.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "irk/controller.hpp"
#include "irk/errors.hpp"
#include "irk/task.hpp"
#include "robots.hpp"
#include "support/planar_scene.hpp"

namespace irk {
namespace {

constexpr double kDt = 0.001;  // the control period of the rows' start latch

class VpcmTest : public ::testing::Test {
 protected:
  VpcmTest()
      : model(RobotModel::fromUrdfFile(test::projectDir() + "/robots/planar4/planar4.urdf", tipOptions())),
        data(model),
        rows(32, 4),
        rhs(32) {
    q << 0.3, 0.4, -0.2, 0.5;
    forwardKinematics(model, data, q);
  }
  static ModelOptions tipOptions() {
    ModelOptions o;
    o.tip_link = "tip";
    return o;
  }
  // A witness on link 3 (index of "link3") at distance d from a point below it.
  Witness witnessAt(double d, std::int64_t id = 7) const {
    Witness w;
    w.link = model.requireLink("link3");
    w.p_link_W = linkPose(data, w.link) * Eigen::Vector3d(0.4, 0, 0);
    w.normal_W = Eigen::Vector3d(0, 1, 0);
    w.p_obstacle_W = w.p_link_W - d * w.normal_W;
    w.distance = d;
    w.obstacle_velocity_W = Eigen::Vector3d(0.1, 0.2, 0);
    w.pair_id = id;
    return w;
  }
  RobotModel model;
  KinematicsData data;
  Eigen::Vector4d q;
  Eigen::MatrixXd rows;
  Eigen::VectorXd rhs;
};

TEST_F(VpcmTest, RowIsTheProjectedPointJacobianAndRhsAddsTheObstacleVelocity) {
  VpcmOptions o;
  o.law = SmoothingLaw::kVelocityDamper;
  Vpcm vpcm(model, o, kDt);
  const Witness w = witnessAt(0.3);
  const int n = vpcm.buildRows(model, data, {w}, Eigen::Vector4d::Zero(), rows, rhs);
  ASSERT_EQ(n, 1);
  Eigen::MatrixXd J(3, 4);
  pointJacobianWorld(model, data, w.link, w.p_link_W, J);
  EXPECT_TRUE(test::CompareMatrices(rows.row(0), w.normal_W.transpose() * J, 1e-14));
  // Damper: t = −ξ (d − d_S)/σ2 = −0.3·0.1/0.4; plus rᵀ v_o = 0.2.
  EXPECT_NEAR(rhs[0], -0.3 * 0.1 / 0.4 + 0.2, 1e-14);
}

TEST_F(VpcmTest, TheRowBoundsTheRateOfTheTrueDistance) {
  // Against a closed-form distance (point to the link's segment): d(q + h q̇) − d(q) ≈ h · row·q̇.
  test::PlanarObstacle point;
  point.center0 = {1.2, -0.4};
  const WitnessProvider provider = test::planarWitnesses({point});
  VpcmOptions o;
  o.law = SmoothingLaw::kVelocityDamper;
  o.sigma2 = 5.0;
  Vpcm vpcm(model, o, kDt);
  std::vector<Witness> witnesses;
  provider(0.0, model, data, witnesses);
  const int n = vpcm.buildRows(model, data, witnesses, Eigen::Vector4d::Zero(), rows, rhs);
  ASSERT_EQ(n, static_cast<int>(witnesses.size()));
  const Eigen::Vector4d qdot(0.3, -0.2, 0.5, 0.1);
  const double h = 1e-6;
  KinematicsData moved(model);
  forwardKinematics(model, moved, q + h * qdot);
  std::vector<Witness> after;
  provider(0.0, model, moved, after);
  for (int k = 0; k < n; ++k) {
    const int w = vpcm.witnessOfRow(k);
    const double rate = (after[w].distance - witnesses[w].distance) / h;
    EXPECT_NEAR(rows.row(k).dot(qdot), rate, 1e-5) << "link " << witnesses[w].link;
  }
}

TEST_F(VpcmTest, PaperLawTracksLatchesRampsAndStops) {
  VpcmOptions o;  // d_S = 0.2, σ1 = 0.2, σ2 = 0.4
  Vpcm vpcm(model, o, kDt);
  // A velocity that approaches the obstacle: P < 0.
  const Eigen::Vector4d approaching(0, 0, -1.0, 0);
  Eigen::MatrixXd J(3, 4);
  const Witness far = witnessAt(0.5);
  pointJacobianWorld(model, data, far.link, far.p_link_W, J);
  const double P = far.normal_W.dot(J * approaching) - far.normal_W.dot(far.obstacle_velocity_W);
  ASSERT_LT(P, 0.0);
  // Tracked but not binding between d_S+σ1 and d_S+σ2.
  EXPECT_EQ(vpcm.buildRows(model, data, {far}, approaching, rows, rhs), 0);
  // Beyond d_S+σ2: nothing.
  EXPECT_EQ(vpcm.buildRows(model, data, {witnessAt(0.7)}, approaching, rows, rhs), 0);
  // Crossing d_S+σ1 latches P_C = P; at the top of the ramp t = P_C.
  ASSERT_EQ(vpcm.buildRows(model, data, {witnessAt(0.4 - 1e-12)}, approaching, rows, rhs), 1);
  EXPECT_NEAR(rhs[0] - 0.2, P, 1e-9);
  // The latch holds whatever the velocity does next; the ramp brings t to 0 at d_S.
  ASSERT_EQ(vpcm.buildRows(model, data, {witnessAt(0.3)}, Eigen::Vector4d::Zero(), rows, rhs), 1);
  EXPECT_NEAR(rhs[0] - 0.2, vpcmRamp(0.5) * P, 1e-12);
  EXPECT_NEAR(vpcmRamp(0.5), 0.5, 1e-12);
  ASSERT_EQ(vpcm.buildRows(model, data, {witnessAt(0.2)}, approaching, rows, rhs), 1);
  EXPECT_NEAR(rhs[0] - 0.2, 0.0, 1e-12);
  ASSERT_EQ(vpcm.buildRows(model, data, {witnessAt(0.1)}, approaching, rows, rhs), 1);
  EXPECT_NEAR(rhs[0] - 0.2, 0.0, 1e-12);  // kPaper: no approach inside d_S, no push out
  // A receding latch (P_C > 0) never forces motion: t = ρ·min(P_C, 0) = 0.
  Vpcm fresh(model, o, kDt);
  EXPECT_EQ(fresh.buildRows(model, data, {witnessAt(0.45, 9)}, -approaching, rows, rhs), 0);
  ASSERT_EQ(fresh.buildRows(model, data, {witnessAt(0.35, 9)}, -approaching, rows, rhs), 1);
  EXPECT_NEAR(rhs[0] - 0.2, 0.0, 1e-12);
}

// g(s) = ρ(s)/s, the ramp's admitted approach per unit of distance, for the bound's tests.
double rampPerDistance(double s) { return vpcmRamp(s) / s; }

TEST(VpcmStartLatch, TheRampThroughTheLatchIsNowhereLooserThanTheDamperAndMeetsItAtItsStart) {
  VpcmOptions o;  // d_S = 0.2, σ1 = 0.2, σ2 = 0.4, ξ = 0.3
  // At s = 1/2, ρ = 1/2 = s: the latch is −ξ σ1/σ2, and the bound there the damper's −ξ (d − d_S)/σ2.
  EXPECT_NEAR(vpcmStartLatch(o, 0.3, kDt), -0.3 * 0.2 / 0.4, 1e-15);
  // ρ(s)/s peaks at s* = (45 − √105)/48 (1.1978): beyond it the latch stays that of s*.
  const double peak = (45.0 - std::sqrt(105.0)) / 48.0;
  EXPECT_NEAR(rampPerDistance(peak), 1.197772, 1e-6);
  EXPECT_LT(rampPerDistance(peak - 1e-4), rampPerDistance(peak));
  EXPECT_LT(rampPerDistance(peak + 1e-4), rampPerDistance(peak));
  EXPECT_NEAR(vpcmStartLatch(o, 0.4, kDt), -0.3 * 0.2 / (0.4 * rampPerDistance(peak)), 1e-15);
  EXPECT_EQ(vpcmStartLatch(o, 0.2, kDt), 0.0);  // at d_S and inside it there is nothing to approach
  EXPECT_EQ(vpcmStartLatch(o, 0.1, kDt), 0.0);
  // A hair above d_S the latch is large but finite, and its bound there and below is ~0.
  VpcmOptions touching = o;
  touching.safety_distance = 0.0;
  const double hair = vpcmStartLatch(touching, 1e-300, kDt);
  EXPECT_TRUE(std::isfinite(hair) && hair < 0.0);
  EXPECT_NEAR(vpcmRamp(1e-300 / 0.2) * hair, 0.0, 1e-12);
  o.damper_speed = 0.6;  // ξ scales it
  EXPECT_NEAR(vpcmStartLatch(o, 0.3, kDt), -0.6 * 0.2 / 0.4, 1e-15);
  // up to σ2/(2Δt): with Δt = 1 s, 0.2 m/s
  EXPECT_NEAR(vpcmStartLatch(o, 0.3, 1.0), -0.2 * 0.2 / 0.4, 1e-15);
  o.damper_speed = 0.3;
  const double h = 1e-4;
  double previous = vpcmStartLatch(o, 0.2 + 1e-12, kDt);
  for (int i = 1; i <= 2000; ++i) {
    const double d0 = 0.2 + i * h, s0 = (d0 - 0.2) / 0.2;
    const double latch = vpcmStartLatch(o, d0, kDt);
    ASSERT_TRUE(std::isfinite(latch) && latch < 0.0) << d0;
    // Continuous in the start distance, and so is the bound at the start (→ 0 at d_S): between
    // neighbours h apart, the latch (∝ 1/s² near d_S) moves by at most 3 h/(d0 − d_S) of itself
    // (from 10 h above d_S) and the bound by at most the damper's slope ξ/σ2 times h.
    const double previous_bound = vpcmRamp((d0 - h - 0.2) / 0.2) * previous;
    if (i >= 10) EXPECT_LE(std::abs(latch - previous), 3.0 * h / (d0 - 0.2) * std::abs(latch)) << d0;
    EXPECT_LE(std::abs(vpcmRamp(s0) * latch - previous_bound), 0.3 / 0.4 * h + 1e-12) << d0;
    previous = latch;
    // At its start the bound is the damper's up to s* (below it where the latch is held at s*).
    const double damper0 = -0.3 * (d0 - 0.2) / 0.4;
    if (s0 <= peak) EXPECT_NEAR(vpcmRamp(s0) * latch, damper0, 1e-12 + 1e-9 * std::abs(damper0)) << d0;
    // Every distance below the start: never a faster approach than the damper's.
    for (int j = 1; j <= 50; ++j) {
      const double x = s0 * j / 50.0;
      EXPECT_GE(vpcmRamp(x) * latch, -0.3 * 0.2 * x / 0.4 - 1e-15) << d0 << " at s " << x;
    }
  }
}

TEST(VpcmStartLatch, TheFastestApproachTheRampAdmitsNeverCrossesTheSafetyDistance) {
  // Steps of Δt at the bound ḋ = ρ(s)·P_C from every start in the ramp: the distance falls toward
  // d_S and never below it. ξ Δt/σ2 = Δt here: up to 0.5 the damper's ξ holds; from there on it is
  // capped at σ2/(2Δt), where the damper law itself would cross d_S in one step (ξ Δt/σ2 ≥ 1).
  for (const double dt : {0.001, 0.01, 0.1, 0.9, 2.0, 50.0}) {
    VpcmOptions o;
    o.safety_distance = 0.05;
    o.sigma1 = 0.1;
    o.sigma2 = 0.3;
    o.damper_speed = 0.3;
    for (int i = 1; i <= 100; ++i) {
      const double d0 = 0.05 + 0.1 * i / 100.0;
      const double latch = vpcmStartLatch(o, d0, dt);
      // The first step at the bound covers at most half of the way to d_S.
      EXPECT_LE(dt * vpcmRamp((d0 - 0.05) / 0.1) * -latch, 0.5 * (d0 - 0.05) + 1e-15) << d0 << " dt " << dt;
      double d = d0;
      for (int k = 0; k < 20000; ++k) {
        d += dt * vpcmRamp((d - 0.05) / 0.1) * latch;
        ASSERT_GT(d, 0.05) << "d0 " << d0 << " dt " << dt << " step " << k;
      }
      EXPECT_LT(d - 0.05, 0.5 * (d0 - 0.05)) << "d0 " << d0 << " dt " << dt;
    }
  }
}

TEST_F(VpcmTest, APairThatStartsAtRestInsideTheRampMayApproachAndOneThatCrossesItKeepsItsSpeed) {
  VpcmOptions o;  // d_S = 0.2, σ1 = 0.2, σ2 = 0.4, ξ = 0.3
  const Eigen::Vector4d rest = Eigen::Vector4d::Zero();
  const auto still = [&](double d, std::int64_t id) {  // a static obstacle: P = 0 at rest
    Witness w = witnessAt(d, id);
    w.obstacle_velocity_W.setZero();
    return w;
  };
  // First seen at rest at d = 0.3 (s = 1/2): the row admits the damper's approach, −0.075 m/s,
  // not ḋ ≥ 0 (the paper's P_C = P = 0 there).
  Vpcm vpcm(model, o, kDt);
  ASSERT_EQ(vpcm.buildRows(model, data, {still(0.3, 7)}, rest, rows, rhs), 1);
  EXPECT_NEAR(rhs[0], -0.075, 1e-12);
  // The latch holds: closer in, the ramp of the same P_C.
  ASSERT_EQ(vpcm.buildRows(model, data, {still(0.25, 7)}, rest, rows, rhs), 1);
  EXPECT_NEAR(rhs[0], vpcmRamp(0.25) * vpcmStartLatch(o, 0.3, kDt), 1e-12);
  // A pair first seen inside the ramp approaching faster than that keeps its own P.
  const Eigen::Vector4d fast(0, 0, -3.0, 0);
  Eigen::MatrixXd J(3, 4);
  const Witness w = still(0.3, 8);
  pointJacobianWorld(model, data, w.link, w.p_link_W, J);
  const double P_fast = w.normal_W.dot(J * fast);
  ASSERT_LT(P_fast, vpcmStartLatch(o, 0.3, kDt));
  Vpcm moving(model, o, kDt);
  ASSERT_EQ(moving.buildRows(model, data, {w}, fast, rows, rhs), 1);
  EXPECT_NEAR(rhs[0], 0.5 * P_fast, 1e-12);
  // A pair that crosses d_S + σ1 from the tracked band latches its P as the paper says (eq. 18),
  // even when that is slower than the start latch: here 0, so ḋ ≥ 0.
  Vpcm crossing(model, o, kDt);
  EXPECT_EQ(crossing.buildRows(model, data, {still(0.45, 9)}, rest, rows, rhs), 0);
  ASSERT_EQ(crossing.buildRows(model, data, {still(0.3, 9)}, rest, rows, rhs), 1);
  EXPECT_NEAR(rhs[0], 0.0, 1e-12);
  // After reset() (a new run) the same pair, at rest inside the ramp, starts there.
  crossing.reset();
  ASSERT_EQ(crossing.buildRows(model, data, {still(0.3, 9)}, rest, rows, rhs), 1);
  EXPECT_NEAR(rhs[0], -0.075, 1e-12);
  // A pair first seen inside d_S latches its P (0) as before, and keeps it in the ramp.
  Vpcm inside(model, o, kDt);
  ASSERT_EQ(inside.buildRows(model, data, {still(0.15, 10)}, rest, rows, rhs), 1);
  ASSERT_EQ(inside.buildRows(model, data, {still(0.3, 10)}, rest, rows, rhs), 1);
  EXPECT_NEAR(rhs[0], 0.0, 1e-12);
  // paper_with_recovery starts the same way.
  o.law = SmoothingLaw::kPaperWithRecovery;
  Vpcm recovering(model, o, kDt);
  ASSERT_EQ(recovering.buildRows(model, data, {still(0.3, 11)}, rest, rows, rhs), 1);
  EXPECT_NEAR(rhs[0], -0.075, 1e-12);
}

TEST_F(VpcmTest, LatchIsForgottenWhenThePairLeaves) {
  VpcmOptions o;
  Vpcm vpcm(model, o, kDt);
  const Eigen::Vector4d approaching(0, 0, -1.0, 0), slower(0, 0, -0.1, 0);
  ASSERT_EQ(vpcm.buildRows(model, data, {witnessAt(0.35)}, approaching, rows, rhs), 1);
  const double first = rhs[0];
  vpcm.buildRows(model, data, {}, approaching, rows, rhs);  // gone for a cycle
  ASSERT_EQ(vpcm.buildRows(model, data, {witnessAt(0.35)}, slower, rows, rhs), 1);
  EXPECT_GT(rhs[0], first);  // latched anew from the slower approach
}

TEST_F(VpcmTest, RecoveryPushesOutInsideTheSafetyDistance) {
  VpcmOptions o;
  o.law = SmoothingLaw::kPaperWithRecovery;
  o.recovery_gain = 3.0;
  Vpcm vpcm(model, o, kDt);
  ASSERT_EQ(vpcm.buildRows(model, data, {witnessAt(0.15)}, Eigen::Vector4d::Zero(), rows, rhs), 1);
  EXPECT_NEAR(rhs[0] - 0.2, 3.0 * (0.2 - 0.15), 1e-12);
}

TEST_F(VpcmTest, NearestFirstAndAtMostMaxRows) {
  VpcmOptions o;
  o.law = SmoothingLaw::kVelocityDamper;
  o.max_rows = 2;
  Vpcm vpcm(model, o, kDt);
  const std::vector<Witness> ws = {witnessAt(0.5, 1), witnessAt(0.1, 2), witnessAt(0.3, 3),
                                   witnessAt(0.9, 4)};
  ASSERT_EQ(vpcm.buildRows(model, data, ws, Eigen::Vector4d::Zero(), rows, rhs), 2);
  EXPECT_EQ(vpcm.witnessOfRow(0), 1);
  EXPECT_EQ(vpcm.witnessOfRow(1), 2);
}

TEST_F(VpcmTest, BadOptionsAndWitnesses) {
  VpcmOptions o;
  o.sigma2 = 0.1;  // below σ1
  EXPECT_THROW(o.validate(), InputError);
  o = {};
  o.safety_distance = -1;
  EXPECT_THROW(o.validate(), InputError);
  Vpcm vpcm(model, {}, kDt);
  Witness bad = witnessAt(0.3);
  bad.link = 99;
  EXPECT_THROW(vpcm.buildRows(model, data, {bad}, Eigen::Vector4d::Zero(), rows, rhs), InputError);
}

// The case on irk7: the arm at rest with a sphere inside the ramp of its last link's
// capsule, the task pushing the tool into the sphere. The clearance falls toward d_S (the paper's
// P_C = P = 0 held it at its start) and never below d_S.
TEST(VpcmRun, AnArmAtRestNearAnObstacleMayApproachItToTheSafetyDistanceAndNoCloser) {
  const RobotModel model = test::loadIrk7();
  KinematicsData data(model);
  const Eigen::VectorXd q0 = test::irk7SampleQ();
  forwardKinematics(model, data, q0);
  const Eigen::Isometry3d A = linkPose(data, model.tipLink());
  // A sphere 0.3 m ahead of the tool along +y, sized so that link 7's capsule starts at
  // d_S + 0.6 σ1 = 0.11 m from it.
  test::MovingSphere sphere;
  sphere.center0 = A.translation() + Eigen::Vector3d(0, 0.3, 0);
  sphere.radius = 0;
  const int link7 = model.requireLink("irk7_link7");
  const auto distanceOfLink7 = [&](const std::vector<Witness>& ws) {
    for (const Witness& w : ws) {
      if (w.link == link7) return w.distance;
    }
    return 1e9;
  };
  std::vector<Witness> witnesses;
  test::sphereWitnesses({sphere})(0.0, model, data, witnesses);
  sphere.radius = distanceOfLink7(witnesses) - 0.11;
  ASSERT_GT(sphere.radius, 0.05);
  const WitnessProvider provider = test::sphereWitnesses({sphere});
  Eigen::Isometry3d B = A;
  B.translation() += Eigen::Vector3d(0, 0.3, 0);  // into the sphere's centre
  const WaypointTrajectory line({0.0, 2.0}, {A, B});
  const ControllerOptions o = test::sphereSceneOptions();
  Controller controller(model, o);
  Eigen::VectorXd q = q0, qdot = Eigen::VectorXd::Zero(7);
  double start = 0.0, closest = 1e9, closest_any = 1e9;
  for (int k = 0; k < 2000; ++k) {
    const double t = k * o.dt;
    forwardKinematics(model, data, q);
    witnesses.clear();
    provider(t, model, data, witnesses);
    if (k == 0) start = distanceOfLink7(witnesses);
    closest = std::min(closest, distanceOfLink7(witnesses));
    for (const Witness& w : witnesses) closest_any = std::min(closest_any, w.distance);
    const StepResult& r = controller.step(q, qdot, line.sample(t), witnesses);
    ASSERT_NE(r.rung, Rung::kBrake) << "t " << t;
    qdot = r.qdot;
    q += o.dt * qdot;
  }
  ASSERT_NEAR(start, 0.11, 1e-9);
  EXPECT_LT(closest, 0.05 + 0.25 * 0.1) << "the clearance stayed near its start value";
  EXPECT_GE(closest_any, 0.05 - 1e-3);
}

}  // namespace
}  // namespace irk
