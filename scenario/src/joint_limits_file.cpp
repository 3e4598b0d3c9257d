#include "irk/scenario/joint_limits_file.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>

#include "irk/errors.hpp"
#include "yaml_reader.hpp"

namespace irk {
namespace {

std::string at(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  return mark.line >= 0 ? " (line " + std::to_string(mark.line + 1) + ")" : "";
}

// One kind of limit of a joint_limits.yaml joint entry, as MoveIt and ros2_control's joint_limits
// name it: its flag has_KIND_limits and its value keys.
struct LimitKind {
  const char* flag;
  std::vector<const char*> values;
};

const LimitKind kKinds[] = {
    {"has_position_limits", {"min_position", "max_position"}},
    {"has_velocity_limits", {"max_velocity"}},
    {"has_acceleration_limits", {"max_acceleration"}},
    {"has_deceleration_limits", {"max_deceleration"}},
    {"has_jerk_limits", {"max_jerk"}},
    {"has_effort_limits", {"max_effort"}},
};

// The per-joint keys irk reads and does not use, with why.
const std::map<std::string, const char*> kUnused = {
    {"max_deceleration", "irk keeps one acceleration limit for speeding up and slowing down"},
    {"max_effort", "irk commands velocities and has no effort limit"},
    {"angle_wraparound", "a continuous joint has no position limit in irk; a limited one does not wrap"},
};

const char* const kScalingFactors[] = {"default_velocity_scaling_factor", "default_acceleration_scaling_factor"};

class Reader {
 public:
  Reader(const std::string& path, ModelOptions& options) : path_(path), options_(options) {}

  std::vector<std::string> read() {
    const YAML::Node root = loadYamlFile(path_);
    if (!root.IsMap()) fail("(top level)", root, "expected a map with the key 'joint_limits'");
    checkMapKeys(root, path_, "");
    for (const auto& entry : root) {
      const std::string key = entry.first.as<std::string>();
      if (key == "joint_limits") continue;
      if (std::find(std::begin(kScalingFactors), std::end(kScalingFactors), key) == std::end(kScalingFactors)) {
        fail(key, entry.first,
             "unknown key (expected joint_limits, default_velocity_scaling_factor, "
             "default_acceleration_scaling_factor)");
      }
      scalingFactor(key, entry.second);
    }
    const YAML::Node limits = root["joint_limits"];
    if (!limits || !limits.IsMap()) fail("joint_limits", root, "expected a map of joint names");
    checkMapKeys(limits, path_, "joint_limits");  // a joint given twice is an error, not the first winning
    for (const auto& joint_entry : limits) joint(joint_entry.first.as<std::string>(), joint_entry.second);
    for (const auto& [key, joints] : unused_) {
      notes_.push_back(path_ + ": " + key + " (" + joints + ") is read and not used: " + kUnused.at(key));
    }
    return notes_;
  }

 private:
  [[noreturn]] void fail(const std::string& key, const YAML::Node& node, const std::string& what) const {
    throw InputError(path_ + ": " + key + at(node) + ": " + what);
  }

  double number(const std::string& key, const YAML::Node& node) const {
    try {
      return node.as<double>();
    } catch (const YAML::Exception&) {
      fail(key, node, "expected a number, got '" + node.Scalar() + "'");
    }
  }

  bool boolean(const std::string& key, const YAML::Node& node) const {
    try {
      return node.as<bool>();
    } catch (const YAML::Exception&) {
      fail(key, node, "expected true or false, got '" + node.Scalar() + "'");
    }
  }

  // MoveIt scales its planning requests by these by default; irk's limits stay as they are.
  void scalingFactor(const std::string& key, const YAML::Node& node) {
    const double value = number(key, node);
    if (!(value > 0.0 && value <= 1.0)) fail(key, node, "expected a value in (0, 1], got " + formatNumber(value));
    notes_.push_back(path_ + ": " + key + at(node) + ": " + formatNumber(value) +
                     " is not applied: MoveIt scales its planning requests by it; irk keeps the limits as they are "
                     "(controller.velocity_factor and acceleration_factor scale them)");
  }

