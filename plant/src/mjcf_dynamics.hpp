#pragma once
// (Private to irk::plant.) The dynamics the model (from its URDF) gives each moving body of a chain: its links'
// inertias combined, and its joint's damping and friction.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "irk/model.hpp"

namespace irk::plant::detail {

struct BodyDynamics {
  double mass = 0.0;                                    ///< kg
  Eigen::Vector3d com = Eigen::Vector3d::Zero();        ///< In the body's frame (m).
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();    ///< About com, in the body's frame (kg·m²).
  bool stated = false;  ///< The URDF gave its links no mass: the stated inertia.
  double damping = 0.0, friction = 0.0;                  ///< The joint's <dynamics>.
};

/// One per chain joint, from the model's link inertials and joint dynamics (as the URDF gave them).
std::vector<BodyDynamics> bodyDynamics(const RobotModel& model);

/// The lines Mjcf::stated_inertias holds for `dynamics`.
std::vector<std::string> statedInertiaLines(const RobotModel& model, const std::vector<BodyDynamics>& dynamics);

}  // namespace irk::plant::detail
