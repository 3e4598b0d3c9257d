// Builds a RobotModel from urdfdom's parse tree. urdfdom types stay in this file.

#include <console_bridge/console.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <mutex>
#include <map>
#include <set>
#include <sstream>
#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include "irk/errors.hpp"
#include "irk/files.hpp"
#include "irk/model.hpp"
#include "limit_options.hpp"

namespace fs = std::filesystem;

namespace irk {
namespace {

// Collects what urdfdom reports through console_bridge while it parses, so that the reason for a
// failure ends up in our exception instead of on stderr.
class CapturingOutputHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages.push_back(text);
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) errors.push_back(text);
  }
  std::vector<std::string> messages;
  std::vector<std::string> errors;  ///< What urdfdom refused, even where it went on without it.
};

std::string trimmed(std::string text) {
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.pop_back();
  return text;
}

Eigen::Isometry3d toIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() =
      Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
          .normalized()
          .toRotationMatrix();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return X;
}

std::vector<std::string> splitPathList(const char* list) {
  std::vector<std::string> out;
  if (list == nullptr) return out;
  std::stringstream stream(list);
  std::string item;
  while (std::getline(stream, item, ':')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

bool isRegularFile(const fs::path& path) {
  std::error_code ec;
  return fs::is_regular_file(path, ec);
}

// The line of the first element nested deeper than `limit`, or 0. A scan of tags, comments,
// processing instructions, declarations and CDATA (quoted attribute values may hold '>').
int lineNestedDeeperThan(const std::string& xml, int limit) {
  int depth = 0, line = 1;
  const std::size_t n = xml.size();
  auto skipTo = [&](std::size_t i, const char* end) {
    const std::size_t at = xml.find(end, i);
    const std::size_t stop = at == std::string::npos ? n : at + std::char_traits<char>::length(end);
    line += static_cast<int>(std::count(xml.begin() + static_cast<std::ptrdiff_t>(i),
                                        xml.begin() + static_cast<std::ptrdiff_t>(stop), '\n'));
    return stop;
  };
  for (std::size_t i = 0; i < n;) {
    if (xml[i] == '\n') ++line;
    if (xml[i] != '<') {
      ++i;
      continue;
    }
    if (xml.compare(i, 4, "<!--") == 0) {
      i = skipTo(i, "-->");
    } else if (xml.compare(i, 9, "<![CDATA[") == 0) {
      i = skipTo(i, "]]>");
    } else if (xml.compare(i, 2, "<?") == 0) {
      i = skipTo(i, "?>");
    } else if (xml.compare(i, 2, "<!") == 0) {
      i = skipTo(i, ">");
    } else if (xml.compare(i, 2, "</") == 0) {
      --depth;
      i = skipTo(i, ">");
    } else {
      char quote = 0;
      std::size_t j = i + 1;
      for (; j < n; ++j) {
        if (xml[j] == '\n') ++line;
        if (quote != 0) {
          if (xml[j] == quote) quote = 0;
        } else if (xml[j] == '"' || xml[j] == '\'') {
          quote = xml[j];
        } else if (xml[j] == '>') {
          break;
        }
      }
      if (j >= n || xml[j - 1] != '/') {
        if (++depth > limit) return line;
      }
      i = j + 1;
    }
  }
  return 0;
}

}  // namespace

/// Turns a urdfdom tree into a RobotModel. Every error names the source, the element and the value.
class UrdfLoader {
 public:
  UrdfLoader(const ModelOptions& options, std::string source, fs::path mesh_base_dir)
      : options_(options), source_(std::move(source)), mesh_base_dir_(std::move(mesh_base_dir)) {}

  RobotModel load(const std::string& xml) {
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

 private:
  [[noreturn]] void fail(const std::string& what) const { throw InputError(source_ + ": " + what); }

  urdf::ModelInterfaceSharedPtr parse(const std::string& xml) {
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
  static std::string linkLineOf(const std::string& xml, const std::string& messages) {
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

  std::string linkList(const urdf::ModelInterface& urdf) const {
    std::vector<urdf::LinkSharedPtr> links;
    urdf.getLinks(links);
    std::string list;
    for (const auto& link : links) list += (list.empty() ? "" : ", ") + link->name;
    return list;
  }

  urdf::LinkConstSharedPtr findBase(const urdf::ModelInterface& urdf) const {
    if (options_.base_link.empty()) return urdf.getRoot();
    urdf::LinkConstSharedPtr base = urdf.getLink(options_.base_link);
    if (!base) {
      fail("base link '" + options_.base_link + "': no such link (links: " + linkList(urdf) + ")");
    }
    return base;
  }

  static bool isActuated(const urdf::Joint& joint) { return joint.type != urdf::Joint::FIXED; }

  // The leaves below `base` on a fixed joint that are not among `tips`: the tool frames a vendor
  // fixes to the arm's last link (a Jaco's end_effector, an xArm's link_tcp), named so that the
  // ambiguous-tip error offers them.
  static std::string fixedLeaves(const urdf::LinkConstSharedPtr& base, const std::set<std::string>& tips) {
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

  urdf::LinkConstSharedPtr findTip(const urdf::ModelInterface& urdf,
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
  static std::vector<urdf::JointConstSharedPtr> pathJoints(const urdf::LinkConstSharedPtr& base,
                                                           const urdf::LinkConstSharedPtr& tip) {
    std::vector<urdf::JointConstSharedPtr> joints;
    for (urdf::LinkConstSharedPtr link = tip; link != base; link = link->getParent()) {
      joints.push_back(link->parent_joint);
    }
    return {joints.rbegin(), joints.rend()};
  }

  void buildChain(RobotModel& model, const urdf::LinkConstSharedPtr& base,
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

  JointLimits readLimits(const urdf::Joint& uj, JointType type) const {
    const std::string where = "joint '" + uj.name + "': <limit ";
    JointLimits limits;
    if (uj.limits) {
      const urdf::JointLimits& ul = *uj.limits;
      for (const auto& [name, value] :
           {std::pair<const char*, double>{"lower", ul.lower}, {"upper", ul.upper},
            {"velocity", ul.velocity}, {"effort", ul.effort}}) {
        if (!std::isfinite(value)) fail(where + name + ">: expected a finite number, got " + formatNumber(value));
      }
      if (type != JointType::kContinuous) {
        if (ul.lower > ul.upper) {
          fail(where + "lower upper>: lower " + formatNumber(ul.lower) + " is above upper " +
               formatNumber(ul.upper));
        }
        limits.lower = ul.lower;
        limits.upper = ul.upper;
      }
      if (ul.velocity <= 0.0) {
        fail(where + "velocity>: expected a velocity limit > 0, got " + formatNumber(ul.velocity));
      }
      limits.velocity = ul.velocity;
      if (ul.effort > 0.0) limits.effort = ul.effort;
    } else if (type != JointType::kContinuous) {
      fail("joint '" + uj.name + "': expected a <limit> element, got none");
    }
    return limits;
  }

  void buildLinks(RobotModel& model, const urdf::ModelInterface& urdf,
                  const urdf::LinkConstSharedPtr& base, const urdf::LinkConstSharedPtr& tip) {
    std::map<std::string, int> chain_index;
    for (int i = 0; i < model.numJoints(); ++i) chain_index[model.joints_[i].name] = i;

    std::set<std::string> modelled;
    // Depth first, children in file order (iterative: the depth is the file's to choose).
    struct Item {
      urdf::LinkConstSharedPtr link;
      int body;
      Eigen::Isometry3d X_body_link;
    };
    std::vector<Item> stack{{base, -1, Eigen::Isometry3d::Identity()}};
    while (!stack.empty()) {
      const Item item = std::move(stack.back());
      stack.pop_back();
      Link link;
      link.name = item.link->name;
      link.body = item.body;
      link.X_body_link = item.X_body_link;
      readElements(*item.link, link);
      model.links_.push_back(std::move(link));
      modelled.insert(item.link->name);
      for (std::size_t i = item.link->child_joints.size(); i-- > 0;) {
        const urdf::Joint& joint = *item.link->child_joints[i];
        const urdf::LinkConstSharedPtr& child = item.link->child_links[i];
        if (joint.type == urdf::Joint::FIXED) {
          stack.push_back({child, item.body, item.X_body_link * toIsometry(joint.parent_to_joint_origin_transform)});
        } else if (auto it = chain_index.find(joint.name); it != chain_index.end()) {
          stack.push_back({child, it->second, Eigen::Isometry3d::Identity()});
        }
      }
    }

    std::vector<urdf::LinkSharedPtr> all;
    urdf.getLinks(all);
    for (const auto& link : all) {
      if (modelled.count(link->name)) continue;
      model.unmodelled_links_.push_back(link->name);
      if (!link->collision_array.empty() || link->collision) model.unmodelled_collision_links_.push_back(link->name);
    }
    model.base_link_ = model.linkIndex(base->name);
    model.tip_link_ = model.linkIndex(tip->name);
  }

  void readElements(const urdf::Link& ulink, Link& link) const {
    for (std::size_t k = 0; k < ulink.collision_array.size(); ++k) {
      const urdf::Collision& uc = *ulink.collision_array[k];
      link.collisions.push_back(readGeometry(ulink, "<collision>", k, uc.name, uc.origin, uc.geometry.get(), true));
    }
    for (std::size_t k = 0; k < ulink.visual_array.size(); ++k) {
      const urdf::Visual& uv = *ulink.visual_array[k];
      VisualElement visual;
      visual.geometry = readGeometry(ulink, "<visual>", k, uv.name, uv.origin, uv.geometry.get(), false);
      if (uv.material) {
        const urdf::Color& c = uv.material->color;
        const Eigen::Vector4d rgba(c.r, c.g, c.b, c.a);
        if (rgba.allFinite() && rgba.minCoeff() >= 0.0 && rgba.maxCoeff() <= 1.0 && rgba.any()) {
          visual.rgba = rgba;
          visual.has_color = true;
        }
      }
      link.visuals.push_back(std::move(visual));
    }
  }

  // The geometry of one <collision> or <visual> element (`kind`, the k-th of its link). A visual's
  // mesh that does not resolve is kept with an empty path (the controller never uses it).
  CollisionElement readGeometry(const urdf::Link& ulink, const char* kind, std::size_t k, const std::string& name,
                                const urdf::Pose& origin, const urdf::Geometry* geometry, bool collision) const {
    const std::string where = "link '" + ulink.name + "': " + kind + " #" + std::to_string(k + 1) +
                              (name.empty() ? "" : " ('" + name + "')");
    if (!geometry) fail(where + ": expected a <geometry>, got none");
    CollisionElement element;
    element.name = name;
    element.X_link_geometry = toIsometry(origin);
    // Sizes may be 0 (a degenerate element: a point or a disc; real files have them).
    auto size = [&](const char* what, double value) {
      if (!(std::isfinite(value) && value >= 0.0)) {
        fail(where + ": " + what + ": expected a finite value >= 0, got " + formatNumber(value));
      }
      return value;
    };
    auto positive = [&](const char* what, double value) {
      if (!(std::isfinite(value) && value > 0.0)) {
        fail(where + ": " + what + ": " + expectedPositive(value));
      }
      return value;
    };
    switch (geometry->type) {
      case urdf::Geometry::SPHERE: {
        const auto& s = static_cast<const urdf::Sphere&>(*geometry);
        element.type = GeometryType::kSphere;
        element.size = {size("<sphere radius>", s.radius), 0.0, 0.0};
        break;
      }
      case urdf::Geometry::BOX: {
        const auto& b = static_cast<const urdf::Box&>(*geometry);
        element.type = GeometryType::kBox;
        element.size = {size("<box size> x", b.dim.x), size("<box size> y", b.dim.y),
                        size("<box size> z", b.dim.z)};
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& c = static_cast<const urdf::Cylinder&>(*geometry);
        element.type = GeometryType::kCylinder;
        element.size = {size("<cylinder radius>", c.radius),
                        size("<cylinder length>", c.length), 0.0};
        break;
      }
      case urdf::Geometry::MESH: {
        const auto& m = static_cast<const urdf::Mesh&>(*geometry);
        element.type = GeometryType::kMesh;
        element.mesh_uri = m.filename;
        element.mesh_scale = {positive("<mesh scale> x", m.scale.x),
                              positive("<mesh scale> y", m.scale.y),
                              positive("<mesh scale> z", m.scale.z)};
        element.mesh_path = resolveMesh(m.filename, where, collision && options_.require_mesh_files);
        break;
      }
      default:
        fail(where + ": unsupported geometry type");
    }
    return element;
  }

  // Resolves a mesh filename: a relative path (against the URDF's folder), an absolute path,
  // file://PATH, or package://NAME/REST (searched in the package roots and the URDF's ancestors).
  std::string resolveMesh(const std::string& uri, const std::string& where, bool required) const {
    std::vector<fs::path> candidates;
    const std::string package_scheme = "package://";
    const std::string file_scheme = "file://";
    if (uri.empty()) fail(where + ": <mesh filename>: expected a file name, got an empty one");
    if (uri.rfind(package_scheme, 0) == 0) {
      const std::string rest = uri.substr(package_scheme.size());
      const std::size_t slash = rest.find('/');
      if (slash == std::string::npos || slash == 0) {
        fail(where + ": <mesh filename> '" + uri + "': expected package://NAME/PATH");
      }
      const std::string package = rest.substr(0, slash);
      const std::string inside = rest.substr(slash + 1);
      std::vector<std::string> roots = options_.package_paths;
      for (const char* variable : {"ROS_PACKAGE_PATH", "IRK_PACKAGE_PATH"}) {
        for (const std::string& root : splitPathList(std::getenv(variable))) roots.push_back(root);
      }
      for (const std::string& root : roots) {
        if (fs::path(root).filename() == package) candidates.push_back(fs::path(root) / inside);
        candidates.push_back(fs::path(root) / package / inside);
      }
      for (fs::path dir = fs::absolute(mesh_base_dir_); !dir.empty(); dir = dir.parent_path()) {
        if (dir.filename() == package) candidates.push_back(dir / inside);
        candidates.push_back(dir / package / inside);
        if (dir == dir.root_path()) break;
      }
    } else if (uri.rfind(file_scheme, 0) == 0) {
      const fs::path path = uri.substr(file_scheme.size());
      candidates.push_back(path.is_absolute() ? path : mesh_base_dir_ / path);
    } else if (uri.find("://") != std::string::npos) {
      fail(where + ": <mesh filename> '" + uri +
           "': unsupported URI scheme (expected a path, file:// or package://)");
    } else {
      const fs::path path = uri;
      candidates.push_back(path.is_absolute() ? path : mesh_base_dir_ / path);
    }
    for (const fs::path& candidate : candidates) {
      if (isRegularFile(candidate)) return fs::absolute(candidate).lexically_normal().string();
    }
    if (!required) return {};
    std::string tried;
    for (const fs::path& candidate : candidates) {
      tried += (tried.empty() ? "" : ", ") + candidate.lexically_normal().string();
    }
    fail(where + ": <mesh filename> '" + uri + "' does not resolve to a file (tried: " + tried + ")");
  }

  // Drake's URDF extension /robot/joint/limit/@drake:acceleration (urdfdom skips it): the joint's
  // acceleration limit, unless ModelOptions gives one (applied after).
  void applyDrakeAccelerations(RobotModel& model, const std::string& xml) const {
    if (xml.find("drake:acceleration") == std::string::npos) return;
    tinyxml2::XMLDocument doc;
    if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS || !doc.RootElement()) return;  // urdfdom read it
    for (const tinyxml2::XMLElement* joint = doc.RootElement()->FirstChildElement("joint"); joint;
         joint = joint->NextSiblingElement("joint")) {
      const tinyxml2::XMLElement* limit = joint->FirstChildElement("limit");
      const char* text = limit ? limit->Attribute("drake:acceleration") : nullptr;
      if (!text) continue;
      const std::string name = joint->Attribute("name") ? joint->Attribute("name") : "";
      const std::string where = "line " + std::to_string(limit->GetLineNum()) + ": joint '" + name +
                                "' <limit drake:acceleration=\"" + text + "\">";
      char* end = nullptr;
      const double value = std::strtod(text, &end);
      if (end == text || *end != '\0' || !(std::isfinite(value) && value > 0.0)) {
        fail(where + ": " + (end == text || *end != '\0' ? std::string("expected a number") : expectedPositive(value)));
      }
      const int index = model.jointIndex(name);
      if (index >= 0) model.joints_[index].limits.acceleration = value;
    }
  }

  void applyLimitOptions(RobotModel& model, const urdf::ModelInterface& urdf) const {
    detail::applyLimitOptions(
        model.joints_, options_, [&](const std::string& name) { return urdf.getJoint(name) != nullptr; }, source_);
  }

  const ModelOptions& options_;
  std::string source_;
  fs::path mesh_base_dir_;
};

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
