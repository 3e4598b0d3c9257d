// irk.MujocoPlantOptions, irk.PhysicsMetrics and irk.MujocoPlant: the arm as MuJoCo simulates it,
// stepped from a Python loop with the GIL released in the physics.
#include <cmath>
#include <functional>
#include <limits>

#include "common.hpp"
#include "irk/geometry/self_filter.hpp"
#include "irk/plant/depth_camera.hpp"
#include "irk/plant/mujoco_plant.hpp"

namespace irk::python {

using irk::DepthCameraOptions;

namespace {

// A whole-number field checked at assignment by `check` (which throws InputError naming it), as
// validate() checks it: the value is taken as a double so that 2.5 is refused, not rounded.
template <class T>
void wholeField(py::class_<T>& cls, const char* name, int T::*field, std::function<void(double)> check,
                const std::string& doc) {
  cls.def_property(
      name, [field](const T& o) { return o.*field; },
      [field, check](T& o, double value) {
        check(value);
        o.*field = static_cast<int>(value);
      },
      doc.c_str());
}

// A latency field (whole control cycles), checked as validate() checks it.
void cyclesField(py::class_<plant::MujocoPlantOptions>& cls, const char* name,
                 int plant::MujocoPlantOptions::*field) {
  const std::string full = std::string("MujocoPlantOptions.") + name;
  wholeField(cls, name, field, [full](double value) {
    if (const std::string problem = plant::latencyProblem(value); !problem.empty()) throw InputError(full + ": " + problem);
  }, "Control cycles, a whole number in [0, " + std::to_string(plant::kMaxLatencyCycles) + "] (plant." + name +
         " in a scenario file).");
}

// A pixel count of the range table (the camera's width and height): the range first, in the
// table's words, then whether it is whole.
void pixelsField(py::class_<DepthCameraOptions>& cls, int DepthCameraOptions::*field, const OptionRange& range) {
  const std::string name = range.name, key = name.substr(name.find('.') + 1);
  wholeField(cls, key.c_str(), field, [&range, name](double value) {
    range.check(value);
    if (value != std::floor(value)) throw InputError(name + ": expected a whole number, got " + formatNumber(value));
  }, "A whole number in [" + formatNumber(range.lo) + ", " + formatNumber(range.hi) + "] (" + range.file_key +
         " in a scenario file).");
}

// irk.DepthCameraOptions and irk.SelfFilterOptions: a scenario's camera: and self_filter:, each
// field checked at assignment by the one table, the whole by the C++ validate().
void bindCamera(py::module_& m) {
  auto camera = optionsClass<DepthCameraOptions>(m, "DepthCameraOptions",
                                                 "The simulated depth camera (docs/scenario.md, camera).");
  camera.def_readwrite("position", &DepthCameraOptions::position, "The camera's origin in the world (m).")
      .def_readwrite("rpy", &DepthCameraOptions::rpy, "Roll, pitch, yaw of the camera's frame (rad; unused with look_at).")
      .def_readwrite("look_at", &DepthCameraOptions::look_at, "A point the optical axis passes through, or None.");
  pixelsField(camera, &DepthCameraOptions::width, ranges::kCameraWidth);
  pixelsField(camera, &DepthCameraOptions::height, ranges::kCameraHeight);
  rangedField(camera, &DepthCameraOptions::horizontal_fov, ranges::kCameraFov);
  rangedField(camera, &DepthCameraOptions::rate, ranges::kCameraRate);
  rangedField(camera, &DepthCameraOptions::min_range, ranges::kCameraMinRange);
  rangedField(camera, &DepthCameraOptions::max_range, ranges::kCameraMaxRange);
  rangedField(camera, &DepthCameraOptions::noise, ranges::kCameraNoise);
  camera.def_readwrite("seed", &DepthCameraOptions::seed, "Of the depth noise.")
      .def("validate", &DepthCameraOptions::validate,
           "Raises InputError naming the field (max_range not above min_range, look_at at the position, ...).");
  auto filter = optionsClass<geometry::SelfFilterOptions>(
      m, "SelfFilterOptions", "The self-filter of a sensor's points (docs/scenario.md, self_filter).");
  rangedField(filter, &geometry::SelfFilterOptions::padding, ranges::kSelfFilterPadding);
  filter.def("validate", &geometry::SelfFilterOptions::validate,
             "Raises InputError naming the field when the padding is out of range.");
}

}  // namespace

void bindPlant(py::module_& m) {
  bindCamera(m);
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

  py::class_<DepthCamera>(m, "DepthCamera",
                          "A simulated depth camera: capture(plant, t) casts one ray a pixel in the plant's MuJoCo "
                          "scene as it stands (the arm included) and returns the points it hit.")
      .def(py::init<const DepthCameraOptions&>(), py::arg("options") = DepthCameraOptions{},
           "Raises InputError naming the field when an option is out of range (DepthCameraOptions.validate).")
      .def(
          "capture",
          [](DepthCamera& camera, const MujocoPlant& plant, double t) {
            std::vector<Eigen::Vector3f> points;
            {
              py::gil_scoped_release release;
              std::lock_guard<std::mutex> lock(objectLock(&plant));
              camera.capture(plant.scene(), t, points);
            }
            Eigen::MatrixXd out(static_cast<Eigen::Index>(points.size()), 3);
            for (std::size_t k = 0; k < points.size(); ++k) out.row(static_cast<Eigen::Index>(k)) = points[k].cast<double>();
            return out;
          },
          py::arg("plant"), py::arg("t") = 0.0,
          "The world points (N x 3, m) the rays hit within [min_range, max_range] in `plant`'s scene after its "
          "last step; t (s) seeds the frame's noise. The rays are cast without the GIL.")
      .def_property_readonly("pose", [](const DepthCamera& c) { return c.pose().matrix(); },
                             "The camera's frame in W (4 x 4): x along the optical axis.")
      .def_property_readonly("options", &DepthCamera::options, "The options it was made with.");
}

}  // namespace irk::python
