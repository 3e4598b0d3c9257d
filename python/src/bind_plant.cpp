// irk.MujocoPlantOptions, irk.PhysicsMetrics and irk.MujocoPlant: the arm as MuJoCo simulates it,
// stepped from a Python loop with the GIL released in the physics.
#include <limits>

#include "common.hpp"
#include "irk/plant/mujoco_plant.hpp"

namespace irk::python {

namespace {

// A latency field (whole control cycles), checked at assignment as validate() checks it.
void cyclesField(py::class_<plant::MujocoPlantOptions>& cls, const char* name,
                 int plant::MujocoPlantOptions::*field) {
  const std::string full = std::string("MujocoPlantOptions.") + name;
  cls.def_property(
      name, [field](const plant::MujocoPlantOptions& o) { return o.*field; },
      [field, full](plant::MujocoPlantOptions& o, double value) {
        if (const std::string problem = plant::latencyProblem(value); !problem.empty())
          throw InputError(full + ": " + problem);
        o.*field = static_cast<int>(value);
      },
      ("Control cycles, a whole number in [0, " + std::to_string(plant::kMaxLatencyCycles) + "] (plant." + name +
       " in a scenario file).")
          .c_str());
}

}  // namespace

void bindPlant(py::module_& m) {
  using plant::MujocoPlant;
  using plant::MujocoPlantOptions;
  auto options = optionsClass<MujocoPlantOptions>(m, "MujocoPlantOptions",
                                                  "The MuJoCo plant's actuation and imperfections (docs/scenario.md, plant).");
  options.def_property(
      "actuation", [](const MujocoPlantOptions& o) { return std::string(plant::to_string(o.actuation)); },
      [](MujocoPlantOptions& o, const std::string& name) { o.actuation = plant::actuationFromString(name); },
      "velocity, position or torque.");
  rangedField(options, &MujocoPlantOptions::timestep, ranges::kPlantTimestep);
  rangedField(options, &MujocoPlantOptions::velocity_gain, ranges::kPlantVelocityGain);
  rangedField(options, &MujocoPlantOptions::kp, ranges::kPlantKp);
  rangedField(options, &MujocoPlantOptions::kv, ranges::kPlantKv);
  rangedField(options, &MujocoPlantOptions::encoder_noise, ranges::kPlantEncoderNoise);
  rangedField(options, &MujocoPlantOptions::clearance_reach, ranges::kPlantClearanceReach);
  cyclesField(options, "command_latency", &MujocoPlantOptions::command_latency);
  cyclesField(options, "measurement_latency", &MujocoPlantOptions::measurement_latency);
  options.def_readwrite("seed", &MujocoPlantOptions::seed)
      .def_readwrite("finite_difference_velocity", &MujocoPlantOptions::finite_difference_velocity)
      .def_readwrite("self_collision", &MujocoPlantOptions::self_collision)
      .def("validate", &MujocoPlantOptions::validate, "Raises InputError naming the field when a value is out of range.");

  py::class_<plant::PhysicsMetrics>(m, "PhysicsMetrics", "What the physics said over a run (docs/method.md).")
      .def_readonly("steps", &plant::PhysicsMetrics::steps)
      .def_readonly("contacts", &plant::PhysicsMetrics::contacts)
      .def_readonly("contact_steps", &plant::PhysicsMetrics::contact_steps)
      .def_readonly("max_penetration", &plant::PhysicsMetrics::max_penetration)
      .def_readonly("min_clearance", &plant::PhysicsMetrics::min_clearance)
      .def_readonly("self_contact_steps", &plant::PhysicsMetrics::self_contact_steps)
      .def_readonly("torque_saturation_steps", &plant::PhysicsMetrics::torque_saturation_steps)
      .def_readonly("max_torque_rate_ratio", &plant::PhysicsMetrics::max_torque_rate_ratio)
      .def_readonly("torque_spike_steps", &plant::PhysicsMetrics::torque_spike_steps)
      .def_readonly("clearance_incomplete_steps", &plant::PhysicsMetrics::clearance_incomplete_steps)
      .def_readonly("tracking_error_rms", &plant::PhysicsMetrics::tracking_error_rms)
      .def_readonly("tracking_error_max", &plant::PhysicsMetrics::tracking_error_max);

  py::class_<MujocoPlant>(m, "MujocoPlant",
                          "The arm as MuJoCo simulates it: reset(q0, dt), then step(qdot) once a control cycle.")
      .def(py::init([](const RobotModel& model, const std::vector<geometry::Obstacle>& obstacles,
                       const MujocoPlantOptions& o) { return std::make_unique<MujocoPlant>(model, obstacles, o); }),
           py::arg("model"), py::arg("obstacles") = std::vector<geometry::Obstacle>{},
           py::arg("options") = MujocoPlantOptions{}, py::keep_alive<1, 2>(),
           "Builds and compiles the MuJoCo model of `model` among `obstacles` (it keeps `model` alive).")
      .def(
          "reset",
          [](MujocoPlant& p, const Eigen::VectorXd& q0, double dt) {
            py::gil_scoped_release release;
            std::lock_guard<std::mutex> lock(objectLock(&p));
            p.reset(q0, dt);
          },
          py::arg("q0"), py::arg("dt"), "Starts at q0 at rest; dt (s) is the control period.")
      .def(
          "step",
          [](MujocoPlant& p, const Eigen::VectorXd& qdot, double t) {
            py::gil_scoped_release release;
            std::lock_guard<std::mutex> lock(objectLock(&p));
            p.apply(qdot, t);
          },
          py::arg("qdot"), py::arg("t") = 0.0,
          "Applies the joint velocity command over one control cycle from time t (s): the physics steps "
          "without the GIL.")
      .def_property_readonly("q", [](const MujocoPlant& p) { return Eigen::VectorXd(p.q()); },
                             "The measured q (with latency and noise).")
      .def_property_readonly("qdot", [](const MujocoPlant& p) { return Eigen::VectorXd(p.qdot()); },
                             "The measured q̇.")
      .def_property_readonly("physics_q", &MujocoPlant::physicsQ, "The physics' own q now.")
      .def_property_readonly("physics_qdot", &MujocoPlant::physicsQdot, "The physics' own q̇ now.")
      .def_property_readonly("contacts", &MujocoPlant::contactsNow,
                             "Arm–obstacle pairs penetrating after the last step.")
      .def_property_readonly("clearance", &MujocoPlant::clearanceNow,
                             "Least arm–obstacle distance after the last step (m; inf beyond clearance_reach).")
      .def_property_readonly("metrics", &MujocoPlant::metrics, "The run's PhysicsMetrics since reset.")
      .def_property_readonly("substeps", &MujocoPlant::substeps, "Physics steps per control cycle.");
}

}  // namespace irk::python
