// A run that knows the world only through the depth camera, in the real MuJoCo: on the shipped
// irk7_boxes_camera scenario (position servo, 2 ms of command latency) irk makes no contact and keeps
// the clearance MuJoCo measures at or above d_S − B, with B the bound the README derives (latency,
// servo tracking, the voxels' quantisation, the noise), while the plain QP, DLS and the gradient
// baseline touch a box; without the self-filter the camera's map holds the arm itself.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "irk/geometry/self_filter.hpp"
#include "irk/kinematics.hpp"
#include "irk/scenario/run.hpp"
#include "irk/scenario/scenario.hpp"
#include "support/test_support.hpp"

namespace irk {
namespace {

Scenario cameraBoxes() { return readScenario(test::projectDir() + "/data/scenarios/irk7_boxes_camera.yaml"); }

const nlohmann::json& methodOf(const ScenarioRun& run, const std::string& method) {
  return run.summary.at("methods").at(method);
}

// The largest speed of a point of the arm's collision geometry under command q̇ at q: for each
// element's bounding sphere (the self-filter's bodies with no padding), its centre's speed plus
// |ω| times its radius (a rigid body's points move at most that fast).
double pointSpeed(const RobotModel& model, const geometry::SelfFilter& bodies, const Eigen::VectorXd& q,
                  const Eigen::VectorXd& qdot) {
  KinematicsData data(model);
  forwardKinematics(model, data, q);
  double fastest = 0.0;
  for (const geometry::SelfFilter::Body& b : bodies.bodies()) {
    const Eigen::Vector3d c = data.linkPoses()[static_cast<std::size_t>(b.link)] * (b.X_link_body * b.center);
    Eigen::Vector3d v = Eigen::Vector3d::Zero(), omega = Eigen::Vector3d::Zero();
    // The joints that move it: those of the chain up to its link's body (a serial chain).
    const int body = model.links()[static_cast<std::size_t>(b.link)].body;
    for (int i = 0; i <= body; ++i) {
      const Eigen::Vector3d axis = data.jointAxes().col(i);
      v += qdot[i] * axis.cross(c - data.jointOrigins().col(i));
      omega += qdot[i] * axis;
    }
    fastest = std::max(fastest, v.norm() + omega.norm() * b.bound);
  }
  return fastest;
}

// The farthest a point of the arm lies from any joint's axis point at q, summed over the joints:
// Σ ρ_i, which turns a joint error e (rad, each joint) into at most e·Σ ρ_i of Cartesian error.
double leverSum(const RobotModel& model, const geometry::SelfFilter& bodies, const Eigen::VectorXd& q) {
  KinematicsData data(model);
  forwardKinematics(model, data, q);
  double sum = 0.0;
  for (int i = 0; i < model.numJoints(); ++i) {
    double rho = 0.0;
    for (const geometry::SelfFilter::Body& b : bodies.bodies()) {
      if (model.links()[static_cast<std::size_t>(b.link)].body < i) continue;  // not moved by joint i
      const Eigen::Vector3d c = data.linkPoses()[static_cast<std::size_t>(b.link)] * (b.X_link_body * b.center);
      rho = std::max(rho, (c - data.jointOrigins().col(i)).norm() + b.bound);
    }
    sum += rho;
  }
  return sum;
}

// The bound B of README's "Physics in the loop" for a run of the scenario: under the L commands
// still in flight the arm moves at most L·Δt·v_max (v_max the fastest point of the arm under irk's
// commands over the run); the servo puts it at most e·Σ ρ_i from where irk integrated it (e its
// largest joint error); a seen point lies within a voxel's half-diagonal of its voxel's centre, and
// within 3σ of the surface.
double boundB(const Scenario& s, const SimulationResult& irk, double tracking_error_max) {
  const RobotModel& model = *s.model;
  const geometry::SelfFilter bodies(model, {0.0});
  double v_max = 0.0, lever_sum = 0.0;
  for (const LogRow& row : irk.log) {
    v_max = std::max(v_max, pointSpeed(model, bodies, row.q, row.qdot));
    lever_sum = std::max(lever_sum, leverSum(model, bodies, row.q));
  }
  const double latency = s.plant_options.command_latency * s.controller.dt * v_max;
  const double servo = tracking_error_max * lever_sum;
  const double voxel = 0.5 * std::sqrt(3.0) * s.perception.resolution;
  const double noise = 3.0 * s.perception.camera.noise;
  std::printf("B = %.4f (latency %.4f: v_max %.2f m/s; servo %.4f: sum of lever arms %.2f m; voxel %.4f; noise %.4f)\n",
              latency + servo + voxel + noise, latency, v_max, servo, lever_sum, voxel, noise);
  return latency + servo + voxel + noise;
}

TEST(CameraRun, IrkKeepsDsMinusBInThePhysicsWhereTheBaselinesTouchABox) {
  const Scenario s = cameraBoxes();
  ASSERT_TRUE(s.perception.isCamera());
  ASSERT_EQ(s.plant_options.command_latency, 2) << "2 ms at dt = 1 ms";
  const ScenarioRun run = runScenarioMethods(s, nullptr);
  const nlohmann::json& irk = methodOf(run, "irk");
  const double d_s = s.controller.vpcm.safety_distance;
  const double b = boundB(s, run.results[0], irk.at("physics").at("tracking_error_max").get<double>());
  // The bound holds only while the obstacle stays visible: points within the self-filter's padding of
  // a link are removed with the arm's, so the scenario keeps d_S − B above it.
  EXPECT_GT(d_s - b, s.perception.self_filter->padding);
  EXPECT_EQ(irk.at("physics").at("contacts").get<int>(), 0);
  EXPECT_GE(irk.at("physics").at("min_clearance").get<double>(), d_s - b);
  for (const std::string method : {"irk_plain", "dls", "gpm_obstacle"}) {
    EXPECT_GE(methodOf(run, method).at("physics").at("contacts").get<int>(), 1) << method;
  }
  // Every method saw through the camera: 30 frames a second over the 4 s, each used.
  EXPECT_EQ(irk.at("perception").at("frames").get<int>(), 120);
  ASSERT_EQ(run.camera_logs.size(), s.methods.size());
  const auto irk_at = std::find(s.methods.begin(), s.methods.end(), "irk") - s.methods.begin();
  ASSERT_TRUE(run.camera_logs[static_cast<std::size_t>(irk_at)]);
  const CameraFrameLog& irk_log = *run.camera_logs[static_cast<std::size_t>(irk_at)];
  ASSERT_EQ(irk_log.frames.size(), 120u);
  EXPECT_GT(irk_log.frames[0].update.filtered, 1000u);
  EXPECT_GT(irk_log.frames[0].kept, 0u) << "the view's sample of the kept points";
  EXPECT_EQ(irk.at("perception").at("frames_unused").get<int>(), 0);
  EXPECT_TRUE(run.summary.at("perception").at("camera").contains("look_at"));
}

// Without the self-filter the camera's map holds the arm: several links lie within a voxel of it at
// the start; with the filter those points are removed (over a thousand a frame) and every link is
// farther from the map than d_S (the boxes are).
TEST(CameraRun, WithoutTheSelfFilterTheArmSeesItself) {
  Scenario s = cameraBoxes();
  s.methods = {"irk"};
  s.simulation.duration = 0.05;
  auto nearLinks = [](const SimulationResult& r) {
    int near = 0;
    for (double c : r.log.front().link_clearance) near += c < 0.02;
    return near;
  };
  const ScenarioRun on = runScenarioMethods(s, nullptr);
  s.perception.self_filter.reset();
  const ScenarioRun off = runScenarioMethods(s, nullptr);
  EXPECT_GE(nearLinks(off.results[0]), 3);
  EXPECT_LT(off.results[0].metrics.min_clearance, 0.02);
  EXPECT_TRUE(methodOf(off, "irk").at("perception").at("points_removed_by_self_filter_per_frame").is_null());
  EXPECT_EQ(nearLinks(on.results[0]), 0);
  EXPECT_GT(on.results[0].metrics.min_clearance, s.controller.vpcm.safety_distance);
  EXPECT_GT(methodOf(on, "irk").at("perception").at("points_removed_by_self_filter_per_frame").at("mean").get<double>(),
            1000.0);
}

}  // namespace
}  // namespace irk
