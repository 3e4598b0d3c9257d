// The C++ side of the Python tests' kinematics comparison: prints, as JSON with every digit, the pose
// of every link and the frame Jacobian of every link (at its origin) of URDF [--tip TIP] at q.
//   irk_python_reference URDF TIP q0,q1,...

#include <nlohmann/json.hpp>

#include <iostream>
#include <sstream>

#include "irk/errors.hpp"
#include "irk/kinematics.hpp"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: irk_python_reference URDF TIP q0,q1,...\n";
    return 2;
  }
  try {
    irk::ModelOptions options;
    options.tip_link = argv[2];
    const irk::RobotModel model = irk::RobotModel::fromUrdfFile(argv[1], options);
    std::vector<double> values;
    std::stringstream list(argv[3]);
    for (std::string item; std::getline(list, item, ',');) values.push_back(std::stod(item));
    const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
    irk::KinematicsData data(model);
    irk::forwardKinematics(model, data, q);
    nlohmann::json out;
    Eigen::MatrixXd J(6, model.numJoints());
    for (std::size_t l = 0; l < model.links().size(); ++l) {
      const Eigen::Matrix4d X = irk::linkPose(data, static_cast<int>(l)).matrix();
      irk::frameJacobian(model, data, static_cast<int>(l), Eigen::Vector3d::Zero(), J);
      nlohmann::json pose = nlohmann::json::array(), jac = nlohmann::json::array();
      for (int r = 0; r < 4; ++r) {
        std::vector<double> row;
        for (int c = 0; c < 4; ++c) row.push_back(X(r, c));
        pose.push_back(row);
      }
      for (int r = 0; r < 6; ++r) {
        std::vector<double> row;
        for (int c = 0; c < model.numJoints(); ++c) row.push_back(J(r, c));
        jac.push_back(row);
      }
      out[model.links()[l].name] = {{"pose", pose}, {"jacobian", jac}};
    }
    std::cout << out.dump() << "\n";
    return 0;
  } catch (const irk::InputError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
}
