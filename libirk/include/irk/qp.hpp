#pragma once
/// @file
/// A dense strictly convex QP solver: the dual active-set method of Goldfarb and Idnani.
///
/// Solves
/// @code
///   minimize    ½ xᵀ H x + gᵀ x
///   subject to  A x = b                      (equalities, num_equalities rows)
///               c_lower ≤ C x ≤ c_upper      (general inequalities, num_inequalities rows)
///               lower ≤ x ≤ upper            (bounds)
/// @endcode
/// with H symmetric positive definite. Infinite entries of c_lower, c_upper, lower, upper mean "no
/// constraint on that side". Sized once for the largest problem; a solve allocates nothing. The
/// rows of C are read where they are (scaled by 1/‖row‖ on the fly); 6, 7 and 8 variables run
/// loops of fixed length, other sizes the same code at run-time size.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <vector>

namespace irk {

/// Capacities of a QP: the number of variables and the most rows of each kind it will hold.
struct QpDimensions {
  int variables = 0;
  int max_equalities = 0;
  int max_inequalities = 0;
};

/// Problem data, filled in place each cycle (sized once from QpDimensions).
class QpProblem {
 public:
  explicit QpProblem(const QpDimensions& dims);

  /// Sets H = I, g = 0, no rows, infinite bounds.
  void reset();

  /// Adds the equality row aᵀx = value; returns its index. @throws InputError when full.
  int addEquality(const Eigen::Ref<const Eigen::RowVectorXd>& a, double value);
  /// Adds the row lower ≤ cᵀx ≤ upper; returns its index. @throws InputError when full.
  int addInequality(const Eigen::Ref<const Eigen::RowVectorXd>& c, double lower, double upper);

  const QpDimensions& dimensions() const { return dims_; }
  int numVariables() const { return dims_.variables; }

  Eigen::MatrixXd H;        ///< n×n, symmetric positive definite.
  Eigen::VectorXd g;        ///< n.
  Eigen::MatrixXd A;        ///< max_equalities×n; the first num_equalities rows are used.
  Eigen::VectorXd b;        ///< max_equalities.
  Eigen::MatrixXd C;        ///< max_inequalities×n; the first num_inequalities rows are used.
  Eigen::VectorXd c_lower;  ///< max_inequalities.
  Eigen::VectorXd c_upper;  ///< max_inequalities.
  Eigen::VectorXd lower;    ///< n.
  Eigen::VectorXd upper;    ///< n.
  int num_equalities = 0;
  int num_inequalities = 0;

 private:
  QpDimensions dims_;
};

/// Outcome of a solve. Numerical outcomes are statuses, never exceptions.
enum class QpStatus {
  kOptimal,        ///< x is the unique minimizer.
  kInfeasible,     ///< The constraints have no common point (x is the last iterate).
  kMaxIterations,  ///< The iteration limit was reached (x is the last iterate).
  kInvalidInput,   ///< NaN data, H not positive definite, bounds with lower > upper, bad sizes,
                   ///< or data so large that the iterate overflows.
};

/// "optimal", "infeasible", "max iterations", "invalid input".
const char* to_string(QpStatus status);

struct QpSettings {
  /// A row counts as violated when it is off by more than this (rows are scaled to unit norm).
  double feasibility_tolerance = 1e-10;
  /// A new active row whose component outside the span of the active rows is below this (relative)
  /// is linearly dependent on them.
  double dependency_tolerance = 1e-12;
  /// Iteration limit; 0 means 5·(variables + rows) + 20.
  int max_iterations = 0;
  /// @throws InputError naming the field when a value is out of range.
  void validate() const;
};

/// Solution and diagnostics. Multipliers satisfy H x + g = Aᵀ y + Cᵀ z + w, with z_i > 0 where the
/// lower side of row i is active, z_i < 0 where its upper side is, and likewise w for the bounds.
struct QpResult {
  QpStatus status = QpStatus::kInvalidInput;
  Eigen::VectorXd x;                     ///< n.
  Eigen::VectorXd equality_multipliers;  ///< y, num_equalities used.
  Eigen::VectorXd inequality_multipliers;  ///< z, num_inequalities used.
  Eigen::VectorXd bound_multipliers;     ///< w, n.
  double objective = 0.0;
  int iterations = 0;                    ///< Active-set changes.
  int active_inequalities = 0;           ///< Rows (general and bounds) active at the solution.
};

/// Goldfarb–Idnani dual active-set solver with warm start from the previous active set.
class QpSolver {
 public:
  explicit QpSolver(const QpDimensions& dims, const QpSettings& settings = {});

