#include "irk/geometry/obstacles.hpp"

#include <cmath>
#include <sstream>

#include "irk/errors.hpp"
#include "irk/rotation.hpp"

namespace irk::geometry {

Motion Motion::fixed(const Eigen::Isometry3d& pose) {
  Motion m;
  m.kind_ = Kind::kFixed;
  m.pose0_ = pose;
  return m;
}

Motion Motion::constantVelocity(const Eigen::Isometry3d& pose, const Eigen::Vector3d& v,
                                const Eigen::Vector3d& omega) {
  if (!v.allFinite() || !omega.allFinite()) throw InputError("motion: velocities must be finite");
  Motion m;
  m.kind_ = Kind::kConstant;
  m.pose0_ = pose;
  m.v_ = v;
  m.omega_ = omega;
  return m;
}

Motion Motion::waypoints(std::vector<double> times, std::vector<Eigen::Isometry3d> poses) {
  if (times.size() < 1 || times.size() != poses.size()) {
    throw InputError("motion waypoints: expected as many times as poses (at least one), got " +
                     std::to_string(times.size()) + " times and " + std::to_string(poses.size()) + " poses");
  }
  for (std::size_t k = 0; k < times.size(); ++k) {
    if (!std::isfinite(times[k]) || (k > 0 && !(times[k] > times[k - 1]))) {
      throw InputError("motion waypoints: times must be finite and increase strictly; time " +
                       std::to_string(k) + " is " + formatNumber(times[k]));
    }
  }
  Motion m;
  m.kind_ = Kind::kWaypoints;
  m.times_ = std::move(times);
  m.poses_ = std::move(poses);
  m.pose0_ = m.poses_.front();
  return m;
}

void Motion::state(double t, Eigen::Isometry3d& pose, Eigen::Vector3d& v, Eigen::Vector3d& omega) const {
  v.setZero();
  omega.setZero();
  switch (kind_) {
    case Kind::kFixed:
      pose = pose0_;
      return;
    case Kind::kConstant:
      pose.linear() = expSO3(omega_ * t) * pose0_.linear();
      pose.translation() = pose0_.translation() + v_ * t;
      pose.makeAffine();
      v = v_;
      omega = omega_;
      return;
    case Kind::kWaypoints: {
      if (t <= times_.front()) {
        pose = poses_.front();
        return;
      }
      if (t >= times_.back()) {
        pose = poses_.back();
        return;
      }
      std::size_t k = 1;
      while (times_[k] < t) ++k;
      const double T = times_[k] - times_[k - 1];
      const double s = (t - times_[k - 1]) / T;
      const Eigen::Isometry3d& A = poses_[k - 1];
      const Eigen::Isometry3d& B = poses_[k];
      const Eigen::Vector3d w = logSO3(B.linear() * A.linear().transpose());
      v = (B.translation() - A.translation()) / T;
      omega = w / T;
      pose.linear() = expSO3(s * w) * A.linear();
      pose.translation() = A.translation() + s * (B.translation() - A.translation());
      pose.makeAffine();
      return;
    }
  }
}

Eigen::Isometry3d Motion::pose(double t) const {
  Eigen::Isometry3d X;
  Eigen::Vector3d v, w;
  state(t, X, v, w);
  return X;
}

Eigen::Vector3d Motion::pointVelocity(const Eigen::Vector3d& p_W, double t) const {
  Eigen::Isometry3d X;
  Eigen::Vector3d v, w;
  state(t, X, v, w);
  return v + w.cross(p_W - X.translation());
}

const char* to_string(ObstacleShape shape) {
  switch (shape) {
    case ObstacleShape::kSphere:
      return "sphere";
    case ObstacleShape::kBox:
      return "box";
    case ObstacleShape::kCylinder:
      return "cylinder";
    case ObstacleShape::kCapsule:
      return "capsule";
    case ObstacleShape::kMesh:
      return "mesh";
    case ObstacleShape::kPointCloud:
      return "point_cloud";
  }
  return "unknown";
}

Obstacle Obstacle::sphere(std::string name, double radius, Motion motion) {
  Obstacle o{std::move(name), ObstacleShape::kSphere, {radius, 0, 0}, nullptr, nullptr, std::move(motion)};
  o.validate();
  return o;
}
Obstacle Obstacle::box(std::string name, const Eigen::Vector3d& size, Motion motion) {
  Obstacle o{std::move(name), ObstacleShape::kBox, size, nullptr, nullptr, std::move(motion)};
  o.validate();
  return o;
}
Obstacle Obstacle::cylinder(std::string name, double radius, double length, Motion motion) {
  Obstacle o{std::move(name), ObstacleShape::kCylinder, {radius, length, 0}, nullptr, nullptr, std::move(motion)};
  o.validate();
  return o;
}
Obstacle Obstacle::capsule(std::string name, double radius, double length, Motion motion) {
  Obstacle o{std::move(name), ObstacleShape::kCapsule, {radius, length, 0}, nullptr, nullptr, std::move(motion)};
  o.validate();
  return o;
}
Obstacle Obstacle::fromMesh(std::string name, std::shared_ptr<const Mesh> mesh, Motion motion) {
  Obstacle o{std::move(name), ObstacleShape::kMesh, {0, 0, 0}, std::move(mesh), nullptr, std::move(motion)};
  o.validate();
  return o;
}
Obstacle Obstacle::fromCloud(std::string name, std::shared_ptr<const OccupancyMap> map, Motion motion) {
  Obstacle o{std::move(name), ObstacleShape::kPointCloud, {0, 0, 0}, nullptr, std::move(map), std::move(motion)};
  o.validate();
  return o;
}

Obstacle Obstacle::fromPoints(std::string name, const PointCloud& cloud, const OccupancyMapOptions& options,
                              const Eigen::Isometry3d& pose, const Motion* motion) {
  auto map = std::make_shared<OccupancyMap>(options);
  const Eigen::Isometry3d X_WC = motion ? Eigen::Isometry3d::Identity() : pose;
  // A point the map cannot hold is an error here, not a point quietly left out: a cloud in the
  // wrong unit or placed by a wrong pose would otherwise lose its far part without a word.
  std::size_t beyond = 0, first = 0;
  for (std::size_t i = cloud.points.size(); i-- > 0;) {
    if (!map->reaches(X_WC * cloud.points[i].cast<double>())) ++beyond, first = i;
  }
  if (beyond > 0) {
    const Eigen::Vector3d w = X_WC * cloud.points[first].cast<double>();
    std::ostringstream what;
    what << "obstacle '" << name << "': " << beyond << " of " << cloud.points.size()
         << " points lie beyond the map's reach (" << map->reach() << " m from the world origin along each axis at "
         << "resolution " << map->resolution() << " m); the first is point " << first + 1 << ", at (" << w.x() << ", "
         << w.y() << ", " << w.z() << ") m in the world (a cloud in millimetres, or a pose too far?)";
    throw InputError(what.str());
  }
  map->insert(cloud, X_WC);
  Obstacle o{std::move(name), ObstacleShape::kPointCloud, {0, 0, 0}, nullptr, std::move(map),
             motion ? *motion : Motion::fixed(Eigen::Isometry3d::Identity())};
  o.validate();
  return o;
}

void Obstacle::validate() const {
  auto positive = [&](double v, const char* what) {
    if (!(v > 0.0 && std::isfinite(v))) {
      requirePositive(v, "obstacle '" + name + "': " + what);
    }
  };
  switch (shape) {
    case ObstacleShape::kSphere:
      positive(size.x(), "radius");
      break;
    case ObstacleShape::kBox:
      positive(size.x(), "size x");
      positive(size.y(), "size y");
      positive(size.z(), "size z");
      break;
    case ObstacleShape::kCylinder:
    case ObstacleShape::kCapsule:
      positive(size.x(), "radius");
      positive(size.y(), "length");
      break;
    case ObstacleShape::kMesh:
      if (!mesh) throw InputError("obstacle '" + name + "': expected a mesh, got none");
      try {
        checkMesh(*mesh);
      } catch (const InputError& e) {
        throw InputError("obstacle '" + name + "': mesh: " + e.what());
      }
      break;
    case ObstacleShape::kPointCloud:
      if (!cloud) throw InputError("obstacle '" + name + "': expected a point cloud map");
      break;
  }
}

}  // namespace irk::geometry
