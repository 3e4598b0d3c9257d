#include <cmath>

#include "irk/errors.hpp"
#include "irk/option_ranges.hpp"
#include "irk/plant/mujoco_plant.hpp"

namespace irk::plant {

const char* to_string(Actuation actuation) {
  switch (actuation) {
    case Actuation::kVelocity: return "velocity";
    case Actuation::kPosition: return "position";
    case Actuation::kTorque: return "torque";
  }
  return "?";
}

Actuation actuationFromString(const std::string& name) {
  for (Actuation a : {Actuation::kVelocity, Actuation::kPosition, Actuation::kTorque})
    if (name == to_string(a)) return a;
  throw InputError("expected velocity, position or torque, got '" + name + "'");
}

std::string latencyProblem(double cycles) {
  if (cycles >= 0 && cycles <= kMaxLatencyCycles && cycles == std::floor(cycles)) return "";
  return "expected a whole number of control cycles in [0, " + std::to_string(kMaxLatencyCycles) + "], got " +
         formatNumber(cycles);
}

void MujocoPlantOptions::validate() const {
  ranges::kPlantTimestep.check(timestep);
  ranges::kPlantVelocityGain.check(velocity_gain);
  ranges::kPlantKp.check(kp);
  ranges::kPlantKv.check(kv);
  for (const auto& [name, cycles] : {std::pair<const char*, int>{"MujocoPlantOptions.command_latency", command_latency},
                                     {"MujocoPlantOptions.measurement_latency", measurement_latency}})
    if (const std::string problem = latencyProblem(cycles); !problem.empty())
      throw InputError(std::string(name) + ": " + problem);
  ranges::kPlantEncoderNoise.check(encoder_noise);
  ranges::kPlantClearanceReach.check(clearance_reach);
}

}  // namespace irk::plant
