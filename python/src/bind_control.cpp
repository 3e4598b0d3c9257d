// The controller's options, trajectories and references, witnesses, the step result, and the
// method and every baseline behind one interface.

#include <pybind11/stl_bind.h>

#include <chrono>
#include <cmath>
#include <optional>

#include "common.hpp"

#include "irk/baselines.hpp"
#include "irk/controller.hpp"
#include "irk/task.hpp"

namespace irk::python {

namespace {

int numJoints(const VelocityController& controller) { return static_cast<int>(controller.kinematics().q().size()); }

// A 3-vector field as a property: read as an array, written through vector3Arg (a wrong size or
// dtype is an InputError naming the field).
template <class T>
auto vector3Getter(Eigen::Vector3d T::*field) {
  return [field](const T& object) { return Eigen::Vector3d(object.*field); };
}
template <class T>
auto vector3Setter(Eigen::Vector3d T::*field, const char* name) {
  return [field, name](T& object, const py::handle& value) { object.*field = vector3Arg(value, name); };
}

// One step from NumPy arguments: q and qdot_prev pass without a copy when they are float64 arrays.
StepResult step(VelocityController& controller, const py::handle& q, const py::handle& qdot_prev,
                const TaskReference& reference, const std::vector<Witness>& witnesses) {
  const int m = numJoints(controller);
  py::array_t<double, py::array::c_style> keep_q, keep_v;
  const auto q_map = vectorArg(q, "q", m, keep_q);
  const auto v_map = vectorArg(qdot_prev, "qdot_prev", m, keep_v);
  py::gil_scoped_release release;  // two controllers step in two threads at once
  const std::lock_guard<std::mutex> guard(objectLock(&controller));  // one controller, one step at a time
  return controller.step(q_map, v_map, reference, witnesses);
}

std::vector<std::string> bindingNames(unsigned binding) {
  std::vector<std::string> names;
  const std::pair<unsigned, const char*> families[] = {
      {kBindPosition, "position"}, {kBindVelocity, "velocity"}, {kBindAcceleration, "acceleration"},
      {kBindObstacle, "obstacle"}, {kBindEscape, "escape"},     {kBindJerk, "jerk"}};
  for (const auto& [flag, name] : families) {
    if (binding & flag) names.emplace_back(name);
  }
  return names;
}

const char* kStepDoc = R"doc(One control step.

q, qdot_prev: joint positions and the previous command (arrays of num_joints float64; other real
    dtypes are converted, a wrong size is an InputError naming the argument).
reference: the TaskReference (desired pose and twist) at this instant.
witnesses: the obstacle witnesses at q (a WitnessList, e.g. from Proximity.compute, or a list of
    Witness). Another thread may not change this list while the step runs.

Returns a StepResult (a copy: it stays valid after the next step). Releases the GIL while it runs.
An input the step refuses (a NaN or an infinity anywhere, a qdot_prev entry beyond MAX_VELOCITY_PER_LIMIT
times its joint's velocity limit, a witness normal that is not a unit vector, a witness link the model does
not have) gives status INVALID_INPUT,
invalid_input and invalid_index naming it, and the brake command; it raises nothing.)doc";

}  // namespace

