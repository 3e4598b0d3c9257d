#pragma once
/// @file
/// Singularity avoidance by online task modification (OTMM, paper eq. 20–21), and damped least
/// squares (eq. 22) as its reference.

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

namespace irk {

/// Parameters of OTMM. Every singular direction with σ ≤ σ_s has its task component scaled by
/// p(σ) = (σ/σ_s)^(1/κ): p(0) = 0, p(σ_s) = 1.
struct OtmmOptions {
  bool enabled = true;
  double sigma_s = 0.05;  ///< σ_s > 0, in the scaled task space (m/rad... see length).
  double kappa = 3.0;     ///< κ > 0; 3 is the paper's cube root.
  /// Characteristic length L (m) > 0: angular task rows are multiplied by L so that they are
  /// commensurate with linear ones (S = diag(1, 1, 1, L, L, L) on the selected rows).
  double characteristic_length = 1.0;
  /// @throws InputError naming the field when a value is out of range.
  void validate() const;
};

/// Workspace for OTMM on task Jacobians of up to 6 rows.
class Otmm {
 public:
  /// Fixed-capacity types: no heap allocation for up to 6 task rows.
  using TaskMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;
  using TaskVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>;

  Otmm() = default;

  /// Computes ẋ_R from ẋ for the task Jacobian J (n×m, n ≤ 6). Row i of J is angular when
  /// angular_rows[i] is true. The eigen-decomposition starts from the last call's eigenvectors
  /// (equal to the decomposition from scratch to round-off; see decompose()).
  /// @param[out] xdot_R n. With options.enabled false, xdot_R = xdot (σ's are still computed).
  void modify(const OtmmOptions& options, const Eigen::Ref<const Eigen::MatrixXd>& J,
              const bool* angular_rows, const Eigen::Ref<const Eigen::VectorXd>& xdot,
              Eigen::Ref<Eigen::VectorXd> xdot_R);

  /// Singular values of S·J from the last call, ascending (n of them; when n > m the first n − m
  /// are structurally zero).
  const TaskVector& singularValues() const { return sigma_; }
  /// The smallest of the min(n, m) singular values of S·J.
  double sigmaMin() const { return sigma_min_; }
  /// Directions modified in the last call (σ ≤ σ_s).
  int numModified() const { return modified_; }
  /// The eigenvectors of M = (S J)(S J)ᵀ from the last call, in the order of singularValues().
  const TaskMatrix& directions() const { return U_; }
  /// Whether the last call started from the call before's eigenvectors (a few Jacobi sweeps on
  /// the nearly diagonal Vᵀ M V) rather than decomposing M from scratch.
  bool lastWasWarm() const { return warm_; }
  /// The next call decomposes M from scratch (Eigen's tridiagonal QR), as the first one does.
  void clearWarmStart() { has_vectors_ = false; }

 private:
  // Eigenvalues (ascending, into lambda_) and eigenvectors (U_) of M_: warm-started from U_ when
  // the last call left it, else (or when the sweeps do not converge) from scratch.
  void decompose();

  TaskMatrix M_, U_;
  TaskVector sigma_, scaled_, scale_, lambda_;
  Eigen::SelfAdjointEigenSolver<TaskMatrix> eigen_;
  double sigma_min_ = 0.0;
  int modified_ = 0;
  bool has_vectors_ = false, warm_ = false;
};

/// p(σ) = (σ/σ_s)^(1/κ) for σ < σ_s, else 1.
double otmmFactor(double sigma, double sigma_s, double kappa);

/// Damped least squares q̇ = Jᵀ (J Jᵀ + μ I)⁻¹ ẋ (eq. 22), for up to 6 task rows.
/// @param[out] qdot m.
void dampedLeastSquares(const Eigen::Ref<const Eigen::MatrixXd>& J,
                        const Eigen::Ref<const Eigen::VectorXd>& xdot, double mu,
                        Eigen::Ref<Eigen::VectorXd> qdot);

/// Adaptive damping μ = μ_max (1 − (σ_min/σ_s)²) below σ_s, 0 above (Nakamura–Hanafusa).
double adaptiveDamping(double sigma_min, double sigma_s, double mu_max);

}  // namespace irk
