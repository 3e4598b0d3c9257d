// irk's QP solver beside DAQP and eiquadprog on problems shaped like the controller's (n = 7):
// 6 equality rows and the box; the same plus 16 or 32 inequality rows; and the TaskRelaxed rung's
// dense H with 16 rows. Each family is a sequence of 256 slowly changing problems, solved cold
// (every solver from scratch) and warm (each from its previous working set, where it can). Before
// timing, every solver's answer to every problem of the sequence is compared with irk's: they must
// agree to 1e-8, or the benchmark reports the error instead of a time.
//
// The peers are built from ../shared/peers (DAQP: C; eiquadprog: EiquadprogFast, dynamic sizes, and
// RtEiquadprog, fixed sizes), for this benchmark only; bench/CMakeLists.txt skips it when they are absent.

#include <benchmark/benchmark.h>

#include <Eigen/Dense>
#include <cmath>
#include <eiquadprog/eiquadprog-fast.hpp>
#include <eiquadprog/eiquadprog-rt.hpp>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "irk/qp.hpp"

extern "C" {
#include "api.h"
#include "utils.h"
}

namespace {

constexpr int kN = 7;
constexpr int kSequence = 256;

struct Family {
  const char* name;
  int equalities;
  int inequalities;
  bool dense;  // the relaxed rung: H = rho J^T J + W and no equality
};
constexpr Family kFamilies[] = {{"equality_box", 6, 0, false},
                                {"equality_16_rows", 6, 16, false},
                                {"equality_32_rows", 6, 32, false},
                                {"relaxed_dense_16_rows", 0, 16, true}};

// One problem in plain form: min 1/2 x'Hx + g'x, A x = b, C x >= l, lower <= x <= upper.
struct Plain {
  Eigen::MatrixXd H, A, C;
  Eigen::VectorXd g, b, l, lower, upper;
};

// Problem k of a family's sequence: the data turn slowly with k (as a control loop's do), and a
// known point x_f keeps every problem feasible; rows with no slack at x_f tend to be active.
Plain makeProblem(const Family& f, int k) {
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  const double theta = 0.01 * k;
  Eigen::MatrixXd J0(6, kN), J1(6, kN);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < kN; ++j) J0(i, j) = normal(rng), J1(i, j) = normal(rng);
  const Eigen::MatrixXd J = J0 + 0.2 * std::sin(theta) * J1;
  Eigen::VectorXd x_f(kN), w(kN), g(kN);
  for (int j = 0; j < kN; ++j) {
    x_f[j] = 0.3 * std::sin(theta + j);
    w[j] = 1.0 + 0.1 * j;
    g[j] = 0.5 * std::cos(1.3 * theta + 0.7 * j);
  }
  Plain p;
  p.H = w.asDiagonal();
  p.g = g;
  if (f.dense) {
    const Eigen::VectorXd xdot = J * x_f + 0.4 * Eigen::VectorXd::Ones(6) * std::cos(theta);
    p.H += 100.0 * J.transpose() * J;
    p.g -= 100.0 * J.transpose() * xdot;
  }
  p.A = J.topRows(f.equalities);
  p.b = p.A * x_f;
  p.C.resize(f.inequalities, kN);
  p.l.resize(f.inequalities);
  for (int i = 0; i < f.inequalities; ++i) {
    Eigen::VectorXd r(kN);
    for (int j = 0; j < kN; ++j) r[j] = normal(rng) + 0.1 * std::sin(theta * (j + 1) + i);
    r.normalize();
    p.C.row(i) = r.transpose();
    p.l[i] = r.dot(x_f) - (i % 3 == 0 ? 0.0 : 0.05 * (1 + i % 5));
  }
  p.lower = Eigen::VectorXd::Constant(kN, -0.35);
  p.upper = Eigen::VectorXd::Constant(kN, 0.35);
  return p;
}

std::vector<Plain> sequence(const Family& f) {
  std::vector<Plain> s;
  for (int k = 0; k < kSequence; ++k) s.push_back(makeProblem(f, k));
  return s;
}

// ---- irk ----
struct IrkSolver {
  explicit IrkSolver(const Family& f)
      : problem({kN, std::max(f.equalities, 1), std::max(f.inequalities, 1)}), solver(problem.dimensions()) {}
  // As the controller fills its problems: in place, no copy of a row.
  void load(const Plain& p) {
    const int eq = static_cast<int>(p.A.rows()), ni = static_cast<int>(p.C.rows());
    problem.H = p.H;
    problem.g = p.g;
    problem.A.topRows(eq) = p.A;
    problem.b.head(eq) = p.b;
    problem.C.topRows(ni) = p.C;
    problem.c_lower.head(ni) = p.l;
    problem.c_upper.head(ni).setConstant(INFINITY);
    problem.num_equalities = eq;
    problem.num_inequalities = ni;
    problem.lower = p.lower;
    problem.upper = p.upper;
  }
  bool solve(bool warm) { return solver.solve(problem, warm).status == irk::QpStatus::kOptimal; }
  Eigen::VectorXd x() const { return solver.result().x; }
  irk::QpProblem problem;
  irk::QpSolver solver;
};

