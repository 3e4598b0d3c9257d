#pragma once
// The world of `irk soak`: random moving obstacles and a jumping point-cloud blob scaled to the
// arm's reach, and random reachable targets.

#include <Eigen/Core>

#include <memory>
#include <random>
#include <vector>

#include "irk/geometry/occupancy_map.hpp"
#include "irk/geometry/proximity.hpp"
#include "irk/kinematics.hpp"
#include "irk/scenario/scenario.hpp"
#include "irk/task.hpp"

namespace irk::apps {

/// A random configuration inside the limits (shrunk by 10 % of each range); continuous joints anywhere.
Eigen::VectorXd randomQ(const RobotModel& model, std::mt19937_64& rng);

/// How far the arm reaches from `base`: the farthest tip over 200 random configurations.
double tipReach(const RobotModel& model, const Eigen::Vector3d& base, std::mt19937_64& rng);

/// The farthest point of any link's capsule (linkCapsules) from `base` at configuration q.
double armExtent(const RobotModel& model, const Eigen::VectorXd& q, const Eigen::Vector3d& base);

/// The soak's world: two spheres, a box and a cylinder on random waypoints through the workspace
/// (they cross the arm at times), and a point-cloud blob that jumps every 0.5 s, never appearing
/// closer to the arm than its reach d_S + sigma2 (a sensor sees an obstacle come; a teleport inside
/// the reach would be no test of the method). The moving obstacles start farther from the base
/// than 1.3 reaches and than `extent` (the arm at its start, armExtent) + d_S + sigma2 + their own
/// size: on a small arm the first is inside d_S + sigma2 of the links.
class SoakScene {
 public:
  SoakScene(const RobotModel& model, const Scenario& s, const Eigen::Vector3d& base, double reach, double extent,
            double horizon, std::mt19937_64& rng);

  /// Every 0.5 s a new blob, placed clear of the arm at configuration q.
  void update(double t, const Eigen::VectorXd& q);
  void witnesses(const KinematicsData& data, double t, std::vector<Witness>& out) { proximity_.compute(data, t, out); }
  /// The moving obstacles and the cloud (last).
  const std::vector<geometry::Obstacle>& obstacles() const { return proximity_.obstacles(); }
  /// A lower bound of the clearance between the links (at `data`) and the moving obstacles at
  /// time t: each obstacle taken as its bounding sphere.
  double clearanceBound(const KinematicsData& data, double t) const;

 private:
  geometry::Motion path(double r_lo, double r_hi, double size, double horizon);
  std::vector<geometry::Obstacle> obstacles(double horizon);
  void newCloud(const Eigen::VectorXd& q_now);

  const RobotModel& model_;
  KinematicsData probe_;
  Eigen::Vector3d base_;
  double reach_, extent_, appear_;
  std::mt19937_64& rng_;
  std::uniform_real_distribution<double> u_{0.0, 1.0};
  geometry::OccupancyMapOptions map_options_;
  int cloud_index_ = 0;
  geometry::Proximity proximity_;  // after everything obstacles() uses
  double next_cloud_ = 0.0;
};

/// Random reachable targets: a random configuration inside the limits, reached by a minimum-jerk
/// segment of 1.5-3 s, then held for 0.5 s.
class RandomTargets {
 public:
  RandomTargets(const RobotModel& model, std::mt19937_64& rng) : model_(model), probe_(model), rng_(rng) {}
  /// The reference at time t; a new target when the last one is done (the arm is at q).
  TaskReference at(double t, const Eigen::VectorXd& q);
  long count() const { return count_; }

 private:
  const RobotModel& model_;
  KinematicsData probe_;
  std::mt19937_64& rng_;
  std::unique_ptr<WaypointTrajectory> segment_;
  double start_ = 0.0, end_ = -1.0;
  long count_ = 0;
};

}  // namespace irk::apps
