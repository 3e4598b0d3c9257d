#include "irk/scenario/joint_limits_file.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <optional>

#include "irk/errors.hpp"
#include "yaml_reader.hpp"

namespace irk {
namespace {

std::string at(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  return mark.line >= 0 ? " (line " + std::to_string(mark.line + 1) + ")" : "";
}

[[noreturn]] void throwAt(const std::string& path, const std::string& key, const YAML::Node& node,
                          const std::string& what) {
  throw InputError(path + ": " + key + at(node) + ": " + what);
}

}  // namespace

static void readJointLimitsFileUnguarded(const std::string& path, ModelOptions& options);

void readJointLimitsFile(const std::string& path, ModelOptions& options) {
  guardYaml(path, [&] { readJointLimitsFileUnguarded(path, options); });
}

static void readJointLimitsFileUnguarded(const std::string& path, ModelOptions& options) {
  const YAML::Node root = loadYamlFile(path);
  auto fail = [&](const std::string& key, const YAML::Node& node, const std::string& what) {
    throwAt(path, key, node, what);
  };
  if (!root.IsMap()) fail("(top level)", root, "expected a map with the key 'joint_limits'");
  checkMapKeys(root, path, "");
  for (const auto& entry : root) {
    const std::string key = entry.first.as<std::string>();
    if (key != "joint_limits") fail(key, entry.first, "unknown key (expected 'joint_limits')");
  }
  const YAML::Node limits = root["joint_limits"];
  if (!limits || !limits.IsMap()) fail("joint_limits", root, "expected a map of joint names");
  checkMapKeys(limits, path, "joint_limits");  // a joint given twice is an error, not the first winning

  for (const auto& joint_entry : limits) {
    const std::string joint = joint_entry.first.as<std::string>();
    const std::string prefix = "joint_limits." + joint;
    const YAML::Node& fields = joint_entry.second;
    if (!fields.IsMap()) fail(prefix, fields, "expected a map of limit keys");
    checkMapKeys(fields, path, prefix);
    std::optional<bool> has_velocity, has_acceleration, has_jerk;
    YAML::Node max_velocity, max_acceleration, max_jerk;  // null when absent
    for (const auto& field : fields) {
      const std::string key = field.first.as<std::string>();
      const std::string full = prefix + "." + key;
      auto boolean = [&]() {
        try {
          return field.second.as<bool>();
        } catch (const YAML::Exception&) {
          throwAt(path, full, field.second,
                  "expected true or false, got '" + field.second.Scalar() + "'");
        }
      };
      if (key == "has_velocity_limits") {
        has_velocity = boolean();
      } else if (key == "has_acceleration_limits") {
        has_acceleration = boolean();
      } else if (key == "max_velocity") {
        max_velocity = field.second;
      } else if (key == "max_acceleration") {
        max_acceleration = field.second;
      } else if (key == "has_jerk_limits") {
        has_jerk = boolean();
      } else if (key == "max_jerk") {
        max_jerk = field.second;
      } else {
        fail(full, field.first,
             "unknown key (expected has_velocity_limits, max_velocity, has_acceleration_limits, "
             "max_acceleration, has_jerk_limits, max_jerk)");
      }
    }
    auto positive = [&](const YAML::Node& node, const std::string& key) {
      double value = 0.0;
      try {
        value = node.as<double>();
      } catch (const YAML::Exception&) {
        fail(key, node, "expected a number, got '" + node.Scalar() + "'");
      }
      if (!(std::isfinite(value) && value > 0.0)) {
        fail(key, node, expectedPositive(value));
      }
      return value;
    };
    auto read = [&](const std::optional<bool>& has, const YAML::Node& value, const char* name,
                    std::map<std::string, double>& out) {
      const std::string key = prefix + "." + name;
      if (has.has_value() && !*has) return;  // explicitly without this limit
      if (value.IsDefined() && !value.IsNull()) {
        out[joint] = positive(value, key);
      } else if (has.value_or(false)) {
        fail(key, fields, std::string("missing, but its has_..._limits flag is true"));
      }
    };
    read(has_velocity, max_velocity, "max_velocity", options.velocity_limits);
    read(has_acceleration, max_acceleration, "max_acceleration", options.acceleration_limits);
    read(has_jerk, max_jerk, "max_jerk", options.jerk_limits);
  }
}

}  // namespace irk
