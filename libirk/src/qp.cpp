// Goldfarb–Idnani dual active-set method (Math. Programming 27, 1983), written for small dense
// problems: the active normals are kept as J = L⁻ᵀQ and the triangular R with Jᵀ N_A = [R; 0],
// updated by Givens rotations when a row enters or leaves.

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
  max_rows_ = dims.max_equalities + 2 * dims.max_inequalities + 2 * n_;
  N_.resize(n_, max_rows_);
  rhs_.resize(max_rows_);
  scale_.resize(max_rows_);
  kind_.resize(max_rows_);
  index_.resize(max_rows_);
  side_.resize(max_rows_);
  J_.resize(n_, n_);
  R_.resize(n_, n_);
  x_.resize(n_);
  u_.resize(n_ + 1);
  d_.resize(n_);
  z_.resize(n_);
  r_.resize(n_);
  x_unc_.resize(n_);
  tmp_.resize(n_);
  active_.reserve(n_ + 1);
  is_active_.resize(max_rows_);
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

bool QpSolver::checkInput(const QpProblem& p) const {
  const int n = n_;
  if (!p.H.allFinite() || !p.g.allFinite()) return false;
  if (!p.A.topRows(p.num_equalities).allFinite() || !p.b.head(p.num_equalities).allFinite()) {
    return false;
  }
  if (!p.C.topRows(p.num_inequalities).allFinite()) return false;
  for (int i = 0; i < p.num_inequalities; ++i) {
    if (std::isnan(p.c_lower[i]) || std::isnan(p.c_upper[i])) return false;
  }
  for (int j = 0; j < n; ++j) {
    if (std::isnan(p.lower[j]) || std::isnan(p.upper[j])) return false;
  }
  // Symmetry (relative to the largest entry).
  const double h_max = p.H.cwiseAbs().maxCoeff();
  for (int r = 0; r < n; ++r) {
    for (int c = r + 1; c < n; ++c) {
      if (std::abs(p.H(r, c) - p.H(c, r)) > 1e-9 * (1.0 + h_max)) return false;
    }
  }
  return true;
}

// Every constraint as a unit-norm row nᵀx ≥ rhs (equalities first, as nᵀx = rhs).
void QpSolver::buildRows(const QpProblem& p) {
  num_rows_ = 0;
  auto add = [&](const auto& row, double value, int kind, int index, int side) {
    const double norm = row.norm();
    N_.col(num_rows_) = row.transpose() * (side / norm);
    rhs_[num_rows_] = value * side / norm;
    scale_[num_rows_] = 1.0 / norm;
    kind_[num_rows_] = kind;
    index_[num_rows_] = index;
    side_[num_rows_] = side;
    ++num_rows_;
  };
  for (int i = 0; i < p.num_equalities; ++i) {
    if (p.A.row(i).norm() > 0.0) add(p.A.row(i), p.b[i], kEq, i, 1);
  }
  for (int i = 0; i < p.num_inequalities; ++i) {
    if (p.c_lower[i] == p.c_upper[i] && p.C.row(i).norm() > 0.0) {
      add(p.C.row(i), p.c_lower[i], kIneq, i, 1);
    }
  }
  for (int j = 0; j < n_; ++j) {
    if (p.lower[j] == p.upper[j]) add(Eigen::RowVectorXd::Unit(n_, j), p.lower[j], kBound, j, 1);
  }
  num_eq_rows_ = num_rows_;
  for (int i = 0; i < p.num_inequalities; ++i) {
    if (p.c_lower[i] == p.c_upper[i] || p.C.row(i).norm() == 0.0) continue;
    if (p.c_lower[i] > -kInf) add(p.C.row(i), p.c_lower[i], kIneq, i, 1);
    if (p.c_upper[i] < kInf) add(p.C.row(i), p.c_upper[i], kIneq, i, -1);
  }
  auto addBound = [&](int j, double value, int side) {  // unit rows need no normalisation
    N_.col(num_rows_).setZero();
    N_(j, num_rows_) = side;
    rhs_[num_rows_] = value * side;
    scale_[num_rows_] = 1.0;
    kind_[num_rows_] = kBound;
    index_[num_rows_] = j;
    side_[num_rows_] = side;
    ++num_rows_;
  };
  for (int j = 0; j < n_; ++j) {
    if (p.lower[j] == p.upper[j]) continue;
    if (p.lower[j] > -kInf) addBound(j, p.lower[j], 1);
    if (p.upper[j] < kInf) addBound(j, p.upper[j], -1);
  }
}

