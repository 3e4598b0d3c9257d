#pragma once
// Reader for joint_limits.yaml files as MoveIt writes them (the Setup Assistant's, and the keys of
// ros2_control's joint_limits that MoveIt's files carry), which give what URDF lacks (acceleration
// and jerk limits) and may tighten its velocity and position limits:
//
//   default_velocity_scaling_factor: 0.1       # read, not applied (a note says so)
//   default_acceleration_scaling_factor: 0.1
//   joint_limits:
//     joint1:
//       has_position_limits: true
//       min_position: -2.5                     # within the URDF's range
//       max_position: 2.5
//       has_velocity_limits: true
//       max_velocity: 0.9                      # at most the URDF's
//       has_acceleration_limits: true
//       max_acceleration: 6.0
//       has_jerk_limits: true
//       max_jerk: 3000
//       has_effort_limits: true                # read, not used (a note says so)
//       max_effort: 87
//
// README's "Robot model" section says what irk does with each key.

#include <string>
#include <vector>

#include "irk/model.hpp"

namespace irk {

/// Reads `path` and adds its limits to options.acceleration_limits, jerk_limits, velocity_limits,
/// lower_position_limits and upper_position_limits. has_KIND_limits: false gives no limit of that
/// kind from the file (its values are not read; the URDF's stay). Returns the notes of what the file
/// says and irk does not apply, one line each naming the file (and the key and line): the scaling
/// factors, has_velocity_limits: false, and the keys read and not used (max_effort,
/// max_deceleration, angle_wraparound).
/// @throws InputError naming the file, the key path (joint_limits.NAME.KEY), the line and the value
///         for unknown keys, wrong types and values out of range.
std::vector<std::string> readJointLimitsFile(const std::string& path, ModelOptions& options);

}  // namespace irk
