// OTMM (eq. 20–21) and DLS (eq. 22).

#include "irk/otmm.hpp"

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <random>

#include "irk/errors.hpp"
#include "support/test_support.hpp"

namespace irk {
namespace {

using test::CompareMatrices;

// A task Jacobian with prescribed singular values (n×m) and random singular vectors.
Eigen::MatrixXd withSingularValues(const Eigen::VectorXd& sigma, int m, std::mt19937& rng,
                                   Eigen::MatrixXd* U_out = nullptr) {
  const int n = static_cast<int>(sigma.size());
  std::normal_distribution<double> N(0.0, 1.0);
  const Eigen::MatrixXd A = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return N(rng); });
  const Eigen::MatrixXd B = Eigen::MatrixXd::NullaryExpr(m, m, [&] { return N(rng); });
  const Eigen::MatrixXd U = Eigen::HouseholderQR<Eigen::MatrixXd>(A).householderQ();
  const Eigen::MatrixXd V = Eigen::HouseholderQR<Eigen::MatrixXd>(B).householderQ();
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(n, m);
  for (int i = 0; i < n; ++i) S(i, i) = sigma[i];
  if (U_out) *U_out = U;
  return U * S * V.transpose();
}

const bool kLinear[6] = {false, false, false, false, false, false};

TEST(Otmm, NothingIsRemovedAboveSigmaS) {
  std::mt19937 rng(1);
  Otmm otmm;
  OtmmOptions o;
  Eigen::VectorXd xdot = Eigen::VectorXd::Random(6), out(6);
  const Eigen::MatrixXd J = withSingularValues((Eigen::VectorXd(6) << 2, 1.5, 1, 0.5, 0.2, 0.051).finished(), 7, rng);
  otmm.modify(o, J, kLinear, xdot, out);
  EXPECT_EQ(otmm.numModified(), 0);
  EXPECT_TRUE(CompareMatrices(out, xdot, 1e-14));
  EXPECT_NEAR(otmm.sigmaMin(), 0.051, 1e-12);
}

TEST(Otmm, TheWholeSingularComponentIsRemovedAtZero) {
  std::mt19937 rng(2);
  Otmm otmm;
  OtmmOptions o;
  Eigen::MatrixXd U;
  const Eigen::MatrixXd J =
      withSingularValues((Eigen::VectorXd(6) << 2, 1.5, 1, 0.5, 0.0, 0.0).finished(), 7, rng, &U);
  const Eigen::VectorXd xdot = Eigen::VectorXd::Random(6);
  Eigen::VectorXd out(6);
  otmm.modify(o, J, kLinear, xdot, out);
  EXPECT_EQ(otmm.numModified(), 2);  // every direction at or below σ_s, not only the smallest
  // ẋ_R has no component along the two null directions, and keeps the others.
  EXPECT_NEAR(U.col(4).dot(out), 0.0, 1e-9);
  EXPECT_NEAR(U.col(5).dot(out), 0.0, 1e-9);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(U.col(i).dot(out), U.col(i).dot(xdot), 1e-9);
  // So J q̇ = ẋ_R is solvable although J is rank deficient.
  const Eigen::VectorXd qdot = J.jacobiSvd(Eigen::ComputeThinU | Eigen::ComputeThinV).solve(out);
  EXPECT_TRUE(CompareMatrices(J * qdot, out, 1e-9));
}

TEST(Otmm, ContinuousAtSigmaSAndScaledByTheCubeRootBelow) {
  std::mt19937 rng(3);
  Otmm otmm;
  OtmmOptions o;
  Eigen::MatrixXd U;
  const Eigen::VectorXd xdot = Eigen::VectorXd::Random(6);
  Eigen::VectorXd out(6), previous(6);
  bool first = true;
  const Eigen::MatrixXd J0 = withSingularValues(Eigen::VectorXd::Ones(6), 7, rng, &U);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(J0, Eigen::ComputeFullV);
  for (double s = 0.0501; s >= 0.0499; s -= 0.00001) {
    Eigen::VectorXd sigma = Eigen::VectorXd::Ones(6);
    sigma[5] = s;
    Eigen::MatrixXd S = Eigen::MatrixXd::Zero(6, 7);
    S.diagonal() = sigma;
    const Eigen::MatrixXd J = U * S * svd.matrixV().transpose();
    otmm.modify(o, J, kLinear, xdot, out);
    if (!first) EXPECT_LT((out - previous).norm(), 1e-3) << "sigma " << s;
    previous = out;
    first = false;
  }
  // Below σ_s the component is scaled by exactly p(σ) = (σ/σ_s)^(1/3).
  Eigen::VectorXd sigma = Eigen::VectorXd::Ones(6);
  sigma[5] = 0.05 / 8;  // p = 1/2
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(6, 7);
  S.diagonal() = sigma;
  otmm.modify(o, U * S * svd.matrixV().transpose(), kLinear, xdot, out);
  EXPECT_NEAR(U.col(5).dot(out), 0.5 * U.col(5).dot(xdot), 1e-9);
  EXPECT_NEAR(otmmFactor(0.05 / 8, 0.05, 3.0), 0.5, 1e-12);
  EXPECT_EQ(otmmFactor(0.0, 0.05, 3.0), 0.0);
  EXPECT_EQ(otmmFactor(0.05, 0.05, 3.0), 1.0);
}

