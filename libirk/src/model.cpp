#include "irk/model.hpp"

#include <cmath>

#include "irk/errors.hpp"

namespace irk {

const char* to_string(JointType type) {
  switch (type) {
    case JointType::kRevolute:
      return "revolute";
    case JointType::kContinuous:
      return "continuous";
    case JointType::kPrismatic:
      return "prismatic";
  }
  return "unknown";
}

const char* to_string(GeometryType type) {
  switch (type) {
    case GeometryType::kSphere:
      return "sphere";
    case GeometryType::kBox:
      return "box";
    case GeometryType::kCylinder:
      return "cylinder";
    case GeometryType::kMesh:
      return "mesh";
  }
  return "unknown";
}

int RobotModel::linkIndex(const std::string& name) const {
  for (std::size_t i = 0; i < links_.size(); ++i) {
    if (links_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

int RobotModel::requireLink(const std::string& name) const {
  const int index = linkIndex(name);
  if (index >= 0) return index;
  std::string known;
  for (const Link& link : links_) known += (known.empty() ? "" : ", ") + link.name;
  throw InputError(source_ + ": link '" + name + "': no such link in the model (links: " + known +
                   ")");
}

int RobotModel::jointIndex(const std::string& name) const {
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    if (joints_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

namespace {
template <typename Field>
Eigen::VectorXd collect(const std::vector<Joint>& joints, Field field) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(joints.size()));
  for (std::size_t i = 0; i < joints.size(); ++i) out[static_cast<Eigen::Index>(i)] = field(joints[i]);
  return out;
}
}  // namespace

Eigen::VectorXd RobotModel::lowerPositionLimits() const {
  return collect(joints_, [](const Joint& j) { return j.limits.lower; });
}
Eigen::VectorXd RobotModel::upperPositionLimits() const {
  return collect(joints_, [](const Joint& j) { return j.limits.upper; });
}
Eigen::VectorXd RobotModel::velocityLimits() const {
  return collect(joints_, [](const Joint& j) { return j.limits.velocity; });
}
Eigen::VectorXd RobotModel::accelerationLimits() const {
  return collect(joints_, [](const Joint& j) { return j.limits.acceleration; });
}

Eigen::VectorXd RobotModel::jerkLimits() const {
  return collect(joints_, [](const Joint& j) { return j.limits.jerk; });
}

Eigen::VectorXd RobotModel::neutralConfiguration() const {
  return collect(joints_, [](const Joint& j) {
    if (!j.hasPositionLimits() || (j.limits.lower <= 0.0 && 0.0 <= j.limits.upper)) return 0.0;
    return 0.5 * (j.limits.lower + j.limits.upper);
  });
}

std::vector<std::string> RobotModel::jointsOutsideLimits(
    const Eigen::Ref<const Eigen::VectorXd>& q) const {
  checkSize(q.size(), numJoints(), "q");
  std::vector<std::string> outside;
  for (int i = 0; i < numJoints(); ++i) {
    const JointLimits& l = joints_[i].limits;
    if (!(q[i] >= l.lower && q[i] <= l.upper)) outside.push_back(joints_[i].name);
  }
  return outside;
}

std::string RobotModel::configurationProblem(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  if (q.size() != numJoints()) {
    return "expected " + std::to_string(numJoints()) + " numbers, got " + std::to_string(q.size());
  }
  for (int i = 0; i < numJoints(); ++i) {
    if (!std::isfinite(q[i])) {
      return "item " + std::to_string(i + 1) + " (joint '" + joints_[i].name + "'): expected a finite number, got " +
             formatNumber(q[i]);
    }
  }
  return {};
}

ModelOptions chainAndLimitOptions(const RobotModel& model) {
  ModelOptions options;
  options.base_link = model.links()[static_cast<std::size_t>(model.baseLink())].name;
  options.tip_link = model.links()[static_cast<std::size_t>(model.tipLink())].name;
  for (const Joint& j : model.joints()) {
    options.velocity_limits[j.name] = j.limits.velocity;
    if (std::isfinite(j.limits.acceleration)) options.acceleration_limits[j.name] = j.limits.acceleration;
    if (std::isfinite(j.limits.jerk)) options.jerk_limits[j.name] = j.limits.jerk;
  }
  return options;
}

std::vector<std::string> meshFiles(const RobotModel& model) {
  std::vector<std::string> files;
  for (const Link& link : model.links()) {
    for (const CollisionElement& c : link.collisions) {
      if (!c.mesh_path.empty()) files.push_back(c.mesh_path);
    }
    for (const VisualElement& v : link.visuals) {
      if (!v.geometry.mesh_path.empty()) files.push_back(v.geometry.mesh_path);
    }
  }
  return files;
}

}  // namespace irk
