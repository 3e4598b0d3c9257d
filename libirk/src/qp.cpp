// Goldfarb–Idnani dual active-set method (Math. Programming 27, 1983), written for small dense
// problems: the active normals are kept as J = L⁻ᵀQ and the triangular R with Jᵀ N_A = [R; 0].
// A row entering is one Householder reflection of J's last n−q columns (the equalities together
// are a Householder QR); a row leaving, Givens rotations that restore R. R's inverse diagonal is
// kept, so the triangular solves multiply instead of divide.

#include "irk/qp.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "irk/errors.hpp"

namespace irk {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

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
}  // namespace

const char* to_string(QpStatus status) {
  switch (status) {
    case QpStatus::kOptimal:
      return "optimal";
    case QpStatus::kInfeasible:
      return "infeasible";
    case QpStatus::kMaxIterations:
      return "max iterations";
    case QpStatus::kInvalidInput:
      return "invalid input";
  }
  return "unknown";
}

void QpSettings::validate() const {
  if (!(feasibility_tolerance > 0.0 && feasibility_tolerance < 1e-2)) {
    throw InputError("QpSettings.feasibility_tolerance: expected a value in (0, 1e-2), got " +
                     formatNumber(feasibility_tolerance));
  }
  if (!(dependency_tolerance > 0.0 && dependency_tolerance < 1e-2)) {
    throw InputError("QpSettings.dependency_tolerance: expected a value in (0, 1e-2), got " +
                     formatNumber(dependency_tolerance));
  }
  if (max_iterations < 0) {
    throw InputError("QpSettings.max_iterations: expected >= 0, got " +
                     std::to_string(max_iterations));
  }
}

QpProblem::QpProblem(const QpDimensions& dims) : dims_(dims) {
  if (dims.variables <= 0 || dims.max_equalities < 0 || dims.max_inequalities < 0) {
    throw InputError("QpDimensions: expected variables > 0 and non-negative row counts, got " +
                     std::to_string(dims.variables) + " variables, " +
                     std::to_string(dims.max_equalities) + " equalities, " +
                     std::to_string(dims.max_inequalities) + " inequalities");
  }
  const int n = dims.variables;
  H.resize(n, n);
  g.resize(n);
  A.resize(dims.max_equalities, n);
  b.resize(dims.max_equalities);
  C.resize(dims.max_inequalities, n);
  c_lower.resize(dims.max_inequalities);
  c_upper.resize(dims.max_inequalities);
  lower.resize(n);
  upper.resize(n);
  reset();
}

void QpProblem::reset() {
  H.setIdentity();
  g.setZero();
  A.setZero();
  b.setZero();
  C.setZero();
  c_lower.setConstant(-kInf);
  c_upper.setConstant(kInf);
  lower.setConstant(-kInf);
  upper.setConstant(kInf);
  num_equalities = 0;
  num_inequalities = 0;
}

int QpProblem::addEquality(const Eigen::Ref<const Eigen::RowVectorXd>& a, double value) {
  checkSize(a.size(), dims_.variables, "QpProblem::addEquality row");
  if (num_equalities >= dims_.max_equalities) {
    throw InputError("QpProblem::addEquality: expected at most " +
                     std::to_string(dims_.max_equalities) + " equalities, got one more");
  }
  A.row(num_equalities) = a;
  b[num_equalities] = value;
  return num_equalities++;
}

int QpProblem::addInequality(const Eigen::Ref<const Eigen::RowVectorXd>& c, double lo, double hi) {
  checkSize(c.size(), dims_.variables, "QpProblem::addInequality row");
  if (num_inequalities >= dims_.max_inequalities) {
    throw InputError("QpProblem::addInequality: expected at most " +
                     std::to_string(dims_.max_inequalities) + " inequalities, got one more");
  }
  C.row(num_inequalities) = c;
  c_lower[num_inequalities] = lo;
  c_upper[num_inequalities] = hi;
  return num_inequalities++;
}

QpSolver::QpSolver(const QpDimensions& dims, const QpSettings& settings)
    : dims_(dims), settings_(settings), llt_(dims.variables) {
  settings.validate();
  QpProblem check(dims);  // validates the dimensions
  n_ = dims.variables;
  const int max_eq = dims.max_equalities + dims.max_inequalities + n_;
  eq_normal_.resize(n_, max_eq);
  eq_products_.resize(n_, max_eq);
  eq_rhs_.resize(max_eq);
  eq_scale_.resize(max_eq);
  eq_kind_.resize(max_eq);
  eq_index_.resize(max_eq);
  row_.resize(n_);
  row_values_.resize(dims.max_inequalities);
  in_lower_.resize(dims.max_inequalities);
  in_upper_.resize(dims.max_inequalities);
  in_scale_.resize(dims.max_inequalities);
  bound_lower_.resize(n_);
  bound_upper_.resize(n_);
  J_.resize(n_, n_);
  R_.resize(n_, n_);
  r_inv_.resize(n_);
  x_.resize(n_);
  u_.resize(n_ + 1);
  d_.resize(n_);
  z_.resize(n_);
  r_.resize(n_);
  x_unc_.resize(n_);
  tmp_.resize(n_);
  active_.reserve(n_ + 1);
  is_active_.resize(max_eq + 2 * dims.max_inequalities + 2 * n_);  // every id
  previous_kind_.reserve(n_);
  previous_index_.reserve(n_);
  previous_side_.reserve(n_);
  result_.x.setZero(n_);
  result_.equality_multipliers.setZero(dims.max_equalities);
  result_.inequality_multipliers.setZero(dims.max_inequalities);
  result_.bound_multipliers.setZero(n_);
}

void QpSolver::clearWarmStart() {
  previous_kind_.clear();
  previous_index_.clear();
  previous_side_.clear();
}

