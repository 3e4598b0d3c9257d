#pragma once
// Closed-form witnesses for the paper's planar examples: links as the segments of their cylinder
// collision elements, obstacles as moving discs, points and triangles in the z = 0 plane.

#include <Eigen/Core>
#include <vector>

#include "irk/sim.hpp"

namespace irk::test {

struct PlanarObstacle {
  enum Kind { kDisc, kTriangle } kind = kDisc;
  Eigen::Vector2d center0 = Eigen::Vector2d::Zero();  ///< Disc centre at t = 0.
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
  double radius = 0.0;                                ///< Disc radius (0: a point).
  std::vector<Eigen::Vector2d> vertices;              ///< Triangle (static).
  Eigen::Vector2d centerAt(double t) const { return center0 + t * velocity; }
};

/// Closest points of segment [a, b] and point c: the parameter on the segment.
double closestOnSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                        const Eigen::Vector2d& c);

/// The segments of the links that have one cylinder collision element (index, ends in world).
struct LinkSegment {
  int link;
  Eigen::Vector3d a, b;
  double radius;  ///< Of the cylinder (the paper's planar examples use the bare segment).
};
std::vector<LinkSegment> linkSegments(const RobotModel& model, const KinematicsData& data);

/// A sphere moving at constant velocity (3-D scenes).
struct MovingSphere {
  Eigen::Vector3d center0 = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  double radius = 0.1;
};

/// The controller of the 3-D obstacle scenes: Δt = 2 ms, d_S = 5 cm, σ1 = 10 cm, σ2 = 20 cm.
inline ControllerOptions sphereSceneOptions() {
  ControllerOptions o;
  o.dt = 0.002;
  o.vpcm.safety_distance = 0.05;
  o.vpcm.sigma1 = 0.1;
  o.vpcm.sigma2 = 0.2;
  return o;
}

/// Witnesses of spheres against the capsules (segment + cylinder radius) of the links' first
/// cylinder element; pair ids are link·100 + sphere.
WitnessProvider sphereWitnesses(std::vector<MovingSphere> spheres);

/// A witness provider for these obstacles; pair ids are link·100 + obstacle.
WitnessProvider planarWitnesses(std::vector<PlanarObstacle> obstacles);

}  // namespace irk::test