void bindControl(py::module_& m) {
  py::enum_<Rung>(m, "Rung", "The rung of the fallback ladder that produced the command.")
      .value("HARD", Rung::kHard)
      .value("TASK_RELAXED", Rung::kTaskRelaxed)
      .value("OBSTACLES_SOFTENED", Rung::kObstaclesSoftened)
      .value("BRAKE", Rung::kBrake);
  py::enum_<StepStatus>(m, "StepStatus",
                        "Outcome of a step: OK, or INVALID_INPUT (an input refused, named by StepResult.invalid_input "
                        "and invalid_index: brake command).")
      .value("OK", StepStatus::kOk)
      .value("INVALID_INPUT", StepStatus::kInvalidInput);
  py::enum_<StepInput>(m, "StepInput", "The input an INVALID_INPUT step refused (StepResult.invalid_input).")
      .value("NONE", StepInput::kNone)
      .value("Q", StepInput::kQ)
      .value("QDOT_PREV", StepInput::kQdotPrev)
      .value("REFERENCE_POSE", StepInput::kReferencePose)
      .value("REFERENCE_TWIST", StepInput::kReferenceTwist)
      .value("WITNESS_POINT", StepInput::kWitnessPoint)
      .value("WITNESS_NORMAL", StepInput::kWitnessNormal)
      .value("WITNESS_DISTANCE", StepInput::kWitnessDistance)
      .value("WITNESS_VELOCITY", StepInput::kWitnessVelocity)
      .value("WITNESS_OTHER_LINK", StepInput::kWitnessOtherLink)
      .value("WITNESS_LINK", StepInput::kWitnessLink);
  m.attr("MAX_VELOCITY_PER_LIMIT") = kMaxVelocityPerLimit;
  m.attr("MAX_UNLIMITED_VELOCITY") = kMaxUnlimitedVelocity;
  m.attr("UNIT_TOLERANCE") = kUnitTolerance;
  py::enum_<QpStatus>(m, "QpStatus", "Outcome of a QP solve.")
      .value("OPTIMAL", QpStatus::kOptimal)
      .value("INFEASIBLE", QpStatus::kInfeasible)
      .value("MAX_ITERATIONS", QpStatus::kMaxIterations)
      .value("INVALID_INPUT", QpStatus::kInvalidInput);
  py::enum_<BindingFamily>(m, "BindingFamily", "Bit flags of StepResult.binding.", py::arithmetic())
      .value("POSITION", kBindPosition)
      .value("VELOCITY", kBindVelocity)
      .value("ACCELERATION", kBindAcceleration)
      .value("OBSTACLE", kBindObstacle)
      .value("ESCAPE", kBindEscape)
      .value("JERK", kBindJerk);
  py::enum_<BoundSource>(m, "BoundSource", "Which limit defines one side of a joint's velocity box.")
      .value("NONE", BoundSource::kNone)
      .value("POSITION", BoundSource::kPosition)
      .value("VELOCITY", BoundSource::kVelocity)
      .value("ACCELERATION", BoundSource::kAcceleration)
      .value("JERK", BoundSource::kJerk);
  py::enum_<JointLimitState>(m, "JointLimitState")
      .value("INSIDE", JointLimitState::kInside)
      .value("OUTSIDE_POSITION", JointLimitState::kOutsidePosition)
      .value("TOO_FAST", JointLimitState::kTooFast);
  py::enum_<SmoothingLaw>(m, "SmoothingLaw", "How the bound on the distance rate depends on the distance.")
      .value("PAPER", SmoothingLaw::kPaper)
      .value("VELOCITY_DAMPER", SmoothingLaw::kVelocityDamper)
      .value("PAPER_WITH_RECOVERY", SmoothingLaw::kPaperWithRecovery);
  py::enum_<GpmCriterion>(m, "GpmCriterion")
      .value("OBSTACLE_DISTANCE", GpmCriterion::kObstacleDistance)
      .value("MANIPULABILITY", GpmCriterion::kManipulability);
  py::enum_<BaselineKind>(m, "BaselineKind")
      .value("PSEUDOINVERSE", BaselineKind::kPseudoinverse)
      .value("DAMPED_LEAST_SQUARES", BaselineKind::kDampedLeastSquares)
      .value("ADAPTIVE_DLS", BaselineKind::kAdaptiveDls)
      .value("GRADIENT_PROJECTION", BaselineKind::kGradientProjection)
      .value("WEIGHTED_SUM_QP", BaselineKind::kWeightedSumQp);

  // ---- task axes, references, trajectories ----
  py::class_<TaskAxes>(m, "TaskAxes", "The controlled task axes, a subset of x, y, z, rx, ry, rz (world frame).")
      .def(py::init<>(), "All six axes.")
      .def(py::init(&TaskAxes::parse), py::arg("axes"), "From text such as \"x,y,z\" (any subset, any order).")
      .def_readwrite("enabled", &TaskAxes::enabled, "Six booleans: x, y, z, rx, ry, rz.")
      .def_property_readonly("count", &TaskAxes::count)
      .def("__str__", &TaskAxes::toString)
      .def("__repr__", [](const TaskAxes& a) { return "TaskAxes('" + a.toString() + "')"; });
  py::implicitly_convertible<std::string, TaskAxes>();

  py::class_<TaskReference>(m, "TaskReference", "A desired pose (4x4) and twist [v; w] (world frame) at one instant.")
      .def(py::init([](const py::object& pose, const py::object& twist) {
             TaskReference r;
             if (!pose.is_none()) r.pose = poseArg(pose, "pose");
             if (!twist.is_none()) r.twist = vectorValue(twist, "twist", 6);
             return r;
           }),
           py::arg("pose") = py::none(), py::arg("twist") = py::none(),
           "pose: 4x4 homogeneous transform (default identity); twist: [v; w] (default 0).")
      .def_property(
          "pose", [](const TaskReference& r) { return poseArray(r.pose); },
          [](TaskReference& r, const py::handle& pose) { r.pose = poseArg(pose, "pose"); })
      .def_property(
          "twist", [](const TaskReference& r) { return Vector6d(r.twist); },
          [](TaskReference& r, const py::handle& twist) { r.twist = vectorValue(twist, "twist", 6); });

  py::class_<Trajectory>(m, "Trajectory", "End-effector poses over [0, duration].")
      .def(
          "sample",
          [](const Trajectory& trajectory, double t) {
            if (!std::isfinite(t)) throw InputError("t: expected a finite time, got " + formatNumber(t));
            return trajectory.sample(t);
          },
          py::arg("t"), "The TaskReference at time t (clamped to [0, duration]).")
      .def_property_readonly("duration", &Trajectory::duration);
  py::class_<CircleTrajectory, Trajectory>(m, "CircleTrajectory", "A circle at constant speed, orientation held.")
      .def(py::init([](const py::handle& center, double radius, double period, const py::handle& normal,
                       const py::handle& x_axis, double start_angle, bool counter_clockwise,
                       const py::handle& orientation, const std::optional<double>& duration) {
             const auto R = matrixValue(orientation, "orientation", 3, 3);
             return CircleTrajectory(vector3Arg(center, "center"), radius, period, vector3Arg(normal, "normal"),
                                     vector3Arg(x_axis, "x_axis"), start_angle, counter_clockwise,
                                     Eigen::Matrix3d(R), duration.value_or(period));
           }),
           py::arg("center"), py::arg("radius"), py::arg("period"), py::arg("normal") = Eigen::Vector3d::UnitZ(),
           py::arg("x_axis") = Eigen::Vector3d::UnitX(), py::arg("start_angle") = 0.0,
           py::arg("counter_clockwise") = true, py::arg("orientation") = Eigen::Matrix3d::Identity(),
           py::arg("duration") = py::none(),
           "center (3), radius (m), period (s), the plane's normal and x axis, the start angle from x_axis, "
           "the orientation held (3x3), duration (s; default: one period).");
  py::class_<WaypointTrajectory, Trajectory>(
      m, "WaypointTrajectory", "Timed poses; straight lines and geodesics between them with minimum-jerk timing.")
      .def(py::init([](const std::vector<double>& times, const py::sequence& poses) {
             return WaypointTrajectory(times, posesArg(poses, "poses"));
           }),
           py::arg("times"), py::arg("poses"), "times strictly increasing from 0; poses 4x4, one per time.");

  // ---- witnesses ----
  py::class_<Witness>(m, "Witness", "The nearest points of one (link shape, obstacle) pair, in the world frame.")
      .def(py::init([](const py::kwargs& kwargs) { return fromKeywords<Witness>(kwargs); }),
           "A witness with the fields given as keywords (an unknown one is an InputError).")
      .def_readwrite("link", &Witness::link, "Index into RobotModel.links.")
      .def_property("p_link_W", vector3Getter(&Witness::p_link_W), vector3Setter(&Witness::p_link_W, "p_link_W"))
      .def_property("p_obstacle_W", vector3Getter(&Witness::p_obstacle_W),
                    vector3Setter(&Witness::p_obstacle_W, "p_obstacle_W"))
      .def_property("normal_W", vector3Getter(&Witness::normal_W), vector3Setter(&Witness::normal_W, "normal_W"),
                    "Unit direction from the obstacle to the link (a step refuses another: WITNESS_NORMAL).")
      .def_readwrite("distance", &Witness::distance, "Signed (< 0 in penetration).")
      .def_property("obstacle_velocity_W", vector3Getter(&Witness::obstacle_velocity_W),
                    vector3Setter(&Witness::obstacle_velocity_W, "obstacle_velocity_W"))
      .def_readwrite("pair_id", &Witness::pair_id, "Identifies the pair across cycles.")
      .def_readwrite("other_link", &Witness::other_link, "For self-collision: the other link (-1: an obstacle).")
      .def("__repr__", [](const Witness& w) {
        return "Witness(link=" + std::to_string(w.link) + ", distance=" + formatNumber(w.distance) +
               ", pair_id=" + std::to_string(w.pair_id) + ")";
      });
  py::bind_vector<std::vector<Witness>>(m, "WitnessList", "A list of Witness held in C++ (no conversion per step).");
  py::implicitly_convertible<py::list, std::vector<Witness>>();

  // ---- options ----
  auto taskOptions = optionsClass<TaskOptions>(m, "TaskOptions", "Which frame, which axes, which gains.")
      .def_readwrite("tip_link", &TaskOptions::tip_link, "Index into model.links (-1: the model's tip).")
      .def_property("tip_offset", vector3Getter(&TaskOptions::tip_offset),
                    vector3Setter(&TaskOptions::tip_offset, "TaskOptions.tip_offset"), "Task point in the tip link frame (3).")
      .def_readwrite("axes", &TaskOptions::axes)
      .def("validate", &TaskOptions::validate, py::arg("model"), "Raises InputError naming the field when a value does not fit model.");
  rangedField(taskOptions, &TaskOptions::position_gain, ranges::kPositionGain);
  rangedField(taskOptions, &TaskOptions::orientation_gain, ranges::kOrientationGain);
  auto jointBoundOptions = optionsClass<JointBoundOptions>(m, "JointBoundOptions", "Factors and policies of the joint bounds.")
      .def_readwrite("braking", &JointBoundOptions::braking)
      .def_readwrite("recovery_time", &JointBoundOptions::recovery_time)
      .def("validate", &JointBoundOptions::validate, "Raises InputError naming the field when a value is out of range.");
  rangedField(jointBoundOptions, &JointBoundOptions::position_factor_lower, ranges::kPositionFactorLower);
  rangedField(jointBoundOptions, &JointBoundOptions::position_factor_upper, ranges::kPositionFactorUpper);
  rangedField(jointBoundOptions, &JointBoundOptions::velocity_factor, ranges::kVelocityFactor);
  rangedField(jointBoundOptions, &JointBoundOptions::acceleration_factor, ranges::kAccelerationFactor);
  auto otmmOptions = optionsClass<OtmmOptions>(m, "OtmmOptions", "Singularity avoidance by online task modification.")
      .def_readwrite("enabled", &OtmmOptions::enabled)
      .def("validate", &OtmmOptions::validate, "Raises InputError naming the field when a value is out of range.");
  rangedField(otmmOptions, &OtmmOptions::sigma_s, ranges::kOtmmSigmaS);
  rangedField(otmmOptions, &OtmmOptions::kappa, ranges::kKappa);
  rangedField(otmmOptions, &OtmmOptions::characteristic_length, ranges::kCharacteristicLength);
  auto vpcmOptions = optionsClass<VpcmOptions>(m, "VpcmOptions", "Obstacle avoidance rows (safety distance d_S, buffers sigma1 < sigma2).")
      .def_readwrite("enabled", &VpcmOptions::enabled)
      .def_readwrite("law", &VpcmOptions::law)
      .def_readwrite("max_rows", &VpcmOptions::max_rows)
      .def("reach", &VpcmOptions::reach, "d_S + sigma2: pairs farther apart get no row.")
      .def("validate", &VpcmOptions::validate, "Raises InputError naming the field when a value is out of range.");
  rangedField(vpcmOptions, &VpcmOptions::safety_distance, ranges::kSafetyDistance);
  rangedField(vpcmOptions, &VpcmOptions::sigma1, ranges::kSigma1);
  rangedField(vpcmOptions, &VpcmOptions::sigma2, ranges::kSigma2);
  rangedField(vpcmOptions, &VpcmOptions::damper_speed, ranges::kDamperSpeed);
  rangedField(vpcmOptions, &VpcmOptions::recovery_gain, ranges::kRecoveryGain);
  optionsClass<QpSettings>(m, "QpSettings", "Tolerances and iteration limit of the QP solver.")
      .def_readwrite("feasibility_tolerance", &QpSettings::feasibility_tolerance)
      .def_readwrite("dependency_tolerance", &QpSettings::dependency_tolerance)
      .def_readwrite("max_iterations", &QpSettings::max_iterations)
      .def("validate", &QpSettings::validate, "Raises InputError naming the field when a value is out of range.");
  auto controllerOptions = optionsClass<ControllerOptions>(m, "ControllerOptions",
                                  "Parameters of the method's step (validated by validate(model) and by Controller).")
      .def_readwrite("task", &ControllerOptions::task)
      .def_readwrite("bounds", &ControllerOptions::bounds)
      .def_readwrite("otmm", &ControllerOptions::otmm)
      .def_readwrite("vpcm", &ControllerOptions::vpcm)
      .def_readwrite("weights", &ControllerOptions::weights, "Diagonal of W (m, > 0); empty: identity.")
      .def_readwrite("linear_cost", &ControllerOptions::linear_cost, "phi (m); empty: none.")
      .def_readwrite("escapable_singularities", &ControllerOptions::escapable_singularities)
      .def_readwrite("escape_radius", &ControllerOptions::escape_radius)
      .def_readwrite("task_relaxation_weight", &ControllerOptions::task_relaxation_weight)
      .def_readwrite("obstacle_softening_weight", &ControllerOptions::obstacle_softening_weight)
      .def_readwrite("warm_start", &ControllerOptions::warm_start)
      .def_readwrite("default_jerk_limit", &ControllerOptions::default_jerk_limit,
                     "irk's default jerk limit (half the acceleration limit per step) on joints without one; False: none.")
      .def_readwrite("qp", &ControllerOptions::qp)
      .def("validate", &ControllerOptions::validate, py::arg("model"),
           "Raises InputError naming the field (ControllerOptions.vpcm.sigma2: ...) when a value is out of range or does not fit model.");
  rangedField(controllerOptions, &ControllerOptions::dt, ranges::kDt);
  rangedField(controllerOptions, &ControllerOptions::joint_centering_gain, ranges::kJointCenteringGain);
  auto baselineOptions = optionsClass<BaselineOptions>(m, "BaselineOptions", "What only the baselines have.")
      .def_readwrite("clip_to_bounds", &BaselineOptions::clip_to_bounds)
      .def_readwrite("gpm_criterion", &BaselineOptions::gpm_criterion)
      .def("validate", &BaselineOptions::validate, "Raises InputError naming the field when a value is out of range.");
  rangedField(baselineOptions, &BaselineOptions::damping, ranges::kDamping);
  rangedField(baselineOptions, &BaselineOptions::max_damping, ranges::kMaxDamping);
  rangedField(baselineOptions, &BaselineOptions::sigma_s, ranges::kBaselineSigmaS);
  rangedField(baselineOptions, &BaselineOptions::pinv_tolerance, ranges::kPinvTolerance);
  rangedField(baselineOptions, &BaselineOptions::gpm_gain, ranges::kGpmGain);
  rangedField(baselineOptions, &BaselineOptions::influence_distance, ranges::kInfluenceDistance);
  rangedField(baselineOptions, &BaselineOptions::task_weight, ranges::kTaskWeight);
  rangedField(baselineOptions, &BaselineOptions::velocity_weight, ranges::kVelocityWeight);
  rangedField(baselineOptions, &BaselineOptions::obstacle_weight, ranges::kObstacleWeight);
  m.def(
      "option_ranges",
      [] {
        py::list out;
        for (const OptionRange* r : optionRanges()) {
          out.append(py::dict(py::arg("name") = r->name, py::arg("file_key") = r->file_key, py::arg("lo") = r->lo,
                              py::arg("hi") = r->hi));
        }
        return out;
      },
      "The range of every number option a scenario file sets, both ends included: a list of dicts (name: the "
      "field, 'ControllerOptions.dt'; file_key: its key in a scenario file, 'controller.dt'; lo; hi). The setters, "
      "validate() and the file reader all refuse a value outside, in one text.");

  // ---- results ----
  py::class_<JointBounds>(m, "JointBounds", "The box lower <= qdot <= upper of one step, and where each side comes from.")
      .def_readonly("lower", &JointBounds::lower)
      .def_readonly("upper", &JointBounds::upper)
      .def_readonly("lower_source", &JointBounds::lower_source)
      .def_readonly("upper_source", &JointBounds::upper_source)
      .def_readonly("state", &JointBounds::state)
      .def("all_inside", &JointBounds::allInside, "True when every joint is INSIDE its limits.");

  py::class_<StepResult>(m, "StepResult", "Everything a step reports.")
      .def_readonly("status", &StepResult::status)
      .def_readonly("invalid_input", &StepResult::invalid_input, "With INVALID_INPUT: the input refused (NONE when OK).")
      .def_readonly("invalid_index", &StepResult::invalid_index,
                    "Its entry: the joint (Q, QDOT_PREV), the witness (WITNESS_*) or the component (REFERENCE_*); -1 when OK.")
      .def_property_readonly(
          "invalid_input_text", [](const StepResult& r) { return describeInvalidInput(r.invalid_input, r.invalid_index); },
          "What was refused and what it should be ('witnesses[0].normal_W: expected a finite unit vector ...'); '' when OK.")
      .def_readonly("rung", &StepResult::rung)
      .def_readonly("binding", &StepResult::binding, "BindingFamily flags.")
      .def_property_readonly("binding_families", [](const StepResult& r) { return bindingNames(r.binding); },
                             "The binding families by name ('position', 'obstacle', ...).")
      .def_readonly("qdot", &StepResult::qdot, "The command (m), always finite.")
      .def_readonly("task_velocity", &StepResult::task_velocity)
      .def_readonly("task_velocity_modified", &StepResult::task_velocity_modified)
      .def_readonly("pose_error", &StepResult::pose_error)
      .def_readonly("position_error", &StepResult::position_error)
      .def_readonly("orientation_error", &StepResult::orientation_error)
      .def_readonly("task_residual", &StepResult::task_residual)
      .def_readonly("sigma_min", &StepResult::sigma_min)
      .def_readonly("singular_directions", &StepResult::singular_directions)
      .def_readonly("obstacle_rows", &StepResult::obstacle_rows)
      .def_readonly("rows", &StepResult::rows)
      .def_readonly("qp_iterations", &StepResult::qp_iterations)
      .def_readonly("qp_status", &StepResult::qp_status)
      .def_readonly("min_distance", &StepResult::min_distance)
      .def_readonly("limits_recovering", &StepResult::limits_recovering)
      .def_readonly("solve_time_us", &StepResult::solve_time_us)
      .def("__repr__", [](const StepResult& r) {
        const std::string refused = describeInvalidInput(r.invalid_input, r.invalid_index);
        return std::string("StepResult(rung=") + to_string(r.rung) + ", status=" + to_string(r.status) +
               (refused.empty() ? "" : " (" + refused + ")") + ", binding=" + bindingToString(r.binding) + ")";
      });

  // ---- controllers ----
  py::class_<VelocityController>(m, "VelocityController", "The interface the method and every baseline share.")
      .def("step", &step, py::arg("q"), py::arg("qdot_prev"), py::arg("reference"),
           py::arg("witnesses") = std::vector<Witness>{}, kStepDoc)
      .def(
          "reset",
          [](VelocityController& c) {
            py::gil_scoped_release release;
            const std::lock_guard<std::mutex> guard(objectLock(&c));
            c.reset();
          },
          "Forgets state carried between steps (latches, warm start).")
      .def_property_readonly("name", &VelocityController::name)
      .def_property_readonly("num_joints", &numJoints);
  py::class_<Controller, VelocityController>(
      m, "Controller",
      "The method: the task as a hard equality after OTMM, joint bounds, VPCM and escape rows in one QP,\n"
      "with the fallback ladder HARD -> TASK_RELAXED -> OBSTACLES_SOFTENED -> BRAKE.\n"
      "After the first step, step() allocates nothing in C++.")
      .def(py::init<const RobotModel&, const ControllerOptions&>(), py::arg("model"),
           py::arg("options") = ControllerOptions{}, py::keep_alive<1, 2>(),
           "Raises InputError when options.validate(model) fails.")
      .def_property_readonly("options", &Controller::options, py::return_value_policy::copy)
      .def_property_readonly(
          "joint_bounds",
          [](const Controller& c) {
            py::gil_scoped_release release;
            const std::lock_guard<std::mutex> guard(objectLock(static_cast<const VelocityController*>(&c)));
            return JointBounds(c.jointBounds());
          },
          "The joint box of the last step.");
  py::class_<BaselineController, VelocityController>(m, "BaselineController",
                                                     "A baseline: pseudoinverse, DLS, adaptive DLS, gradient "
                                                     "projection or the weighted-sum QP.")
      .def(py::init<const RobotModel&, BaselineKind, const ControllerOptions&, const BaselineOptions&>(),
           py::arg("model"), py::arg("kind"), py::arg("options") = ControllerOptions{},
           py::arg("baseline_options") = BaselineOptions{}, py::keep_alive<1, 2>(),
           "Delta t, the task and the joint bounds come from options; raises InputError when they do not validate.");
  // Benchmark support (bench/python/step_overhead.py): n steps in a C++ loop, each from the last
  // command, as the Python loop it is compared with does; the seconds they took.
  m.def(
      "_time_cpp_steps",
      [](VelocityController& controller, const py::handle& q, const py::handle& qdot_prev,
         const TaskReference& reference, const std::vector<Witness>& witnesses, long n) {
        Eigen::VectorXd qdot = vectorValue(qdot_prev, "qdot_prev", numJoints(controller));
        const Eigen::VectorXd q_value = vectorValue(q, "q", numJoints(controller));
        py::gil_scoped_release release;
        const std::lock_guard<std::mutex> guard(objectLock(&controller));
        const auto start = std::chrono::steady_clock::now();
        for (long k = 0; k < n; ++k) qdot = controller.step(q_value, qdot, reference, witnesses).qdot;
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      },
      py::arg("controller"), py::arg("q"), py::arg("qdot_prev"), py::arg("reference"), py::arg("witnesses"),
      py::arg("n"));
  m.def(
      "make_controller",
      [](const RobotModel& model, const std::string& name, const ControllerOptions& options,
         const BaselineOptions& baseline_options) { return makeController(model, name, options, baseline_options); },
      py::arg("model"), py::arg("name"), py::arg("options") = ControllerOptions{},
      py::arg("baseline_options") = BaselineOptions{}, py::keep_alive<0, 1>(),
      "The method or a baseline by name: irk, irk_plain, pinv, dls, adaptive_dls, gpm_obstacle, "
      "gpm_manipulability, weighted_sum.");
}

}  // namespace irk::python
