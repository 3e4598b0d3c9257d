// The dense QP solver as a library in its own right: KKT residuals on random problems, brute-force
// active-set enumeration, degenerate and infeasible cases, warm start, no allocation.

#include "irk/qp.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>

#include "irk/errors.hpp"
#include "support/test_support.hpp"

namespace irk {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Kkt {
  double stationarity = 0, primal = 0, dual = 0, complementarity = 0;
  double worst() const { return std::max({stationarity, primal, dual, complementarity}); }
};

// KKT residuals of a result, all in the problem's own units.
Kkt kktResiduals(const QpProblem& p, const QpResult& r) {
  Kkt k;
  const int n = p.numVariables();
  const auto A = p.A.topRows(p.num_equalities);
  const auto C = p.C.topRows(p.num_inequalities);
  const Eigen::VectorXd y = r.equality_multipliers.head(p.num_equalities);
  const Eigen::VectorXd z = r.inequality_multipliers.head(p.num_inequalities);
  const Eigen::VectorXd& w = r.bound_multipliers;
  const Eigen::VectorXd& x = r.x;
  k.stationarity =
      (p.H * x + p.g - A.transpose() * y - C.transpose() * z - w).lpNorm<Eigen::Infinity>();
  if (p.num_equalities > 0) {
    k.primal = (A * x - p.b.head(p.num_equalities)).lpNorm<Eigen::Infinity>();
  }
  const Eigen::VectorXd cx = C * x;
  for (int i = 0; i < p.num_inequalities; ++i) {
    k.primal = std::max({k.primal, p.c_lower[i] - cx[i], cx[i] - p.c_upper[i]});
    // z > 0 needs the lower side, z < 0 the upper side; the product with the slack must vanish.
    if (z[i] > 0) {
      k.dual = std::max(k.dual, p.c_lower[i] == -kInf ? z[i] : 0.0);
      if (p.c_lower[i] > -kInf) k.complementarity = std::max(k.complementarity, z[i] * (cx[i] - p.c_lower[i]));
    } else if (z[i] < 0) {
      k.dual = std::max(k.dual, p.c_upper[i] == kInf ? -z[i] : 0.0);
      if (p.c_upper[i] < kInf) k.complementarity = std::max(k.complementarity, -z[i] * (p.c_upper[i] - cx[i]));
    }
  }
  for (int j = 0; j < n; ++j) {
    k.primal = std::max({k.primal, p.lower[j] - x[j], x[j] - p.upper[j]});
    if (w[j] > 0) {
      k.dual = std::max(k.dual, p.lower[j] == -kInf ? w[j] : 0.0);
      if (p.lower[j] > -kInf) k.complementarity = std::max(k.complementarity, w[j] * (x[j] - p.lower[j]));
    } else if (w[j] < 0) {
      k.dual = std::max(k.dual, p.upper[j] == kInf ? -w[j] : 0.0);
      if (p.upper[j] < kInf) k.complementarity = std::max(k.complementarity, -w[j] * (p.upper[j] - x[j]));
    }
  }
  k.primal = std::max(k.primal, 0.0);
  return k;
}

// A random strictly convex problem of n variables with a known feasible point.
void randomFeasibleProblem(std::mt19937& rng, int n, int num_eq, int num_ineq, bool bounds,
                           QpProblem& p) {
  std::normal_distribution<double> N(0.0, 1.0);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  p.reset();
  Eigen::MatrixXd M(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) M(i, j) = N(rng);
  p.H = M.transpose() * M + 0.1 * Eigen::MatrixXd::Identity(n, n);
  for (int i = 0; i < n; ++i) p.g[i] = 3 * N(rng);
  Eigen::VectorXd x0(n);
  for (int i = 0; i < n; ++i) x0[i] = N(rng);
  Eigen::RowVectorXd row(n);
  for (int e = 0; e < num_eq; ++e) {
    for (int j = 0; j < n; ++j) row[j] = N(rng);
    p.addEquality(row, row.dot(x0));
  }
  for (int i = 0; i < num_ineq; ++i) {
    for (int j = 0; j < n; ++j) row[j] = N(rng);
    const double v = row.dot(x0);
    const double kind = U(rng);
    const double lo = kind < 0.66 ? v - 0.5 * U(rng) : -kInf;
    const double hi = kind > 0.33 ? v + 0.5 * U(rng) : kInf;
    p.addInequality(row, lo, hi);
  }
  if (bounds) {
    for (int j = 0; j < n; ++j) {
      if (U(rng) < 0.7) p.lower[j] = x0[j] - U(rng);
      if (U(rng) < 0.7) p.upper[j] = x0[j] + U(rng);
    }
  }
}

TEST(QpSolver, KktResidualsOnThousandsOfRandomFeasibleProblems) {
  std::mt19937 rng(42);
  int solved = 0;
  for (int n = 1; n <= 12; ++n) {
    const QpDimensions dims{n, n, 40};
    QpProblem p(dims);
    QpSolver solver(dims);
    for (int trial = 0; trial < 300; ++trial) {
      const int num_eq = std::uniform_int_distribution<int>(0, n - 1)(rng);
      const int num_ineq = std::uniform_int_distribution<int>(0, 40 - num_eq)(rng);
      randomFeasibleProblem(rng, n, num_eq, num_ineq, trial % 2 == 0, p);
      const QpResult& r = solver.solve(p, trial % 3 == 0);
      ASSERT_EQ(r.status, QpStatus::kOptimal) << "n=" << n << " trial " << trial;
      const Kkt k = kktResiduals(p, r);
      const double scale = 1.0 + p.g.lpNorm<Eigen::Infinity>() + p.H.lpNorm<Eigen::Infinity>();
      ASSERT_LT(k.worst(), 1e-9 * scale)
          << "n=" << n << " trial " << trial << ": stationarity " << k.stationarity << " primal "
          << k.primal << " dual " << k.dual << " complementarity " << k.complementarity;
      ++solved;
    }
  }
  EXPECT_EQ(solved, 3600);
}

// Brute force: every subset of the inequality rows as the active set; the optimum is the one
// feasible, dual-feasible KKT point (unique by strict convexity).
Eigen::VectorXd bruteForce(const Eigen::MatrixXd& H, const Eigen::VectorXd& g,
                           const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                           const Eigen::MatrixXd& G, const Eigen::VectorXd& h, bool& found) {
  // minimize ½xᵀHx + gᵀx s.t. Ax = b, Gx ≥ h.
  const int n = static_cast<int>(H.rows());
  const int me = static_cast<int>(A.rows()), mi = static_cast<int>(G.rows());
  found = false;
  Eigen::VectorXd best;
  double best_obj = kInf;
  for (int mask = 0; mask < (1 << mi); ++mask) {
    std::vector<int> act;
    for (int i = 0; i < mi; ++i)
      if (mask & (1 << i)) act.push_back(i);
    const int k = me + static_cast<int>(act.size());
    if (k > n) continue;
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + k, n + k);
    Eigen::VectorXd rhs(n + k);
    K.topLeftCorner(n, n) = H;
    rhs.head(n) = -g;
    for (int e = 0; e < me; ++e) {
      K.block(n + e, 0, 1, n) = A.row(e);
      K.block(0, n + e, n, 1) = -A.row(e).transpose();
      rhs[n + e] = b[e];
    }
    for (std::size_t a = 0; a < act.size(); ++a) {
      const int row = n + me + static_cast<int>(a);
      K.block(row, 0, 1, n) = G.row(act[a]);
      K.block(0, row, n, 1) = -G.row(act[a]).transpose();
      rhs[row] = h[act[a]];
    }
    Eigen::FullPivLU<Eigen::MatrixXd> lu(K);
    if (lu.rank() < n + k) continue;
    const Eigen::VectorXd sol = lu.solve(rhs);
    const Eigen::VectorXd x = sol.head(n);
    bool ok = true;
    for (std::size_t a = 0; a < act.size(); ++a) ok &= sol[n + me + static_cast<long>(a)] >= -1e-9;
    for (int i = 0; i < mi; ++i) ok &= G.row(i).dot(x) >= h[i] - 1e-9;
    if (!ok) continue;
    const double obj = 0.5 * x.dot(H * x) + g.dot(x);
    if (obj < best_obj) {
      best_obj = obj;
      best = x;
      found = true;
    }
  }
  return best;
}

