#include "limit_options.hpp"

#include <cmath>
#include <map>

#include "irk/errors.hpp"

namespace irk::detail {

namespace {

struct Applier {
  std::vector<Joint>& joints;
  const std::function<bool(const std::string&)>& in_urdf;
  const std::string& source;

  const std::map<std::string, std::string>& origins;

  [[noreturn]] void fail(const std::string& what) const { throw InputError(source + ": " + what); }
  // The error of the `kind` override of `joint`, named where it was written (a joint_limits.yaml's
  // key and line) when the options say so, else by the URDF.
  [[noreturn]] void failAt(const std::string& kind, const std::string& joint, const std::string& what) const {
    const auto origin = origins.find(kind + " " + joint);
    if (origin == origins.end()) fail(what);
    throw InputError(origin->second + ": " + what + " (the URDF: " + source + ")");
  }

  // Each value of `values` to its chain joint by `setter`, once the URDF has the name and `check`
  // ("" or what is wrong) passes it.
  template <class Check, class Setter>
  void apply(const std::map<std::string, double>& values, const std::string& kind, const std::string& what,
             Check check, Setter setter) const {
    for (const auto& [name, value] : values) {
      if (!in_urdf(name)) {
        std::string chain;
        for (const Joint& j : joints) chain += (chain.empty() ? "" : ", ") + j.name;
        failAt(kind, name, what + " for joint '" + name + "': no such joint in the URDF (chain joints: " + chain + ")");
      }
      if (const std::string problem = check(value); !problem.empty())
        failAt(kind, name, what + " for joint '" + name + "': " + problem);
      for (Joint& joint : joints) {
        if (joint.name == name) setter(joint, value);
      }
    }
  }
};

std::string positiveProblem(double value) {
  return std::isfinite(value) && value > 0.0 ? std::string() : expectedPositive(value);
}

std::string finiteProblem(double value) {
  return std::isfinite(value) ? std::string() : "expected a finite number, got " + formatNumber(value);
}

}  // namespace

void applyLimitOptions(std::vector<Joint>& joints, const ModelOptions& options,
                       const std::function<bool(const std::string&)>& in_urdf, const std::string& source) {
  const Applier a{joints, in_urdf, source, options.limit_origins};
  a.apply(options.acceleration_limits, "acceleration", "acceleration limit", positiveProblem,
          [](Joint& joint, double value) { joint.limits.acceleration = value; });
  a.apply(options.jerk_limits, "jerk", "jerk limit", positiveProblem,
          [](Joint& joint, double value) { joint.limits.jerk = value; });
  a.apply(options.velocity_limits, "velocity", "velocity limit", positiveProblem, [&](Joint& joint, double value) {
    if (value > joint.limits.velocity) {
      a.failAt("velocity", joint.name, "velocity limit for joint '" + joint.name + "': " + formatNumber(value) + " is above the URDF's " +
             formatNumber(joint.limits.velocity) + " (an override may only tighten it)");
    }
    joint.limits.velocity = value;
  });
  const std::vector<Joint> urdf = joints;  // each position limit is checked against the URDF's range
  for (const bool upper : {false, true}) {
    const std::string what = upper ? "upper position limit" : "lower position limit";
    const std::string kind = upper ? "upper_position" : "lower_position";
    a.apply(upper ? options.upper_position_limits : options.lower_position_limits, kind, what, finiteProblem,
            [&](Joint& joint, double value) {
              const JointLimits& range = urdf[static_cast<std::size_t>(&joint - joints.data())].limits;
              if (!joint.hasPositionLimits()) {
                a.failAt(kind, joint.name, what + " for joint '" + joint.name +
                       "': the joint is continuous: it has no position limits to tighten");
              }
              if (value < range.lower || value > range.upper) {
                a.failAt(kind, joint.name, what + " for joint '" + joint.name + "': " + formatNumber(value) + " is outside the URDF's [" +
                       formatNumber(range.lower) + ", " + formatNumber(range.upper) +
                       "] (an override may only tighten it)");
              }
              (upper ? joint.limits.upper : joint.limits.lower) = value;
            });
  }
  for (const Joint& joint : joints) {
    if (joint.limits.lower > joint.limits.upper) {
      a.fail("position limits for joint '" + joint.name + "': lower " + formatNumber(joint.limits.lower) +
             " is above upper " + formatNumber(joint.limits.upper));
    }
  }
}

}  // namespace irk::detail
