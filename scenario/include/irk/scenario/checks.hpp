#pragma once
// The checks of a scenario's values, one per concept, run by every door that makes a Scenario: the
// scenario file (readScenario puts the file, the key path and the line before the text), the Python
// module (the argument's name before it) and C++ code (checkScenario). Each returns "" for a good
// value, else what is wrong, in the words that follow the key in the file reader's message.

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "irk/geometry/obstacles.hpp"
#include "irk/rotation.hpp"  // rpyProblem
#include "irk/scenario/scenario.hpp"

namespace irk {

/// The most simulated time a scenario may wait before its metrics count (controller.settle_time, s).
inline constexpr double kMaxSettleTime = 3600.0;

/// "expected a finite number, got nan" or "expected a value in [LO, HI], got VALUE" (as YAML
/// numbers with a range are checked); "" inside [lo, hi].
std::string rangeProblem(double value, double lo, double hi);

/// The most a joint without position limits (continuous) may start from 0 (rad): beyond, the steps
/// of a run no longer change its value in a double.
inline constexpr double kMaxUnlimitedStart = 1e4;

/// A given start configuration (robot.initial_q): a configuration of the model
/// (RobotModel::configurationProblem), each joint inside its limits or outside them by at most
/// their width (farther is a typo or degrees, not a start the bounds should bring back), a joint
/// without limits within ±kMaxUnlimitedStart.
std::string initialQProblem(const RobotModel& model, const Eigen::VectorXd& q);

/// What a start outside the limits (but within initialQProblem's bound) does, naming the first
/// such joint; "" when every joint is inside. The file reader and the Python Scenario put it in
/// Scenario::warnings.
std::string initialQOutsideNote(const RobotModel& model, const Eigen::VectorXd& q);

/// The methods to run: at least one, each a name makeController takes, none twice.
std::string methodsProblem(const std::vector<std::string>& methods);

/// A given simulated duration (s): in [kMinDuration, kMaxDuration].
std::string durationProblem(double duration);

/// The settle time (s): in [0, kMaxSettleTime] and not longer than the run (run_duration s).
std::string settleTimeProblem(double settle_time, double run_duration);

/// The range of an obstacle's radius and length (m).
inline constexpr double kMinObstacleSize = 1e-6, kMaxObstacleSize = 1e3;

/// A sphere's, cylinder's or capsule's radius or length: in [kMinObstacleSize, kMaxObstacleSize].
std::string obstacleSizeProblem(double size);

/// A box's three full sizes: finite and > 0.
std::string boxSizeProblem(const Eigen::Vector3d& size);

/// The number of obstacles: at most kMaxObstacles.
std::string obstacleCountProblem(std::size_t count);

/// Obstacle k's name: not the name of an obstacle before it.
std::string obstacleNameProblem(const std::vector<geometry::Obstacle>& obstacles, std::size_t k);

/// The first obstacle inside a link of s.model at s.initial_q ("obstacles[k] 'NAME' is inside link
/// ..."): no method can undo that, and penetration keeps every step on the softened rung.
std::string startInsideProblem(const Scenario& s);

/// A warning ("" for none) when s has obstacles and no moving link of s.model has collision geometry
/// (a URDF without <collision> elements on the chain): nothing of the arm can be kept away from them.
std::string unseenObstaclesWarning(const Scenario& s);

/// A warning ("" for none) when s has obstacles and links of the URDF with collision geometry are
/// not in s.model (above the base, or beyond a joint off the chain: a gripper's fingers), naming them.
std::string unmodelledGeometryWarning(const Scenario& s);

/// The simulated duration of a run of s: simulation.duration, or the trajectory's when that is 0.
double runDuration(const Scenario& s);

/// Every check above on a whole scenario, as code built it or changed it since, then the
/// controller's options and each method's own (makeController); the settle time only within
/// [0, kMaxSettleTime] (overrideScenario may shorten the run below it).
/// @throws InputError "FIELD: WHAT" naming the field (initial_q, methods, simulation.duration,
///         simulation.settle_time, obstacles[k].name, obstacles, controller, ...).
void checkScenario(const Scenario& s);

}  // namespace irk