TEST(Otmm, TaskScalingMakesAngularRowsCommensurate) {
  // J = diag(1, 0.01): with L = 1 the angular row's σ = 0.01 is below σ_s and is cut; with L = 10
  // the scaled σ = 0.1 is above σ_s and the task is kept.
  Eigen::MatrixXd J(2, 2);
  J << 1, 0, 0, 0.01;
  const bool angular[2] = {false, true};
  Otmm otmm;
  OtmmOptions o;
  Eigen::Vector2d xdot(1, 1), out;
  otmm.modify(o, J, angular, xdot, out);
  EXPECT_LT(out[1], 1.0);
  o.characteristic_length = 10.0;
  otmm.modify(o, J, angular, xdot, out);
  EXPECT_TRUE(CompareMatrices(out, xdot, 1e-12));
  EXPECT_NEAR(otmm.sigmaMin(), 0.1, 1e-12);
}

TEST(Otmm, DisabledLeavesTheTaskAndStillReportsSigma) {
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(2, 3);
  J(0, 0) = 1;
  Otmm otmm;
  OtmmOptions o;
  o.enabled = false;
  Eigen::Vector2d xdot(1, 1), out;
  otmm.modify(o, J, kLinear, xdot, out);
  EXPECT_TRUE(CompareMatrices(out, xdot, 0.0));
  EXPECT_EQ(otmm.sigmaMin(), 0.0);
}

TEST(Otmm, DampedLeastSquaresMatchesItsClosedFormAndTheAdaptiveLaw) {
  std::mt19937 rng(4);
  const Eigen::MatrixXd J = withSingularValues((Eigen::VectorXd(3) << 1, 0.3, 0.01).finished(), 5, rng);
  const Eigen::VectorXd xdot = Eigen::VectorXd::Random(3);
  Eigen::VectorXd qdot(5);
  dampedLeastSquares(J, xdot, 0.01, qdot);
  const Eigen::VectorXd ref =
      J.transpose() * (J * J.transpose() + 0.01 * Eigen::MatrixXd::Identity(3, 3)).inverse() * xdot;
  EXPECT_TRUE(CompareMatrices(qdot, ref, 1e-10));
  EXPECT_EQ(adaptiveDamping(0.06, 0.05, 0.1), 0.0);
  EXPECT_NEAR(adaptiveDamping(0.0, 0.05, 0.1), 0.1, 1e-15);
  EXPECT_NEAR(adaptiveDamping(0.025, 0.05, 0.1), 0.075, 1e-15);
}

TEST(Otmm, BadOptionsAndSizes) {
  OtmmOptions o;
  o.sigma_s = 0;
  EXPECT_THROW(o.validate(), InputError);
  o = {};
  o.kappa = -1;
  EXPECT_THROW(o.validate(), InputError);
  Otmm otmm;
  Eigen::MatrixXd J(7, 7);
  Eigen::VectorXd x(7), out(7);
  EXPECT_THROW(otmm.modify({}, J, kLinear, x, out), InputError);
}

TEST(Otmm, ModifyDoesNotAllocate) {
  IRK_REQUIRE_ALLOCATION_COUNTER();
  std::mt19937 rng(5);
  const Eigen::MatrixXd J = withSingularValues((Eigen::VectorXd(6) << 2, 1, 0.5, 0.04, 0.01, 0).finished(), 7, rng);
  Otmm otmm;
  Eigen::VectorXd xdot = Eigen::VectorXd::Random(6), out(6);
  otmm.modify({}, J, kLinear, xdot, out);
  test::beginCountingAllocations();
  for (int k = 0; k < 10; ++k) otmm.modify({}, J, kLinear, xdot, out);
  EXPECT_EQ(test::endCountingAllocations(), 0);
}

}  // namespace
}  // namespace irk
