#pragma once
/// @file
/// Small SO(3) helpers: exponential and logarithm maps, URDF roll-pitch-yaw.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>

namespace irk {

/// Rotation vector ω (axis·angle, |ω| ≤ π) with exp(ω^) = R. Accurate near 0 and near π.
/// @param[in] R a rotation matrix (orthonormal, det +1).
Eigen::Vector3d logSO3(const Eigen::Matrix3d& R);

/// exp(ω^), the rotation about ω/|ω| by |ω|.
Eigen::Matrix3d expSO3(const Eigen::Vector3d& omega);

/// URDF roll-pitch-yaw (fixed axes x, y, z: R = Rz(yaw)·Ry(pitch)·Rx(roll)) from a rotation.
Eigen::Vector3d rpyFromRotation(const Eigen::Matrix3d& R);

/// Rotation from URDF roll-pitch-yaw.
Eigen::Matrix3d rotationFromRpy(const Eigen::Vector3d& rpy);

/// Roll, pitch and yaw (rad), of a pose in a scenario file, of replay's --pose or of a camera: each
/// within ±2π (a value beyond was almost surely meant in degrees). "item K: ..." names the angle
/// (1 to 3); "" when all three are within.
std::string rpyProblem(const Eigen::Vector3d& rpy);

}  // namespace irk
