#include "scenario_plant.hpp"

#include <algorithm>
#include <cmath>

#include "irk/errors.hpp"
#include "irk/option_ranges.hpp"

namespace irk::detail {
namespace {

int cycles(const YamlMap& p, const std::string& key, int fallback) {
  const double v = p.number(key, fallback);
  if (const std::string problem = plant::latencyProblem(v); !problem.empty()) p.fail(key, problem);
  return static_cast<int>(v);
}

void readMujocoOptions(const YamlMap& p, plant::MujocoPlantOptions& o) {
  const std::string actuation = p.choice("actuation", "velocity", {"velocity", "position", "torque"});
  o.actuation = plant::actuationFromString(actuation);
  o.timestep = p.number(ranges::kPlantTimestep, o.timestep);
  o.velocity_gain = p.number(ranges::kPlantVelocityGain, o.velocity_gain);
  o.kp = p.number(ranges::kPlantKp, o.kp);
  o.kv = p.number(ranges::kPlantKv, o.kv);
  o.command_latency = cycles(p, "command_latency", o.command_latency);
  o.measurement_latency = cycles(p, "measurement_latency", o.measurement_latency);
  o.encoder_noise = p.number(ranges::kPlantEncoderNoise, o.encoder_noise);
  o.seed = static_cast<std::uint64_t>(p.integer("seed", 1, 0, 2147483647));
  o.finite_difference_velocity = p.boolean("finite_difference_velocity", o.finite_difference_velocity);
  o.clearance_reach = p.number(ranges::kPlantClearanceReach, o.clearance_reach);
}

}  // namespace

void readPlant(const YamlMap& top, Scenario& s) {
  if (!top.has("plant")) return;
  if (top.node("plant").IsScalar()) {
    s.plant = top.choice("plant", "kinematic", {"kinematic", "mujoco"});
    return;
  }
  const YamlMap p = top.map("plant");
  s.plant = p.choice("kind", "mujoco", {"kinematic", "mujoco"});
  if (s.plant == "kinematic") {
    for (const std::string& key : p.keys())
      if (key != "kind") p.fail(key, "is an option of the MuJoCo plant, and plant.kind is kinematic");
  }
  readMujocoOptions(p, s.plant_options);
  s.plant_clearance_reach_given = p.has("clearance_reach");
  p.rejectUnknown();
  if (s.plant == "mujoco") {
    const double n = std::round(s.controller.dt / s.plant_options.timestep);
    if (n < 1 || std::abs(n * s.plant_options.timestep - s.controller.dt) > 1e-9 * s.controller.dt)
      p.fail("timestep", "expected a whole fraction of controller.dt (" + formatNumber(s.controller.dt) + " s), got " +
                             formatNumber(s.plant_options.timestep));
  }
}

std::shared_ptr<plant::MujocoPlant> makePlant(const Scenario& s) {
  if (s.plant != "mujoco") return nullptr;
  plant::MujocoPlantOptions options = s.plant_options;
  if (!s.plant_clearance_reach_given) {
    options.clearance_reach = std::min(std::max(options.clearance_reach, 2.0 * s.simulation.safety_distance),
                                       ranges::kPlantClearanceReach.hi);
  }
  try {
    return std::make_shared<plant::MujocoPlant>(*s.model, s.obstacles, options);
  } catch (const InputError& e) {
    throw InputError((s.file.empty() ? std::string("the scenario") : s.file) + ": plant: " + e.what());
  }
}

nlohmann::json physicsJson(const plant::PhysicsMetrics& m) {
  auto finite = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  return {{"steps", m.steps},
          {"contacts", m.contacts},
          {"contact_steps", m.contact_steps},
          {"max_penetration", m.max_penetration},
          {"min_clearance", finite(m.min_clearance)},
          {"self_contact_steps", m.self_contact_steps},
          {"torque_saturation_steps", m.torque_saturation_steps},
          {"max_torque_rate_ratio", m.max_torque_rate_ratio},
          {"torque_spike_steps", m.torque_spike_steps},
          {"clearance_incomplete_steps", m.clearance_incomplete_steps},
          {"tracking_error_rms", m.tracking_error_rms},
          {"tracking_error_max", m.tracking_error_max}};
}

}  // namespace irk::detail