TEST(QpSolver, AgreesWithBruteForceActiveSetEnumeration) {
  std::mt19937 rng(9);
  std::normal_distribution<double> N(0.0, 1.0);
  int compared = 0, infeasible = 0;
  for (int trial = 0; trial < 1500; ++trial) {
    const int n = 1 + trial % 4;
    const int me = std::uniform_int_distribution<int>(0, n - 1)(rng);
    const int mi = std::uniform_int_distribution<int>(1, 7)(rng);
    Eigen::MatrixXd M = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return N(rng); });
    const Eigen::MatrixXd H = M.transpose() * M + 0.2 * Eigen::MatrixXd::Identity(n, n);
    const Eigen::VectorXd g = Eigen::VectorXd::NullaryExpr(n, [&] { return 2 * N(rng); });
    const Eigen::MatrixXd A = Eigen::MatrixXd::NullaryExpr(me, n, [&] { return N(rng); });
    const Eigen::VectorXd b = Eigen::VectorXd::NullaryExpr(me, [&] { return N(rng); });
    const Eigen::MatrixXd G = Eigen::MatrixXd::NullaryExpr(mi, n, [&] { return N(rng); });
    // Right-hand sides not tied to a feasible point: some problems are infeasible.
    const Eigen::VectorXd h = Eigen::VectorXd::NullaryExpr(mi, [&] { return N(rng); });
    bool found = false;
    const Eigen::VectorXd ref = bruteForce(H, g, A, b, G, h, found);

    QpProblem p({n, me, mi});
    p.H = H;
    p.g = g;
    for (int e = 0; e < me; ++e) p.addEquality(A.row(e), b[e]);
    for (int i = 0; i < mi; ++i) p.addInequality(G.row(i), h[i], kInf);
    QpSolver solver({n, me, mi});
    const QpResult& r = solver.solve(p);
    if (found) {
      ASSERT_EQ(r.status, QpStatus::kOptimal) << "trial " << trial;
      EXPECT_TRUE(test::CompareMatrices(r.x, ref, 1e-7)) << "trial " << trial;
      ++compared;
    } else {
      EXPECT_EQ(r.status, QpStatus::kInfeasible) << "trial " << trial;
      ++infeasible;
    }
  }
  EXPECT_GT(compared, 800);
  EXPECT_GT(infeasible, 20);
}