  /// Solves `problem`. With warm_start, the rows active at the previous solution (by kind and index)
  /// are tried first; the answer is the same, only reached in fewer iterations.
  /// @throws InputError when `problem` was sized for other dimensions.
  const QpResult& solve(const QpProblem& problem, bool warm_start = false);

  /// Forgets the previous active set: the next warm-started solve starts cold.
  void clearWarmStart();

  const QpResult& result() const { return result_; }
  const QpSettings& settings() const { return settings_; }

 private:
  // This solve's constraints, each side of each row a "≥" row with an id: the equalities first
  // (rows of A, rows of C with equal sides, fixed bounds), then side s (0: lower, 1: upper) of row i
  // of C as num_eq_ + 2i + s, then side s of the bound on x_j as num_eq_ + 2·num_in_ + 2j + s.
  enum RowKind : int { kEq = 0, kIneq = 1, kBound = 2 };

  // The solve for n = N variables (N = 0: n_ at run time); the fixed sizes let loops unroll.
  template <int N> void solveFor(const QpProblem& p, bool warm_start);
  template <int N> QpStatus prepare(const QpProblem& p);
  template <int N> bool takeAsEquality(int id);
  template <int N> void retakePreviousActiveSet(const QpProblem& p);
  template <int N> bool projectNormal(int id);
  template <int N> void stepDirections();
  template <int N> bool dependent() const;
  template <int N> void addToActive(int id, double* also, int also_columns);
  template <int N> void dropFromActive(int position);
  template <int N> void subproblemSolution(const QpProblem& p);
  template <int N> double dotNormal(int id, const double* v) const;
  double rhsOf(int id) const;
  // The side behind an id ≥ num_eq_: of a bound or of a row of C, its index, and which side.
  struct Side {
    bool bound;
    int index;
    bool upper;
  };
  Side sideOf(int id) const {
    id -= num_eq_;
    const bool bound = id >= 2 * num_in_;
    if (bound) id -= 2 * num_in_;
    return {bound, id / 2, id % 2 != 0};
  }
  void finish(const QpProblem& p, QpStatus status);

  QpDimensions dims_;
  QpSettings settings_;
  QpResult result_;

  int n_ = 0;
  // Equality rows, scaled to unit norm (columns of eq_normal_), with their right-hand sides, the
  // scale 1/‖row‖ that maps their multipliers back, and where they came from.
  Eigen::MatrixXd eq_normal_;
  Eigen::MatrixXd eq_products_;  // JᵀN_E while the equalities enter
  Eigen::VectorXd eq_rhs_, eq_scale_;
  std::vector<int> eq_kind_, eq_index_;
  int num_eq_ = 0;
  // The rows of C are read in place (c_data_, leading dimension c_ld_), scaled by in_scale_ =
  // 1/‖row‖; in_lower_, in_upper_ are the scaled sides, ∓∞ where a side does not constrain
  // (infinite, or the row is an equality or zero).
  const double* c_data_ = nullptr;
  int c_ld_ = 0;
  Eigen::VectorXd in_lower_, in_upper_, in_scale_;
  Eigen::VectorXd row_, row_values_;  // one scaled row; C x
  int num_in_ = 0;
  // The bounds, with ∓∞ for a fixed variable (an equality then).
  Eigen::VectorXd bound_lower_, bound_upper_;
  bool h_diagonal_ = false;
  int num_sides_ = 0;  // equalities plus finite sides: the iteration limit's size

  Eigen::LLT<Eigen::MatrixXd> llt_;
  Eigen::MatrixXd J_;        // n×n: the first q columns span the active normals (in H⁻¹ metric)
  Eigen::MatrixXd R_;        // n×n upper triangular (top-left q×q used)
  Eigen::VectorXd r_inv_;    // 1 / R's diagonal
  Eigen::VectorXd x_, u_, d_, z_, r_, x_unc_, tmp_;
  std::vector<int> active_;  // ids in the active set, in order; q = active_.size()
  std::vector<char> is_active_;
  int q_ = 0;

  // Previous active set for warm start: (kind, index, side) triples.
  std::vector<int> previous_kind_, previous_index_, previous_side_;
};

}  // namespace irk
