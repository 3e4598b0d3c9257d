// The URDF loader's base and tip selection and the chain of joints between them.

#include "urdf_loader.hpp"

namespace irk {

using namespace urdf_detail;

std::string UrdfLoader::linkList(const urdf::ModelInterface& urdf) const {
  std::vector<urdf::LinkSharedPtr> links;
  urdf.getLinks(links);
  std::string list;
  for (const auto& link : links) list += (list.empty() ? "" : ", ") + link->name;
  return list;
}

urdf::LinkConstSharedPtr UrdfLoader::findBase(const urdf::ModelInterface& urdf) const {
  if (options_.base_link.empty()) return urdf.getRoot();
  urdf::LinkConstSharedPtr base = urdf.getLink(options_.base_link);
  if (!base) {
    fail("base link '" + options_.base_link + "': no such link (links: " + linkList(urdf) + ")");
  }
  return base;
}

// The leaves below `base` on a fixed joint that are not among `tips`: the tool frames a vendor
// fixes to the arm's last link (a Jaco's end_effector, an xArm's link_tcp), named so that the
// ambiguous-tip error offers them.
std::string UrdfLoader::fixedLeaves(const urdf::LinkConstSharedPtr& base, const std::set<std::string>& tips) {
  std::string list;
  std::vector<urdf::LinkConstSharedPtr> stack{base};
  while (!stack.empty()) {
    const urdf::LinkConstSharedPtr link = stack.back();
    stack.pop_back();
    for (const urdf::LinkSharedPtr& child : link->child_links) stack.push_back(child);
    const bool fixed_leaf = link != base && link->child_links.empty() && link->parent_joint &&
                            !isActuated(*link->parent_joint) && tips.count(link->name) == 0;
    if (fixed_leaf) list += (list.empty() ? "" : ", ") + link->name;
  }
  return list;
}

urdf::LinkConstSharedPtr UrdfLoader::findTip(const urdf::ModelInterface& urdf,
                                 const urdf::LinkConstSharedPtr& base) const {
  if (!options_.tip_link.empty()) {
    urdf::LinkConstSharedPtr tip = urdf.getLink(options_.tip_link);
    if (!tip) {
      fail("tip link '" + options_.tip_link + "': no such link (links: " + linkList(urdf) + ")");
    }
    for (urdf::LinkConstSharedPtr link = tip; link; link = link->getParent()) {
      if (link == base) return tip;
    }
    fail("tip link '" + tip->name + "' is not below base link '" + base->name + "'");
  }
  // Every leaf below the base defines a chain of actuated joints; the chains that are not a
  // prefix of another one end at the child of an actuated joint with no actuated joint below it.
  // One such child: the tip. (Iterative: the depth of the tree is the file's to choose.)
  std::set<std::string> tips;
  std::vector<std::pair<urdf::LinkConstSharedPtr, bool>> stack{{base, false}};
  std::map<const urdf::Link*, bool> actuated_below;
  while (!stack.empty()) {
    auto [link, expanded] = stack.back();
    if (!expanded) {
      stack.back().second = true;
      for (const urdf::LinkSharedPtr& child : link->child_links) stack.push_back({child, false});
      continue;
    }
    stack.pop_back();
    bool below = false;
    for (std::size_t i = 0; i < link->child_joints.size(); ++i) {
      const bool child_below = actuated_below[link->child_links[i].get()];
      if (isActuated(*link->child_joints[i])) {
        if (!child_below) tips.insert(link->child_links[i]->name);
        below = true;
      }
      below = below || child_below;
    }
    actuated_below[link.get()] = below;
  }
  if (tips.empty()) fail("no actuated joint below base link '" + base->name + "'");
  if (tips.size() > 1) {
    std::string list;
    for (const std::string& name : tips) list += (list.empty() ? "" : ", ") + name;
    const std::string frames = fixedLeaves(base, tips);
    fail("the tip of the chain is ambiguous: candidate tips below base link '" + base->name +
         "' are " + list + (frames.empty() ? "" : "; links fixed at the end of a branch (a tool frame?): " + frames) +
         "; choose one (tip_link, or --tip)");
  }
  return urdf.getLink(*tips.begin());
}

// Joints from base to tip, in order.
std::vector<urdf::JointConstSharedPtr> UrdfLoader::pathJoints(const urdf::LinkConstSharedPtr& base,
                                                         const urdf::LinkConstSharedPtr& tip) {
  std::vector<urdf::JointConstSharedPtr> joints;
  for (urdf::LinkConstSharedPtr link = tip; link != base; link = link->getParent()) {
    joints.push_back(link->parent_joint);
  }
  return {joints.rbegin(), joints.rend()};
}

void UrdfLoader::buildChain(RobotModel& model, const urdf::LinkConstSharedPtr& base,
                const urdf::LinkConstSharedPtr& tip) {
  Eigen::Isometry3d accumulated = Eigen::Isometry3d::Identity();
  for (const urdf::JointConstSharedPtr& uj : pathJoints(base, tip)) {
    const std::string where = "joint '" + uj->name + "'";
    if (uj->type == urdf::Joint::FIXED) {
      accumulated = accumulated * toIsometry(uj->parent_to_joint_origin_transform);
      continue;
    }
    if (uj->mimic) {
      fail(where + ": mimic joints (of '" + uj->mimic->joint_name +
           "') are not supported inside the chain " + base->name + " -> " + tip->name);
    }
    Joint joint;
    joint.name = uj->name;
    switch (uj->type) {
      case urdf::Joint::REVOLUTE:
        joint.type = JointType::kRevolute;
        break;
      case urdf::Joint::CONTINUOUS:
        joint.type = JointType::kContinuous;
        break;
      case urdf::Joint::PRISMATIC:
        joint.type = JointType::kPrismatic;
        break;
      case urdf::Joint::FLOATING:
        fail(where + ": type 'floating' is not supported inside the chain " + base->name +
             " -> " + tip->name);
      case urdf::Joint::PLANAR:
        fail(where + ": type 'planar' is not supported inside the chain " + base->name + " -> " +
             tip->name);
      default:
        fail(where + ": unknown joint type inside the chain");
    }
    const Eigen::Vector3d axis(uj->axis.x, uj->axis.y, uj->axis.z);
    if (!axis.allFinite() || axis.norm() < 1e-9) {
      fail(where + ": <axis xyz>: expected a non-zero direction, got (" + formatNumber(axis.x()) +
           " " + formatNumber(axis.y()) + " " + formatNumber(axis.z()) + ")");
    }
    joint.axis = axis.normalized();
    joint.X_parent_joint = accumulated * toIsometry(uj->parent_to_joint_origin_transform);
    accumulated = Eigen::Isometry3d::Identity();
    joint.limits = readLimits(*uj, joint.type);
    if (uj->dynamics) {
      joint.damping = std::max(0.0, uj->dynamics->damping);  // a NaN is none too
      joint.friction = std::max(0.0, uj->dynamics->friction);
    }
    model.joints_.push_back(joint);
  }
  if (model.joints_.empty()) {
    fail("the chain " + base->name + " -> " + tip->name + " has no actuated joint");
  }
  if (model.numJoints() > RobotModel::kMaxJoints) {
    fail("the chain " + base->name + " -> " + tip->name + " has " + std::to_string(model.numJoints()) +
         " actuated joints, more than the " + std::to_string(RobotModel::kMaxJoints) + " irk supports");
  }
}

}  // namespace irk
