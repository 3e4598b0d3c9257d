// OTMM (eq. 20–21) and DLS (eq. 22).

#include "irk/otmm.hpp"

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <algorithm>
#include <random>

#include "irk/errors.hpp"
#include "irk/kinematics.hpp"
#include "irk/model.hpp"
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

// The warm-started decomposition (from the last call's eigenvectors) against the one from scratch,
// call by call, on irk7's tip Jacobian (6×7, angular rows scaled by L) along a path of 1 ms steps.
// Everything OTMM gives and everything it uses agree to 1e-10: the singular values in their
// (ascending) order, σ_min, which directions are modified, ẋ_R, and each eigenvector up to its
// sign (OTMM uses u uᵀ only), where its eigenvalue is apart from its neighbours (within a cluster
// an eigenvector is not defined; OTMM's result then is, and is compared).
struct WarmAgainstCold {
  RobotModel model = [] {
    ModelOptions options;
    options.tip_link = "irk7_tool0";
    return RobotModel::fromUrdfFile(test::projectDir() + "/robots/irk7/irk7.urdf", options);
  }();
  KinematicsData data{model};
  OtmmOptions options;
  Otmm warm, cold;
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(6, 7);
  const bool angular[6] = {false, false, false, true, true, true};
  int calls = 0, warm_calls = 0, modifying_calls = 0;
  double smallest_sigma = 1e300, worst_cold_error = 0.0;

  // OTMM's ẋ_R in long double (64-bit mantissa) for J.
  Eigen::VectorXd exactOutput(const Eigen::VectorXd& xdot) const {
    using Long = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
    Long S = Long::Identity(6, 6);
    for (int i = 3; i < 6; ++i) S(i, i) = options.characteristic_length;
    const Long SJ = S * J.cast<long double>();
    const Long M = SJ * SJ.transpose();
    Eigen::SelfAdjointEigenSolver<Long> eigen(M);
    Eigen::Matrix<long double, Eigen::Dynamic, 1> x = S * xdot.cast<long double>();
    for (int i = 0; i < 6; ++i) {
      const long double lambda = eigen.eigenvalues()[i];
      const long double sigma = lambda <= 0.0L ? 0.0L : std::sqrt(lambda);
      if (sigma > options.sigma_s) break;
      const long double keep = std::pow(sigma / options.sigma_s, 1.0L / options.kappa);
      x -= (1.0L - keep) * eigen.eigenvectors().col(i).dot(x) * eigen.eigenvectors().col(i);
    }
    return (S.inverse() * x).cast<double>();
  }

  void compareAt(const Eigen::VectorXd& q, const Eigen::VectorXd& xdot) {
    forwardKinematics(model, data, q);
    frameJacobian(model, data, model.tipLink(), Eigen::Vector3d::Zero(), J);
    Eigen::VectorXd out_warm(6), out_cold(6);
    warm.modify(options, J, angular, xdot, out_warm);
    cold.clearWarmStart();
    cold.modify(options, J, angular, xdot, out_cold);
    ASSERT_FALSE(cold.lastWasWarm());
    ++calls;
    warm_calls += warm.lastWasWarm();
    modifying_calls += cold.numModified() > 0;
    smallest_sigma = std::min(smallest_sigma, cold.sigmaMin());
    const auto& sw = warm.singularValues();
    const auto& sc = cold.singularValues();
    ASSERT_TRUE(CompareMatrices(sw, sc, 1e-10)) << "call " << calls;
    ASSERT_EQ(warm.sigmaMin(), sw[0]);
    ASSERT_EQ(warm.numModified(), cold.numModified()) << "call " << calls;
    // Near σ = 0, p(σ) = (σ/σ_s)^(1/3) amplifies round-off: there ẋ_R from scratch is itself only
    // as close as this to the exact one (long double), and the warm one may differ by that.
    const double cold_error = (out_cold - exactOutput(xdot)).lpNorm<Eigen::Infinity>();
    worst_cold_error = std::max(worst_cold_error, cold_error);
    // At a singularity itself an eigenvalue is round-off of either sign, of size n ε ‖M‖_F in any
    // decomposition, and p(σ) turns σ = √(n ε ‖M‖_F) into a share (σ/σ_s)^(1/κ) of ẋ along it.
    const double m_norm = std::sqrt(sc.array().pow(4).sum());
    const double roundoff_sigma = std::sqrt(6 * std::numeric_limits<double>::epsilon() * m_norm);
    const double amplified = 2.0 * std::pow(roundoff_sigma / options.sigma_s, 1.0 / options.kappa) * xdot.norm();
    ASSERT_TRUE(CompareMatrices(out_warm, out_cold, 1e-10 + std::max(4.0 * cold_error, amplified))) << "call " << calls;
    const double gap = 1e-3 * sc.maxCoeff() * sc.maxCoeff();
    for (int i = 0; i < 6; ++i) {
      const double lambda = sc[i] * sc[i];
      if (i > 0 && lambda - sc[i - 1] * sc[i - 1] < gap) continue;
      if (i < 5 && sc[i + 1] * sc[i + 1] - lambda < gap) continue;
      const auto uw = warm.directions().col(i), uc = cold.directions().col(i);
      ASSERT_NEAR(std::abs(uw.dot(uc)), 1.0, 1e-10) << "call " << calls << " direction " << i;
      ASSERT_NEAR(uw.norm(), 1.0, 1e-12) << "call " << calls;
    }
  }
};