TEST(QpSolver, EqualityOnlyMatchesTheKktSystem) {
  QpProblem p({3, 2, 0});
  p.H = Eigen::Vector3d(1, 2, 3).asDiagonal();
  p.g << 1, -1, 0.5;
  p.addEquality(Eigen::RowVector3d(1, 1, 1), 1.0);
  p.addEquality(Eigen::RowVector3d(1, -1, 0), 0.2);
  QpSolver solver({3, 2, 0});
  const QpResult& r = solver.solve(p);
  ASSERT_EQ(r.status, QpStatus::kOptimal);
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(5, 5);
  K.topLeftCorner(3, 3) = p.H;
  K.block(0, 3, 3, 2) = p.A.transpose();
  K.block(3, 0, 2, 3) = p.A;
  Eigen::VectorXd rhs(5);
  rhs << -p.g, p.b;
  const Eigen::VectorXd sol = K.fullPivLu().solve(rhs);
  EXPECT_TRUE(test::CompareMatrices(r.x, sol.head(3), 1e-12));
  EXPECT_TRUE(test::CompareMatrices(r.equality_multipliers, -sol.tail(2), 1e-12));
}

TEST(QpSolver, BoundsOnlyWithDiagonalHessianIsAClamp) {
  std::mt19937 rng(4);
  std::normal_distribution<double> N(0.0, 2.0);
  QpProblem p({6, 0, 0});
  QpSolver solver({6, 0, 0});
  for (int trial = 0; trial < 200; ++trial) {
    p.reset();
    Eigen::VectorXd h(6), expected(6);
    for (int j = 0; j < 6; ++j) {
      h[j] = 0.5 + std::abs(N(rng));
      p.g[j] = N(rng);
      p.lower[j] = -std::abs(N(rng));
      p.upper[j] = std::abs(N(rng));
      expected[j] = std::clamp(-p.g[j] / h[j], p.lower[j], p.upper[j]);
    }
    p.H = h.asDiagonal();
    const QpResult& r = solver.solve(p, trial % 2 == 1);
    ASSERT_EQ(r.status, QpStatus::kOptimal);
    EXPECT_TRUE(test::CompareMatrices(r.x, expected, 1e-12));
  }
}

