#include "irk/plant/depth_camera.hpp"

#include <cmath>

#include "irk/errors.hpp"
#include "irk/option_ranges.hpp"
#include "irk/rotation.hpp"
#include "mujoco_scene.hpp"

namespace irk {
namespace {

// The camera's frame looking from `from` at `to`: x along the view, z as near the world's +z as it
// can be (+x when the view is along z).
Eigen::Matrix3d lookAt(const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  const Eigen::Vector3d x = (to - from).normalized();
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  if (x.cross(up).norm() < 1e-9) up = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d y = up.cross(x).normalized();
  Eigen::Matrix3d R;
  R << x, y, x.cross(y);
  return R;
}

}  // namespace

void DepthCameraOptions::validate() const {
  ranges::kCameraWidth.check(width);
  ranges::kCameraHeight.check(height);
  ranges::kCameraFov.check(horizontal_fov);
  ranges::kCameraRate.check(rate);
  ranges::kCameraMinRange.check(min_range);
  ranges::kCameraMaxRange.check(max_range);
  ranges::kCameraNoise.check(noise);
  if (!(max_range > min_range)) {
    throw InputError("DepthCameraOptions.max_range: expected more than min_range (" + formatNumber(min_range) +
                     " m), got " + formatNumber(max_range));
  }
  if (!position.allFinite()) {
    throw InputError("DepthCameraOptions.position: expected finite coordinates, got " + formatPoint(position));
  }
  if (look_at) {
    if (!look_at->allFinite()) {
      throw InputError("DepthCameraOptions.look_at: expected finite coordinates, got " + formatPoint(*look_at));
    }
    if ((*look_at - position).norm() < 1e-9) {
      throw InputError("DepthCameraOptions.look_at: " + formatPoint(*look_at) +
                       " is the camera's own position, which gives no direction to look in");
    }
  } else if (const std::string problem = rpyProblem(rpy); !problem.empty()) {
    throw InputError("DepthCameraOptions.rpy: " + problem);
  }
}

Eigen::Isometry3d DepthCameraOptions::pose() const {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = position;
  X.linear() = look_at ? lookAt(position, *look_at) : rotationFromRpy(rpy);
  return X;
}

DepthCamera::DepthCamera(const DepthCameraOptions& options) : options_(options), gauss_(0.0, 1.0) {
  options_.validate();
  X_W_camera_ = options_.pose();
  const int w = options_.width, h = options_.height;
  // A pinhole of square pixels: the focal length in pixels from the horizontal field of view;
  // each ray through its pixel's centre.
  const double f = 0.5 * w / std::tan(0.5 * options_.horizontal_fov);
  rays_C_.resize(3, static_cast<Eigen::Index>(w) * h);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const Eigen::Vector3d d(f, -(u + 0.5 - 0.5 * w), -(v + 0.5 - 0.5 * h));
      rays_C_.col(static_cast<Eigen::Index>(v) * w + u) = d.normalized();
    }
  }
}

void DepthCamera::setPose(const Eigen::Isometry3d& X_W_camera) {
  if (!X_W_camera.matrix().allFinite()) throw InputError("DepthCamera::setPose: expected a finite pose");
  X_W_camera_ = X_W_camera;
}

std::int64_t DepthCamera::frameAt(double t) const {
  return static_cast<std::int64_t>(std::floor(t * options_.rate + 1e-9));
}

std::size_t DepthCamera::capture(const MujocoScene& scene, double time, std::vector<Eigen::Vector3f>& points) {
  points.clear();
  points.reserve(static_cast<std::size_t>(rays_C_.cols()));
  if (options_.noise > 0.0) {
    rng_.seed(options_.seed ^ (0x9E3779B97F4A7C15ULL * static_cast<std::uint64_t>(frameAt(time) + 1)));
    gauss_.reset();
  }
  const Eigen::Matrix3d& R = X_W_camera_.linear();
  const mjtNum origin[3] = {X_W_camera_.translation().x(), X_W_camera_.translation().y(),
                            X_W_camera_.translation().z()};
  for (Eigen::Index k = 0; k < rays_C_.cols(); ++k) {
    const Eigen::Vector3d ray = R * rays_C_.col(k);
    const mjtNum vec[3] = {ray.x(), ray.y(), ray.z()};
    int geom = -1;
    // Every geom group (nullptr), static geoms too (1), no body left out (-1). vec is a unit
    // vector: the distance is in metres; -1 when nothing is hit.
    double distance = mj_ray(scene.model.get(), scene.data.get(), origin, vec, nullptr, 1, -1, &geom);
    if (distance < 0.0 || distance < options_.min_range || distance > options_.max_range) continue;
    if (options_.noise > 0.0) distance = std::max(0.0, distance + options_.noise * gauss_(rng_));
    points.push_back((X_W_camera_.translation() + distance * ray).cast<float>());
  }
  return points.size();
}

}  // namespace irk
