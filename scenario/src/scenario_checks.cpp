#include "irk/scenario/checks.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "irk/baselines.hpp"
#include "irk/errors.hpp"
#include "irk/geometry/shapes.hpp"
#include "irk/kinematics.hpp"

namespace irk {

std::string rangeProblem(double value, double lo, double hi) {
  if (!std::isfinite(value)) return "expected a finite number, got " + formatNumber(value);
  if (!(value >= lo && value <= hi)) {
    return "expected a value in [" + formatNumber(lo) + ", " + formatNumber(hi) + "], got " + formatNumber(value);
  }
  return {};
}

namespace {

// "item K (joint 'NAME')": joint i of q, as configurationProblem names it.
std::string jointItem(const RobotModel& model, int i) {
  return "item " + std::to_string(i + 1) + " (joint '" + model.joints()[static_cast<std::size_t>(i)].name + "')";
}

}  // namespace

std::string initialQProblem(const RobotModel& model, const Eigen::VectorXd& q) {
  if (std::string problem = model.configurationProblem(q); !problem.empty()) return problem;
  for (int i = 0; i < model.numJoints(); ++i) {
    const JointLimits& l = model.joints()[static_cast<std::size_t>(i)].limits;
    if (!model.joints()[static_cast<std::size_t>(i)].hasPositionLimits()) {
      if (std::abs(q[i]) > kMaxUnlimitedStart) {
        return jointItem(model, i) + ": expected a value in [" + formatNumber(-kMaxUnlimitedStart) + ", " +
               formatNumber(kMaxUnlimitedStart) + "] (the joint has no limits), got " + formatNumber(q[i]);
      }
      continue;
    }
    const double width = l.upper - l.lower;
    if (q[i] < l.lower - width || q[i] > l.upper + width) {
      return jointItem(model, i) + ": expected a value inside the limits [" + formatNumber(l.lower) + ", " +
             formatNumber(l.upper) + "] or outside them by at most their width (" + formatNumber(width) + "), got " +
             formatNumber(q[i]) + " (degrees? a joint's position is in rad or m)";
    }
  }
  return {};
}

std::string initialQOutsideNote(const RobotModel& model, const Eigen::VectorXd& q) {
  std::string first;
  int outside = 0;
  for (int i = 0; i < model.numJoints(); ++i) {
    const Joint& j = model.joints()[static_cast<std::size_t>(i)];
    if (q[i] >= j.limits.lower && q[i] <= j.limits.upper) continue;
    if (outside++ == 0) {
      first = "joint '" + j.name + "' starts at " + formatNumber(q[i]) + ", outside its limits [" +
              formatNumber(j.limits.lower) + ", " + formatNumber(j.limits.upper) + "]";
    }
  }
  if (outside == 0) return {};
  return first + (outside > 1 ? " (and " + std::to_string(outside - 1) + " more joints)" : std::string()) +
         ": the joint bounds bring it back first (step status limits_recovering)";
}

std::string methodsProblem(const std::vector<std::string>& methods) {
  if (methods.empty()) return "expected at least one method, got an empty list";
  const std::vector<std::string>& known = methodNames();
  for (std::size_t i = 0; i < methods.size(); ++i) {
    if (std::find(known.begin(), known.end(), methods[i]) == known.end()) {
      std::string list;
      for (const std::string& name : known) list += (list.empty() ? "" : ", ") + name;
      return "method '" + methods[i] + "': expected one of " + list;
    }
    for (std::size_t k = 0; k < i; ++k) {
      if (methods[k] == methods[i]) return "'" + methods[i] + "' is listed twice";
    }
  }
  return {};
}

std::string durationProblem(double duration) { return rangeProblem(duration, kMinDuration, kMaxDuration); }

std::string settleTimeProblem(double settle_time, double run_duration) {
  if (std::string range = rangeProblem(settle_time, 0.0, kMaxSettleTime); !range.empty()) return range;
  if (settle_time > run_duration) {
    return "is " + formatNumber(settle_time) + " s, longer than the run (" + formatNumber(run_duration) + " s)";
  }
  return {};
}

std::string obstacleSizeProblem(double size) { return rangeProblem(size, kMinObstacleSize, kMaxObstacleSize); }

std::string boxSizeProblem(const Eigen::Vector3d& size) {
  for (int k = 0; k < 3; ++k) {
    if (!std::isfinite(size[k])) {
      return "item " + std::to_string(k + 1) + ": expected a finite number, got " + formatNumber(size[k]);
    }
  }
  if ((size.array() <= 0.0).any()) return "expected three sizes > 0";
  return {};
}

std::string obstacleCountProblem(std::size_t count) {
  if (count <= kMaxObstacles) return {};
  return std::to_string(count) + " obstacles, more than the " + std::to_string(kMaxObstacles) +
         " a scenario may have";
}

std::string obstacleNameProblem(const std::vector<geometry::Obstacle>& obstacles, std::size_t k) {
  for (std::size_t j = 0; j < k; ++j) {
    if (obstacles[j].name == obstacles[k].name) {
      return "'" + obstacles[k].name + "' is the name of obstacles[" + std::to_string(j) + "] too";
    }
  }
  return {};
}

namespace {

// The first witness of the arm inside one of `obstacles` at `start` (as the run's proximity
// measures it, without self pairs), or none.
std::optional<Witness> firstPenetration(const Scenario& s, const KinematicsData& start,
                                          std::vector<geometry::Obstacle> obstacles) {
  geometry::ProximityOptions po = s.proximity;
  po.self_collision = false;
  geometry::Proximity proximity(*s.model, std::move(obstacles), po);
  std::vector<Witness> w;
  proximity.compute(start, 0.0, w);
  for (const Witness& x : w) {
    if (x.distance < 0.0) return x;
  }
  return std::nullopt;
}

}  // namespace

std::string startInsideProblem(const Scenario& s) {
  if (s.obstacles.empty()) return {};
  if (!s.model->configurationProblem(s.initial_q).empty()) return {};  // initial_q's own check says so
  KinematicsData start(*s.model);
  forwardKinematics(*s.model, start, s.initial_q);
  // One proximity for the whole scene (a tight link shape is fitted once); only when the arm is in
  // one of them, one per obstacle to name it.
  if (!firstPenetration(s, start, s.obstacles)) return {};
  for (std::size_t k = 0; k < s.obstacles.size(); ++k) {
    if (const std::optional<Witness> x = firstPenetration(s, start, {s.obstacles[k]})) {
      return "obstacles[" + std::to_string(k) + "] '" + s.obstacles[k].name + "' is inside link '" +
             s.model->links()[static_cast<std::size_t>(x->link)].name + "' at robot.initial_q (depth " +
             formatNumber(-x->distance) + " m): start the scene clear of the obstacles";
    }
  }
  return {};
}

std::string unseenObstaclesWarning(const Scenario& s) {
  if (s.obstacles.empty()) return {};
  for (const Link& link : s.model->links()) {
    if (link.body >= 0 && std::any_of(link.collisions.begin(), link.collisions.end(), geometry::hasSurface)) return {};
  }
  return "obstacles: no link of " + s.model->name() + " that moves has collision geometry (a <collision> element in " +
         s.model->source() + "): irk cannot keep the arm away from the " + std::to_string(s.obstacles.size()) +
         (s.obstacles.size() == 1 ? " obstacle" : " obstacles") + " with this model, and the run reports no clearance ('-')";
}

std::string unmodelledGeometryWarning(const Scenario& s) {
  const std::vector<std::string>& links = s.model->unmodelledCollisionLinks();
  if (s.obstacles.empty() || links.empty()) return {};
  std::string list;
  for (const std::string& name : links) list += (list.empty() ? "" : ", ") + name;
  return "obstacles: " + std::to_string(links.size()) + (links.size() == 1 ? " link" : " links") + " of " +
         s.model->source() + " with collision geometry " + (links.size() == 1 ? "is" : "are") +
         " not in the model (above the base or beyond a joint off the chain, such as a gripper's fingers): " + list +
         "; irk does not keep the obstacles from them";
}

double runDuration(const Scenario& s) {
  return s.simulation.duration > 0.0 ? s.simulation.duration : s.trajectory->duration();
}

namespace {

// Throws InputError("FIELD: PROBLEM") for a problem that is not "".
void require(const std::string& field, const std::string& problem) {
  if (!problem.empty()) throw InputError(field + ": " + problem);
}

}  // namespace

void checkScenario(const Scenario& s) {
  if (!s.model || !s.trajectory) throw InputError("Scenario: expected a model and a trajectory, got none");
  require("initial_q", initialQProblem(*s.model, s.initial_q));
  require("methods", methodsProblem(s.methods));
  if (s.simulation.duration != 0.0) require("simulation.duration", durationProblem(s.simulation.duration));
  // Not against the run's duration: a shorter --duration (Scenario.override) is a quick look, its
  // metrics "after settle" null.
  require("simulation.settle_time", rangeProblem(s.simulation.settle_time, 0.0, kMaxSettleTime));
  require("obstacles", obstacleCountProblem(s.obstacles.size()));
  for (std::size_t k = 0; k < s.obstacles.size(); ++k) {
    require("obstacles[" + std::to_string(k) + "].name", obstacleNameProblem(s.obstacles, k));
  }
  s.controller.validate(*s.model);
  for (const std::string& name : s.methods) makeController(*s.model, name, s.controller, s.baseline);
  require("obstacles", startInsideProblem(s));
}

}  // namespace irk
