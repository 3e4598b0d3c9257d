#include "irk/task.hpp"

#include <cmath>
#include <sstream>

#include "irk/errors.hpp"
#include "irk/option_ranges.hpp"
#include "irk/rotation.hpp"

namespace irk {

namespace {
const char* kAxisNames[6] = {"x", "y", "z", "rx", "ry", "rz"};
}

TaskAxes TaskAxes::parse(const std::string& text) {
  TaskAxes axes;
  axes.enabled.fill(false);
  for (const std::string& item : splitNames(text, "task axes")) {
    bool found = false;
    for (int k = 0; k < 6; ++k) {
      if (item == kAxisNames[k]) {
        axes.enabled[k] = true;
        found = true;
      }
    }
    if (!found) {
      throw InputError("task axes: expected a subset of x,y,z,rx,ry,rz, got '" + item + "'");
    }
  }
  if (axes.count() == 0) throw InputError("task axes: expected at least one axis, got none");
  return axes;
}

int TaskAxes::count() const {
  int n = 0;
  for (bool e : enabled) n += e ? 1 : 0;
  return n;
}

int TaskAxes::axis(int k) const {
  for (int i = 0; i < 6; ++i) {
    if (enabled[i] && k-- == 0) return i;
  }
  return -1;
}

std::string TaskAxes::toString() const {
  std::string out;
  for (int i = 0; i < 6; ++i) {
    if (enabled[i]) out += (out.empty() ? "" : ",") + std::string(kAxisNames[i]);
  }
  return out;
}

Vector6d poseError(const Eigen::Isometry3d& desired, const Eigen::Isometry3d& actual) {
  Vector6d e;
  e.head<3>() = desired.translation() - actual.translation();
  e.tail<3>() = logSO3(desired.linear() * actual.linear().transpose());
  return e;
}

void minimumJerk(double tau, double& s, double& ds) {
  if (tau <= 0.0) {
    s = 0.0;
    ds = 0.0;
    return;
  }
  if (tau >= 1.0) {
    s = 1.0;
    ds = 0.0;
    return;
  }
  const double t2 = tau * tau;
  s = t2 * tau * (10.0 - 15.0 * tau + 6.0 * t2);
  ds = 30.0 * t2 * (1.0 - 2.0 * tau + t2);
}

CircleTrajectory::CircleTrajectory(const Eigen::Vector3d& center, double radius, double period,
                                   const Eigen::Vector3d& normal, const Eigen::Vector3d& x_axis,
                                   double start_angle, bool counter_clockwise,
                                   const Eigen::Matrix3d& orientation, double duration)
    : center_(center),
      radius_(radius),
      omega_((counter_clockwise ? 2.0 : -2.0) * M_PI / period),
      start_angle_(start_angle),
      duration_(duration),
      orientation_(orientation) {
  ranges::kCircleRadius.check(radius);
  ranges::kCirclePeriod.check(period);
  requirePositive(duration, "circle duration");
  if (!center.allFinite()) throw InputError("circle center: expected finite numbers");
  // The words of the scenario file's task.trajectory.normal and x_axis.
  if (!(normal.norm() > 1e-9)) throw InputError("circle normal: expected a direction, got the zero vector");
  if (!(x_axis.norm() > 1e-9)) throw InputError("circle x_axis: expected a direction, got the zero vector");
  if (!std::isfinite(start_angle)) {
    throw InputError("circle start_angle: expected a finite number, got " + formatNumber(start_angle));
  }
  const double off = (orientation.transpose() * orientation - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (!(off <= 1e-6) || orientation.determinant() < 0.0) {
    throw InputError("circle orientation: expected a rotation matrix (orthonormal, determinant 1), got |R'R - I| = " +
                     formatNumber(off));
  }
  const Eigen::Vector3d n = normal.normalized();
  e1_ = x_axis - x_axis.dot(n) * n;
  if (!(e1_.norm() > 1e-9) || !n.allFinite()) {
    throw InputError("circle plane: expected a normal and an x axis that are not parallel");
  }
  e1_.normalize();
  e2_ = n.cross(e1_);
}

TaskReference CircleTrajectory::sample(double t) const {
  const double tc = std::clamp(t, 0.0, duration_);
  const double angle = start_angle_ + omega_ * tc;
  TaskReference ref;
  ref.pose.linear() = orientation_;
  ref.pose.translation() = center_ + radius_ * (std::cos(angle) * e1_ + std::sin(angle) * e2_);
  if (t >= 0.0 && t <= duration_) {
    ref.twist.head<3>() = radius_ * omega_ * (-std::sin(angle) * e1_ + std::cos(angle) * e2_);
  }
  return ref;
}

WaypointTrajectory::WaypointTrajectory(std::vector<double> times,
                                       std::vector<Eigen::Isometry3d> poses)
    : times_(std::move(times)), poses_(std::move(poses)) {
  if (times_.size() < 2 || times_.size() != poses_.size()) {
    throw InputError("waypoints: expected at least 2 times and as many poses, got " +
                     std::to_string(times_.size()) + " times and " +
                     std::to_string(poses_.size()) + " poses");
  }
  if (times_[0] != 0.0) {
    throw InputError("waypoints: expected the first time to be 0, got " + formatNumber(times_[0]));
  }
  for (std::size_t k = 0; k < poses_.size(); ++k) {
    if (!poses_[k].matrix().allFinite()) {
      throw InputError("waypoints: pose " + std::to_string(k) + " holds a NaN or an infinity");
    }
  }
  for (std::size_t k = 1; k < times_.size(); ++k) {
    if (!(times_[k] > times_[k - 1]) || !std::isfinite(times_[k])) {
      throw InputError("waypoints: times must increase strictly; time " + std::to_string(k) +
                       " is " + formatNumber(times_[k]) + " after " + formatNumber(times_[k - 1]));
    }
  }
}

TaskReference WaypointTrajectory::sample(double t) const {
  TaskReference ref;
  if (t <= 0.0) {
    ref.pose = poses_.front();
    return ref;
  }
  if (t >= times_.back()) {
    ref.pose = poses_.back();
    return ref;
  }
  std::size_t k = 1;
  while (times_[k] < t) ++k;
  const double T = times_[k] - times_[k - 1];
  double s, ds;
  minimumJerk((t - times_[k - 1]) / T, s, ds);
  const Eigen::Isometry3d& A = poses_[k - 1];
  const Eigen::Isometry3d& B = poses_[k];
  const Eigen::Vector3d dp = B.translation() - A.translation();
  const Eigen::Vector3d w = logSO3(B.linear() * A.linear().transpose());  // world frame
  ref.pose.translation() = A.translation() + s * dp;
  ref.pose.linear() = expSO3(s * w) * A.linear();
  ref.twist.head<3>() = dp * (ds / T);
  ref.twist.tail<3>() = w * (ds / T);
  return ref;
}

}  // namespace irk