TEST(QpSolver, LinearlyDependentAndRedundantRows) {
  QpSolver solver({3, 4, 6});
  QpProblem p({3, 4, 6});
  p.g << -1, -2, -3;
  // The same equality three times (consistent), and a multiple of it.
  p.addEquality(Eigen::RowVector3d(1, 1, 0), 1.0);
  p.addEquality(Eigen::RowVector3d(1, 1, 0), 1.0);
  p.addEquality(Eigen::RowVector3d(2, 2, 0), 2.0);
  // Duplicated and scaled inequalities.
  p.addInequality(Eigen::RowVector3d(0, 0, 1), -kInf, 0.5);
  p.addInequality(Eigen::RowVector3d(0, 0, 1), -kInf, 0.5);
  p.addInequality(Eigen::RowVector3d(0, 0, 3), -kInf, 1.5);
  p.addInequality(Eigen::RowVector3d(0, 0, 1), -kInf, 0.7);  // redundant: never binding
  const QpResult& r = solver.solve(p);
  ASSERT_EQ(r.status, QpStatus::kOptimal);
  // min ½|x|² − (1,2,3)·x with x1 + x2 = 1, x3 ≤ 0.5: x = (0, 1, 0.5).
  EXPECT_TRUE(test::CompareMatrices(r.x, Eigen::Vector3d(0, 1, 0.5), 1e-12));
  EXPECT_LT(kktResiduals(p, r).worst(), 1e-12);
  // An inconsistent copy of the equality makes it infeasible.
  p.addEquality(Eigen::RowVector3d(1, 1, 0), 1.5);
  EXPECT_EQ(solver.solve(p).status, QpStatus::kInfeasible);
}

TEST(QpSolver, InfeasibleProblemsSayInfeasible) {
  QpSolver solver({2, 2, 3});
  QpProblem p({2, 2, 3});
  // x1 ≥ 1 and x1 ≤ 0 as two rows.
  p.addInequality(Eigen::RowVector2d(1, 0), 1.0, kInf);
  p.addInequality(Eigen::RowVector2d(1, 0), -kInf, 0.0);
  EXPECT_EQ(solver.solve(p).status, QpStatus::kInfeasible);
  // A row against a bound.
  p.reset();
  p.addInequality(Eigen::RowVector2d(1, 1), 3.0, kInf);
  p.upper << 1, 1;
  EXPECT_EQ(solver.solve(p).status, QpStatus::kInfeasible);
  // Equalities against bounds.
  p.reset();
  p.addEquality(Eigen::RowVector2d(1, 0), 2.0);
  p.upper << 1, 1;
  EXPECT_EQ(solver.solve(p).status, QpStatus::kInfeasible);
  // Lower above upper, on a bound and on a row; a zero row with a positive lower side.
  p.reset();
  p.lower[0] = 1;
  p.upper[0] = 0;
  EXPECT_EQ(solver.solve(p).status, QpStatus::kInfeasible);
  p.reset();
  p.addInequality(Eigen::RowVector2d(1, 1), 1.0, 0.0);
  EXPECT_EQ(solver.solve(p).status, QpStatus::kInfeasible);
  p.reset();
  p.addInequality(Eigen::RowVector2d(0, 0), 1.0, kInf);
  EXPECT_EQ(solver.solve(p).status, QpStatus::kInfeasible);
  // A zero row that holds is fine.
  p.reset();
  p.addInequality(Eigen::RowVector2d(0, 0), -1.0, kInf);
  EXPECT_EQ(solver.solve(p).status, QpStatus::kOptimal);
  // Equal infinite sides ask for a value no x reaches: on a row, on a bound.
  p.reset();
  p.addInequality(Eigen::RowVector2d(1, 0), kInf, kInf);
  EXPECT_EQ(solver.solve(p).status, QpStatus::kInfeasible);
  p.reset();
  p.lower[1] = -kInf;
  p.upper[1] = -kInf;
  EXPECT_EQ(solver.solve(p).status, QpStatus::kInfeasible);
}