namespace {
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
template <int N>
inline double dot(const double* a, const double* b, int n_runtime) {
  const int n = N > 0 ? N : n_runtime;
  double s = 0.0;
  for (int k = 0; k < n; ++k) s += a[k] * b[k];
  return s;
}
}  // namespace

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
  invalid |= !allFinite(p.g.data(), n, 1) || asymmetry > 1e-9 * (1.0 + h_max);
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
    const double norm = std::sqrt(squaredNorm(row, n, ld_a));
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
    in_lower_[i] = -kInf;
    in_upper_[i] = kInf;
    in_scale_[i] = 1.0;
    const bool used = lo > -kInf || hi < kInf;
    const double* row = c_data_ + i;
    if (std::isnan(lo) || std::isnan(hi) || std::isnan(inv_norm) ||
        (inv_norm == 0.0 && (used || !allFinite(row, n, ld_c)))) {
      invalid = true;
    } else if (lo > hi || (lo == hi && std::isinf(lo))) {
      infeasible = true;
    } else if (inv_norm == kInf) {
      infeasible |= lo > tol || hi < -tol;
    } else if (inv_norm == 0.0) {
      // a row too large to scale, with no side: it constrains nothing
    } else if (lo == hi) {
      addEquality(row, ld_c, inv_norm, lo, kIneq, i);
    } else {
      in_lower_[i] = lo * inv_norm;
      in_upper_[i] = hi * inv_norm;
      in_scale_[i] = inv_norm;
      finite_sides += (lo > -kInf) + (hi < kInf);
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
      bound_lower_[j] = -kInf;
      bound_upper_[j] = kInf;
      tmp_.setZero();
      tmp_[j] = 1.0;
      addEquality(tmp_.data(), 1, 1.0, lo, kBound, j);
    } else {
      finite_sides += (lo > -kInf) + (hi < kInf);
    }
  }
  num_sides_ = num_eq_ + finite_sides;
  if (invalid) return QpStatus::kInvalidInput;
  if (infeasible) return QpStatus::kInfeasible;

  h_diagonal_ = diagonal;
  if (diagonal) {
    double d_min = kInf, d_max = 0.0;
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
    if (!factorisationUsable(llt)) return QpStatus::kInvalidInput;
    Eigen::Matrix<double, N, N> J = Eigen::Matrix<double, N, N>::Identity();
    llt.matrixU().solveInPlace(J);
    J_ = J;
    x_unc_ = -llt.solve(p.g);
  } else {
    llt_.compute(p.H);
    if (!factorisationUsable(llt_)) return QpStatus::kInvalidInput;
    J_.setIdentity();
    llt_.matrixU().solveInPlace(J_);
    x_unc_ = -p.g;
    llt_.solveInPlace(x_unc_);
  }
  return QpStatus::kOptimal;
}

double QpSolver::rhsOf(int id) const {
  if (id < num_eq_) return eq_rhs_[id];
  const Side s = sideOf(id);
  if (s.bound) return s.upper ? -bound_upper_[s.index] : bound_lower_[s.index];
  return s.upper ? -in_upper_[s.index] : in_lower_[s.index];
}

// n_idᵀ v.
template <int N>
double QpSolver::dotNormal(int id, const double* v) const {
  if (id < num_eq_) return dot<N>(eq_normal_.col(id).data(), v, n_);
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
    for (int k = 0; k < n; ++k) d[k] = dot<N>(J + k * n, v, n);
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
    for (int k = 0; k < n; ++k) d[k] = sign * dot<N>(J + k * n, row, n);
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
    givens(R[j + j * n], R[j + 1 + j * n], c, s);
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
  for (int k = 0; k < q; ++k) v[k] += dot<N>(J + k * n, p.g.data(), n);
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

void QpSolver::finish(const QpProblem& p, QpStatus status) {
  // Finite data can still be so large that the iterate overflows (found by fuzzing: rows of 1e170
  // against bounds of 1e307): never an optimum then.
  if (status == QpStatus::kOptimal && !(x_.allFinite() && u_.head(q_).allFinite())) {
    status = QpStatus::kInvalidInput;
  }
  result_.status = status;
  result_.x = x_;
  result_.equality_multipliers.setZero();
  result_.inequality_multipliers.setZero();
  result_.bound_multipliers.setZero();
  result_.active_inequalities = 0;
  previous_kind_.clear();
  previous_index_.clear();
  previous_side_.clear();
  for (int k = 0; k < q_; ++k) {
    const int id = active_[k];
    if (id < num_eq_) {
      const double value = u_[k] * eq_scale_[id];
      switch (eq_kind_[id]) {
        case kEq:
          result_.equality_multipliers[eq_index_[id]] += value;
          break;
        case kIneq:
          result_.inequality_multipliers[eq_index_[id]] += value;
          break;
        default:
          result_.bound_multipliers[eq_index_[id]] += value;
          break;
      }
      continue;
    }
    ++result_.active_inequalities;
    const Side s = sideOf(id);
    const int side = s.upper ? -1 : 1;
    const double value = u_[k] * side * (s.bound ? 1.0 : in_scale_[s.index]);
    (s.bound ? result_.bound_multipliers : result_.inequality_multipliers)[s.index] += value;
    if (status == QpStatus::kOptimal) {
      previous_kind_.push_back(s.bound ? kBound : kIneq);
      previous_index_.push_back(s.index);
      previous_side_.push_back(side);
    }
  }
  tmp_.noalias() = p.H * x_;
  result_.objective = 0.5 * x_.dot(tmp_) + p.g.dot(x_);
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
  // Then the previous active rows, taken as equalities: full primal steps.
  if (warm_start && !previous_kind_.empty()) {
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
