// Forward kinematics and Jacobians: finite differences, Orocos KDL, closed forms, no allocation.

#include "irk/kinematics.hpp"

#include <gtest/gtest.h>

#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <random>

#include "irk/errors.hpp"
#include "irk/rotation.hpp"
#include "robots.hpp"
#include "kdl_chain.hpp"

namespace irk {
namespace {

using test::CompareMatrices;

RobotModel load(const test::RobotCase& c) {
  ModelOptions options;
  options.base_link = c.base;
  options.tip_link = c.tip;
  return RobotModel::fromUrdfFile(c.urdf, options);
}

// A random configuration inside the limits (continuous joints: within ±π).
Eigen::VectorXd randomQ(const RobotModel& model, std::mt19937& rng) {
  Eigen::VectorXd q(model.numJoints());
  for (int i = 0; i < model.numJoints(); ++i) {
    const JointLimits& l = model.joints()[i].limits;
    const double lo = std::isfinite(l.lower) ? l.lower : -M_PI;
    const double hi = std::isfinite(l.upper) ? l.upper : M_PI;
    q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

// Central differences of a link frame at an offset: linear part from positions, angular part from
// log(R(q+h) R(q−h)ᵀ) / 2h.
Eigen::MatrixXd numericFrameJacobian(const RobotModel& model, int link, const Eigen::Vector3d& p_L,
                                     const Eigen::VectorXd& q, double h) {
  KinematicsData plus(model), minus(model);
  Eigen::MatrixXd J(6, model.numJoints());
  for (int j = 0; j < model.numJoints(); ++j) {
    Eigen::VectorXd qp = q, qm = q;
    qp[j] += h;
    qm[j] -= h;
    forwardKinematics(model, plus, qp);
    forwardKinematics(model, minus, qm);
    const Eigen::Isometry3d& Xp = linkPose(plus, link);
    const Eigen::Isometry3d& Xm = linkPose(minus, link);
    J.block<3, 1>(0, j) = (Xp * p_L - Xm * p_L) / (2 * h);
    J.block<3, 1>(3, j) = logSO3(Xp.linear() * Xm.linear().transpose()) / (2 * h);
  }
  return J;
}

TEST(Kinematics, JacobiansMatchCentralFiniteDifferencesOnEveryRobot) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> offset(-0.2, 0.2);
  for (const test::RobotCase& c : test::allRobots()) {
    SCOPED_TRACE(c.name);
    const RobotModel model = load(c);
    KinematicsData data(model);
    Eigen::MatrixXd J6(6, model.numJoints()), J3(3, model.numJoints()), J3w(3, model.numJoints());
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::VectorXd q = randomQ(model, rng);
      forwardKinematics(model, data, q);
      // The tip frame with a random offset, and a random point on a random link.
      const Eigen::Vector3d p_L(offset(rng), offset(rng), offset(rng));
      frameJacobian(model, data, model.tipLink(), p_L, J6);
      EXPECT_TRUE(CompareMatrices(J6, numericFrameJacobian(model, model.tipLink(), p_L, q, 1e-6),
                                  1e-6));
      const int link = std::uniform_int_distribution<int>(
          0, static_cast<int>(model.links().size()) - 1)(rng);
      pointJacobian(model, data, link, p_L, J3);
      EXPECT_TRUE(CompareMatrices(
          J3, numericFrameJacobian(model, link, p_L, q, 1e-6).topRows(3), 1e-6))
          << model.links()[link].name;
      pointJacobianWorld(model, data, link, linkPose(data, link) * p_L, J3w);
      EXPECT_TRUE(CompareMatrices(J3w, J3, 1e-12));
    }
  }
  IRK_SKIPPED_WITHOUT_SHARED("the real robots");
}

TEST(Kinematics, JacobianTimesVelocityIsTheFrameTwist) {
  // J q̇ against the twist obtained by integrating q along q̇ for a tiny step.
  std::mt19937 rng(11);
  for (const test::RobotCase& c : test::allRobots()) {
    SCOPED_TRACE(c.name);
    const RobotModel model = load(c);
    KinematicsData a(model), b(model);
    Eigen::MatrixXd J(6, model.numJoints());
    const Eigen::VectorXd q = randomQ(model, rng);
    const Eigen::VectorXd qdot = Eigen::VectorXd::Random(model.numJoints());
    const double h = 1e-7;
    forwardKinematics(model, a, q - 0.5 * h * qdot);
    forwardKinematics(model, b, q + 0.5 * h * qdot);
    Eigen::Matrix<double, 6, 1> twist;
    const Eigen::Isometry3d& Xa = linkPose(a, model.tipLink());
    const Eigen::Isometry3d& Xb = linkPose(b, model.tipLink());
    twist << (Xb.translation() - Xa.translation()) / h,
        logSO3(Xb.linear() * Xa.linear().transpose()) / h;
    KinematicsData mid(model);
    forwardKinematics(model, mid, q);
    frameJacobian(model, mid, model.tipLink(), Eigen::Vector3d::Zero(), J);
    EXPECT_TRUE(CompareMatrices(J * qdot, twist, 1e-6));
  }
  IRK_SKIPPED_WITHOUT_SHARED("the real robots");
}

TEST(Kinematics, AgreesWithOrocosKdlOnTheRealRobots) {
  IRK_REQUIRE_SHARED();
  std::mt19937 rng(3);
  for (const test::RobotCase& c : test::allRobots()) {
    SCOPED_TRACE(c.name);
    const RobotModel model = load(c);
    const std::string base = model.links()[model.baseLink()].name;
    const KDL::Chain chain = reference::kdlChainFromUrdf(c.urdf, base, c.tip);
    ASSERT_EQ(static_cast<int>(chain.getNrOfJoints()), model.numJoints());
    KDL::ChainFkSolverPos_recursive fk(chain);
    KDL::ChainJntToJacSolver jac(chain);
    KinematicsData data(model);
    Eigen::MatrixXd J(6, model.numJoints());
    for (int trial = 0; trial < 50; ++trial) {
      const Eigen::VectorXd q = randomQ(model, rng);
      KDL::JntArray q_kdl(chain.getNrOfJoints());
      q_kdl.data = q;
      KDL::Frame frame;
      ASSERT_GE(fk.JntToCart(q_kdl, frame), 0);
      KDL::Jacobian J_kdl(chain.getNrOfJoints());
      ASSERT_GE(jac.JntToJac(q_kdl, J_kdl), 0);

      forwardKinematics(model, data, q);
      const Eigen::Isometry3d& X = linkPose(data, model.tipLink());
      Eigen::Matrix4d T_kdl;
      for (int r = 0; r < 3; ++r) {
        for (int col = 0; col < 3; ++col) T_kdl(r, col) = frame.M(r, col);
        T_kdl(r, 3) = frame.p(r);
      }
      T_kdl.row(3) << 0, 0, 0, 1;
      EXPECT_TRUE(CompareMatrices(X.matrix(), T_kdl, 1e-9));
      frameJacobian(model, data, model.tipLink(), Eigen::Vector3d::Zero(), J);
      EXPECT_TRUE(CompareMatrices(J, J_kdl.data, 1e-9));
    }
  }
}

TEST(Kinematics, PlanarArmsMatchClosedFormForwardKinematics) {
  std::mt19937 rng(5);
  for (const auto& [name, lengths] :
       {std::pair<std::string, std::vector<double>>{"planar4", {1, 0.8, 0.8, 0.6}},
        {"planar6", {1, 1, 1, 1, 1, 1}}}) {
    SCOPED_TRACE(name);
    ModelOptions options;
    options.tip_link = "tip";
    const RobotModel model =
        RobotModel::fromUrdfFile(test::projectDir() + "/robots/" + name + "/" + name + ".urdf",
                                 options);
    KinematicsData data(model);
    for (int trial = 0; trial < 100; ++trial) {
      const Eigen::VectorXd q = randomQ(model, rng);
      forwardKinematics(model, data, q);
      double x = 0, y = 0, phi = 0;
      for (std::size_t i = 0; i < lengths.size(); ++i) {
        phi += q[static_cast<Eigen::Index>(i)];
        x += lengths[i] * std::cos(phi);
        y += lengths[i] * std::sin(phi);
      }
      const Eigen::Isometry3d& X = linkPose(data, model.tipLink());
      EXPECT_NEAR(X.translation().x(), x, 1e-12);
      EXPECT_NEAR(X.translation().y(), y, 1e-12);
      EXPECT_NEAR(X.translation().z(), 0.0, 1e-12);
      EXPECT_NEAR(logSO3(X.linear()).z(), std::remainder(phi, 2 * M_PI), 1e-9);
      // Closed-form Jacobian of the tip position: ∂x/∂q_j = −Σ_{i≥j} l_i sin φ_i, ∂y/∂q_j = Σ l_i cos φ_i.
      Eigen::MatrixXd J(3, model.numJoints());
      pointJacobian(model, data, model.tipLink(), Eigen::Vector3d::Zero(), J);
      Eigen::MatrixXd J_ref = Eigen::MatrixXd::Zero(3, model.numJoints());
      double phi_i = 0;
      for (std::size_t i = 0; i < lengths.size(); ++i) {
        phi_i += q[static_cast<Eigen::Index>(i)];
        for (std::size_t j = 0; j <= i; ++j) {
          J_ref(0, static_cast<Eigen::Index>(j)) -= lengths[i] * std::sin(phi_i);
          J_ref(1, static_cast<Eigen::Index>(j)) += lengths[i] * std::cos(phi_i);
        }
      }
      EXPECT_TRUE(CompareMatrices(J, J_ref, 1e-12));
    }
  }
}

TEST(Kinematics, LinksOffTheJointAxisMoveWithTheirBody) {
  // Every link's Jacobian columns beyond its body are zero, and joints before it are not all zero.
  for (const test::RobotCase& c : test::allRobots()) {
    SCOPED_TRACE(c.name);
    const RobotModel model = load(c);
    KinematicsData data(model);
    forwardKinematics(model, data, model.neutralConfiguration());
    Eigen::MatrixXd J(6, model.numJoints());
    for (int k = 0; k < static_cast<int>(model.links().size()); ++k) {
      frameJacobian(model, data, k, Eigen::Vector3d(0.1, 0.2, 0.3), J);
      const int body = model.links()[k].body;
      if (body + 1 < model.numJoints()) {
        EXPECT_TRUE(J.rightCols(model.numJoints() - body - 1).isZero(0.0)) << model.links()[k].name;
      }
      if (body >= 0) EXPECT_GT(J.leftCols(body + 1).norm(), 0.0) << model.links()[k].name;
    }
  }
  IRK_SKIPPED_WITHOUT_SHARED("the real robots");
}

TEST(Kinematics, AllocationCounterSeesAllocations) {
  IRK_REQUIRE_ALLOCATION_COUNTER();
  // Guards the no-allocation test below against a counter that cannot count.
  test::beginCountingAllocations();
  auto* p = new std::vector<double>(100);
  Eigen::MatrixXd m(10, 10);
  const long n = test::endCountingAllocations();
  delete p;
  EXPECT_GE(n, 3);
  (void)m;
}

TEST(Kinematics, UpdateAndJacobiansDoNotAllocate) {
  IRK_REQUIRE_ALLOCATION_COUNTER();
  for (const test::RobotCase& c : test::allRobots()) {
    SCOPED_TRACE(c.name);
    const RobotModel model = load(c);
    KinematicsData data(model);
    Eigen::MatrixXd J6(6, model.numJoints()), J3(3, model.numJoints());
    const Eigen::VectorXd q = model.neutralConfiguration();
    const Eigen::Vector3d p(0.1, 0.0, 0.05);
    test::beginCountingAllocations();
    for (int i = 0; i < 10; ++i) {
      forwardKinematics(model, data, q);
      frameJacobian(model, data, model.tipLink(), p, J6);
      pointJacobian(model, data, 0, p, J3);
      pointJacobianWorld(model, data, model.tipLink(), p, J3);
    }
    EXPECT_EQ(test::endCountingAllocations(), 0);
  }
  IRK_SKIPPED_WITHOUT_SHARED("the real robots");
}

TEST(Kinematics, BadSizesAndIndicesThrow) {
  const test::RobotCase c = test::projectRobots().back();
  const RobotModel model = load(c);
  KinematicsData data(model);
  EXPECT_THROW(forwardKinematics(model, data, Eigen::VectorXd::Zero(3)), InputError);
  forwardKinematics(model, data, Eigen::VectorXd::Zero(7));
  Eigen::MatrixXd wrong(6, 6), J(6, 7);
  EXPECT_THROW(frameJacobian(model, data, model.tipLink(), Eigen::Vector3d::Zero(), wrong),
               InputError);
  EXPECT_THROW(frameJacobian(model, data, 999, Eigen::Vector3d::Zero(), J), InputError);
  EXPECT_THROW(frameJacobian(model, data, -1, Eigen::Vector3d::Zero(), J), InputError);
  const RobotModel other = load(test::projectRobots().front());
  EXPECT_THROW(forwardKinematics(other, data, Eigen::VectorXd::Zero(4)), InputError);
}

}  // namespace
}  // namespace irk
