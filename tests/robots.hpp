#pragma once
// The robots every kinematics test runs on: the project's own and the real ones in ../shared.

#include <string>
#include <vector>

#include "irk/model.hpp"
#include "irk/scenario/joint_limits_file.hpp"
#include "scenes.hpp"
#include "support/test_support.hpp"

namespace irk::test {

struct RobotCase {
  std::string name;        ///< For test output.
  std::string urdf;        ///< Absolute path.
  std::string limits;      ///< joint_limits.yaml or empty.
  std::string base, tip;   ///< Links (base empty: the URDF root).
  int joints;              ///< Expected number of actuated joints.
};

inline std::vector<RobotCase> projectRobots() {
  const std::string r = projectDir() + "/robots/";
  return {{"planar4", r + "planar4/planar4.urdf", r + "planar4/joint_limits.yaml", "", "tip", 4},
          {"planar6", r + "planar6/planar6.urdf", r + "planar6/joint_limits.yaml", "", "tip", 6},
          {"irk7", r + "irk7/irk7.urdf", r + "irk7/joint_limits.yaml", "", "irk7_tool0", 7}};
}

/// Empty when ../shared is absent.
inline std::vector<RobotCase> sharedRobots() {
  const std::string s = sharedDir();
  if (s.empty()) return {};
  const std::string r = s + "/robots/";
  return {
      {"panda", r + "panda/panda.urdf", "", "panda_link0", "panda_hand_tcp", 7},
      {"panda_collision", r + "panda/panda_collision.urdf", "", "panda_link0", "panda_link8", 7},
      {"ur5", r + "ur5/ur5_robot.urdf", "", "", "tool0", 6},
      {"ur5_limited", r + "ur5/ur5_joint_limited_robot.urdf", "", "base_link", "ee_link", 6},
      {"jaco2", r + "kinova_jaco2_j2s7s300/j2s7s300_arm.urdf", "", "", "j2s7s300_link_7", 7},
      {"jaco2_spheres", r + "kinova_jaco2_j2s7s300/j2s7s300_arm_sphere_collision.urdf", "", "",
       "j2s7s300_link_7", 7},
  };
}

/// The project's 7-joint arm with its acceleration limits, tip irk7_tool0.
inline RobotModel loadIrk7() {
  ModelOptions options;
  options.tip_link = "irk7_tool0";
  readJointLimitsFile(projectDir() + "/robots/irk7/joint_limits.yaml", options);
  return RobotModel::fromUrdfFile(projectDir() + "/robots/irk7/irk7.urdf", options);
}

/// A regular configuration of irk7 (σ_min ≈ 0.2, every joint well inside its range).
inline Eigen::VectorXd irk7SampleQ() { return reference::irk7SampleQ(); }

inline std::vector<RobotCase> allRobots() {
  std::vector<RobotCase> all = projectRobots();
  for (const RobotCase& c : sharedRobots()) all.push_back(c);
  return all;
}

}  // namespace irk::test
