#pragma once
/// @file
/// A simulated depth camera: one ray a pixel cast in a MuJoCo scene (mj_ray), occlusion and all,
/// giving the world points it hits. No MuJoCo type here: the scene is a forward declaration.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <random>
#include <vector>

namespace irk {

struct MujocoScene;

/// Where the camera is, what it sees and how well. The camera's frame has x along its optical
/// axis (the view direction), y to the left of the image and z up in it, as a ROS camera_link:
/// rpy (0, 0, 0) looks along the world's +x, pitch π/2 straight down.
struct DepthCameraOptions {
  Eigen::Vector3d position = Eigen::Vector3d(2.0, 0.0, 1.0);  ///< The camera's origin in W (m).
  /// URDF roll-pitch-yaw of the camera's frame in W (rad; each within ±2π). Unused with look_at.
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();
  /// A point in W the optical axis passes through: the camera then looks at it with the image's
  /// up as close to the world's +z as it can (the world's +x when it looks straight up or down).
  std::optional<Eigen::Vector3d> look_at;
  int width = 160;                ///< Pixels across (columns).
  int height = 120;               ///< Pixels down (rows).
  double horizontal_fov = 1.0472;  ///< Horizontal field of view (rad); square pixels give the vertical.
  double rate = 30.0;             ///< Frames per second (Hz).
  double min_range = 0.05;        ///< Hits nearer than this along the ray give no point (m).
  double max_range = 5.0;         ///< Hits farther give no point (m); > min_range.
  /// Depth noise: σ of a zero-mean Gaussian added to each hit's distance along its ray (m; a
  /// constant σ, the same at every range; 0: exact). Seeded: the same seed and frame time give
  /// the same noise.
  double noise = 0.0;
  std::uint64_t seed = 1;

  /// @throws InputError("DepthCameraOptions.width: expected a value in [1, 4096], got 0") and the
  ///         like for each field out of irk/option_ranges.hpp's range; max_range ≤ min_range; a
  ///         look_at at the camera's position; an rpy beyond ±2π (degrees?).
  void validate() const;
  /// The camera's frame in W (from rpy or look_at).
  Eigen::Isometry3d pose() const;
};

/// A depth camera in a MuJoCo scene. After the first frame, capture() allocates nothing.
class DepthCamera {
 public:
  /// @throws InputError as DepthCameraOptions::validate.
  explicit DepthCamera(const DepthCameraOptions& options);

  const DepthCameraOptions& options() const { return options_; }
  const Eigen::Isometry3d& pose() const { return X_W_camera_; }
  /// Moves the camera (a camera on a mount that moves). @throws InputError for a pose that is not finite.
  void setPose(const Eigen::Isometry3d& X_W_camera);
  /// The frame a time falls in: floor(t · rate) (the camera takes frame k at k / rate).
  std::int64_t frameAt(double t) const;

  /// Casts one ray a pixel from the camera's pose in `scene` as its data stands (positions as of
  /// its last mj_forward/mj_kinematics/mj_step) and writes the world points the rays hit within
  /// [min_range, max_range] into `points` (cleared first; at most width·height). Every geom of the
  /// scene is seen, static ones too. `time` seeds the frame's noise.
  /// @returns the number of points.
  std::size_t capture(const MujocoScene& scene, double time, std::vector<Eigen::Vector3f>& points);

 private:
  DepthCameraOptions options_;
  Eigen::Isometry3d X_W_camera_ = Eigen::Isometry3d::Identity();
  Eigen::Matrix3Xd rays_C_;  // unit ray of each pixel in the camera's frame, row by row
  std::mt19937_64 rng_;
  std::normal_distribution<double> gauss_;
};

}  // namespace irk
