#pragma once
/// @file
/// The self-filter of a sensor's points: the points that lie on the arm's own links, each link's
/// collision geometry padded, are removed before they reach the map (as MoveIt's octomap updater
/// does), so that the arm does not avoid itself.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <vector>

#include "irk/kinematics.hpp"
#include "irk/model.hpp"

namespace irk::geometry {

struct SelfFilterOptions {
  /// How far beyond each collision element a point still counts as the arm's (m). As MoveIt's
  /// padding_offset (with padding_scale 1): a sphere's and a cylinder's radius, a box's half sizes,
  /// a cylinder's half length and a mesh's convex hull (each face plane moved out, and cut by the
  /// sphere 4 paddings beyond the hull's bounding sphere, so that a spike's corner does not grow
  /// without bound) grow by it. The
  /// default 3 cm covers a depth camera's noise of a few millimetres and a frame's latency of a
  /// few control cycles at an arm's speed.
  double padding = 0.03;
  /// @throws InputError("SelfFilterOptions.padding: expected a value in [0, 1], got -1") and the
  ///         like (irk/option_ranges.hpp).
  void validate() const;
};

/// The padded collision geometry of every link of a model, ready to test points against. Built
/// once (meshes read and their hulls taken); apply() allocates nothing.
class SelfFilter {
 public:
  /// @throws InputError as SelfFilterOptions::validate, or naming the link and mesh that cannot be read.
  SelfFilter(const RobotModel& model, const SelfFilterOptions& options = {});

  const SelfFilterOptions& options() const { return options_; }

  /// Removes from `points` (in the sensor's frame, which X_WC places in W) those inside a link's
  /// padded geometry at the link poses of `data` (after forwardKinematics at the configuration of
  /// the frame's time); the others keep their order.
  /// @returns how many were removed.
  std::size_t apply(const KinematicsData& data, std::vector<Eigen::Vector3f>& points,
                    const Eigen::Isometry3d& X_WC = Eigen::Isometry3d::Identity());

  /// Whether the world point p lies inside a link's padded geometry at `data`'s link poses.
  bool contains(const KinematicsData& data, const Eigen::Vector3d& p_W);

  /// One padded collision element, in the frame of its link.
  struct Body {
    enum class Kind { kSphere, kBox, kCylinder, kHull } kind = Kind::kSphere;
    int link = -1;
    Eigen::Isometry3d X_link_body = Eigen::Isometry3d::Identity();
    Eigen::Vector3d half = Eigen::Vector3d::Zero();  ///< sphere: (r, 0, 0); box: half sizes; cylinder: (r, half length, 0); all padded.
    std::vector<Eigen::Vector4d> planes;             ///< hull: n·p ≤ d (n unit, padded d), in the body frame.
    Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< Of a sphere that bounds the padded body (body frame).
    double bound = 0.0;                                ///< Its radius.
  };
  const std::vector<Body>& bodies() const { return bodies_; }

 private:
  void placeBodies(const KinematicsData& data);
  bool inside(const Eigen::Vector3d& p_W) const;

  SelfFilterOptions options_;
  std::vector<Body> bodies_;
  std::vector<Eigen::Isometry3d> X_body_W_;  // per body, at the last placeBodies
  std::vector<Eigen::Vector3d> center_W_;
};

/// Whether a point (in the body's frame) lies inside a padded body: the one test of the filter.
bool insideBody(const SelfFilter::Body& body, const Eigen::Vector3d& p_B);

}  // namespace irk::geometry