TEST(Otmm, WarmStartEqualsTheDecompositionFromScratchOnRandomWalks) {
  WarmAgainstCold c;
  c.options.characteristic_length = 0.3;
  c.options.sigma_s = 0.2;  // some walks come below it
  for (unsigned seed = 1; seed <= 4; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> U(-1.0, 1.0);
    Eigen::VectorXd q = Eigen::VectorXd::NullaryExpr(7, [&] { return 2.0 * U(rng); });
    Eigen::VectorXd qdot = Eigen::VectorXd::Zero(7);
    c.warm.clearWarmStart();
    for (int k = 0; k < 3000; ++k) {
      // A velocity that wanders (up to about 2 rad/s a joint), integrated over 1 ms.
      for (int j = 0; j < 7; ++j) qdot[j] = std::clamp(qdot[j] + 0.2 * U(rng), -2.0, 2.0);
      q += 1e-3 * qdot;
      const Eigen::VectorXd xdot = Eigen::VectorXd::NullaryExpr(6, [&] { return U(rng); });
      c.compareAt(q, xdot);
      if (HasFatalFailure()) return;
    }
  }
  EXPECT_GT(c.warm_calls, 0.99 * c.calls);  // the warm path is the one compared
  EXPECT_GT(c.modifying_calls, 0);
}

TEST(Otmm, WarmStartEqualsTheDecompositionFromScratchThroughTheStretchedArm) {
  // q = 0 stretches irk7 straight up: the tip cannot move along the arm, and joints 1, 3, 5, 7
  // turn about the same line. The straight path from q_a to −q_a passes through it.
  WarmAgainstCold c;
  Eigen::VectorXd q_a(7);
  q_a << 0.4, -0.5, 0.3, 0.6, -0.2, 0.5, 0.1;
  const int steps = 2001;  // the middle one is q = 0 exactly
  for (int k = 0; k < steps; ++k) {
    const double t = 1.0 - 2.0 * k / (steps - 1.0);
    const Eigen::VectorXd xdot = (Eigen::VectorXd(6) << 0.1, -0.2, 0.3, 0.2, 0.1, -0.1).finished();
    c.compareAt(t * q_a, xdot);
    if (HasFatalFailure()) return;
  }
  EXPECT_GT(c.warm_calls, 0.99 * c.calls);
  EXPECT_LT(c.smallest_sigma, 1e-6);  // it went through the singularity
  EXPECT_GT(c.modifying_calls, 100);
}

TEST(Otmm, ClearingTheWarmStartGivesTheFirstCallsResultBitForBit) {
  std::mt19937 rng(6);
  const Eigen::MatrixXd J0 = withSingularValues((Eigen::VectorXd(6) << 2, 1, 0.5, 0.04, 0.01, 0.1).finished(), 7, rng);
  const Eigen::MatrixXd J1 = J0 + 1e-3 * Eigen::MatrixXd::Random(6, 7);
  const Eigen::VectorXd xdot = Eigen::VectorXd::Random(6);
  Otmm fresh, used;
  Eigen::VectorXd a(6), b(6);
  fresh.modify({}, J1, kLinear, xdot, a);
  used.modify({}, J0, kLinear, xdot, b);
  used.modify({}, J1, kLinear, xdot, b);
  EXPECT_TRUE(used.lastWasWarm());
  used.clearWarmStart();
  used.modify({}, J1, kLinear, xdot, b);
  EXPECT_FALSE(used.lastWasWarm());
  EXPECT_TRUE(CompareMatrices(a, b, 0.0));
  EXPECT_TRUE(CompareMatrices(fresh.singularValues(), used.singularValues(), 0.0));
}

TEST(Otmm, AJumpFarFromTheLastCallStillGivesTheDecompositionFromScratch) {
  // Unrelated Jacobians one after the other: the sweeps from the last eigenvectors may not
  // converge (then the decomposition is from scratch); either way the results agree.
  std::mt19937 rng(7);
  Otmm warm, cold;
  for (int k = 0; k < 50; ++k) {
    const Eigen::MatrixXd J = withSingularValues((Eigen::VectorXd(6) << 2, 1, 0.5, 0.04, 0.01, 0.1).finished(), 7, rng);
    const Eigen::VectorXd xdot = Eigen::VectorXd::Random(6);
    Eigen::VectorXd a(6), b(6);
    warm.modify({}, J, kLinear, xdot, a);
    cold.clearWarmStart();
    cold.modify({}, J, kLinear, xdot, b);
    EXPECT_TRUE(CompareMatrices(a, b, 1e-10)) << k;
    EXPECT_TRUE(CompareMatrices(warm.singularValues(), cold.singularValues(), 1e-10)) << k;
  }
}

TEST(Otmm, ModifyDoesNotAllocate) {
  IRK_REQUIRE_ALLOCATION_COUNTER();
  std::mt19937 rng(5);
  const Eigen::MatrixXd J = withSingularValues((Eigen::VectorXd(6) << 2, 1, 0.5, 0.04, 0.01, 0).finished(), 7, rng);
  Otmm otmm;
  Eigen::VectorXd xdot = Eigen::VectorXd::Random(6), out(6);
  otmm.modify({}, J, kLinear, xdot, out);
  const Eigen::MatrixXd dJ = 1e-4 * Eigen::MatrixXd::Random(6, 7);
  Eigen::MatrixXd Jk = J;
  test::beginCountingAllocations();
  for (int k = 0; k < 10; ++k) {
    Jk += dJ;
    otmm.modify({}, Jk, kLinear, xdot, out);
  }
  EXPECT_EQ(test::endCountingAllocations(), 0);
  EXPECT_TRUE(otmm.lastWasWarm());
}

}  // namespace
}  // namespace irk
