#include <irk/geometry/shapes.hpp>
#include <irk/kinematics.hpp>
#include <irk/model.hpp>
#include <iostream>

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const irk::RobotModel model = irk::RobotModel::fromUrdfFile(argv[1]);
  irk::KinematicsData data(model);
  irk::forwardKinematics(model, data, model.neutralConfiguration());
  std::cout << "joints=" << model.numJoints()
            << " tip=" << irk::linkPose(data, model.tipLink()).translation().transpose()
            << " capsules=" << irk::geometry::linkCapsules(model).size() << "\n";
  return 0;
}
