#pragma once
// Scenario files (YAML): a robot, a task, obstacles, controller parameters and the methods to run.
// Unknown keys, wrong types and out-of-range values are errors naming the key path and the value;
// relative paths resolve against the scenario file. See data/scenarios/*.yaml and the README.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "irk/baselines.hpp"
#include "irk/geometry/proximity.hpp"
#include "irk/geometry/self_pairs.hpp"
#include "irk/plant/mujoco_plant.hpp"
#include "irk/scenario/perception.hpp"
#include "irk/sim.hpp"

namespace irk {

struct Scenario {
  std::string file;
  std::string name;
  std::string description;
  std::string urdf;
  /// Immutable once read, so that a copy of the scenario shares it (a run reads its own copy).
  std::shared_ptr<const RobotModel> model;
  Eigen::VectorXd initial_q;
  std::shared_ptr<const Trajectory> trajectory;
  ControllerOptions controller;
  BaselineOptions baseline;
  SimulationOptions simulation;
  std::vector<geometry::Obstacle> obstacles;
  geometry::ProximityOptions proximity;
  std::vector<std::string> methods;
  /// What the commands drive: "kinematic" (q ← q + q̇ Δt) or "mujoco" (plant_options).
  std::string plant = "kinematic";
  irk::plant::MujocoPlantOptions plant_options;
  /// True when the file gives plant.clearance_reach; otherwise the run measures MuJoCo's clearance
  /// out to max(plant_options.clearance_reach, 2 d_S), so that a pair near d_S is never "none near".
  bool plant_clearance_reach_given = false;
  /// What the controller knows of the world: the obstacles exactly, or a depth camera's frames.
  Perception perception;
  /// Every file the scenario made irk read (itself, the URDF and its meshes, limits, obstacle
  /// files, a parameter file): no output may be, hold or replace one of them.
  std::vector<std::string> inputs;
  /// What the reader noticed but allowed (a start off the trajectory's first pose): one line each.
  std::vector<std::string> warnings;
  /// With self_collision and no robot.srdf: the pairs skipped, with their reasons
  /// (generateDisabledPairs), and the lines that say how many and why (printed on stderr at load).
  std::vector<geometry::DisabledPair> disabled_pairs;
  std::vector<std::string> notes;
};

/// The range of controller.duration and --duration (s).
inline constexpr double kMinDuration = 1e-3, kMaxDuration = 3600.0;

/// The most obstacles a scenario may list.
inline constexpr std::size_t kMaxObstacles = 1000;

/// Reads and validates a scenario. @throws InputError naming the file, key path, line and value.
Scenario readScenario(const std::string& path);

/// The command line's overrides: methods "a,b" (each checked, none twice) when not empty, the
/// simulated duration when given (finite, in the scenario's range), the parameters of a parameter
/// file (`irk tune`'s output) when one is named.
/// @throws InputError for an unknown or repeated method, a bad duration or a bad parameter file.
void overrideScenario(Scenario& scenario, const std::string& methods, const std::optional<double>& duration,
                      const std::string& params_file = "");

}  // namespace irk