// ---- DAQP, through its workspace: set up once, then each problem's data updated in place ----
struct DaqpSolver {
  explicit DaqpSolver(const Family& f) : rows(f.equalities + f.inequalities), m(kN + rows) {
    H.resize(kN * kN), fv.resize(kN), A.resize(rows * kN), bu.resize(m), bl.resize(m), sense0.assign(m, 0);
    for (int i = 0; i < f.equalities; ++i) sense0[kN + i] = DAQP_ACTIVE | DAQP_IMMUTABLE;
    sense = sense0;
    x.resize(kN), lam.resize(m);
    qp = DAQPProblem{kN, m, kN, H.data(), fv.data(), A.data(), bu.data(), bl.data(), sense.data(), nullptr, 0, 0};
    result.x = x.data();
    result.lam = lam.data();
    work.settings = nullptr;
  }
  ~DaqpSolver() {
    if (ready) {
      free_daqp_ldp(&work);
      free_daqp_workspace(&work);
    }
  }
  void load(const Plain& p) {
    for (int i = 0; i < kN; ++i)
      for (int j = 0; j < kN; ++j) H[i * kN + j] = p.H(i, j);
    for (int j = 0; j < kN; ++j) fv[j] = p.g[j], bl[j] = p.lower[j], bu[j] = p.upper[j];
    const int eq = static_cast<int>(p.A.rows());
    for (int i = 0; i < eq; ++i) {
      for (int j = 0; j < kN; ++j) A[i * kN + j] = p.A(i, j);
      bl[kN + i] = bu[kN + i] = p.b[i];
    }
    for (int i = 0; i < p.C.rows(); ++i) {
      for (int j = 0; j < kN; ++j) A[(eq + i) * kN + j] = p.C(i, j);
      bl[kN + eq + i] = p.l[i], bu[kN + eq + i] = DAQP_INF;
    }
    if (!ready) {
      ready = setup_daqp(&qp, &work, nullptr) >= 0;
      if (ready) work.settings->primal_tol = 1e-10;
      return;
    }
    loaded = true;
  }
  bool solve(bool warm) {
    if (!ready) return false;
    // The working set is rebuilt from `sense`: cold, the equalities only; warm, the rows active at
    // the previous solution (DAQP's factorisation of the old set does not fit the new data).
    const int mask = DAQP_UPDATE_Rinv | DAQP_UPDATE_M | DAQP_UPDATE_v | DAQP_UPDATE_d | DAQP_UPDATE_sense;
    if (warm) {
      for (int i = 0; i < m; ++i) sense[i] = work.sense[i];
    } else {
      sense = sense0;
    }
    if (loaded && daqp_update_ldp(mask, &work, &qp) < 0) return false;
    daqp_solve(&result, &work);
    return result.exitflag == DAQP_EXIT_OPTIMAL;
  }
  Eigen::VectorXd xVector() const { return Eigen::Map<const Eigen::VectorXd>(x.data(), kN); }
  int rows, m;
  std::vector<double> H, fv, A, bu, bl, x, lam;
  std::vector<int> sense0, sense;
  DAQPProblem qp;
  DAQPWorkspace work{};
  DAQPResult result{};
  bool ready = false, loaded = false;
};

// ---- eiquadprog, dynamic sizes: CE x + ce0 = 0, CI x + ci0 >= 0 (the box as 14 rows) ----
struct EiquadprogFastSolver {
  explicit EiquadprogFastSolver(const Family& f) {
    solver.reset(kN, f.equalities, f.inequalities + 2 * kN);
  }
  void load(const Plain& p) {
    H = p.H, g = p.g;
    CE = p.A, ce0 = -p.b;
    const int ni = static_cast<int>(p.C.rows());
    CI.resize(ni + 2 * kN, kN);
    ci0.resize(ni + 2 * kN);
    CI.topRows(ni) = p.C, ci0.head(ni) = -p.l;
    CI.middleRows(ni, kN) = Eigen::MatrixXd::Identity(kN, kN), ci0.segment(ni, kN) = -p.lower;
    CI.bottomRows(kN) = -Eigen::MatrixXd::Identity(kN, kN), ci0.tail(kN) = p.upper;
  }
  bool solve(bool) {
    return solver.solve_quadprog(H, g, CE, ce0, CI, ci0, x) == eiquadprog::solvers::EIQUADPROG_FAST_OPTIMAL;
  }
  Eigen::VectorXd xVector() const { return x; }
  eiquadprog::solvers::EiquadprogFast solver;
  Eigen::MatrixXd H, CE, CI;
  Eigen::VectorXd g, ce0, ci0, x;
};

