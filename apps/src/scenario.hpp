#pragma once
// Scenario files (YAML): a robot, a task, obstacles, controller parameters and the methods to run.
// Unknown keys, wrong types and out-of-range values are errors naming the key path and the value;
// relative paths resolve against the scenario file. See data/scenarios/*.yaml and the README.

#include <memory>
#include <string>
#include <vector>

#include "irk/baselines.hpp"
#include "irk/geometry/proximity.hpp"
#include "irk/sim.hpp"

namespace irk::apps {

struct Scenario {
  std::string file;
  std::string name;
  std::string description;
  std::string urdf;
  std::unique_ptr<RobotModel> model;
  Eigen::VectorXd initial_q;
  std::unique_ptr<Trajectory> trajectory;
  ControllerOptions controller;
  BaselineOptions baseline;
  SimulationOptions simulation;
  std::vector<geometry::Obstacle> obstacles;
  geometry::ProximityOptions proximity;
  std::vector<std::string> methods;
};

/// Reads and validates a scenario. @throws InputError naming the file, key path, line and value.
Scenario readScenario(const std::string& path);

/// The command line's overrides: methods "a,b" (each checked) when not empty, the simulated
/// duration when > 0, the parameters of a parameter file (`irk tune`'s output) when one is named.
/// @throws InputError for an unknown method or a bad parameter file.
void overrideScenario(Scenario& scenario, const std::string& methods, double duration,
                      const std::string& params_file = "");

}  // namespace irk::apps
