#include "irk/otmm.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>
#include <utility>

#include "irk/errors.hpp"
#include "irk/option_ranges.hpp"

namespace irk {

void OtmmOptions::validate() const {
  ranges::kOtmmSigmaS.check(sigma_s);
  ranges::kKappa.check(kappa);
  ranges::kCharacteristicLength.check(characteristic_length);
}

double otmmFactor(double sigma, double sigma_s, double kappa) {
  if (sigma >= sigma_s) return 1.0;
  if (sigma <= 0.0) return 0.0;
  return std::pow(sigma / sigma_s, 1.0 / kappa);
}

namespace {

// Cyclic Jacobi sweeps, at most this many: from the last cycle's eigenvectors two or three reach
// the tolerance (the off-diagonal part shrinks quadratically); more means M moved far.
constexpr int kMaxSweeps = 5;

// The rotation (c, s) of the classic Jacobi method (Golub & Van Loan, Alg. 8.5.1) that zeroes the
// off-diagonal entry apq between diagonal entries app and aqq. Near the diagonal (|t| < 1e-5)
// t = r (1 − r²) and c = 1 − t²/2 are exact to round-off (the next terms are below 1e-20) and
// take one division instead of two square roots and two divisions.
void jacobiRotation(double app, double aqq, double apq, double& c, double& s) {
  const double d = aqq - app;
  double t;
  if (std::abs(apq) < 1e-5 * std::abs(d)) {
    const double r = apq / d;
    t = r * (1.0 - r * r);
    c = 1.0 - 0.5 * t * t;
  } else {
    const double tau = d / (2.0 * apq);
    t = (tau >= 0.0 ? 1.0 : -1.0) / (std::abs(tau) + std::sqrt(1.0 + tau * tau));
    c = 1.0 / std::sqrt(1.0 + t * t);
  }
  s = t * c;
}

// The eigen-decomposition of the symmetric N×N M warm-started from V (the last cycle's
// eigenvectors, columns ascending): V is made orthonormal again (one Newton–Schulz step,
// V (3I − VᵀV)/2, so that round-off does not accumulate over cycles), A = Vᵀ M V is nearly
// diagonal, and cyclic Jacobi sweeps rotate it until its off-diagonal part has a Frobenius norm
// ≤ ε ‖M‖_F: then each diagonal entry is within ε ‖M‖_F of an eigenvalue (Weyl), the accuracy of
// the cold tridiagonal QR's backward error. On success V holds the eigenvectors and lambda the
// eigenvalues, both ascending; false (V undefined) when the sweeps do not get there.
template <int N>
bool warmEigen(const Otmm::TaskMatrix& M_in, Otmm::TaskMatrix& V_io, Otmm::TaskVector& lambda) {
  using Square = Eigen::Matrix<double, N, N>;
  const Square M = M_in;
  Square V = V_io, A, B;
  B.noalias() = -0.5 * (V.transpose() * V);
  B.diagonal().array() += 1.5;
  A.noalias() = V * B;
  V = A;
  B.noalias() = V.transpose() * M;
  A.noalias() = B * V;
  const double tol = std::numeric_limits<double>::epsilon() * M.norm();
  for (int sweep = 0;; ++sweep) {
    double off2 = 0.0;
    for (int q = 1; q < N; ++q) off2 += A.col(q).head(q).squaredNorm();
    if (off2 <= tol * tol) break;  // also false for a NaN: the cold decomposition takes it
    if (sweep == kMaxSweeps) return false;
    for (int q = 1; q < N; ++q) {
      for (int p = 0; p < q; ++p) {
        if (A(p, q) == 0.0) continue;
        double c, s;
        jacobiRotation(A(p, p), A(q, q), A(p, q), c, s);
        for (int k = 0; k < N; ++k) {  // A ← A G, then A ← Gᵀ A, V ← V G
          const double akp = A(k, p), akq = A(k, q);
          A(k, p) = c * akp - s * akq;
          A(k, q) = s * akp + c * akq;
        }
        for (int k = 0; k < N; ++k) {
          const double apk = A(p, k), aqk = A(q, k);
          A(p, k) = c * apk - s * aqk;
          A(q, k) = s * apk + c * aqk;
        }
        for (int k = 0; k < N; ++k) {
          const double vkp = V(k, p), vkq = V(k, q);
          V(k, p) = c * vkp - s * vkq;
          V(k, q) = s * vkp + c * vkq;
        }
      }
    }
  }
  // Ascending, as the cold decomposition gives them (an insertion sort: the order changes only
  // where two eigenvalues cross).
  lambda = A.diagonal();
  for (int i = 1; i < N; ++i) {
    for (int j = i; j > 0 && lambda[j] < lambda[j - 1]; --j) {
      std::swap(lambda[j], lambda[j - 1]);
      V.col(j).swap(V.col(j - 1));
    }
  }
  V_io = V;
  return true;
}

bool warmEigenOfSize(const Otmm::TaskMatrix& M, Otmm::TaskMatrix& V, Otmm::TaskVector& lambda) {
  switch (M.rows()) {
    case 1: return false;  // nothing to warm-start
    case 2: return warmEigen<2>(M, V, lambda);
    case 3: return warmEigen<3>(M, V, lambda);
    case 4: return warmEigen<4>(M, V, lambda);
    case 5: return warmEigen<5>(M, V, lambda);
    default: return warmEigen<6>(M, V, lambda);
  }
}

}  // namespace

void Otmm::decompose() {
  const int n = static_cast<int>(M_.rows());
  warm_ = has_vectors_ && U_.rows() == n && warmEigenOfSize(M_, U_, lambda_);
  if (!warm_) {
    eigen_.compute(M_, Eigen::ComputeEigenvectors);
    lambda_ = eigen_.eigenvalues();
    U_ = eigen_.eigenvectors();
  }
  has_vectors_ = lambda_.allFinite() && U_.allFinite();
}

void Otmm::modify(const OtmmOptions& options, const Eigen::Ref<const Eigen::MatrixXd>& J,
                  const bool* angular_rows, const Eigen::Ref<const Eigen::VectorXd>& xdot,
                  Eigen::Ref<Eigen::VectorXd> xdot_R) {
  const int n = static_cast<int>(J.rows());
  const int m = static_cast<int>(J.cols());
  if (n < 1 || n > 6) throw InputError("Otmm: expected 1..6 task rows, got " + std::to_string(n));
  checkSize(xdot.size(), n, "Otmm: xdot");
  checkSize(xdot_R.size(), n, "Otmm: xdot_R");
  scale_.resize(n);
  for (int i = 0; i < n; ++i) scale_[i] = angular_rows[i] ? options.characteristic_length : 1.0;
  // eq. 20 (J = U Σ Vᵀ) through M = (S J)(S J)ᵀ = S (J Jᵀ) S: its eigenvectors are the left
  // singular vectors of S·J, its eigenvalues the squared singular values.
  M_.resize(n, n);
  M_.noalias() = J * J.transpose();
  M_ = scale_.asDiagonal() * M_ * scale_.asDiagonal();
  decompose();
  sigma_.resize(n);
  for (int i = 0; i < n; ++i) sigma_[i] = std::sqrt(std::max(lambda_[i], 0.0));
  const int structural_zeros = std::max(0, n - m);
  sigma_min_ = sigma_[std::min(structural_zeros, n - 1)];
  const bool modify = options.enabled && sigma_[0] <= options.sigma_s;

  scaled_ = scale_.cwiseProduct(xdot);
  modified_ = 0;
  if (modify) {
    for (int i = 0; i < n; ++i) {
      if (sigma_[i] > options.sigma_s) break;  // ascending
      const double keep = otmmFactor(sigma_[i], options.sigma_s, options.kappa);
      const double component = U_.col(i).dot(scaled_);
      scaled_ -= (1.0 - keep) * component * U_.col(i);  // eq. 21, for every σ_i ≤ σ_s
      ++modified_;
    }
  }
  xdot_R = scaled_.cwiseQuotient(scale_);
}

void dampedLeastSquares(const Eigen::Ref<const Eigen::MatrixXd>& J,
                        const Eigen::Ref<const Eigen::VectorXd>& xdot, double mu,
                        Eigen::Ref<Eigen::VectorXd> qdot) {
  const int n = static_cast<int>(J.rows());
  if (n < 1 || n > 6) throw InputError("dampedLeastSquares: expected 1..6 task rows, got " + std::to_string(n));
  checkSize(xdot.size(), n, "dampedLeastSquares: xdot");
  checkSize(qdot.size(), J.cols(), "dampedLeastSquares: qdot");
  Otmm::TaskMatrix A(n, n);
  A.noalias() = J * J.transpose();
  A.diagonal().array() += mu;
  Otmm::TaskVector y = xdot;
  // LDLT copes with a singular J J ᵀ when μ = 0 (pseudoinverse on the range).
  Eigen::LDLT<Otmm::TaskMatrix> ldlt(A);
  y = ldlt.solve(y);
  qdot.noalias() = J.transpose() * y;
}

double adaptiveDamping(double sigma_min, double sigma_s, double mu_max) {
  if (sigma_min >= sigma_s) return 0.0;
  const double ratio = sigma_min / sigma_s;
  return mu_max * (1.0 - ratio * ratio);
}

}  // namespace irk