// Adds row `row` to the active set: rotates d = Jᵀn so that its tail vanishes and appends d's head
// as a new column of R. Returns false (and changes nothing) when the row depends on the active ones.
bool QpSolver::addToActive(int row) {
  const int q = q_;
  d_.noalias() = J_.transpose().lazyProduct(N_.col(row));
  const double tail = d_.tail(n_ - q).norm();
  if (tail <= settings_.dependency_tolerance * (1.0 + d_.norm())) return false;
  for (int j = n_ - 1; j > q; --j) {
    double c, s;
    givens(d_[j - 1], d_[j], c, s);
    if (s == 0.0) continue;
    d_[j - 1] = c * d_[j - 1] + s * d_[j];
    d_[j] = 0.0;
    for (int k = 0; k < n_; ++k) {
      const double a = J_(k, j - 1), b = J_(k, j);
      J_(k, j - 1) = c * a + s * b;
      J_(k, j) = -s * a + c * b;
    }
  }
  R_.col(q).head(q + 1) = d_.head(q + 1);
  active_.push_back(row);
  is_active_[row] = 1;
  ++q_;
  return true;
}

// Removes the active row at `position` (and its multiplier), restoring R to upper triangular.
void QpSolver::dropFromActive(int position) {
  const int q = q_;
  is_active_[active_[position]] = 0;
  for (int k = position; k < q - 1; ++k) {
    R_.col(k).head(k + 2) = R_.col(k + 1).head(k + 2);
    u_[k] = u_[k + 1];
    active_[k] = active_[k + 1];
  }
  active_.pop_back();
  for (int j = position; j < q - 1; ++j) {
    double c, s;
    givens(R_(j, j), R_(j + 1, j), c, s);
    if (s == 0.0) continue;
    for (int k = j; k < q - 1; ++k) {
      const double a = R_(j, k), b = R_(j + 1, k);
      R_(j, k) = c * a + s * b;
      R_(j + 1, k) = -s * a + c * b;
    }
    R_(j + 1, j) = 0.0;
    for (int k = 0; k < n_; ++k) {
      const double a = J_(k, j), b = J_(k, j + 1);
      J_(k, j) = c * a + s * b;
      J_(k, j + 1) = -s * a + c * b;
    }
  }
  --q_;
}

// x and u of the problem restricted to the active set as equalities:
// v = R⁻ᵀ b_A + J₁ᵀ g, x = x_unc + J₁ v, u = R⁻¹ v.
void QpSolver::subproblemSolution(const Eigen::VectorXd& g) {
  const int q = q_;
  for (int k = 0; k < q; ++k) tmp_[k] = rhs_[active_[k]];
  auto Rq = R_.topLeftCorner(q, q).triangularView<Eigen::Upper>();
  Rq.transpose().solveInPlace(tmp_.head(q));
  tmp_.head(q).noalias() += J_.leftCols(q).transpose() * g;
  x_ = x_unc_;
  x_.noalias() += J_.leftCols(q) * tmp_.head(q);
  u_.head(q) = tmp_.head(q);
  Rq.solveInPlace(u_.head(q));
}

