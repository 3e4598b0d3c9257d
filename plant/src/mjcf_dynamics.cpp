#include "mjcf_dynamics.hpp"

#include <Eigen/Geometry>

#include "irk/errors.hpp"
#include "irk/plant/mjcf.hpp"

namespace irk::plant::detail {
namespace {

// Adds one link's inertial (in the link's frame X_body_link) to the body's sum.
void addInertial(BodyDynamics& body, const Eigen::Isometry3d& X_body_link, const LinkInertial& inertial) {
  if (!(inertial.mass > 0.0)) return;
  const Eigen::Matrix3d& R = X_body_link.linear();
  const Eigen::Vector3d c = X_body_link * inertial.com;
  // Parallel axes: move both the sum and the new part to the new centre of mass.
  const double mass = body.mass + inertial.mass;
  const Eigen::Vector3d com = (body.mass * body.com + inertial.mass * c) / mass;
  auto shift = [&](double m, const Eigen::Vector3d& d) {
    return Eigen::Matrix3d(m * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose()));
  };
  body.inertia = body.inertia + shift(body.mass, body.com - com) + R * inertial.inertia * R.transpose() +
                 shift(inertial.mass, c - com);
  body.mass = mass;
  body.com = com;
}

// A body whose parts give no mass, or a point mass with no rotational inertia, gets the stated one.
void stateWhereMissing(BodyDynamics& body) {
  if (body.mass > 0.0 && body.inertia.trace() > 0.0) return;
  if (body.mass > 0.0) {
    body.inertia += kStatedInertia * Eigen::Matrix3d::Identity();
  } else {
    body.mass = kStatedMass;
    body.com.setZero();
    body.inertia = kStatedInertia * Eigen::Matrix3d::Identity();
  }
  body.stated = true;
}

}  // namespace

std::vector<BodyDynamics> bodyDynamics(const RobotModel& model) {
  std::vector<BodyDynamics> out(static_cast<std::size_t>(model.numJoints()));
  for (const Link& link : model.links())
    if (link.body >= 0) addInertial(out[static_cast<std::size_t>(link.body)], link.X_body_link, link.inertial);
  for (int i = 0; i < model.numJoints(); ++i) {
    out[static_cast<std::size_t>(i)].damping = model.joints()[static_cast<std::size_t>(i)].damping;
    out[static_cast<std::size_t>(i)].friction = model.joints()[static_cast<std::size_t>(i)].friction;
  }
  for (BodyDynamics& body : out) stateWhereMissing(body);
  return out;
}

std::vector<std::string> statedInertiaLines(const RobotModel& model, const std::vector<BodyDynamics>& dynamics) {
  std::vector<std::string> lines;
  for (std::size_t i = 0; i < dynamics.size(); ++i) {
    if (!dynamics[i].stated) continue;
    std::string links;
    for (const Link& link : model.links())
      if (link.body == static_cast<int>(i)) links += (links.empty() ? "" : ", ") + link.name;
    lines.push_back("joint '" + model.joints()[i].name + "' (links " + links +
                    "): the URDF gives no inertia (or a zero one); the MuJoCo model gives it " +
                    formatNumber(kStatedMass) + " kg and " + formatNumber(kStatedInertia) + " kg·m² (at least)");
  }
  return lines;
}

}  // namespace irk::plant::detail
