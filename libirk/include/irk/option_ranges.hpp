#pragma once
/// @file
/// The range of every number option a scenario file sets, in one table that every door checks
/// with: the options' validate() (the C++ API), the scenario file reader, parameter files and
/// irk tune, and the Python module's setters at assignment. A value outside is refused with one
/// text, "expected a value in [LO, HI], got VALUE", after the name of the door: the field
/// ("ControllerOptions.dt") in C++ and Python, the key path and line in a file ("controller.dt").

#include <string>
#include <vector>

namespace irk {

/// One option's range, both ends included.
struct OptionRange {
  const char* name;      ///< The field, as C++ and Python name it: "ControllerOptions.dt".
  const char* file_key;  ///< Its key path in a scenario file: "controller.dt".
  double lo, hi;

  /// The key within its map of the file: the part of file_key after the last '.' ("dt").
  std::string key() const;
  /// "" inside [lo, hi]; else "expected a finite number, got nan" or "expected a value in [LO,
  /// HI], got VALUE".
  std::string problem(double value) const;
  /// @throws InputError("NAME: " + problem(value)) unless value is inside.
  void check(double value) const;
};

/// The table, one entry an option (see optionRanges() for the list).
namespace ranges {
inline constexpr OptionRange kDt{"ControllerOptions.dt", "controller.dt", 1e-5, 0.1};
inline constexpr OptionRange kJointCenteringGain{"ControllerOptions.joint_centering_gain",
                                                 "controller.joint_centering_gain", 0.0, 1e6};
inline constexpr OptionRange kSafetyDistance{"VpcmOptions.safety_distance", "controller.safety_distance", 0.0, 10.0};
inline constexpr OptionRange kSigma1{"VpcmOptions.sigma1", "controller.sigma1", 1e-6, 10.0};
// Above sigma1 at both ends: sigma2 > sigma1, and its default is twice sigma1.
inline constexpr OptionRange kSigma2{"VpcmOptions.sigma2", "controller.sigma2", 2e-6, 20.0};
inline constexpr OptionRange kDamperSpeed{"VpcmOptions.damper_speed", "controller.damper_speed", 1e-6, 100.0};
inline constexpr OptionRange kRecoveryGain{"VpcmOptions.recovery_gain", "controller.recovery_gain", 1e-6, 1e4};
inline constexpr OptionRange kOtmmSigmaS{"OtmmOptions.sigma_s", "controller.sigma_s", 1e-9, 100.0};
inline constexpr OptionRange kKappa{"OtmmOptions.kappa", "controller.kappa", 1e-3, 100.0};
inline constexpr OptionRange kCharacteristicLength{"OtmmOptions.characteristic_length",
                                                   "controller.characteristic_length", 1e-6, 1e3};
inline constexpr OptionRange kPositionFactorLower{"JointBoundOptions.position_factor_lower",
                                                  "controller.position_factor_lower", 1e-6, 1.0};
inline constexpr OptionRange kPositionFactorUpper{"JointBoundOptions.position_factor_upper",
                                                  "controller.position_factor_upper", 1e-6, 1.0};
inline constexpr OptionRange kVelocityFactor{"JointBoundOptions.velocity_factor", "controller.velocity_factor", 1e-6,
                                             1.0};
inline constexpr OptionRange kAccelerationFactor{"JointBoundOptions.acceleration_factor",
                                                 "controller.acceleration_factor", 1e-6, 1.0};
inline constexpr OptionRange kPositionGain{"TaskOptions.position_gain", "task.position_gain", 0.0, 1e6};
inline constexpr OptionRange kOrientationGain{"TaskOptions.orientation_gain", "task.orientation_gain", 0.0, 1e6};
inline constexpr OptionRange kDamping{"BaselineOptions.damping", "baselines.damping", 1e-9, 1e3};
inline constexpr OptionRange kMaxDamping{"BaselineOptions.max_damping", "baselines.max_damping", 1e-9, 1e3};
inline constexpr OptionRange kBaselineSigmaS{"BaselineOptions.sigma_s", "baselines.sigma_s", 1e-9, 1e3};
inline constexpr OptionRange kPinvTolerance{"BaselineOptions.pinv_tolerance", "baselines.pinv_tolerance", 1e-15, 1.0};
inline constexpr OptionRange kGpmGain{"BaselineOptions.gpm_gain", "baselines.gpm_gain", 0.0, 1e6};
inline constexpr OptionRange kInfluenceDistance{"BaselineOptions.influence_distance", "baselines.influence_distance",
                                                0.0, 100.0};
inline constexpr OptionRange kTaskWeight{"BaselineOptions.task_weight", "baselines.task_weight", 1e-9, 1e12};
inline constexpr OptionRange kVelocityWeight{"BaselineOptions.velocity_weight", "baselines.velocity_weight", 1e-9,
                                             1e12};
inline constexpr OptionRange kObstacleWeight{"BaselineOptions.obstacle_weight", "baselines.obstacle_weight", 0.0, 1e12};
inline constexpr OptionRange kCircleRadius{"CircleTrajectory.radius", "task.trajectory.radius", 1e-6, 1e3};
inline constexpr OptionRange kCirclePeriod{"CircleTrajectory.period", "task.trajectory.period", 1e-3, 1e6};
inline constexpr OptionRange kCloudResolution{"OccupancyMapOptions.resolution", "obstacles[k].resolution", 1e-3, 1.0};
// The simulated depth camera (irk/plant/depth_camera.hpp; a scenario's camera: section) and the
// self-filter of clouds (irk/geometry/self_filter.hpp; self_filter:, and irk replay --self-filter).
inline constexpr OptionRange kCameraWidth{"DepthCameraOptions.width", "camera.width", 1.0, 4096.0};
inline constexpr OptionRange kCameraHeight{"DepthCameraOptions.height", "camera.height", 1.0, 4096.0};
inline constexpr OptionRange kCameraFov{"DepthCameraOptions.horizontal_fov", "camera.horizontal_fov", 1e-3, 3.1};
inline constexpr OptionRange kCameraRate{"DepthCameraOptions.rate", "camera.rate", 1e-3, 1e4};
inline constexpr OptionRange kCameraMinRange{"DepthCameraOptions.min_range", "camera.min_range", 0.0, 100.0};
inline constexpr OptionRange kCameraMaxRange{"DepthCameraOptions.max_range", "camera.max_range", 1e-3, 1e3};
inline constexpr OptionRange kCameraNoise{"DepthCameraOptions.noise", "camera.noise", 0.0, 1.0};
inline constexpr OptionRange kSelfFilterPadding{"SelfFilterOptions.padding", "self_filter.padding", 0.0, 1.0};
inline constexpr OptionRange kPlantTimestep{"MujocoPlantOptions.timestep", "plant.timestep", 1e-5, 1e-3};
inline constexpr OptionRange kPlantVelocityGain{"MujocoPlantOptions.velocity_gain", "plant.velocity_gain", 1e-3, 1e5};
inline constexpr OptionRange kPlantKp{"MujocoPlantOptions.kp", "plant.kp", 0.0, 1e8};
inline constexpr OptionRange kPlantKv{"MujocoPlantOptions.kv", "plant.kv", 0.0, 1e5};
inline constexpr OptionRange kPlantEncoderNoise{"MujocoPlantOptions.encoder_noise", "plant.encoder_noise", 0.0, 1.0};
inline constexpr OptionRange kPlantClearanceReach{"MujocoPlantOptions.clearance_reach", "plant.clearance_reach", 1e-4,
                                                  10.0};
}  // namespace ranges

/// Every entry of the table above, each once, for the tests that walk it and Python's
/// irk.option_ranges().
const std::vector<const OptionRange*>& optionRanges();

}  // namespace irk