void QpSolver::finish(const QpProblem& p, QpStatus status) {
  // Finite data can still be so large that the iterate overflows (found by fuzzing: rows of 1e170
  // against bounds of 1e307): never an optimum then.
  if (status == QpStatus::kOptimal && !(x_.allFinite() && u_.head(q_).allFinite())) status = QpStatus::kInvalidInput;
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
    const int row = active_[k];
    const double value = u_[k] * side_[row] * scale_[row];
    switch (kind_[row]) {
      case kEq:
        result_.equality_multipliers[index_[row]] += value;
        break;
      case kIneq:
        result_.inequality_multipliers[index_[row]] += value;
        break;
      case kBound:
        result_.bound_multipliers[index_[row]] += value;
        break;
    }
    if (row >= num_eq_rows_) {
      ++result_.active_inequalities;
      if (status == QpStatus::kOptimal) {
        previous_kind_.push_back(kind_[row]);
        previous_index_.push_back(index_[row]);
        previous_side_.push_back(side_[row]);
      }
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
  result_.iterations = 0;
  q_ = 0;
  active_.clear();
  x_.setZero();
  u_.setZero();
  if (!checkInput(p)) {
    finish(p, QpStatus::kInvalidInput);
    return result_;
  }
  // Bounds or rows whose two sides contradict each other.
  for (int j = 0; j < n_; ++j) {
    if (p.lower[j] > p.upper[j]) {
      finish(p, QpStatus::kInfeasible);
      return result_;
    }
  }
  for (int i = 0; i < p.num_inequalities; ++i) {
    const bool zero_row = p.C.row(i).norm() == 0.0;
    if (p.c_lower[i] > p.c_upper[i] ||
        (zero_row && (p.c_lower[i] > settings_.feasibility_tolerance ||
                      p.c_upper[i] < -settings_.feasibility_tolerance))) {
      finish(p, QpStatus::kInfeasible);
      return result_;
    }
  }
  for (int i = 0; i < p.num_equalities; ++i) {
    if (p.A.row(i).norm() == 0.0 && std::abs(p.b[i]) > settings_.feasibility_tolerance) {
      finish(p, QpStatus::kInfeasible);
      return result_;
    }
  }

  // J = L⁻ᵀ with H = L Lᵀ, so that Jᵀ H J = I. A diagonal H (the usual W) needs no factorisation.
  bool diagonal = true;
  for (int c = 0; c < n_ && diagonal; ++c) {
    for (int r = 0; r < n_; ++r) {
      if (r != c && p.H(r, c) != 0.0) {
        diagonal = false;
        break;
      }
    }
  }
  if (diagonal) {
    const double h_min = p.H.diagonal().minCoeff(), h_max = p.H.diagonal().maxCoeff();
    if (!(h_min > 1e-24 * h_max) || !(h_min > 0.0)) {
      finish(p, QpStatus::kInvalidInput);
      return result_;
    }
    J_.setZero();
    J_.diagonal() = p.H.diagonal().cwiseSqrt().cwiseInverse();
    x_unc_ = -p.g.cwiseQuotient(p.H.diagonal());
  } else {
    llt_.compute(p.H);
    if (llt_.info() != Eigen::Success) {
      finish(p, QpStatus::kInvalidInput);
      return result_;
    }
    const double l_min = llt_.matrixLLT().diagonal().minCoeff();
    const double l_max = llt_.matrixLLT().diagonal().maxCoeff();
    if (!(l_min > 1e-12 * l_max)) {  // numerically singular H
      finish(p, QpStatus::kInvalidInput);
      return result_;
    }
    J_.setIdentity();
    llt_.matrixU().solveInPlace(J_);
    x_unc_ = -p.g;
    llt_.solveInPlace(x_unc_);
  }
  R_.setZero();
  x_ = x_unc_;

  buildRows(p);
  std::fill(is_active_.begin(), is_active_.begin() + num_rows_, 0);
  const double tol = settings_.feasibility_tolerance;
  const int max_iterations =
      settings_.max_iterations > 0 ? settings_.max_iterations : 5 * (n_ + num_rows_) + 20;

  // Equalities, then the previous active rows, taken as equalities: full primal steps.
  auto takeAsEquality = [&](int row) {
    d_.noalias() = J_.transpose().lazyProduct(N_.col(row));
    const int q = q_;
    z_.noalias() = J_.rightCols(n_ - q).lazyProduct(d_.tail(n_ - q));
    const double residual = rhs_[row] - N_.col(row).dot(x_);
    if (d_.tail(n_ - q).norm() <= settings_.dependency_tolerance * (1.0 + d_.norm())) {
      return std::abs(residual) <= tol ? 0 : -1;  // redundant (consistent) or contradicting
    }
    r_.head(q) = d_.head(q);
    R_.topLeftCorner(q, q).triangularView<Eigen::Upper>().solveInPlace(r_.head(q));
    const double t = residual / z_.dot(N_.col(row));
    x_ += t * z_;
    u_.head(q) -= t * r_.head(q);
    if (!addToActive(row)) return 0;
    u_[q] = t;
    return 1;
  };
  for (int row = 0; row < num_eq_rows_; ++row) {
    if (takeAsEquality(row) < 0) {
      finish(p, QpStatus::kInfeasible);
      return result_;
    }
  }
  if (warm_start && !previous_kind_.empty()) {
    bool added = false;
    for (std::size_t k = 0; k < previous_kind_.size(); ++k) {
      for (int row = num_eq_rows_; row < num_rows_; ++row) {
        if (kind_[row] == previous_kind_[k] && index_[row] == previous_index_[k] &&
            side_[row] == previous_side_[k] && !is_active_[row]) {
          if (q_ < n_ && takeAsEquality(row) > 0) added = true;
          break;
        }
      }
    }
    if (added) {
      // Drop warm-start rows whose multiplier came out negative, re-solving the subproblem each time.
      while (true) {
        subproblemSolution(p.g);
        int worst = -1;
        double most_negative = 0.0;
        for (int k = 0; k < q_; ++k) {
          if (active_[k] >= num_eq_rows_ && u_[k] < most_negative) {
            most_negative = u_[k];
            worst = k;
          }
        }
        if (worst < 0) break;
        dropFromActive(worst);
      }
    }
  }

  while (true) {
    if (++result_.iterations > max_iterations) {
      finish(p, QpStatus::kMaxIterations);
      return result_;
    }
    // The most violated inactive row.
    int violated = -1;
    double worst = -tol;
    for (int row = num_eq_rows_; row < num_rows_; ++row) {
      if (is_active_[row]) continue;
      const double slack = N_.col(row).dot(x_) - rhs_[row];
      if (slack < worst) {
        worst = slack;
        violated = row;
      }
    }
    if (violated < 0) {
      finish(p, QpStatus::kOptimal);
      return result_;
    }
    double u_plus = 0.0;
    double slack = worst;
    while (true) {
      const int q = q_;
      d_.noalias() = J_.transpose().lazyProduct(N_.col(violated));
      z_.noalias() = J_.rightCols(n_ - q).lazyProduct(d_.tail(n_ - q));
      r_.head(q) = d_.head(q);
      R_.topLeftCorner(q, q).triangularView<Eigen::Upper>().solveInPlace(r_.head(q));
      // Dual step: the largest t keeping the active inequalities' multipliers non-negative.
      double t1 = kInf;
      int leaving = -1;
      for (int k = 0; k < q; ++k) {
        if (active_[k] < num_eq_rows_ || r_[k] <= 0.0) continue;
        const double ratio = u_[k] / r_[k];
        if (ratio < t1) {
          t1 = ratio;
          leaving = k;
        }
      }
      // Primal step: the t that makes the violated row hold with equality.
      const bool z_zero =
          d_.tail(n_ - q).norm() <= settings_.dependency_tolerance * (1.0 + d_.norm());
      const double t2 = z_zero ? kInf : -slack / z_.dot(N_.col(violated));
      const double t = std::min(t1, t2);
      if (t == kInf) {
        finish(p, QpStatus::kInfeasible);
        return result_;
      }
      if (++result_.iterations > max_iterations) {
        finish(p, QpStatus::kMaxIterations);
        return result_;
      }
      u_.head(q) -= t * r_.head(q);
      u_plus += t;
      if (t2 == kInf) {
        dropFromActive(leaving);
        continue;
      }
      x_ += t * z_;
      if (t2 <= t1) {
        if (!addToActive(violated)) {
          finish(p, QpStatus::kInfeasible);
          return result_;
        }
        u_[q_ - 1] = u_plus;
        break;
      }
      dropFromActive(leaving);
      slack = N_.col(violated).dot(x_) - rhs_[violated];
    }
  }
}

}  // namespace irk
