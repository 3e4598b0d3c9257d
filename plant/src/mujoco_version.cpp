#include "irk/plant/mujoco_version.hpp"

#include <mujoco/mujoco.h>

#include "irk/errors.hpp"

namespace irk {

std::string mujocoVersion() {
  const int v = mj_version();
  if (v != mjVERSION_HEADER)
    throw InputError("MuJoCo: the library loaded is version " + std::to_string(v) + ", irk was built against " +
                     std::to_string(mjVERSION_HEADER) + " (reinstall libmujoco-dev)");
  return std::to_string(v / 100) + "." + std::to_string(v / 10 % 10) + "." + std::to_string(v % 10);
}

}  // namespace irk
