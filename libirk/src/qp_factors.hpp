#pragma once
// The QP's factorisation updates (see qp.cpp): J = L⁻ᵀQ and R with Jᵀ N_A = [R; 0] as rows enter
// (one Householder reflection) and leave (Givens rotations), the step directions and the
// subproblem's solution. Templates on the number of variables (0: at run time), included only by
// qp_active_set.cpp, whose loop they are unrolled into.

#include <cmath>

#include "irk/qp.hpp"

namespace irk {
namespace qp_detail {

// Rotates (a, b) into (hypot, 0); returns c, s with a' = c a + s b, b' = −s a + c b.
// Rotates (a, b) into (hypot, 0); returns c, s with a' = c a + s b, b' = −s a + c b.
inline void givens(double a, double b, double& c, double& s) {
  const double h = std::sqrt(a * a + b * b);  // rows are unit-norm: no overflow to guard against
  if (h == 0.0) {
    c = 1.0;
    s = 0.0;
  } else {
    c = a / h;
    s = b / h;
  }
}
template <int N>
inline double dot(const double* a, const double* b, int n_runtime) {
  const int n = N > 0 ? N : n_runtime;
  double s = 0.0;
  for (int k = 0; k < n; ++k) s += a[k] * b[k];
  return s;
}

}  // namespace qp_detail

inline double QpSolver::rhsOf(int id) const {
  if (id < num_eq_) return eq_rhs_[id];
  const Side s = sideOf(id);
  if (s.bound) return s.upper ? -bound_upper_[s.index] : bound_lower_[s.index];
  return s.upper ? -in_upper_[s.index] : in_lower_[s.index];
}

// n_idᵀ v.
template <int N>
double QpSolver::dotNormal(int id, const double* v) const {
  if (id < num_eq_) return qp_detail::dot<N>(eq_normal_.col(id).data(), v, n_);
  const Side s = sideOf(id);
  double value;
  if (s.bound) {
    value = v[s.index];
  } else {
    const int n = N > 0 ? N : n_;
    const double* row = c_data_ + s.index;
    value = 0.0;
    for (int k = 0; k < n; ++k) value += row[k * c_ld_] * v[k];
    value *= in_scale_[s.index];
  }
  return s.upper ? -value : value;
}

// For the row `id`: d = Jᵀn. Returns true when n depends on the active rows (d's tail, after the
// q active columns, vanishes to within the dependency tolerance).
template <int N>
bool QpSolver::projectNormal(int id) {
  const int n = N > 0 ? N : n_;
  const double* J = J_.data();
  double* d = d_.data();
  if (id < num_eq_) {
    const double* v = eq_normal_.col(id).data();
    for (int k = 0; k < n; ++k) d[k] = qp_detail::dot<N>(J + k * n, v, n);
    return dependent<N>();
  }
  const Side s = sideOf(id);
  const double sign = s.upper ? -1.0 : 1.0;
  if (s.bound) {  // d is a row of J
    for (int k = 0; k < n; ++k) d[k] = sign * J[s.index + k * n];
  } else {
    double* row = row_.data();
    const double* c = c_data_ + s.index;
    for (int k = 0; k < n; ++k) row[k] = c[k * c_ld_] * in_scale_[s.index];
    for (int k = 0; k < n; ++k) d[k] = sign * qp_detail::dot<N>(J + k * n, row, n);
  }
  return dependent<N>();
}

// Whether d = Jᵀn's tail, after the q active columns, vanishes to within the dependency tolerance.
template <int N>
bool QpSolver::dependent() const {
  const int n = N > 0 ? N : n_;
  const double* d = d_.data();
  double head = 0.0, tail = 0.0;
  for (int k = 0; k < q_; ++k) head += d[k] * d[k];
  for (int k = q_; k < n; ++k) tail += d[k] * d[k];
  const double bound = settings_.dependency_tolerance * (1.0 + std::sqrt(tail + head));
  return tail <= bound * bound;
}

// From d = Jᵀn: the primal direction z = J₂d₂ and the dual direction r = R⁻¹d₁, with J = [J₁ J₂]
// split after the q active columns.
template <int N>
void QpSolver::stepDirections() {
  const int n = N > 0 ? N : n_;
  const int q = q_;
  const double* J = J_.data();
  const double* d = d_.data();
  double* z = z_.data();
  for (int i = 0; i < n; ++i) z[i] = 0.0;
  for (int k = q; k < n; ++k) {
    const double* column = J + k * n;
    for (int i = 0; i < n; ++i) z[i] += column[i] * d[k];
  }
  const double* R = R_.data();
  const double* r_inv = r_inv_.data();
  double* r = r_.data();
  for (int i = q - 1; i >= 0; --i) {
    double s = d[i];
    for (int k = i + 1; k < q; ++k) s -= R[i + k * n] * r[k];
    r[i] = s * r_inv[i];
  }
}

// Adds row `id` to the active set, with d = Jᵀn from projectNormal: one Householder reflection P
// maps d's tail (entries q…n−1) onto e_q, J's last n−q columns become J₂P, and d's head becomes a
// new column of R (its diagonal entry may be negative: r and z do not depend on the signs). The
// `also_columns` columns of `also` (n×·, products Jᵀn of rows still to come) are reflected alike.
template <int N>
void QpSolver::addToActive(int id, double* also, int also_columns) {
  const int n = N > 0 ? N : n_;
  const int q = q_;
  double* J = J_.data();
  double* d = d_.data();
  double below = 0.0;  // ‖d_{q+1…}‖²
  for (int k = q + 1; k < n; ++k) below += d[k] * d[k];
  if (below > 0.0) {
    const double alpha = std::sqrt(d[q] * d[q] + below);
    const double beta = d[q] >= 0.0 ? -alpha : alpha;
    d[q] -= beta;  // d's tail is now the reflector's vector v, with vᵀv = 2α(α + |d_q|)
    const double scale = 1.0 / (alpha * (alpha + std::abs(d[q] + beta)));
    double* w = tmp_.data();  // w = J₂ v
    for (int i = 0; i < n; ++i) w[i] = 0.0;
    for (int k = q; k < n; ++k) {
      const double* column = J + k * n;
      for (int i = 0; i < n; ++i) w[i] += column[i] * d[k];
    }
    for (int k = q; k < n; ++k) {  // J₂ −= (2 / vᵀv) w vᵀ
      double* column = J + k * n;
      const double f = scale * d[k];
      for (int i = 0; i < n; ++i) column[i] -= f * w[i];
    }
    for (int c = 0; c < also_columns; ++c) {  // the same reflection of rows q…n−1 of `also`
      double* column = also + c * n;
      double s = 0.0;
      for (int k = q; k < n; ++k) s += d[k] * column[k];
      s *= scale;
      for (int k = q; k < n; ++k) column[k] -= s * d[k];
    }
    d[q] = beta;
  }
  double* R = R_.data() + q * n;
  for (int k = 0; k <= q; ++k) R[k] = d[k];
  r_inv_[q] = 1.0 / d[q];
  active_.push_back(id);
  is_active_[id] = 1;
  ++q_;
}

// Removes the active row at `position` (and its multiplier), restoring R to upper triangular.
template <int N>
void QpSolver::dropFromActive(int position) {
  const int n = N > 0 ? N : n_;
  const int q = q_;
  double* R = R_.data();
  double* J = J_.data();
  is_active_[active_[position]] = 0;
  for (int k = position; k < q - 1; ++k) {
    for (int i = 0; i < k + 2; ++i) R[i + k * n] = R[i + (k + 1) * n];
    u_[k] = u_[k + 1];
    active_[k] = active_[k + 1];
  }
  active_.pop_back();
  for (int j = position; j < q - 1; ++j) {
    double c, s;
    qp_detail::givens(R[j + j * n], R[j + 1 + j * n], c, s);
    if (s == 0.0) continue;
    for (int k = j; k < q - 1; ++k) {
      const double a = R[j + k * n], b = R[j + 1 + k * n];
      R[j + k * n] = c * a + s * b;
      R[j + 1 + k * n] = -s * a + c * b;
    }
    R[j + 1 + j * n] = 0.0;
    double* a = J + j * n;
    double* b = J + (j + 1) * n;
    for (int k = 0; k < n; ++k) {
      const double ak = a[k], bk = b[k];
      a[k] = c * ak + s * bk;
      b[k] = -s * ak + c * bk;
    }
  }
  for (int j = position; j < q - 1; ++j) r_inv_[j] = 1.0 / R[j + j * n];
  --q_;
}

// x and u of the problem restricted to the active set as equalities:
// v = R⁻ᵀ b_A + J₁ᵀ g, x = x_unc + J₁ v, u = R⁻¹ v.
template <int N>
void QpSolver::subproblemSolution(const QpProblem& p) {
  const int n = N > 0 ? N : n_;
  const int q = q_;
  const double* R = R_.data();
  const double* J = J_.data();
  double* v = tmp_.data();
  for (int i = 0; i < q; ++i) {  // Rᵀ v = b_A, forward
    double s = rhsOf(active_[i]);
    for (int k = 0; k < i; ++k) s -= R[k + i * n] * v[k];
    v[i] = s * r_inv_[i];
  }
  for (int k = 0; k < q; ++k) v[k] += qp_detail::dot<N>(J + k * n, p.g.data(), n);
  double* x = x_.data();
  for (int i = 0; i < n; ++i) x[i] = x_unc_[i];
  for (int k = 0; k < q; ++k) {
    const double* column = J + k * n;
    for (int i = 0; i < n; ++i) x[i] += column[i] * v[k];
  }
  double* u = u_.data();
  for (int i = q - 1; i >= 0; --i) {  // R u = v, backward
    double s = v[i];
    for (int k = i + 1; k < q; ++k) s -= R[i + k * n] * u[k];
    u[i] = s * r_inv_[i];
  }
}

}  // namespace irk
