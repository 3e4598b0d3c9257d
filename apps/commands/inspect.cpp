#include "inspect.hpp"

#include <Eigen/SVD>
#include <sstream>

#include "irk/errors.hpp"
#include "irk/geometry/shapes.hpp"
#include "irk/kinematics.hpp"
#include "irk/model.hpp"
#include "irk/rotation.hpp"
#include "joint_limits_file.hpp"
#include "text.hpp"

namespace irk::apps {
namespace {

std::string vec3(const Eigen::Vector3d& v, int decimals = 4) {
  return "(" + fixed(v.x(), decimals) + ", " + fixed(v.y(), decimals) + ", " +
         fixed(v.z(), decimals) + ")";
}

std::string describe(const CollisionElement& c) {
  std::ostringstream s;
  s << to_string(c.type);
  switch (c.type) {
    case GeometryType::kSphere:
      s << " r=" << fixed(c.size.x(), 4);
      break;
    case GeometryType::kBox:
      s << " size=" << fixed(c.size.x(), 4) << "x" << fixed(c.size.y(), 4) << "x"
        << fixed(c.size.z(), 4);
      break;
    case GeometryType::kCylinder:
      s << " r=" << fixed(c.size.x(), 4) << " length=" << fixed(c.size.y(), 4);
      break;
    case GeometryType::kMesh:
      s << " " << c.mesh_uri;
      if (!c.mesh_scale.isOnes()) s << " scale=" << vec3(c.mesh_scale, 3);
      break;
  }
  if (!c.X_link_geometry.translation().isZero()) {
    s << " at xyz=" << vec3(c.X_link_geometry.translation());
  }
  if (!c.X_link_geometry.linear().isIdentity()) {
    s << " rpy=" << vec3(rpyFromRotation(c.X_link_geometry.linear()));
  }
  return s.str();
}

}  // namespace

void runInspect(const InspectArgs& args, std::ostream& out) {
  ModelOptions options;
  options.base_link = args.base;
  options.tip_link = args.tip;
  if (!args.limits_file.empty()) readJointLimitsFile(args.limits_file, options);
  const RobotModel model = RobotModel::fromUrdfFile(args.urdf, options);
  const int m = model.numJoints();

  Eigen::VectorXd q = model.neutralConfiguration();
  if (!args.q.empty()) {
    q = parseVectorList(args.q, "--q");
    if (q.size() != m) {
      std::string names;
      for (const Joint& j : model.joints()) names += (names.empty() ? "" : ",") + j.name;
      throw InputError("--q: expected " + std::to_string(m) + " values (" + names + "), got " +
                       std::to_string(q.size()));
    }
  }

  std::ostringstream s;
  const auto& links = model.links();
  s << "robot " << model.name() << " from " << model.source() << "\n";
  s << "chain " << links[model.baseLink()].name << " -> " << links[model.tipLink()].name << ": "
    << m << " actuated joints, " << links.size() << " links\n\n";

  s << "joints (chain order; rad or m, rad/s or m/s, rad/s^2 or m/s^2)\n";
  s << "   # " << padRight("name", 24) << padRight("type", 11) << padRight("axis", 26)
    << "     lower     upper  velocity     accel    effort\n";
  for (int i = 0; i < m; ++i) {
    const Joint& j = model.joints()[i];
    s << fixed(i, 0, 4) << " " << padRight(j.name, 24) << padRight(to_string(j.type), 11)
      << padRight(vec3(j.axis, 3), 26) << fixed(j.limits.lower, 4, 10)
      << fixed(j.limits.upper, 4, 10) << fixed(j.limits.velocity, 3, 10)
      << fixed(j.limits.acceleration, 2, 10) << fixed(j.limits.effort, 1, 10) << "\n";
  }
  s << "\nlinks (body = the joint that moves the link, - for the base)\n";
  for (const Link& link : links) {
    s << "  " << padRight(link.name, 28) << "body "
      << (link.body < 0 ? std::string("-") : model.joints()[link.body].name) << "\n";
    if (link.collisions.empty()) s << "      (no collision geometry)\n";
    for (const CollisionElement& c : link.collisions) s << "      collision " << describe(c) << "\n";
  }
  if (!model.unmodelledLinks().empty()) {
    s << "  not in the model (above the base or beyond a joint off the chain):";
    for (const std::string& name : model.unmodelledLinks()) s << " " << name;
    s << "\n";
  }

  s << "\nlink capsules (one per link, containing all of its collision geometry; link frame)\n";
  s << "  " << padRight("link", 28) << "  radius  length   volume m^3  hull m^3  capsule/hull\n";
  for (const geometry::LinkCapsule& c : geometry::linkCapsules(model)) {
    s << "  " << padRight(links[c.link].name, 28) << fixed(c.capsule.radius, 4, 8)
      << fixed((c.capsule.b - c.capsule.a).norm(), 4, 8) << fixed(c.capsule_volume, 6, 13)
      << fixed(c.hull_volume, 6, 10);
    if (c.hull_volume > 0.0) {
      s << fixed(c.capsule_volume / c.hull_volume, 2, 14);
    } else {
      s << "             -";
    }
    s << "\n";
  }

  KinematicsData data(model);
  forwardKinematics(model, data, q);
  const Eigen::Isometry3d& X_WT = linkPose(data, model.tipLink());
  s << "\nq =";
  for (int i = 0; i < m; ++i) s << " " << fixed(q[i], 4);
  s << (args.q.empty() ? "   (neutral configuration)\n" : "\n");
  for (const std::string& name : model.jointsOutsideLimits(q)) {
    s << "  note: joint " << name << " is outside its position limits\n";
  }
  const Eigen::Quaterniond quat(X_WT.linear());
  s << "tip " << links[model.tipLink()].name << " in " << links[model.baseLink()].name << ":\n";
  s << "  position    " << vec3(X_WT.translation(), 6) << " m\n";
  s << "  rpy         " << vec3(rpyFromRotation(X_WT.linear()), 6) << " rad\n";
  s << "  quaternion  (x, y, z, w) = (" << fixed(quat.x(), 6) << ", " << fixed(quat.y(), 6) << ", "
    << fixed(quat.z(), 6) << ", " << fixed(quat.w(), 6) << ")\n";

  if (args.jacobian) {
    Eigen::MatrixXd J(6, m);
    frameJacobian(model, data, model.tipLink(), Eigen::Vector3d::Zero(), J);
    s << "\ntip Jacobian (6x" << m << ", world frame, rows vx vy vz wx wy wz)\n";
    for (int r = 0; r < 6; ++r) {
      s << " ";
      for (int c = 0; c < m; ++c) s << fixed(J(r, c), 4, 9);
      s << "\n";
    }
    const Eigen::VectorXd sigma = Eigen::JacobiSVD<Eigen::MatrixXd>(J).singularValues();
    s << "singular values:";
    for (int i = 0; i < sigma.size(); ++i) s << " " << fixed(sigma[i], 5);
    s << "\nmanipulability sqrt(det(J J^T)) = " << fixed(sigma.prod(), 6) << "\n";
  }
  out << s.str();
}

}  // namespace irk::apps
