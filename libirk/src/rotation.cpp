#include "irk/rotation.hpp"

#include <cmath>

#include "irk/errors.hpp"

namespace irk {

Eigen::Vector3d logSO3(const Eigen::Matrix3d& R) {
  const double cos_theta = std::clamp((R.trace() - 1.0) * 0.5, -1.0, 1.0);
  const Eigen::Vector3d w(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));  // 2 sinθ · axis
  const double sin_theta_2 = w.norm();                                                 // 2 sinθ
  const double theta = std::atan2(0.5 * sin_theta_2, cos_theta);
  if (theta < 1e-6) {
    // θ/(2 sinθ) ≈ 1/2 + θ²/12.
    return (0.5 + theta * theta / 12.0) * w;
  }
  if (M_PI - theta > 1e-4) {
    return (theta / sin_theta_2) * w;
  }
  // Near π: the symmetric part of (R + I)/2 is a aᵀ + O((π − θ)²), so take the axis from its
  // largest diagonal entry, with the sign fixed by the small antisymmetric part.
  const Eigen::Matrix3d B =
      0.25 * (R + R.transpose()) + 0.5 * Eigen::Matrix3d::Identity();
  int k = 0;
  B.diagonal().maxCoeff(&k);
  Eigen::Vector3d axis = B.col(k) / std::sqrt(std::max(B(k, k), 1e-300));
  axis.normalize();
  if (axis.dot(w) < 0.0) axis = -axis;
  return theta * axis;
}

Eigen::Matrix3d expSO3(const Eigen::Vector3d& omega) {
  const double theta = omega.norm();
  if (theta < 1e-12) {
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    R(0, 1) = -omega.z();
    R(0, 2) = omega.y();
    R(1, 0) = omega.z();
    R(1, 2) = -omega.x();
    R(2, 0) = -omega.y();
    R(2, 1) = omega.x();
    return R;
  }
  return Eigen::AngleAxisd(theta, omega / theta).toRotationMatrix();
}

Eigen::Vector3d rpyFromRotation(const Eigen::Matrix3d& R) {
  const double pitch = std::atan2(-R(2, 0), std::hypot(R(0, 0), R(1, 0)));
  if (std::abs(std::abs(pitch) - M_PI / 2) < 1e-9) {
    // Gimbal lock: only roll ∓ yaw is defined; report yaw = 0.
    const double roll = std::atan2(pitch > 0 ? R(0, 1) : -R(0, 1), R(1, 1));
    return {roll, pitch, 0.0};
  }
  return {std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0))};
}

Eigen::Matrix3d rotationFromRpy(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

std::string rpyProblem(const Eigen::Vector3d& rpy) {
  for (int k = 0; k < 3; ++k) {
    if (!(std::abs(rpy[k]) <= 2.0 * M_PI)) {
      return "item " + std::to_string(k + 1) + ": " + formatNumber(rpy[k]) +
             " is beyond ±2π rad (degrees? rpy is in radians)";
    }
  }
  return {};
}

}  // namespace irk