  void joint(const std::string& name, const YAML::Node& fields) {
    const std::string prefix = "joint_limits." + name;
    if (!fields.IsMap()) fail(prefix, fields, "expected a map of limit keys");
    checkMapKeys(fields, path_, prefix);
    for (const auto& field : fields) {
      const std::string key = field.first.as<std::string>();
      if (!known(key)) {
        fail(
            prefix + "." + key, field.first,
            "unknown key (expected has_position_limits, min_position, max_position, has_velocity_limits, max_velocity, "
            "has_acceleration_limits, max_acceleration, has_deceleration_limits, max_deceleration, has_jerk_limits, "
            "max_jerk, has_effort_limits, max_effort, angle_wraparound)");
      }
    }
    if (const YAML::Node wrap = fields["angle_wraparound"]) {
      boolean(prefix + ".angle_wraparound", wrap);
      markUnused("angle_wraparound", name);
    }
    for (const LimitKind& kind : kKinds) limitKind(name, prefix, fields, kind);
  }

  static bool known(const std::string& key) {
    if (key == "angle_wraparound") return true;
    for (const LimitKind& kind : kKinds) {
      if (key == kind.flag) return true;
      for (const char* value : kind.values) {
        if (key == value) return true;
      }
    }
    return false;
  }

  // A kind's flag and values: false means the file gives no such limit (its values are not read:
  // the Setup Assistant writes `has_acceleration_limits: false` with `max_acceleration: 0`); true
  // needs every value; without the flag each value given applies.
  void limitKind(const std::string& name, const std::string& prefix, const YAML::Node& fields, const LimitKind& kind) {
    std::optional<bool> has;
    if (const YAML::Node flag = fields[kind.flag]) has = boolean(prefix + "." + kind.flag, flag);
    if (has == false) {
      if (std::string(kind.flag) == "has_velocity_limits") {
        notes_.push_back(path_ + ": " + prefix + ".has_velocity_limits" + at(fields[kind.flag]) +
                         ": false: irk keeps the URDF's velocity limit of " + name +
                         " (MoveIt would plan it with none; irk does not drop a limit the URDF gives)");
      }
      return;
    }
    for (const char* value_key : kind.values) {
      const std::string key = prefix + "." + value_key;
      const YAML::Node node = fields[value_key];
      if (!node || node.IsNull()) {
        if (has == true) fail(key, fields, std::string("missing, but its ") + kind.flag + " flag is true");
        continue;
      }
      value(name, value_key, key, node);
    }
  }

  static std::string valueProblem(const std::string& value_key, double v) {
    if (value_key == "min_position" || value_key == "max_position") {
      return std::isfinite(v) ? std::string() : "expected a finite number, got " + formatNumber(v);
    }
    if (value_key == "max_deceleration") {  // Pilz writes it negative, ros2_control positive
      return std::isfinite(v) && v != 0.0 ? std::string()
                                          : "expected a finite value other than 0, got " + formatNumber(v);
    }
    return std::isfinite(v) && v > 0.0 ? std::string() : expectedPositive(v);
  }

  void value(const std::string& name, const std::string& value_key, const std::string& key, const YAML::Node& node) {
    const double v = number(key, node);
    if (const std::string problem = valueProblem(value_key, v); !problem.empty()) fail(key, node, problem);
    static const std::map<std::string, std::string> kKindOf = {{"min_position", "lower_position"},
                                                              {"max_position", "upper_position"},
                                                              {"max_velocity", "velocity"},
                                                              {"max_acceleration", "acceleration"},
                                                              {"max_jerk", "jerk"}};
    if (value_key == "min_position") options_.lower_position_limits[name] = v;
    if (value_key == "max_position") options_.upper_position_limits[name] = v;
    if (value_key == "max_velocity") options_.velocity_limits[name] = v;
    if (value_key == "max_acceleration") options_.acceleration_limits[name] = v;
    if (value_key == "max_jerk") options_.jerk_limits[name] = v;
    if (const auto kind = kKindOf.find(value_key); kind != kKindOf.end())
      options_.limit_origins[kind->second + " " + name] = path_ + ": " + key + at(node);
    if (kUnused.count(value_key) > 0) markUnused(value_key, name);
  }

  void markUnused(const std::string& key, const std::string& joint) {
    std::string& joints = unused_[key];
    joints += (joints.empty() ? "" : ", ") + joint;
  }

  const std::string& path_;
  ModelOptions& options_;
  std::vector<std::string> notes_;
  std::map<std::string, std::string> unused_;  // key → the joints that give it
};

}  // namespace

std::vector<std::string> readJointLimitsFile(const std::string& path, ModelOptions& options) {
  return guardYaml(path, [&] { return Reader(path, options).read(); });
}

}  // namespace irk
