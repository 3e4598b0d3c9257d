// VPCM rows (eq. 17–19) and their smoothing laws.

#include "irk/vpcm.hpp"

#include <gtest/gtest.h>

#include "irk/errors.hpp"
#include "robots.hpp"
#include "support/planar_scene.hpp"

namespace irk {
namespace {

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
  Vpcm vpcm(model, o);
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
  Vpcm vpcm(model, o);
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
  Vpcm vpcm(model, o);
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
  Vpcm fresh(model, o);
  ASSERT_EQ(fresh.buildRows(model, data, {witnessAt(0.35, 9)}, -approaching, rows, rhs), 1);
  EXPECT_NEAR(rhs[0] - 0.2, 0.0, 1e-12);
}

TEST_F(VpcmTest, LatchIsForgottenWhenThePairLeaves) {
  VpcmOptions o;
  Vpcm vpcm(model, o);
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
  Vpcm vpcm(model, o);
  ASSERT_EQ(vpcm.buildRows(model, data, {witnessAt(0.15)}, Eigen::Vector4d::Zero(), rows, rhs), 1);
  EXPECT_NEAR(rhs[0] - 0.2, 3.0 * (0.2 - 0.15), 1e-12);
}

TEST_F(VpcmTest, NearestFirstAndAtMostMaxRows) {
  VpcmOptions o;
  o.law = SmoothingLaw::kVelocityDamper;
  o.max_rows = 2;
  Vpcm vpcm(model, o);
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
  Vpcm vpcm(model, {});
  Witness bad = witnessAt(0.3);
  bad.link = 99;
  EXPECT_THROW(vpcm.buildRows(model, data, {bad}, Eigen::Vector4d::Zero(), rows, rhs), InputError);
}

}  // namespace
}  // namespace irk
