#pragma once
/// @file
/// End-effector tasks: which axes are controlled, the pose error, and trajectory references.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

namespace irk {

using Vector6d = Eigen::Matrix<double, 6, 1>;

/// The controlled task axes, a subset of [x, y, z, rx, ry, rz] (world frame).
struct TaskAxes {
  std::array<bool, 6> enabled{{true, true, true, true, true, true}};

  static TaskAxes all() { return {}; }
  static TaskAxes position() { return {{{true, true, true, false, false, false}}}; }
  /// x, y (a planar arm's tip position).
  static TaskAxes planarPosition() { return {{{true, true, false, false, false, false}}}; }
  /// Parses "x,y,z,rx,ry,rz" (any subset, any order); @throws InputError naming the bad item.
  static TaskAxes parse(const std::string& text);

  int count() const;
  /// Index into [x y z rx ry rz] of the k-th enabled axis.
  int axis(int k) const;
  std::string toString() const;
};

/// A desired pose and twist ([linear; angular], world frame) at one instant.
struct TaskReference {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  Vector6d twist = Vector6d::Zero();
};

/// Pose error [p_d − p; log(R_d Rᵀ)] in the world frame.
Vector6d poseError(const Eigen::Isometry3d& desired, const Eigen::Isometry3d& actual);

/// A trajectory of end-effector poses over [0, duration].
class Trajectory {
 public:
  virtual ~Trajectory() = default;
  /// The reference at time t (clamped to [0, duration]; the twist is 0 outside).
  virtual TaskReference sample(double t) const = 0;
  virtual double duration() const = 0;
};

/// Minimum-jerk timing s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ on τ ∈ [0, 1]: bell-shaped velocity, smooth
/// acceleration that starts and ends at 0. Writes s, ds/dτ.
void minimumJerk(double tau, double& s, double& ds);

/// A circle at constant speed. The orientation is held at `orientation`.
class CircleTrajectory : public Trajectory {
 public:
  /// @param normal the plane's normal; positive angle is counter-clockwise about it.
  /// @param start_angle angle of the start point, measured from `x_axis` (in the plane).
  CircleTrajectory(const Eigen::Vector3d& center, double radius, double period,
                   const Eigen::Vector3d& normal, const Eigen::Vector3d& x_axis, double start_angle,
                   bool counter_clockwise, const Eigen::Matrix3d& orientation, double duration);
  TaskReference sample(double t) const override;
  double duration() const override { return duration_; }

 private:
  Eigen::Vector3d center_, e1_, e2_;
  double radius_, omega_, start_angle_, duration_;
  Eigen::Matrix3d orientation_;
};

/// Timed pose waypoints; between two waypoints the position moves on the straight line and the
/// orientation on the geodesic (slerp), both with minimum-jerk timing. One segment with two
/// waypoints is the straight line with a bell-shaped velocity profile.
class WaypointTrajectory : public Trajectory {
 public:
  /// @param times strictly increasing, times[0] = 0; @throws InputError otherwise.
  WaypointTrajectory(std::vector<double> times, std::vector<Eigen::Isometry3d> poses);
  TaskReference sample(double t) const override;
  double duration() const override { return times_.back(); }

 private:
  std::vector<double> times_;
  std::vector<Eigen::Isometry3d> poses_;
};

}  // namespace irk
