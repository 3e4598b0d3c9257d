// Goldfarb–Idnani dual active-set method (Math. Programming 27, 1983), written for small dense
// problems: the active normals are kept as J = L⁻ᵀQ and the triangular R with Jᵀ N_A = [R; 0].
// A row entering is one Householder reflection of J's last n−q columns (the equalities together
// are a Householder QR); a row leaving, Givens rotations that restore R. R's inverse diagonal is
// kept, so the triangular solves multiply instead of divide.
//
// This file: the problem, the settings, the solver's workspace and its result. The factor
// updates are in qp_factors.hpp, the data pass in qp_prepare.hpp, the active-set loop with its
// warm start in qp_active_set.cpp.

#include "irk/qp.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "irk/errors.hpp"

namespace irk {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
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

}  // namespace irk