TEST(QpSolver, EqualSidesActAsEqualities) {
  QpSolver solver({2, 0, 1});
  QpProblem p({2, 0, 1});
  p.g << 1, 1;
  p.addInequality(Eigen::RowVector2d(1, -1), 0.5, 0.5);
  p.lower << 0.25, -kInf;
  p.upper << 0.25, kInf;
  const QpResult& r = solver.solve(p);
  ASSERT_EQ(r.status, QpStatus::kOptimal);
  EXPECT_TRUE(test::CompareMatrices(r.x, Eigen::Vector2d(0.25, -0.25), 1e-12));
  EXPECT_LT(kktResiduals(p, r).worst(), 1e-12);
}

TEST(QpSolver, InvalidInputs) {
  QpSolver solver({2, 1, 1});
  QpProblem p({2, 1, 1});
  p.H(0, 0) = NAN;
  EXPECT_EQ(solver.solve(p).status, QpStatus::kInvalidInput);
  p.reset();
  p.H << 1, 0, 0, -1;  // indefinite
  EXPECT_EQ(solver.solve(p).status, QpStatus::kInvalidInput);
  p.reset();
  p.H << 1, 0.5, 0, 1;  // not symmetric
  EXPECT_EQ(solver.solve(p).status, QpStatus::kInvalidInput);
  p.reset();
  p.addInequality(Eigen::RowVector2d(1, 0), NAN, 1.0);
  EXPECT_EQ(solver.solve(p).status, QpStatus::kInvalidInput);
  // A row too large to scale (its squared norm overflows): invalid when it has a side, ignored
  // when it has none.
  p.reset();
  p.addInequality(Eigen::RowVector2d(1e200, 1), 0.0, kInf);
  EXPECT_EQ(solver.solve(p).status, QpStatus::kInvalidInput);
  p.reset();
  p.addInequality(Eigen::RowVector2d(1e200, 1), -kInf, kInf);
  EXPECT_EQ(solver.solve(p).status, QpStatus::kOptimal);
  // An infinite entry is invalid whether or not the row has a side.
  p.reset();
  p.addInequality(Eigen::RowVector2d(kInf, 1), -kInf, kInf);
  EXPECT_EQ(solver.solve(p).status, QpStatus::kInvalidInput);
  p.reset();
  p.addEquality(Eigen::RowVector2d(1, 0), 0.0);
  EXPECT_THROW(p.addEquality(Eigen::RowVector2d(1, 0), 0.0), InputError);
  EXPECT_THROW(p.addInequality(Eigen::RowVector3d(1, 0, 0), 0.0, 1.0), InputError);
  EXPECT_THROW(QpProblem({0, 1, 1}), InputError);
  QpProblem other({3, 1, 1});
  EXPECT_THROW(solver.solve(other), InputError);
  QpSettings bad;
  bad.feasibility_tolerance = -1;
  EXPECT_THROW(bad.validate(), InputError);
  // Huge and tiny magnitudes stay finite.
  p.reset();
  p.H << 1e8, 0, 0, 1e-4;
  p.g << 1e6, -1e-3;
  p.lower << -1e3, -1e3;
  p.upper << 1e3, 1e3;
  const QpResult& r = solver.solve(p);
  ASSERT_EQ(r.status, QpStatus::kOptimal);
  EXPECT_TRUE(r.x.allFinite());
}

