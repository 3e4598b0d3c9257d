#include "irk/otmm.hpp"

#include <Eigen/Cholesky>
#include <cmath>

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
  // Eigenvalues first; the eigenvectors only when some direction is at or below σ_s.
  eigen_.compute(M_, Eigen::EigenvaluesOnly);
  sigma_.resize(n);
  for (int i = 0; i < n; ++i) sigma_[i] = std::sqrt(std::max(eigen_.eigenvalues()[i], 0.0));
  const int structural_zeros = std::max(0, n - m);
  sigma_min_ = sigma_[std::min(structural_zeros, n - 1)];
  const bool modify = options.enabled && sigma_[0] <= options.sigma_s;
  if (modify) eigen_.compute(M_, Eigen::ComputeEigenvectors);

  scaled_ = scale_.cwiseProduct(xdot);
  modified_ = 0;
  if (modify) {
    const auto& U = eigen_.eigenvectors();
    for (int i = 0; i < n; ++i) {
      if (sigma_[i] > options.sigma_s) break;  // ascending
      const double keep = otmmFactor(sigma_[i], options.sigma_s, options.kappa);
      const double component = U.col(i).dot(scaled_);
      scaled_ -= (1.0 - keep) * component * U.col(i);  // eq. 21, for every σ_i ≤ σ_s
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
