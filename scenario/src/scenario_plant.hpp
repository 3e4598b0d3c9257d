#pragma once
// The plant of a scenario: its `plant:` key read (a kind, or a section of the MuJoCo plant's
// options), the plant a method's run drives, and what the physics said as JSON.

#include <memory>
#include <nlohmann/json.hpp>

#include "irk/plant/mujoco_plant.hpp"
#include "irk/scenario/scenario.hpp"
#include "yaml_reader.hpp"

namespace irk::detail {

/// Reads `plant: kinematic | mujoco`, or `plant:` as a section (kind: mujoco, its default, and the
/// MuJoCo plant's options). Every key is read or refused with its line.
void readPlant(const YamlMap& top, Scenario& s);

/// A fresh plant for one method's run: null for the kinematic one (simulate's default).
std::shared_ptr<plant::MujocoPlant> makePlant(const Scenario& s);

/// summary.json's `physics` object of a method.
nlohmann::json physicsJson(const plant::PhysicsMetrics& m);

}  // namespace irk::detail
