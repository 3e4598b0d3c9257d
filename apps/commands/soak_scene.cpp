#include "soak_scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "irk/geometry/point_cloud.hpp"
#include "irk/geometry/shapes.hpp"

namespace irk::apps {

namespace {

// The largest size each obstacle of the scene may draw (SoakScene::obstacles), as the radius of a
// sphere about its frame that holds it: a sphere of up to 8 cm, a box of up to 12 cm a side, a
// cylinder of up to 6 cm radius and 25 cm length.
constexpr double kSphereBound = 0.08;
const double kBoxBound = 0.5 * std::sqrt(3.0) * 0.12;
const double kCylinderBound = std::hypot(0.06, 0.125);
constexpr double kStartMargin = 0.01;  // beyond d_S + sigma2 at the start

Eigen::Vector3d randomPointInShell(const Eigen::Vector3d& centre, double r0, double r1, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Vector3d d(n(rng), n(rng), std::abs(n(rng)) * 0.8 + 0.1);  // mostly above the base
  d.normalize();
  return centre + std::uniform_real_distribution<double>(r0, r1)(rng) * d;
}

geometry::ProximityOptions withoutSelfPairs(geometry::ProximityOptions po) {
  po.self_collision = false;
  return po;
}

geometry::OccupancyMapOptions cloudOptions() {
  geometry::OccupancyMapOptions o;
  o.resolution = 0.02;
  o.mode = geometry::InsertMode::kOccupiedOnly;
  return o;
}

// The radius of a sphere about the obstacle's frame that holds it.
double boundingRadius(const geometry::Obstacle& o) {
  switch (o.shape) {
    case geometry::ObstacleShape::kSphere:
      return o.size[0];
    case geometry::ObstacleShape::kBox:
      return 0.5 * o.size.norm();
    case geometry::ObstacleShape::kCylinder:
      return std::hypot(o.size[0], 0.5 * o.size[1]);
    case geometry::ObstacleShape::kCapsule:
      return o.size[0] + 0.5 * o.size[1];
    default:
      return std::numeric_limits<double>::infinity();  // not one of the scene's moving shapes
  }
}

}  // namespace

Eigen::VectorXd randomQ(const RobotModel& model, std::mt19937_64& rng) {
  Eigen::VectorXd q(model.numJoints());
  for (int i = 0; i < model.numJoints(); ++i) {
    const JointLimits& l = model.joints()[static_cast<std::size_t>(i)].limits;
    const bool bounded = std::isfinite(l.lower) && std::isfinite(l.upper);
    const double lo = bounded ? l.lower + 0.1 * (l.upper - l.lower) : -M_PI;
    const double hi = bounded ? l.upper - 0.1 * (l.upper - l.lower) : M_PI;
    q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

double tipReach(const RobotModel& model, const Eigen::Vector3d& base, std::mt19937_64& rng) {
  KinematicsData probe(model);
  double reach = 0.0;
  for (int k = 0; k < 200; ++k) {
    forwardKinematics(model, probe, randomQ(model, rng));
    reach = std::max(reach, (linkPose(probe, model.tipLink()).translation() - base).norm());
  }
  return reach;
}

double armExtent(const RobotModel& model, const Eigen::VectorXd& q, const Eigen::Vector3d& base) {
  KinematicsData probe(model);
  forwardKinematics(model, probe, q);
  double extent = 0.0;
  for (const geometry::LinkCapsule& lc : geometry::linkCapsules(model)) {
    const Eigen::Isometry3d& X = linkPose(probe, lc.link);
    for (const Eigen::Vector3d& p : {X * lc.capsule.a, X * lc.capsule.b}) {
      extent = std::max(extent, (p - base).norm() + lc.capsule.radius);
    }
  }
  return extent;
}

SoakScene::SoakScene(const RobotModel& model, const Scenario& s, const Eigen::Vector3d& base, double reach,
                     double extent, double horizon, std::mt19937_64& rng)
    : model_(model),
      probe_(model),
      base_(base),
      reach_(reach),
      extent_(extent),
      appear_(s.controller.vpcm.reach()),
      rng_(rng),
      map_options_(cloudOptions()),
      proximity_(model, obstacles(horizon), withoutSelfPairs(s.proximity)) {}

void SoakScene::update(double t, const Eigen::VectorXd& q) {
  if (t >= next_cloud_) newCloud(q), next_cloud_ += 0.5;
}

double SoakScene::clearanceBound(const KinematicsData& data, double t) const {
  double d = std::numeric_limits<double>::infinity();
  for (const geometry::Obstacle& o : proximity_.obstacles()) {
    if (o.shape == geometry::ObstacleShape::kPointCloud) continue;
    const Eigen::Vector3d centre = o.motion.pose(t).translation();
    for (const geometry::LinkCapsule& lc : proximity_.capsules()) {
      const Eigen::Isometry3d& X = linkPose(data, lc.link);
      const geometry::Capsule world{X * lc.capsule.a, X * lc.capsule.b, lc.capsule.radius};
      d = std::min(d, world.distance(centre) - boundingRadius(o));
    }
  }
  return d;
}

// Random waypoints from well clear of the arm (beyond 1.3 reaches, and beyond d_S + sigma2 of
// every link at the start, for an obstacle of up to `size`), then between r_lo and r_hi reaches of
// the base.
geometry::Motion SoakScene::path(double r_lo, double r_hi, double size, double horizon) {
  std::vector<double> times{0.0};
  std::vector<Eigen::Isometry3d> poses;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const double start = std::max(1.3 * reach_, extent_ + appear_ + size + kStartMargin);
  X.translation() = randomPointInShell(base_, start, start + 0.3 * reach_, rng_);
  poses.push_back(X);
  while (times.back() < horizon) {
    times.push_back(times.back() + std::uniform_real_distribution<double>(1.5, 3.0)(rng_));
    X.translation() = randomPointInShell(base_, r_lo * reach_, r_hi * reach_, rng_);
    poses.push_back(X);
  }
  return geometry::Motion::waypoints(times, poses);
}

std::vector<geometry::Obstacle> SoakScene::obstacles(double horizon) {
  std::vector<geometry::Obstacle> out;
  // One statement each, in this order: the seed's draws stay where they were.
  out.push_back(geometry::Obstacle::sphere("sphere_a", 0.04 + 0.04 * u_(rng_), path(0.4, 1.2, kSphereBound, horizon)));
  out.push_back(geometry::Obstacle::sphere("sphere_b", 0.04 + 0.04 * u_(rng_), path(0.4, 1.2, kSphereBound, horizon)));
  out.push_back(geometry::Obstacle::box(
      "box", Eigen::Vector3d(0.05 + 0.07 * u_(rng_), 0.05 + 0.07 * u_(rng_), 0.05 + 0.07 * u_(rng_)),
      path(0.5, 1.3, kBoxBound, horizon)));
  out.push_back(geometry::Obstacle::cylinder("cylinder", 0.03 + 0.03 * u_(rng_), 0.1 + 0.15 * u_(rng_),
                                             path(0.5, 1.3, kCylinderBound, horizon)));
  out.push_back(geometry::Obstacle::fromCloud("cloud", std::make_shared<geometry::OccupancyMap>(map_options_),
                                              geometry::Motion::fixed(Eigen::Isometry3d::Identity())));
  cloud_index_ = static_cast<int>(out.size()) - 1;
  return out;
}

void SoakScene::newCloud(const Eigen::VectorXd& q_now) {
  forwardKinematics(model_, probe_, q_now);
  for (int attempt = 0; attempt < 50; ++attempt) {
    geometry::PointCloud cloud;
    const Eigen::Vector3d c = randomPointInShell(base_, 0.6 * reach_, 1.3 * reach_, rng_);
    for (int i = 0; i < 300; ++i) {
      cloud.points.emplace_back(
          (c + 0.06 * Eigen::Vector3d(u_(rng_) - 0.5, u_(rng_) - 0.5, u_(rng_) - 0.5)).cast<float>());
    }
    bool clear = true;  // every point outside every link capsule grown by d_S + sigma2 (+ a voxel)
    for (const geometry::LinkCapsule& lc : proximity_.capsules()) {
      const Eigen::Isometry3d& X = linkPose(probe_, lc.link);
      const geometry::Capsule world{X * lc.capsule.a, X * lc.capsule.b, lc.capsule.radius};
      for (const Eigen::Vector3f& p : cloud.points) {
        clear = clear && world.distance(p.cast<double>()) > appear_ + map_options_.resolution;
      }
    }
    if (!clear) continue;
    auto map = std::make_shared<geometry::OccupancyMap>(map_options_);
    map->insert(cloud, Eigen::Isometry3d::Identity());
    proximity_.setCloud(cloud_index_, map);
    return;
  }
  proximity_.setCloud(cloud_index_, std::make_shared<geometry::OccupancyMap>(map_options_));  // none this time
}

TaskReference RandomTargets::at(double t, const Eigen::VectorXd& q) {
  if (t >= end_) {
    forwardKinematics(model_, probe_, q);
    const Eigen::Isometry3d from = linkPose(probe_, model_.tipLink());
    forwardKinematics(model_, probe_, randomQ(model_, rng_));
    const double duration = std::uniform_real_distribution<double>(1.5, 3.0)(rng_);
    segment_ = std::make_unique<WaypointTrajectory>(
        std::vector<double>{0.0, duration}, std::vector<Eigen::Isometry3d>{from, linkPose(probe_, model_.tipLink())});
    start_ = t, end_ = t + duration + 0.5;
    ++count_;
  }
  return segment_->sample(t - start_);
}

}  // namespace irk::apps
