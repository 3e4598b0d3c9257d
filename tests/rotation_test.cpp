#include "irk/rotation.hpp"

#include <gtest/gtest.h>

#include <random>

#include "support/test_support.hpp"

namespace irk {
namespace {

using test::CompareMatrices;

TEST(Rotation, LogInvertsExpAcrossTheWholeRange) {
  std::mt19937 rng(1);
  std::normal_distribution<double> n(0.0, 1.0);
  for (double angle : {0.0, 1e-9, 1e-5, 0.3, 1.0, 2.5, M_PI - 1e-3, M_PI - 1e-6, M_PI}) {
    for (int k = 0; k < 20; ++k) {
      const Eigen::Vector3d axis = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
      const Eigen::Vector3d w = angle * axis;
      const Eigen::Matrix3d R = expSO3(w);
      const Eigen::Vector3d back = logSO3(R);
      // At exactly π, ω and −ω are the same rotation.
      EXPECT_TRUE(CompareMatrices(expSO3(back), R, 1e-9)) << "angle " << angle;
      if (angle < M_PI - 1e-4) EXPECT_TRUE(CompareMatrices(back, w, 1e-9)) << "angle " << angle;
    }
  }
}

TEST(Rotation, RollPitchYawRoundTripsAndFollowsUrdf) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-3.0, 3.0), p(-1.5, 1.5);
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d rpy(u(rng), p(rng), u(rng));
    const Eigen::Matrix3d R = rotationFromRpy(rpy);
    EXPECT_TRUE(CompareMatrices(rpyFromRotation(R), rpy, 1e-9));
  }
  // URDF: rpy = (0, 0, π/2) turns x into y.
  EXPECT_TRUE(CompareMatrices(rotationFromRpy({0, 0, M_PI / 2}) * Eigen::Vector3d::UnitX(),
                              Eigen::Vector3d::UnitY(), 1e-12));
  // Gimbal lock still reproduces the rotation.
  for (double pitch : {M_PI / 2, -M_PI / 2}) {
    const Eigen::Matrix3d R = rotationFromRpy({0.4, pitch, 0.0});
    EXPECT_TRUE(CompareMatrices(rotationFromRpy(rpyFromRotation(R)), R, 1e-9));
  }
}

}  // namespace
}  // namespace irk
