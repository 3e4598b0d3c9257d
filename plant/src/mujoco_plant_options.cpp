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

void MujocoPlantOptions::validate() const {
  ranges::kPlantTimestep.check(timestep);
  ranges::kPlantVelocityGain.check(velocity_gain);
  ranges::kPlantKp.check(kp);
  ranges::kPlantKv.check(kv);
  ranges::kPlantCommandLatency.check(command_latency);
  ranges::kPlantMeasurementLatency.check(measurement_latency);
  ranges::kPlantEncoderNoise.check(encoder_noise);
  ranges::kPlantClearanceReach.check(clearance_reach);
}

}  // namespace irk::plant