TEST(QpSolver, WarmStartGivesTheSameSolutionInFewerIterations) {
  std::mt19937 rng(17);
  const int n = 7;
  const QpDimensions dims{n, 6, 20};
  QpProblem p(dims);
  QpSolver cold(dims), warm(dims);
  randomFeasibleProblem(rng, n, 6, 20, true, p);
  long cold_iterations = 0, warm_iterations = 0;
  std::normal_distribution<double> N(0.0, 0.01);
  for (int step = 0; step < 200; ++step) {
    // A slowly changing problem, as in a control loop.
    for (int j = 0; j < n; ++j) p.g[j] += N(rng);
    const QpResult& rc = cold.solve(p, false);
    const QpResult& rw = warm.solve(p, true);
    ASSERT_EQ(rc.status, QpStatus::kOptimal);
    ASSERT_EQ(rw.status, QpStatus::kOptimal);
    EXPECT_TRUE(test::CompareMatrices(rc.x, rw.x, 1e-9)) << "step " << step;
    cold_iterations += rc.iterations;
    warm_iterations += rw.iterations;
  }
  EXPECT_LT(warm_iterations, cold_iterations);
}

TEST(QpSolver, SolveDoesNotAllocate) {
  IRK_REQUIRE_ALLOCATION_COUNTER();
  std::mt19937 rng(23);
  const QpDimensions dims{12, 6, 30};
  QpProblem p(dims);
  QpSolver solver(dims);
  randomFeasibleProblem(rng, 12, 6, 30, true, p);
  solver.solve(p, false);
  test::beginCountingAllocations();
  for (int k = 0; k < 20; ++k) solver.solve(p, k % 2 == 0);
  EXPECT_EQ(test::endCountingAllocations(), 0);
  EXPECT_EQ(solver.result().status, QpStatus::kOptimal);
}

}  // namespace
}  // namespace irk

namespace irk {
namespace {

// Found by fuzz_qp: finite data so large (rows of 1e170 against a side of −3e307) that the iterate
// overflowed to ±inf while the solver reported an optimum. Now: invalid input, never a
// non-finite optimum.
TEST(QpSolver, FiniteDataThatOverflowsIsNeverAnOptimum) {
  QpSolver solver({3, 0, 7});
  QpProblem p({3, 0, 7});
  p.H << 5.46104345470667, 38199561074.7087, -2.811688285321,  //
      38199561074.7087, 5.94343087323625e+20, -10093004940.3069,  //
      -2.811688285321, -10093004940.3069, 3.45158202201128;
  p.g << 3.9276123046875, 9.33291021771568e-231, 0.0;
  const double inf = std::numeric_limits<double>::infinity();
  p.addInequality(Eigen::RowVector3d(0.32232666015625, -1.19110107421875, -1.56689453125), 6.103515625, inf);
  p.addInequality(Eigen::RowVector3d(0.0274658203125, 1.43731689453125, -6.103515625e-05), -3.04798866121871e+307,
                  -3.04798866121871e+307);
  p.addInequality(Eigen::RowVector3d(-1.56477671881383e+170, -0.04010009765625, -0.62860107421875), -inf, inf);
  p.addInequality(Eigen::RowVector3d(1.30706787109375, 0.828125, 7.22004071918228e-304), -inf, 0.0);
  for (int k = 0; k < 3; ++k) p.addInequality(Eigen::RowVector3d::Zero(), -inf, 0.0);
  const QpResult& r = solver.solve(p);
  EXPECT_NE(r.status, QpStatus::kOptimal);
  if (r.status == QpStatus::kOptimal) EXPECT_TRUE(r.x.allFinite());
}

}  // namespace
}  // namespace irk
