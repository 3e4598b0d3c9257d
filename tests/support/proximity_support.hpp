#pragma once
// Helpers of the proximity tests (proximity_test, proximity_cloud_test, link_shapes_test): a
// one-link robot, the witnesses of a scene at q = 0, a pose, and the consistency of a witness.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <utility>
#include <vector>

#include "irk/geometry/proximity.hpp"
#include "irk/rotation.hpp"
#include "test_support.hpp"

namespace irk::geometry {

// A one-link robot whose link is a capsule-like cylinder along z (r 0.05, 0.4 long), at the origin.
inline RobotModel stick() {
  return RobotModel::fromUrdfString(R"(<robot name="stick"><link name="base"/>
    <joint name="j" type="prismatic"><parent link="base"/><child link="bar"/><axis xyz="1 0 0"/>
      <limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
    <link name="bar"><collision><origin xyz="0 0 0.2"/><geometry><cylinder radius="0.05" length="0.4"/></geometry></collision></link>
  </robot>)");
}

inline std::vector<Witness> witnessesAt(const RobotModel& model, std::vector<Obstacle> obstacles, double t = 0.0,
                                 ProximityOptions options = {}) {
  options.self_collision = false;
  Proximity proximity(model, std::move(obstacles), options);
  KinematicsData data(model);
  forwardKinematics(model, data, Eigen::VectorXd::Zero(model.numJoints()));
  std::vector<Witness> out;
  proximity.compute(data, t, out);
  return out;
}

inline Eigen::Isometry3d at(const Eigen::Vector3d& p, const Eigen::Vector3d& rotation = Eigen::Vector3d::Zero()) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = expSO3(rotation);
  X.translation() = p;
  return X;
}

// Every witness must be consistent: unit normal, points the distance apart along it.
inline void expectConsistent(const Witness& w) {
  EXPECT_NEAR(w.normal_W.norm(), 1.0, 1e-9);
  if (w.distance > 1e-6) {
    EXPECT_TRUE(test::CompareMatrices(w.p_link_W - w.p_obstacle_W, w.distance * w.normal_W, 1e-6));
  }
}

}  // namespace irk::geometry
