// The QP's dual active-set loop (see qp.cpp): the equalities enter first, then the rows of the
// previous solve (the warm start), then the most violated side of every row and bound, one at a
// time, until none is violated.

#include <algorithm>
#include <cmath>
#include <limits>

#include "irk/errors.hpp"
#include "irk/qp.hpp"
#include "qp_factors.hpp"
#include "qp_prepare.hpp"

namespace irk {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

using qp_detail::dot;

// Takes row `id` as an equality with a full primal step. Returns false, changing nothing, when it
// depends on the active rows.
template <int N>
bool QpSolver::takeAsEquality(int id) {
  const int n = N > 0 ? N : n_;
  const int q = q_;
  if (projectNormal<N>(id)) return false;
  stepDirections<N>();
  const double residual = rhsOf(id) - dotNormal<N>(id, x_.data());
  const double t = residual / dotNormal<N>(id, z_.data());
  for (int i = 0; i < n; ++i) x_[i] += t * z_[i];
  for (int k = 0; k < q; ++k) u_[k] -= t * r_[k];
  addToActive<N>(id, nullptr, 0);
  u_[q] = t;
  return true;
}

const QpResult& QpSolver::solve(const QpProblem& p, bool warm_start) {
  const QpDimensions& pd = p.dimensions();
  if (pd.variables != dims_.variables || pd.max_equalities > dims_.max_equalities ||
      pd.max_inequalities > dims_.max_inequalities) {
    throw InputError("QpSolver::solve: expected a problem of " + std::to_string(dims_.variables) +
                     " variables and at most " + std::to_string(dims_.max_equalities) + "/" +
                     std::to_string(dims_.max_inequalities) + " rows, got " +
                     std::to_string(pd.variables) + " variables and " +
                     std::to_string(pd.max_equalities) + "/" + std::to_string(pd.max_inequalities));
  }
  // The sizes of the controller's QPs for 6- and 7-joint arms (m, and m + 1 with the relaxed
  // rung's slack) get loops of fixed length; any other size runs the same code at run-time size.
  switch (n_) {
    case 6:
      solveFor<6>(p, warm_start);
      break;
    case 7:
      solveFor<7>(p, warm_start);
      break;
    case 8:
      solveFor<8>(p, warm_start);
      break;
    default:
      solveFor<0>(p, warm_start);
      break;
  }
  return result_;
}

// The warm start: the previous solve's active rows (by index) taken as equalities, with full
// primal steps; then those whose multiplier came out negative leave, the most negative first,
// each time re-solving.
template <int N>
void QpSolver::retakePreviousActiveSet(const QpProblem& p) {
  if (previous_kind_.empty()) return;
  const int n = N > 0 ? N : n_;
  const int bound_base = num_eq_ + 2 * num_in_;
  bool added = false;
  for (std::size_t k = 0; k < previous_kind_.size() && q_ < n; ++k) {
    const int index = previous_index_[k], s = previous_side_[k] > 0 ? 0 : 1;
    int id = -1;
    if (previous_kind_[k] == kIneq && index < num_in_ &&
        std::isfinite(s == 0 ? in_lower_[index] : in_upper_[index])) {
      id = num_eq_ + 2 * index + s;
    } else if (previous_kind_[k] == kBound &&
               std::isfinite(s == 0 ? bound_lower_[index] : bound_upper_[index])) {
      id = bound_base + 2 * index + s;
    }
    if (id >= 0 && !is_active_[id] && takeAsEquality<N>(id)) added = true;
  }
  // The full steps leave x and u the solution of the subproblem with these rows as equalities.
  // Rows whose multiplier came out negative leave, the most negative first, each time re-solving.
  while (added) {
    int worst = -1;
    double most_negative = 0.0;
    for (int k = 0; k < q_; ++k) {
      if (active_[k] >= num_eq_ && u_[k] < most_negative) {
        most_negative = u_[k];
        worst = k;
      }
    }
    if (worst < 0) break;
    dropFromActive<N>(worst);
    subproblemSolution<N>(p);
  }
}

template <int N>
void QpSolver::solveFor(const QpProblem& p, bool warm_start) {
  const int n = N > 0 ? N : n_;
  result_.iterations = 0;
  q_ = 0;
  num_eq_ = num_in_ = 0;
  active_.clear();
  x_.setZero();
  u_.setZero();
  const QpStatus ready = prepare<N>(p);
  if (ready != QpStatus::kOptimal) {
    finish(p, ready);
    return;
  }
  R_.setZero();
  x_ = x_unc_;
  const int bound_base = num_eq_ + 2 * num_in_;
  std::fill(is_active_.begin(), is_active_.begin() + bound_base + 2 * n, 0);
  const double tol = settings_.feasibility_tolerance;
  const int max_iterations =
      settings_.max_iterations > 0 ? settings_.max_iterations : 5 * (n + num_sides_) + 20;

  // The equalities: into the factorisation one by one, then x and u once; each that depends on
  // the others must hold already.
  // This is a Householder QR of M = JᵀN_E: M's columns are the rows' d, reflected as J is.
  double* M = eq_products_.data();
  const double* J = J_.data();
  for (int e = 0; e < num_eq_; ++e) {
    const double* v = eq_normal_.col(e).data();
    double* column = M + e * n;
    if (h_diagonal_) {
      for (int k = 0; k < n; ++k) column[k] = J[k * (n + 1)] * v[k];
    } else {
      for (int k = 0; k < n; ++k) column[k] = dot<N>(J + k * n, v, n);
    }
  }
  for (int e = 0; e < num_eq_; ++e) {
    for (int k = 0; k < n; ++k) d_[k] = M[k + e * n];
    if (!dependent<N>()) addToActive<N>(e, M + (e + 1) * n, num_eq_ - e - 1);
  }
  if (num_eq_ > 0) {
    subproblemSolution<N>(p);
    for (int id = 0; id < num_eq_; ++id) {
      if (!is_active_[id] &&
          std::abs(rhsOf(id) - dotNormal<N>(id, x_.data())) > settings_.feasibility_tolerance) {
        finish(p, QpStatus::kInfeasible);
        return;
      }
    }
  }
  if (warm_start) retakePreviousActiveSet<N>(p);

  while (true) {
    if (++result_.iterations > max_iterations) {
      finish(p, QpStatus::kMaxIterations);
      return;
    }
    // The most violated inactive side.
    int violated = -1;
    double worst = -tol;
    double* cx = row_values_.data();  // C x, column by column, then scaled
    for (int i = 0; i < num_in_; ++i) cx[i] = 0.0;
    for (int k = 0; k < n; ++k) {
      const double* column = c_data_ + k * c_ld_;
      const double xk = x_[k];
      for (int i = 0; i < num_in_; ++i) cx[i] += column[i] * xk;
    }
    for (int i = 0; i < num_in_; ++i) {
      const double lo = in_lower_[i], hi = in_upper_[i];
      const double v = cx[i] * in_scale_[i];
      const int id = num_eq_ + 2 * i;
      if (v - lo < worst && !is_active_[id]) {
        worst = v - lo;
        violated = id;
      }
      if (hi - v < worst && !is_active_[id + 1]) {
        worst = hi - v;
        violated = id + 1;
      }
    }
    for (int j = 0; j < n; ++j) {
      const double xj = x_[j];
      const int id = bound_base + 2 * j;
      if (xj - bound_lower_[j] < worst && !is_active_[id]) {
        worst = xj - bound_lower_[j];
        violated = id;
      }
      if (bound_upper_[j] - xj < worst && !is_active_[id + 1]) {
        worst = bound_upper_[j] - xj;
        violated = id + 1;
      }
    }
    if (violated < 0) {
      finish(p, QpStatus::kOptimal);
      return;
    }
    double u_plus = 0.0;
    double slack = worst;
    while (true) {
      const int q = q_;
      const bool z_zero = projectNormal<N>(violated);
      stepDirections<N>();
      // Dual step: the largest t keeping the active inequalities' multipliers non-negative.
      double t1 = kInf;
      int leaving = -1;
      for (int k = 0; k < q; ++k) {
        if (active_[k] < num_eq_ || r_[k] <= 0.0) continue;
        const double ratio = u_[k] / r_[k];
        if (ratio < t1) {
          t1 = ratio;
          leaving = k;
        }
      }
      // Primal step: the t that makes the violated row hold with equality.
      const double t2 = z_zero ? kInf : -slack / dotNormal<N>(violated, z_.data());
      const double t = std::min(t1, t2);
      if (t == kInf) {
        finish(p, QpStatus::kInfeasible);
        return;
      }
      if (++result_.iterations > max_iterations) {
        finish(p, QpStatus::kMaxIterations);
        return;
      }
      for (int k = 0; k < q; ++k) u_[k] -= t * r_[k];
      u_plus += t;
      if (t2 == kInf) {
        dropFromActive<N>(leaving);
        continue;
      }
      for (int i = 0; i < n; ++i) x_[i] += t * z_[i];
      if (t2 <= t1) {
        addToActive<N>(violated, nullptr, 0);  // z ≠ 0: it does not depend on the active rows
        u_[q_ - 1] = u_plus;
        break;
      }
      dropFromActive<N>(leaving);
      slack = dotNormal<N>(violated, x_.data()) - rhsOf(violated);
    }
  }
}

}  // namespace irk