// ---- eiquadprog, fixed sizes (RtEiquadprog), one instantiation per family ----
template <int Eq, int Ineq>
struct EiquadprogRtSolver {
  explicit EiquadprogRtSolver(const Family&) {}
  void load(const Plain& p) {
    H = p.H, g = p.g;
    if constexpr (Eq > 0) CE = p.A, ce0 = -p.b;
    const int ni = static_cast<int>(p.C.rows());
    CI.setZero();
    if (ni > 0) CI.topRows(ni) = p.C, ci0.head(ni) = -p.l;
    CI.template middleRows<kN>(ni) = Eigen::Matrix<double, kN, kN>::Identity(), ci0.template segment<kN>(ni) = -p.lower;
    CI.template bottomRows<kN>() = -Eigen::Matrix<double, kN, kN>::Identity(), ci0.template tail<kN>() = p.upper;
  }
  bool solve(bool) {
    return solver.solve_quadprog(H, g, CE, ce0, CI, ci0, x) == eiquadprog::solvers::RT_EIQUADPROG_OPTIMAL;
  }
  Eigen::VectorXd xVector() const { return x; }
  eiquadprog::solvers::RtEiquadprog<kN, Eq, Ineq + 2 * kN> solver;
  Eigen::Matrix<double, kN, kN> H;
  Eigen::Matrix<double, kN, 1> g, x;
  Eigen::Matrix<double, Eq, kN> CE;
  Eigen::Matrix<double, Eq, 1> ce0;
  Eigen::Matrix<double, Ineq + 2 * kN, kN> CI;
  Eigen::Matrix<double, Ineq + 2 * kN, 1> ci0;
};

// irk's answers to a family's sequence (solved cold): the reference the others must meet.
const std::vector<Eigen::VectorXd>& irkAnswers(int family) {
  static std::vector<std::vector<Eigen::VectorXd>> answers(std::size(kFamilies));
  std::vector<Eigen::VectorXd>& a = answers[static_cast<std::size_t>(family)];
  if (a.empty()) {
    IrkSolver s(kFamilies[family]);
    for (const Plain& p : sequence(kFamilies[family])) {
      s.load(p);
      if (!s.solve(false)) throw std::runtime_error("irk did not solve a benchmark problem");
      a.push_back(s.x());
    }
  }
  return a;
}

// Times `Solver` over the family's sequence (cold or warm), after checking every answer.
template <class Solver>
void timeSequence(benchmark::State& state, int family, bool warm) {
  const Family& f = kFamilies[family];
  const std::vector<Plain> problems = sequence(f);
  const std::vector<Eigen::VectorXd>& reference = irkAnswers(family);
  Solver solver(f);
  double worst = 0.0;
  for (std::size_t k = 0; k < problems.size(); ++k) {
    solver.load(problems[k]);
    if (!solver.solve(warm)) {
      state.SkipWithError(("no optimum for problem " + std::to_string(k)).c_str());
      return;
    }
    if constexpr (std::is_same_v<Solver, IrkSolver>) {
      worst = std::max(worst, (solver.x() - reference[k]).cwiseAbs().maxCoeff());
    } else {
      worst = std::max(worst, (solver.xVector() - reference[k]).cwiseAbs().maxCoeff());
    }
  }
  if (!(worst <= 1e-8)) {
    state.SkipWithError(("disagrees with irk by " + std::to_string(worst)).c_str());
    return;
  }
  std::size_t k = 0;
  for (auto _ : state) {
    solver.load(problems[k]);
    benchmark::DoNotOptimize(solver.solve(warm));
    k = (k + 1) % problems.size();
  }
  state.counters["max_dx_vs_irk"] = worst;
}

template <class Solver>
void registerSolver(const char* solver, int family, bool can_warm) {
  for (bool warm : {false, true}) {
    if (warm && !can_warm) continue;
    const std::string name = std::string(kFamilies[family].name) + "/" + solver + (warm ? "/warm" : "/cold");
    benchmark::RegisterBenchmark(name.c_str(), [family, warm](benchmark::State& s) { timeSequence<Solver>(s, family, warm); });
  }
}

template <int F>
void registerFamily() {
  constexpr Family f = kFamilies[F];
  registerSolver<IrkSolver>("irk", F, true);
  registerSolver<DaqpSolver>("daqp", F, true);
  registerSolver<EiquadprogFastSolver>("eiquadprog_fast", F, false);
  registerSolver<EiquadprogRtSolver<f.equalities, f.inequalities>>("eiquadprog_rt", F, false);
}

}  // namespace

int main(int argc, char** argv) {
  registerFamily<0>();
  registerFamily<1>();
  registerFamily<2>();
  registerFamily<3>();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
