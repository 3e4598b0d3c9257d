#pragma once
// The QP's one pass over the data (see qp.cpp): checks, H's factorisation and the rows' scaling.
// Included only by qp_active_set.cpp, so that the solve for each size is compiled as one piece
// (as its own translation unit it cost the warm solves about 8 %).

#include <cmath>
#include <limits>

#include "irk/qp.hpp"

namespace irk {

namespace qp_detail {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The squared norm of n entries a stride apart; whether they are all finite.
inline double squaredNorm(const double* v, int n, int stride) {
  double s = 0.0;
  for (int k = 0; k < n; ++k) s += v[k * stride] * v[k * stride];
  return s;
}
inline bool allFinite(const double* v, int n, int stride) {
  for (int k = 0; k < n; ++k) {
    if (!std::isfinite(v[k * stride])) return false;
  }
  return true;
}
// Whether H = LLᵀ succeeded with L's diagonal not numerically singular.
template <class Llt>
bool factorisationUsable(const Llt& llt) {
  if (llt.info() != Eigen::Success) return false;
  const auto diagonal = llt.matrixLLT().diagonal();
  return diagonal.minCoeff() > 1e-12 * diagonal.maxCoeff();
}
}  // namespace qp_detail

// Checks the data, factorises H (J = L⁻ᵀ, x_unc = −H⁻¹g) and scales every row to unit norm, in one
// pass over the data. Returns kOptimal when the solve can go on, otherwise the status to report:
// invalid input before infeasible.
template <int N>
QpStatus QpSolver::prepare(const QpProblem& p) {
  const int n = N > 0 ? N : n_;
  const double tol = settings_.feasibility_tolerance;
  bool invalid = false, infeasible = false;

  // H: finite, symmetric relative to its largest entry; diagonal (the usual W) needs no Cholesky.
  const double* H = p.H.data();
  double h_max = 0.0, asymmetry = 0.0;
  bool diagonal = true;
  for (int c = 0; c < n; ++c) {
    for (int r = 0; r < n; ++r) {
      const double v = H[r + c * n];
      invalid |= !std::isfinite(v);
      h_max = std::max(h_max, std::abs(v));
      if (r < c) {
        const double w = H[c + r * n];
        asymmetry = std::max(asymmetry, std::abs(v - w));
        diagonal = diagonal && v == 0.0 && w == 0.0;
      }
    }
  }
  invalid |= !qp_detail::allFinite(p.g.data(), n, 1) || asymmetry > 1e-9 * (1.0 + h_max);
  if (invalid) return QpStatus::kInvalidInput;

  // Equalities: the rows of A, then the rows of C with equal sides, then the fixed bounds.
  num_eq_ = 0;
  auto addEquality = [&](const double* row, int stride, double inv_norm, double value, int kind,
                         int index) {
    double* column = eq_normal_.col(num_eq_).data();
    for (int k = 0; k < n; ++k) column[k] = row[k * stride] * inv_norm;
    eq_rhs_[num_eq_] = value * inv_norm;
    eq_scale_[num_eq_] = inv_norm;
    eq_kind_[num_eq_] = kind;
    eq_index_[num_eq_] = index;
    ++num_eq_;
  };
  const int ld_a = static_cast<int>(p.A.rows()), ld_c = static_cast<int>(p.C.rows());
  for (int i = 0; i < p.num_equalities; ++i) {
    const double* row = p.A.data() + i;
    const double norm = std::sqrt(qp_detail::squaredNorm(row, n, ld_a));
    const double b = p.b[i];
    if (!std::isfinite(norm) || !std::isfinite(b)) {
      invalid = true;  // NaN or ∞ in the row, or so large that its norm overflows
    } else if (norm == 0.0) {
      infeasible |= std::abs(b) > tol;
    } else {
      addEquality(row, ld_a, 1.0 / norm, b, kEq, i);
    }
  }
  // The rows of C stay where they are: their squared norms, column by column (C is column-major),
  // classify them; a usable row keeps 1/‖row‖ and its scaled sides.
  num_in_ = p.num_inequalities;
  c_data_ = p.C.data();
  c_ld_ = ld_c;
  double* squared = in_scale_.data();
  for (int i = 0; i < num_in_; ++i) squared[i] = 0.0;
  for (int k = 0; k < n; ++k) {
    const double* column = c_data_ + k * ld_c;
    for (int i = 0; i < num_in_; ++i) squared[i] += column[i] * column[i];
  }
  in_scale_.head(num_in_) = in_scale_.head(num_in_).cwiseSqrt().cwiseInverse();
  int finite_sides = 0;
  for (int i = 0; i < num_in_; ++i) {
    const double inv_norm = in_scale_[i];  // 0 for an overflowing or infinite row, ∞ for a zero row
    const double lo = p.c_lower[i], hi = p.c_upper[i];
    in_lower_[i] = -qp_detail::kInf;
    in_upper_[i] = qp_detail::kInf;
    in_scale_[i] = 1.0;
    const bool used = lo > -qp_detail::kInf || hi < qp_detail::kInf;
    const double* row = c_data_ + i;
    if (std::isnan(lo) || std::isnan(hi) || std::isnan(inv_norm) ||
        (inv_norm == 0.0 && (used || !qp_detail::allFinite(row, n, ld_c)))) {
      invalid = true;
    } else if (lo > hi || (lo == hi && std::isinf(lo))) {
      infeasible = true;
    } else if (inv_norm == qp_detail::kInf) {
      infeasible |= lo > tol || hi < -tol;
    } else if (inv_norm == 0.0) {
      // a row too large to scale, with no side: it constrains nothing
    } else if (lo == hi) {
      addEquality(row, ld_c, inv_norm, lo, kIneq, i);
    } else {
      in_lower_[i] = lo * inv_norm;
      in_upper_[i] = hi * inv_norm;
      in_scale_[i] = inv_norm;
      finite_sides += (lo > -qp_detail::kInf) + (hi < qp_detail::kInf);
    }
  }
  for (int j = 0; j < n; ++j) {
    const double lo = p.lower[j], hi = p.upper[j];
    bound_lower_[j] = lo;
    bound_upper_[j] = hi;
    if (std::isnan(lo) || std::isnan(hi)) {
      invalid = true;
    } else if (lo > hi || (lo == hi && std::isinf(lo))) {
      infeasible = true;
    } else if (lo == hi) {
      bound_lower_[j] = -qp_detail::kInf;
      bound_upper_[j] = qp_detail::kInf;
      tmp_.setZero();
      tmp_[j] = 1.0;
      addEquality(tmp_.data(), 1, 1.0, lo, kBound, j);
    } else {
      finite_sides += (lo > -qp_detail::kInf) + (hi < qp_detail::kInf);
    }
  }
  num_sides_ = num_eq_ + finite_sides;
  if (invalid) return QpStatus::kInvalidInput;
  if (infeasible) return QpStatus::kInfeasible;

  h_diagonal_ = diagonal;
  if (diagonal) {
    double d_min = qp_detail::kInf, d_max = 0.0;
    for (int j = 0; j < n; ++j) {
      d_min = std::min(d_min, H[j * (n + 1)]);
      d_max = std::max(d_max, H[j * (n + 1)]);
    }
    if (!(d_min > 1e-24 * d_max) || !(d_min > 0.0)) return QpStatus::kInvalidInput;
    J_.setZero();
    for (int j = 0; j < n; ++j) {
      J_(j, j) = 1.0 / std::sqrt(H[j * (n + 1)]);
      x_unc_[j] = -p.g[j] / H[j * (n + 1)];
    }
  } else if constexpr (N > 0) {  // fixed sizes: Eigen's LLT on the stack, no dynamic kernels
    const Eigen::LLT<Eigen::Matrix<double, N, N>> llt(p.H);
    if (!qp_detail::factorisationUsable(llt)) return QpStatus::kInvalidInput;
    Eigen::Matrix<double, N, N> J = Eigen::Matrix<double, N, N>::Identity();
    llt.matrixU().solveInPlace(J);
    J_ = J;
    x_unc_ = -llt.solve(p.g);
  } else {
    llt_.compute(p.H);
    if (!qp_detail::factorisationUsable(llt_)) return QpStatus::kInvalidInput;
    J_.setIdentity();
    llt_.matrixU().solveInPlace(J_);
    x_unc_ = -p.g;
    llt_.solveInPlace(x_unc_);
  }
  return QpStatus::kOptimal;
}

}  // namespace irk
