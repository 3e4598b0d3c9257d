// URDF text → RobotModel. Bad input must end in InputError (any other exception, a crash, a leak
// or a sanitizer report is a finding); a model that loads must give finite kinematics.

#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "irk/errors.hpp"
#include "irk/kinematics.hpp"
#include "irk/model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  irk::ModelOptions options;
  options.require_mesh_files = false;  // mesh paths are checked, their files not needed
  try {
    const irk::RobotModel model =
        irk::RobotModel::fromUrdfString(std::string(reinterpret_cast<const char*>(data), size), options);
    irk::KinematicsData kd(model);
    const Eigen::VectorXd q = model.neutralConfiguration();
    irk::forwardKinematics(model, kd, q);
    Eigen::MatrixXd J(6, model.numJoints());
    irk::frameJacobian(model, kd, model.tipLink(), Eigen::Vector3d::Zero(), J);
    if (!J.allFinite() || !irk::linkPose(kd, model.tipLink()).matrix().allFinite()) {
      std::fprintf(stderr, "non-finite kinematics for an accepted model\n");
      std::abort();
    }
  } catch (const irk::InputError&) {
  }
  return 0;
}
