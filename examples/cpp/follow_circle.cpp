// irk from C++: the Panda follows a 10 cm circle while a ball crosses its path, in your own loop --
// the loop of examples/python/quickstart.py against the C++ library.
//   follow_circle SHARED_DIR PROJECT_DIR   (the real robot from SHARED_DIR/robots/panda)
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>

#include "irk/controller.hpp"
#include "irk/errors.hpp"
#include "irk/geometry/proximity.hpp"
#include "irk/scenario/joint_limits_file.hpp"

int main(int argc, char** argv) try {
  if (argc != 3) {
    std::cerr << "usage: follow_circle SHARED_DIR PROJECT_DIR\n";
    return 2;
  }
  const std::filesystem::path panda = std::filesystem::path(argv[1]) / "robots/panda";
  if (!std::filesystem::exists(panda / "panda.urdf")) {
    std::cerr << "follow_circle: skipped: no " << (panda / "panda.urdf").string() << "\n";
    return 77;
  }
  irk::ModelOptions mo;
  mo.tip_link = "panda_hand_tcp";
  irk::readJointLimitsFile(std::string(argv[2]) + "/data/limits/panda_joint_limits.yaml", mo);
  const irk::RobotModel model = irk::RobotModel::fromUrdfFile((panda / "panda.urdf").string(), mo);
  Eigen::VectorXd q(7);
  q << 0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785;  // the Panda's "ready" pose
  irk::KinematicsData data(model);
  irk::forwardKinematics(model, data, q);
  const Eigen::Isometry3d start = irk::linkPose(data, model.tipLink());
  const irk::CircleTrajectory circle(start.translation() - Eigen::Vector3d(0, 0.1, 0), 0.1, 4.0, Eigen::Vector3d::UnitZ(),
                                     Eigen::Vector3d::UnitY(), 0.0, true, start.linear(), 4.0);
  Eigen::Isometry3d ball_pose = Eigen::Isometry3d::Identity();
  ball_pose.translation() << 0.45, 0.5, 0.45;
  const auto ball = irk::geometry::Obstacle::sphere(
      "ball", 0.05, irk::geometry::Motion::constantVelocity(ball_pose, {0, -0.15, 0}, Eigen::Vector3d::Zero()));
  irk::ControllerOptions options;
  options.dt = 0.001;
  options.vpcm.safety_distance = options.vpcm.sigma1 = 0.05;
  options.vpcm.sigma2 = 0.1;
  irk::Controller controller(model, options);
  irk::geometry::ProximityOptions po;  // the ball and the arm's own links
  po.query_distance = options.vpcm.reach();
  po.disabled_pairs = irk::geometry::readSrdfDisabledPairs((panda / "srdf/panda.srdf").string());
  irk::geometry::Proximity proximity(model, {ball}, po);

  Eigen::VectorXd qdot = Eigen::VectorXd::Zero(7);
  std::vector<irk::Witness> witnesses;
  double error_sq = 0, error_max = 0, clearance = INFINITY;
  std::map<std::string, int> rungs;
  const int steps = 8000;  // 8 s at 1 kHz
  for (int k = 0; k < steps; ++k) {
    const double t = k * options.dt;
    irk::forwardKinematics(model, data, q);
    witnesses.clear();
    proximity.compute(data, t, witnesses);  // witnesses at q and t
    const irk::StepResult& result = controller.step(q, qdot, circle.sample(t), witnesses);
    error_sq += result.position_error * result.position_error;
    error_max = std::max(error_max, result.position_error);
    clearance = std::min(clearance, result.min_distance);
    ++rungs[irk::to_string(result.rung)];
    qdot = result.qdot;
    q += qdot * options.dt;  // a perfect velocity-controlled robot
  }
  std::cout << std::fixed << std::setprecision(2) << "tracking error: rms " << std::sqrt(error_sq / steps) * 1000
            << " mm, max " << error_max * 1000 << " mm\n"
            << std::setprecision(1) << "closest approach to the ball: " << clearance * 1000 << " mm (safety distance "
            << std::setprecision(0) << options.vpcm.safety_distance * 1000 << " mm)\nsteps per rung:";
  for (const auto& [rung, count] : rungs) std::cout << " " << rung << " " << count;
  std::cout << "\n";
  return 0;
} catch (const irk::InputError& e) {
  std::cerr << "follow_circle: " << e.what() << "\n";
  return 2;
}
