#pragma once
// Reader for joint_limits.yaml files in the format MoveIt uses, which carry what URDF lacks
// (acceleration and jerk limits) and may tighten its velocity limits:
//
//   joint_limits:
//     joint1:
//       has_velocity_limits: true
//       max_velocity: 0.9
//       has_acceleration_limits: true
//       max_acceleration: 6.0
//       has_jerk_limits: true
//       max_jerk: 3000

#include <string>

#include "irk/model.hpp"

namespace irk {

/// Reads `path` and adds its limits to options.acceleration_limits, jerk_limits and velocity_limits.
/// @throws InputError naming the file, the key path (joint_limits.NAME.KEY), the line and the value
///         for unknown keys, wrong types and values that are not finite and > 0.
void readJointLimitsFile(const std::string& path, ModelOptions& options);

}  // namespace irk
