// Builds a RobotModel from urdfdom's parse tree (see urdf_loader.hpp): the parse, and the checks
// that the file is a tree.

#include "urdf_loader.hpp"

namespace irk {

using namespace urdf_detail;

RobotModel UrdfLoader::load(const std::string& xml) {
  if (const int line = lineNestedDeeperThan(xml, RobotModel::kMaxXmlDepth)) {
    fail("line " + std::to_string(line) + ": elements nested deeper than " +
         std::to_string(RobotModel::kMaxXmlDepth) + " levels: not a URDF");
  }
  const urdf::ModelInterfaceSharedPtr urdf = parse(xml);
  // urdfdom links parents and children through shared pointers: a loop in the file (a joint
  // whose parent is its child, found by fuzzing) would keep the whole tree alive forever. Cut
  // the links' pointers when done, whatever happens.
  struct CutTree {
    urdf::ModelInterface& model;
    ~CutTree() {
      for (auto& [name, link] : model.links_) {
        link->child_links.clear();
        link->child_joints.clear();
        link->parent_joint.reset();
      }
    }
  } cut{*urdf};
  // A URDF is a tree; urdfdom accepts some loops (found by fuzzing), which would make every walk
  // below run forever. Each link is the child of one joint at most, and every link reaches the
  // root by its parents.
  std::map<std::string, std::string> parent_joint_of;
  for (const auto& [name, joint] : urdf->joints_) {
    if (joint->parent_link_name == joint->child_link_name) {
      fail("joint '" + name + "': its parent and child are the same link '" + joint->child_link_name + "'");
    }
    const auto [it, fresh] = parent_joint_of.emplace(joint->child_link_name, name);
    if (!fresh) {
      fail("link '" + joint->child_link_name + "' is the child of two joints, '" + it->second + "' and '" + name +
           "': a URDF must be a tree");
    }
  }
  // Every link reaches the root by its parents: each walk up stops at a link already known to, so
  // that the check is linear in the number of links (a 20 000-link chain is no quadratic walk).
  std::map<const urdf::Link*, int> state;  // 1: on the current walk, 2: reaches the root
  std::vector<const urdf::Link*> walk;
  for (const auto& [name, link] : urdf->links_) {
    walk.clear();
    for (const urdf::Link* up = link.get(); up != nullptr; up = up->getParent().get()) {
      int& s = state[up];
      if (s == 2) break;
      if (s == 1) fail("link '" + name + "' is in a loop of joints: a URDF must be a tree");
      s = 1;
      walk.push_back(up);
    }
    for (const urdf::Link* l : walk) state[l] = 2;
  }
  for (const auto& [name, link] : urdf->links_) {
    if (!isValidUtf8(name)) fail("link '" + escapeInvalidUtf8(name) + "': the name is not valid UTF-8");
  }
  for (const auto& [name, joint] : urdf->joints_) {
    if (!isValidUtf8(name)) fail("joint '" + escapeInvalidUtf8(name) + "': the name is not valid UTF-8");
  }
  RobotModel model;
  model.name_ = urdf->getName();
  model.source_ = source_;

  const urdf::LinkConstSharedPtr base = findBase(*urdf);
  const urdf::LinkConstSharedPtr tip = findTip(*urdf, base);
  buildChain(model, base, tip);
  buildLinks(model, *urdf, base, tip);
  applyDrakeAccelerations(model, xml);
  applyLimitOptions(model, *urdf);
  return model;
}

urdf::ModelInterfaceSharedPtr UrdfLoader::parse(const std::string& xml) {
  static std::mutex mutex;  // console_bridge's handler is process-wide.
  std::lock_guard<std::mutex> lock(mutex);
  CapturingOutputHandler handler;
  console_bridge::useOutputHandler(&handler);
  urdf::ModelInterfaceSharedPtr urdf;
  std::string exception_text;
  try {
    urdf = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    exception_text = e.what();
  }
  console_bridge::restorePreviousOutputHandler();
  if (!urdf) {
    std::string reason = exception_text;
    for (const std::string& message : handler.messages) {
      reason += (reason.empty() ? "" : "; ") + trimmed(message);
    }
    fail("malformed URDF: " + (reason.empty() ? std::string("urdfdom rejected it") : reason));
  }
  // urdfdom drops a <collision> or <visual> it cannot read (a size "nan", a bad number) and goes
  // on: the element would vanish without a word. It is an error here, at the link's line.
  if (!handler.errors.empty()) {
    std::string reason;
    for (const std::string& message : handler.errors) reason += (reason.empty() ? "" : "; ") + trimmed(message);
    fail("malformed URDF" + linkLineOf(xml, reason) + ": " + reason);
  }
  return urdf;
}

// " (line N, link 'NAME')" for the first "Link [NAME]" that urdfdom's messages name, else "".
std::string UrdfLoader::linkLineOf(const std::string& xml, const std::string& messages) {
  const std::size_t at = messages.find("Link [");
  const std::size_t end = at == std::string::npos ? at : messages.find(']', at);
  if (end == std::string::npos) return {};
  const std::string name = messages.substr(at + 6, end - at - 6);
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS || !doc.RootElement()) return {};
  for (const tinyxml2::XMLElement* link = doc.RootElement()->FirstChildElement("link"); link;
       link = link->NextSiblingElement("link")) {
    const char* n = link->Attribute("name");
    if (n && name == n) return " (line " + std::to_string(link->GetLineNum()) + ", link '" + name + "')";
  }
  return {};
}

RobotModel RobotModel::fromUrdfFile(const std::string& path, const ModelOptions& options) {
  const std::string xml = readFileText(path, FileLimits::kUrdf, "a URDF");
  const fs::path base = options.mesh_base_dir.empty() ? fs::absolute(path).parent_path()
                                                      : fs::path(options.mesh_base_dir);
  return UrdfLoader(options, path, base).load(xml);
}

RobotModel RobotModel::fromUrdfString(const std::string& urdf_xml, const ModelOptions& options,
                                      const std::string& source_name) {
  const fs::path base =
      options.mesh_base_dir.empty() ? fs::current_path() : fs::path(options.mesh_base_dir);
  return UrdfLoader(options, source_name, base).load(urdf_xml);
}

}  // namespace irk
