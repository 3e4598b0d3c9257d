// The QP solver on arbitrary problem data: NaN, Inf, huge and tiny magnitudes, indefinite H,
// contradicting rows, crossed bounds. It must return a status without crashing or hanging. Where
// the data are sane (moderate magnitudes, H well conditioned) and it says optimal, the answer must
// be feasible and satisfy the KKT stationarity condition; a warm-started second solve must agree.

#include <Eigen/Eigenvalues>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "fuzz_input.hpp"
#include "irk/errors.hpp"
#include "irk/qp.hpp"

namespace {
[[noreturn]] void finding(const char* what, double value) {
  std::fprintf(stderr, "QP finding: %s (%g)\n", what, value);
  std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  irk::fuzz::Input in(data, size);
  irk::QpDimensions dims;
  dims.variables = in.range(1, 8);
  dims.max_equalities = in.range(0, dims.variables);
  dims.max_inequalities = in.range(0, 8);
  irk::QpProblem p(dims);
  const int n = dims.variables;
  Eigen::MatrixXd M(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) M(i, j) = in.number();
  if (in.byte() < 200) {
    p.H = M * M.transpose() + std::abs(in.number()) * Eigen::MatrixXd::Identity(n, n);
  } else {
    p.H = 0.5 * (M + M.transpose());
  }
  for (int i = 0; i < n; ++i) p.g[i] = in.number(10.0);
  p.num_equalities = dims.max_equalities;
  for (int r = 0; r < p.num_equalities; ++r) {
    for (int j = 0; j < n; ++j) p.A(r, j) = in.number();
    p.b[r] = in.number();
  }
  p.num_inequalities = dims.max_inequalities;
  for (int r = 0; r < p.num_inequalities; ++r) {
    for (int j = 0; j < n; ++j) p.C(r, j) = in.number();
    const double a = in.number(4.0), b = in.byte() < 128 ? a + std::abs(in.number(4.0)) : INFINITY;
    p.c_lower[r] = in.byte() < 40 ? -INFINITY : a;
    p.c_upper[r] = b;
  }
  for (int j = 0; j < n; ++j) {
    const double a = in.number(4.0);
    p.lower[j] = in.byte() < 60 ? -INFINITY : a;
    p.upper[j] = in.byte() < 60 ? INFINITY : a + in.number(4.0);  // may cross: invalid input
  }

  if (std::getenv("IRK_FUZZ_DUMP")) {  // for reading a finding
    std::fprintf(stderr, "n %d me %d mi %d\n", n, p.num_equalities, p.num_inequalities);
    const Eigen::IOFormat f(Eigen::FullPrecision);
    std::cerr << "H\n" << p.H.format(f) << "\ng " << p.g.transpose().format(f) << "\nA " << p.A.format(f) << "\nb " << p.b.transpose().format(f)
              << "\nC " << p.C.format(f) << "\ncl " << p.c_lower.transpose().format(f) << "\ncu " << p.c_upper.transpose().format(f)
              << "\nlo " << p.lower.transpose().format(f) << "\nhi " << p.upper.transpose().format(f) << "\n";
  }
  irk::QpSolver solver(dims);
  irk::QpResult cold;
  try {
    cold = solver.solve(p, false);
  } catch (const irk::InputError&) {
    return 0;
  }
  if (cold.iterations < 0) finding("negative iterations", cold.iterations);
  if (cold.status != irk::QpStatus::kOptimal) return 0;
  if (!cold.x.allFinite()) {
    if (std::getenv("IRK_FUZZ_DUMP")) std::cerr << "x " << cold.x.transpose() << "\n";
    finding("optimal with a non-finite x", 0);
  }

  // Sane data only from here: every entry moderate, H well conditioned.
  double biggest = 0.0;
  auto grow = [&](const Eigen::Ref<const Eigen::MatrixXd>& m) {
    for (int i = 0; i < m.size(); ++i) {
      const double v = m.data()[i];
      if (std::isfinite(v)) biggest = std::max(biggest, std::abs(v));
    }
  };
  grow(p.H), grow(p.g), grow(p.A.topRows(p.num_equalities)), grow(p.b.head(p.num_equalities));
  grow(p.C.topRows(p.num_inequalities)), grow(p.c_lower.head(p.num_inequalities)),
      grow(p.c_upper.head(p.num_inequalities)), grow(p.lower), grow(p.upper);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(p.H);
  const double lmin = eig.eigenvalues().minCoeff(), lmax = eig.eigenvalues().maxCoeff();
  if (biggest > 1e3 || !(lmin > 1e-3 * lmax) || !(lmin > 1e-6)) return 0;
  // Rows with tiny norms are scaled up by the solver; skip them here.
  for (int r = 0; r < p.num_equalities; ++r) if (p.A.row(r).norm() < 1e-3) return 0;
  for (int r = 0; r < p.num_inequalities; ++r) if (p.C.row(r).norm() < 1e-3) return 0;

  const double tol = 1e-6 * (1.0 + biggest) * (1.0 + cold.x.lpNorm<Eigen::Infinity>());
  for (int r = 0; r < p.num_equalities; ++r) {
    const double v = std::abs(p.A.row(r).dot(cold.x) - p.b[r]);
    if (v > tol * (1.0 + p.A.row(r).norm())) finding("equality violated at an optimum", v);
  }
  for (int r = 0; r < p.num_inequalities; ++r) {
    const double cx = p.C.row(r).dot(cold.x), s = tol * (1.0 + p.C.row(r).norm());
    if (cx < p.c_lower[r] - s || cx > p.c_upper[r] + s) finding("inequality violated at an optimum", cx);
  }
  for (int j = 0; j < n; ++j) {
    if (cold.x[j] < p.lower[j] - tol || cold.x[j] > p.upper[j] + tol) finding("bound violated at an optimum", cold.x[j]);
  }
  // Stationarity: H x + g = Aᵀ y + Cᵀ z + w.
  Eigen::VectorXd kkt = p.H * cold.x + p.g - cold.bound_multipliers;
  if (p.num_equalities) kkt -= p.A.topRows(p.num_equalities).transpose() * cold.equality_multipliers.head(p.num_equalities);
  if (p.num_inequalities) kkt -= p.C.topRows(p.num_inequalities).transpose() * cold.inequality_multipliers.head(p.num_inequalities);
  const double mult = 1.0 + cold.equality_multipliers.lpNorm<Eigen::Infinity>() + cold.inequality_multipliers.lpNorm<Eigen::Infinity>() +
                      cold.bound_multipliers.lpNorm<Eigen::Infinity>();
  if (kkt.lpNorm<Eigen::Infinity>() > 1e-6 * (1.0 + biggest) * mult * (1.0 + cold.x.lpNorm<Eigen::Infinity>())) {
    finding("KKT stationarity residual", kkt.lpNorm<Eigen::Infinity>());
  }
  // Warm start: the same problem again gives the same answer. Compared where the answer is of
  // moderate size: a huge x comes from nearly dependent rows, whose answer is only as accurate as
  // their conditioning (a finding of 2e-5 relative at |x| = 1e11 was that, not a bug).
  if (cold.x.lpNorm<Eigen::Infinity>() > 1e4) return 0;
  const irk::QpResult& warm = solver.solve(p, true);
  if (warm.status != irk::QpStatus::kOptimal) finding("warm start lost optimality", static_cast<double>(warm.status));
  if ((warm.x - cold.x).lpNorm<Eigen::Infinity>() > 1e-6 * (1.0 + cold.x.lpNorm<Eigen::Infinity>())) {
    if (std::getenv("IRK_FUZZ_DUMP")) {
      std::cerr << "cold " << cold.x.transpose() << " obj " << cold.objective << "\nwarm " << warm.x.transpose() << " obj "
                << warm.objective << " iters " << warm.iterations << "\n";
    }
    finding("warm start changed the answer", (warm.x - cold.x).lpNorm<Eigen::Infinity>());
  }
  return 0;
}
