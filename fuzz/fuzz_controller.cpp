// One to six control steps of the method on the project's 7-joint arm from an arbitrary state,
// reference and witnesses (any link index, NaN, Inf, huge distances, zero normals). Between steps
// the next q̇_prev is the command (a kinematic plant) or the command plus a measured error (a real
// plant), as the input says. The step must throw nothing but InputError, and its command must
// always be finite; from a state inside the limits with finite inputs it must respect the velocity
// and acceleration limits. Every input starts from a reset controller, so a finding's input alone
// reproduces it.

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>

#include "fuzz_input.hpp"
#include "irk/controller.hpp"
#include "irk/errors.hpp"
#include "irk/rotation.hpp"

#ifndef IRK_PROJECT_DIR
#error "IRK_PROJECT_DIR must name the source tree"
#endif

namespace {

const irk::RobotModel& arm() {
  static const irk::RobotModel model = [] {
    irk::ModelOptions o;
    o.tip_link = "irk7_tool0";
    for (int i = 1; i <= 7; ++i) o.acceleration_limits["irk7_joint" + std::to_string(i)] = 8.0;
    return irk::RobotModel::fromUrdfFile(std::string(IRK_PROJECT_DIR) + "/robots/irk7/irk7.urdf", o);
  }();
  return model;
}

[[noreturn]] void finding(const char* what, double value) {
  std::fprintf(stderr, "controller finding: %s (%g)\n", what, value);
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const irk::RobotModel& model = arm();
  static irk::ControllerOptions options = [] {
    irk::ControllerOptions o;
    o.vpcm.safety_distance = 0.05;
    o.vpcm.sigma1 = 0.05;
    o.vpcm.sigma2 = 0.15;
    return o;
  }();
  static irk::Controller controller(model, options);
  controller.reset();
  irk::fuzz::Input in(data, size);
  const int m = model.numJoints();
  const int links = static_cast<int>(model.links().size());
  Eigen::VectorXd q(m), qdot(m);
  for (int i = 0; i < m; ++i) q[i] = in.number(3.0);
  for (int i = 0; i < m; ++i) qdot[i] = in.number(1.0);
  irk::TaskReference ref;
  ref.pose.translation() = Eigen::Vector3d(in.number(), in.number(), in.number());
  const Eigen::Vector3d w(in.number(3.0), in.number(3.0), in.number(3.0));
  if (w.allFinite()) ref.pose.linear() = irk::expSO3(w);
  else ref.pose.linear() = Eigen::Matrix3d::Constant(w.sum());
  for (int i = 0; i < 6; ++i) ref.twist[i] = in.number();
  std::vector<irk::Witness> witnesses(static_cast<std::size_t>(in.range(0, 6)));
  for (irk::Witness& x : witnesses) {
    x.link = in.byte() < 240 ? in.range(0, links - 1) : in.range(-3, links + 3);
    x.other_link = in.byte() < 220 ? -1 : in.range(-2, links + 1);
    x.p_link_W = Eigen::Vector3d(in.number(), in.number(), in.number());
    x.p_obstacle_W = Eigen::Vector3d(in.number(), in.number(), in.number());
    x.normal_W = Eigen::Vector3d(in.number(), in.number(), in.number());
    if (in.byte() < 200 && x.normal_W.norm() > 1e-9 && x.normal_W.allFinite()) x.normal_W.normalize();
    x.distance = in.number(0.2);
    x.obstacle_velocity_W = Eigen::Vector3d(in.number(), in.number(), in.number());
    x.pair_id = in.byte();
  }
  bool inputs_finite = q.allFinite() && qdot.allFinite() && ref.pose.matrix().allFinite() && ref.twist.allFinite();
  for (const irk::Witness& x : witnesses) {
    inputs_finite = inputs_finite && x.p_link_W.allFinite() && x.p_obstacle_W.allFinite() &&
                    x.normal_W.allFinite() && std::isfinite(x.distance) && x.obstacle_velocity_W.allFinite();
  }
  const int steps = in.range(1, 6);
  for (int k = 0; k < steps; ++k) {
    bool inside = true;
    for (int i = 0; i < m; ++i) {
      const irk::JointLimits& l = model.joints()[static_cast<std::size_t>(i)].limits;
      inside = inside && q[i] >= l.lower && q[i] <= l.upper && std::abs(qdot[i]) <= l.velocity;
    }
    try {
      const irk::StepResult& r = controller.step(q, qdot, ref, witnesses);
      if (!r.qdot.allFinite()) finding("non-finite command", 0);
      if (inputs_finite && inside) {
        for (int i = 0; i < m; ++i) {
          const irk::JointLimits& l = model.joints()[static_cast<std::size_t>(i)].limits;
          if (std::abs(r.qdot[i]) > l.velocity + 1e-9) finding("velocity limit exceeded", r.qdot[i]);
          if (std::abs(r.qdot[i] - qdot[i]) / options.dt > l.acceleration + 1e-6) finding("acceleration limit exceeded", r.qdot[i] - qdot[i]);
        }
      }
      q += r.qdot * options.dt;
      qdot = r.qdot;
      if (in.byte() >= 160) {  // a plant's measured velocity: the command and an error
        for (int i = 0; i < m; ++i) qdot[i] += in.number(0.05);
        inputs_finite = inputs_finite && qdot.allFinite();
      }
    } catch (const irk::InputError&) {
      return 0;
    }
  }
  return 0;
}
