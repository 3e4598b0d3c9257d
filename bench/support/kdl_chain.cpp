#include "kdl_chain.hpp"

#include <stdexcept>
#include <urdf_parser/urdf_parser.h>
#include <vector>

namespace irk::reference {
namespace {

KDL::Frame toFrame(const urdf::Pose& pose) {
  return KDL::Frame(
      KDL::Rotation::Quaternion(pose.rotation.x, pose.rotation.y, pose.rotation.z, pose.rotation.w),
      KDL::Vector(pose.position.x, pose.position.y, pose.position.z));
}

}  // namespace

namespace {
KDL::Chain chainOf(const urdf::ModelInterfaceSharedPtr& urdf, const std::string& base, const std::string& tip);
}  // namespace

KDL::Chain kdlChainFromUrdf(const std::string& urdf_path, const std::string& base,
                            const std::string& tip) {
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDFFile(urdf_path);
  if (!urdf) throw std::runtime_error("urdfdom could not parse " + urdf_path);
  return chainOf(urdf, base, tip);
}

KDL::Chain kdlChainFromUrdfString(const std::string& urdf_xml, const std::string& base, const std::string& tip) {
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(urdf_xml);
  if (!urdf) throw std::runtime_error("urdfdom could not parse the URDF text");
  return chainOf(urdf, base, tip);
}

namespace {
KDL::Chain chainOf(const urdf::ModelInterfaceSharedPtr& urdf, const std::string& base, const std::string& tip) {
  std::vector<urdf::JointConstSharedPtr> path;
  for (urdf::LinkConstSharedPtr link = urdf->getLink(tip); link && link->name != base;
       link = link->getParent()) {
    if (!link->parent_joint) throw std::runtime_error(tip + " is not below " + base);
    path.insert(path.begin(), link->parent_joint);
  }
  KDL::Chain chain;
  for (const urdf::JointConstSharedPtr& joint : path) {
    const KDL::Frame F_parent_joint = toFrame(joint->parent_to_joint_origin_transform);
    const KDL::Vector axis = F_parent_joint.M * KDL::Vector(joint->axis.x, joint->axis.y, joint->axis.z);
    KDL::Joint kdl_joint;
    switch (joint->type) {
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS:
        kdl_joint = KDL::Joint(joint->name, F_parent_joint.p, axis, KDL::Joint::RotAxis);
        break;
      case urdf::Joint::PRISMATIC:
        kdl_joint = KDL::Joint(joint->name, F_parent_joint.p, axis, KDL::Joint::TransAxis);
        break;
      case urdf::Joint::FIXED:
        kdl_joint = KDL::Joint(joint->name, KDL::Joint::None);
        break;
      default:
        throw std::runtime_error("joint type not handled by the KDL reference: " + joint->name);
    }
    chain.addSegment(KDL::Segment(joint->child_link_name, kdl_joint, F_parent_joint));
  }
  return chain;
}
}  // namespace

}  // namespace irk::reference
