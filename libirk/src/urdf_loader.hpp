#pragma once
// The URDF loader (urdf_loader.cpp): urdfdom's parse tree into a RobotModel. Its parts: the
// parse and the tree's checks (urdf_loader.cpp), the base, the tip and the chain (urdf_chain.cpp),
// the links' geometry and meshes (urdf_geometry.cpp), the limits (urdf_limits.cpp). Internal: urdfdom
// types stay in these files.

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
namespace urdf_detail {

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

inline std::string trimmed(std::string text) {
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.pop_back();
  return text;
}

inline Eigen::Isometry3d toIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() =
      Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
          .normalized()
          .toRotationMatrix();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return X;
}

inline std::vector<std::string> splitPathList(const char* list) {
  std::vector<std::string> out;
  if (list == nullptr) return out;
  std::stringstream stream(list);
  std::string item;
  while (std::getline(stream, item, ':')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

inline bool isRegularFile(const fs::path& path) {
  std::error_code ec;
  return fs::is_regular_file(path, ec);
}

// The line of the first element nested deeper than `limit`, or 0. A scan of tags, comments,
// processing instructions, declarations and CDATA (quoted attribute values may hold '>').
inline int lineNestedDeeperThan(const std::string& xml, int limit) {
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

}  // namespace urdf_detail

/// Turns a urdfdom tree into a RobotModel. Every error names the source, the element and the value.
class UrdfLoader {
 public:
  UrdfLoader(const ModelOptions& options, std::string source, fs::path mesh_base_dir)
      : options_(options), source_(std::move(source)), mesh_base_dir_(std::move(mesh_base_dir)) {}

  RobotModel load(const std::string& xml);

 private:
  [[noreturn]] void fail(const std::string& what) const { throw InputError(source_ + ": " + what); }

  urdf::ModelInterfaceSharedPtr parse(const std::string& xml);
  // " (line N, link 'NAME')" for the first "Link [NAME]" that urdfdom's messages name, else "".
  static std::string linkLineOf(const std::string& xml, const std::string& messages);
  std::string linkList(const urdf::ModelInterface& urdf) const;
  urdf::LinkConstSharedPtr findBase(const urdf::ModelInterface& urdf) const;

  static bool isActuated(const urdf::Joint& joint) { return joint.type != urdf::Joint::FIXED; }

  // The leaves below `base` on a fixed joint that are not among `tips`: the tool frames a vendor
  // fixes to the arm's last link (a Jaco's end_effector, an xArm's link_tcp), named so that the
  // ambiguous-tip error offers them.
  static std::string fixedLeaves(const urdf::LinkConstSharedPtr& base, const std::set<std::string>& tips);
  urdf::LinkConstSharedPtr findTip(const urdf::ModelInterface& urdf,
                                   const urdf::LinkConstSharedPtr& base) const;
  // Joints from base to tip, in order.
  static std::vector<urdf::JointConstSharedPtr> pathJoints(const urdf::LinkConstSharedPtr& base,
                                                           const urdf::LinkConstSharedPtr& tip);
  void buildChain(RobotModel& model, const urdf::LinkConstSharedPtr& base,
                  const urdf::LinkConstSharedPtr& tip);
  JointLimits readLimits(const urdf::Joint& uj, JointType type) const;
  void buildLinks(RobotModel& model, const urdf::ModelInterface& urdf,
                  const urdf::LinkConstSharedPtr& base, const urdf::LinkConstSharedPtr& tip);
  void readElements(const urdf::Link& ulink, Link& link) const;
  // The geometry of one <collision> or <visual> element (`kind`, the k-th of its link). A visual's
  // mesh that does not resolve is kept with an empty path (the controller never uses it).
  CollisionElement readGeometry(const urdf::Link& ulink, const char* kind, std::size_t k, const std::string& name,
                                const urdf::Pose& origin, const urdf::Geometry* geometry, bool collision) const;
  // Resolves a mesh filename: a relative path (against the URDF's folder), an absolute path,
  // file://PATH, or package://NAME/REST (searched in the package roots and the URDF's ancestors).
  std::string resolveMesh(const std::string& uri, const std::string& where, bool required) const;
  // Drake's URDF extension /robot/joint/limit/@drake:acceleration (urdfdom skips it): the joint's
  // acceleration limit, unless ModelOptions gives one (applied after).
  void applyDrakeAccelerations(RobotModel& model, const std::string& xml) const;
  void applyLimitOptions(RobotModel& model, const urdf::ModelInterface& urdf) const;

  const ModelOptions& options_;
  std::string source_;
  fs::path mesh_base_dir_;
};

}  // namespace irk
