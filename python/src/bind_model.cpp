// RobotModel and its joints, links and collision elements; forward kinematics and Jacobians.

#include "common.hpp"

#include "irk/kinematics.hpp"
#include "irk/scenario/joint_limits_file.hpp"

namespace irk::python {

namespace {

// A KinematicsData with the model it was sized from (kept alive by Python).
struct Kinematics {
  explicit Kinematics(const RobotModel& m) : model(&m), data(m) {}
  const RobotModel* model;
  KinematicsData data;
  void update(const py::handle& q) {
    py::array_t<double, py::array::c_style> keep;  // q's buffer while it is read
    forwardKinematics(*model, data, vectorArg(q, "q", model->numJoints(), keep));
  }
  void requireValid() const {
    if (!data.valid()) throw InputError("Kinematics: call update(q) first");
  }
};

ModelOptions modelOptions(const py::object& base, const py::object& tip, const py::object& acceleration_limits,
                          const py::object& jerk_limits, const py::object& velocity_limits,
                          const py::object& package_paths, const py::object& joint_limits,
                          const py::object& mesh_base_dir, bool require_mesh_files) {
  ModelOptions options;
  if (!base.is_none()) options.base_link = base.cast<std::string>();
  if (!tip.is_none()) options.tip_link = tip.cast<std::string>();
  auto limits = [](const py::object& object, const char* name) {
    std::map<std::string, double> out;
    if (object.is_none()) return out;
    if (!py::isinstance<py::dict>(object)) {
      throw InputError(std::string(name) + ": expected a dict of joint name -> limit");
    }
    for (const auto& [key, value] : object.cast<py::dict>()) {
      const std::string joint = py::str(key);
      if (!py::isinstance<py::float_>(value) && !py::isinstance<py::int_>(value)) {
        throw InputError(std::string(name) + "['" + joint + "']: expected a number, got " +
                         std::string(py::str(py::repr(value))));
      }
      out[joint] = value.cast<double>();
    }
    return out;
  };
  options.acceleration_limits = limits(acceleration_limits, "acceleration_limits");
  options.jerk_limits = limits(jerk_limits, "jerk_limits");
  options.velocity_limits = limits(velocity_limits, "velocity_limits");
  options.package_paths = pathListArg(package_paths);
  if (!mesh_base_dir.is_none()) options.mesh_base_dir = pathArg(mesh_base_dir);
  options.require_mesh_files = require_mesh_files;
  // A joint_limits.yaml adds to (and is checked against) the dicts' limits, as in scenario files.
  // What the file says and irk does not apply comes as a Python warning, a note each.
  if (!joint_limits.is_none()) {
    for (const std::string& note : readJointLimitsFile(pathArg(joint_limits), options)) {
      if (PyErr_WarnEx(PyExc_UserWarning, note.c_str(), 1) != 0) throw py::error_already_set();
    }
  }
  return options;
}

// frameJacobian, pointJacobian or pointJacobianWorld, into a new rows x m array.
using JacobianFunction = void (*)(const RobotModel&, const KinematicsData&, int, const Eigen::Vector3d&,
                                  Eigen::Ref<Eigen::MatrixXd>);
py::array_t<double> jacobian(const RobotModel& model, const KinematicsData& data, int rows, int link,
                             const Eigen::Vector3d& point, JacobianFunction function) {
  py::array_t<double, py::array::f_style> out({rows, model.numJoints()});
  Eigen::Map<Eigen::MatrixXd> J(out.mutable_data(), rows, model.numJoints());
  function(model, data, link, point, J);
  return out;
}

const char* kFromUrdfDoc = R"doc(Loads a robot arm's chain from a URDF file.

path: the URDF file (str or os.PathLike).
base, tip: the chain's base and tip links (default: the URDF's root, and the single tip of the
    actuated chain; with several tips the error lists them).
acceleration_limits, jerk_limits: dict joint name -> limit (> 0); URDF has neither.
velocity_limits: dict joint name -> limit that tightens the URDF's.
package_paths: folders searched for package://NAME/... (each holds a folder NAME).
joint_limits: a joint_limits.yaml (MoveIt's format) whose limits are added.
mesh_base_dir: where relative mesh paths resolve (default: the URDF's folder).
require_mesh_files: a mesh that does not resolve is an error (default True).

Raises irk.InputError naming the file, the element and the value.)doc";

}  // namespace

void bindModel(py::module_& m) {
  py::enum_<JointType>(m, "JointType", "Kind of an actuated joint.")
      .value("REVOLUTE", JointType::kRevolute)
      .value("CONTINUOUS", JointType::kContinuous)
      .value("PRISMATIC", JointType::kPrismatic);
  py::enum_<GeometryType>(m, "GeometryType", "Shape kind of a URDF collision element.")
      .value("SPHERE", GeometryType::kSphere)
      .value("BOX", GeometryType::kBox)
      .value("CYLINDER", GeometryType::kCylinder)
      .value("MESH", GeometryType::kMesh);

  py::class_<JointLimits>(m, "JointLimits",
                          "Limits of one joint: rad (rad/s, rad/s^2, rad/s^3) or m; inf where there is none.")
      .def_readonly("lower", &JointLimits::lower)
      .def_readonly("upper", &JointLimits::upper)
      .def_readonly("velocity", &JointLimits::velocity)
      .def_readonly("effort", &JointLimits::effort,
                    "max |torque| or |force|: inf when the URDF gives effort=\"0\" (ROS-Industrial's \"unknown\") or no "
                    "<limit>; irk commands velocities and uses no effort limit")
      .def_readonly("acceleration", &JointLimits::acceleration)
      .def_readonly("jerk", &JointLimits::jerk)
      .def("__repr__", [](const JointLimits& l) {
        return "JointLimits(lower=" + formatNumber(l.lower) + ", upper=" + formatNumber(l.upper) +
               ", velocity=" + formatNumber(l.velocity) + ", acceleration=" + formatNumber(l.acceleration) +
               ", jerk=" + formatNumber(l.jerk) + ")";
      });

  py::class_<Joint>(m, "Joint", "One actuated joint of the chain, in chain order (joint i moves body i).")
      .def_readonly("name", &Joint::name)
      .def_readonly("type", &Joint::type)
      .def_property_readonly("axis", [](const Joint& j) { return Eigen::Vector3d(j.axis); },
                             "Unit axis in the joint frame.")
      .def_property_readonly("X_parent_joint", [](const Joint& j) { return poseArray(j.X_parent_joint); },
                             "4x4 pose of the joint frame (at q = 0) in the frame of the body before it.")
      .def_readonly("limits", &Joint::limits)
      .def("has_position_limits", &Joint::hasPositionLimits, "True when the joint has finite position limits.")
      .def("__repr__", [](const Joint& j) { return "Joint('" + j.name + "', " + to_string(j.type) + ")"; });

  py::class_<CollisionElement>(m, "CollisionElement", "One URDF <collision> element, in its link's frame.")
      .def_readonly("name", &CollisionElement::name)
      .def_readonly("type", &CollisionElement::type)
      .def_property_readonly("X_link_geometry", [](const CollisionElement& c) { return poseArray(c.X_link_geometry); })
      .def_property_readonly("size", [](const CollisionElement& c) { return Eigen::Vector3d(c.size); },
                             "sphere: (r, 0, 0); box: full sizes; cylinder: (r, length, 0) along z.")
      .def_readonly("mesh_uri", &CollisionElement::mesh_uri)
      .def_readonly("mesh_path", &CollisionElement::mesh_path)
      .def_property_readonly("mesh_scale", [](const CollisionElement& c) { return Eigen::Vector3d(c.mesh_scale); })
      .def("__repr__", [](const CollisionElement& c) {
        return "CollisionElement('" + c.name + "', " + to_string(c.type) + ")";
      });

  py::class_<Link>(m, "Link", "A link carried by the base (body -1) or by one body of the chain.")
      .def_readonly("name", &Link::name)
      .def_readonly("body", &Link::body)
      .def_property_readonly("X_body_link", [](const Link& l) { return poseArray(l.X_body_link); })
      .def_readonly("collisions", &Link::collisions)
      .def("__repr__", [](const Link& l) {
        return "Link('" + l.name + "', body=" + std::to_string(l.body) + ", collisions=" +
               std::to_string(l.collisions.size()) + ")";
      });

  py::class_<RobotModel>(m, "RobotModel",
                         "The immutable kinematic chain of a robot arm, loaded from URDF.\n\n"
                         "World frame = the base link's frame; twists and Jacobians are [linear; angular].")
      .def_static(
          "from_urdf",
          [](const py::object& path, const py::object& base, const py::object& tip, const py::object& acc,
             const py::object& jerk, const py::object& vel, const py::object& packages, const py::object& joint_limits,
             const py::object& mesh_base_dir, bool require_mesh_files) {
            return RobotModel::fromUrdfFile(pathArg(path), modelOptions(base, tip, acc, jerk, vel, packages,
                                                                        joint_limits, mesh_base_dir,
                                                                        require_mesh_files));
          },
          py::arg("path"), py::kw_only(), py::arg("base") = py::none(), py::arg("tip") = py::none(),
          py::arg("acceleration_limits") = py::none(), py::arg("jerk_limits") = py::none(),
          py::arg("velocity_limits") = py::none(), py::arg("package_paths") = py::none(),
          py::arg("joint_limits") = py::none(), py::arg("mesh_base_dir") = py::none(),
          py::arg("require_mesh_files") = true, kFromUrdfDoc)
      .def_static(
          "from_urdf_string",
          [](const std::string& xml, const py::object& base, const py::object& tip, const py::object& acc,
             const py::object& jerk, const py::object& vel, const py::object& packages, const py::object& joint_limits,
             const py::object& mesh_base_dir, bool require_mesh_files, const std::string& source_name) {
            return RobotModel::fromUrdfString(xml,
                                              modelOptions(base, tip, acc, jerk, vel, packages, joint_limits,
                                                           mesh_base_dir, require_mesh_files),
                                              source_name);
          },
          py::arg("xml"), py::kw_only(), py::arg("base") = py::none(), py::arg("tip") = py::none(),
          py::arg("acceleration_limits") = py::none(), py::arg("jerk_limits") = py::none(),
          py::arg("velocity_limits") = py::none(), py::arg("package_paths") = py::none(),
          py::arg("joint_limits") = py::none(), py::arg("mesh_base_dir") = py::none(),
          py::arg("require_mesh_files") = true, py::arg("source_name") = "<urdf string>",
          "Loads URDF text; source_name stands for the file in error messages. Options as from_urdf.")
      .def_property_readonly("name", &RobotModel::name, "The robot's name attribute.")
      .def_property_readonly("source", &RobotModel::source, "The URDF file (or the source name of a string).")
      .def_property_readonly("num_joints", &RobotModel::numJoints, "m, the size of q.")
      .def_property_readonly("joints", &RobotModel::joints, "The actuated joints, base to tip (copies).")
      .def_property_readonly("links", &RobotModel::links, "The modelled links, in URDF tree order (copies).")
      .def_property_readonly("joint_names",
                             [](const RobotModel& model) {
                               std::vector<std::string> names;
                               for (const Joint& j : model.joints()) names.push_back(j.name);
                               return names;
                             })
      .def_property_readonly("link_names",
                             [](const RobotModel& model) {
                               std::vector<std::string> names;
                               for (const Link& l : model.links()) names.push_back(l.name);
                               return names;
                             })
      .def_property_readonly("unmodelled_links", &RobotModel::unmodelledLinks)
      .def_property_readonly("base_link", &RobotModel::baseLink, "Index of the base link in links.")
      .def_property_readonly("tip_link", &RobotModel::tipLink, "Index of the tip link in links.")
      .def("link_index", &RobotModel::requireLink, py::arg("name"),
           "Index of a link in links; raises InputError listing the links for an unknown name.")
      .def("joint_index", &RobotModel::jointIndex, py::arg("name"), "Index of a joint in joints, or -1.")
      .def_property_readonly("lower_position_limits", &RobotModel::lowerPositionLimits)
      .def_property_readonly("upper_position_limits", &RobotModel::upperPositionLimits)
      .def_property_readonly("velocity_limits", &RobotModel::velocityLimits)
      .def_property_readonly("acceleration_limits", &RobotModel::accelerationLimits)
      .def_property_readonly("jerk_limits", &RobotModel::jerkLimits)
      .def("neutral_configuration", &RobotModel::neutralConfiguration,
           "Each joint at 0, or at the middle of its range when 0 is outside it.")
      .def(
          "joints_outside_limits",
          [](const RobotModel& model, const py::handle& q) {
            return model.jointsOutsideLimits(vectorValue(q, "q", model.numJoints()));
          },
          py::arg("q"), "Names of the joints whose position in q lies outside its limits.")
      .def(
          "link_pose",
          [](const RobotModel& model, const py::handle& q, const py::handle& link) {
            Kinematics k(model);
            k.update(q);
            return poseArray(linkPose(k.data, linkArg(model, link)));
          },
          py::arg("q"), py::arg("link"), "4x4 pose in the world frame of a link (name or index) at q.")
      .def(
          "link_poses",
          [](const RobotModel& model, const py::handle& q) {
            Kinematics k(model);
            k.update(q);
            const auto& poses = k.data.linkPoses();
            py::array_t<double> out({static_cast<py::ssize_t>(poses.size()), py::ssize_t{4}, py::ssize_t{4}});
            auto a = out.mutable_unchecked<3>();
            for (std::size_t l = 0; l < poses.size(); ++l) {
              for (int r = 0; r < 4; ++r) {
                for (int c = 0; c < 4; ++c) a(static_cast<py::ssize_t>(l), r, c) = poses[l].matrix()(r, c);
              }
            }
            return out;
          },
          py::arg("q"), "The poses of every link at q, an array of shape (len(links), 4, 4).")
      .def(
          "frame_jacobian",
          [](const RobotModel& model, const py::handle& q, const py::handle& link, const py::handle& offset) {
            Kinematics k(model);
            k.update(q);
            return jacobian(model, k.data, 6, linkArg(model, link), vector3Arg(offset, "offset"), &frameJacobian);
          },
          py::arg("q"), py::arg("link"), py::arg("offset") = Eigen::Vector3d::Zero(),
          "6 x m geometric Jacobian [linear; angular] in the world frame of the frame on `link` at `offset` "
          "(in the link frame).")
      .def(
          "point_jacobian",
          [](const RobotModel& model, const py::handle& q, const py::handle& link, const py::handle& point) {
            Kinematics k(model);
            k.update(q);
            return jacobian(model, k.data, 3, linkArg(model, link), vector3Arg(point, "point"), &pointJacobian);
          },
          py::arg("q"), py::arg("link"), py::arg("point") = Eigen::Vector3d::Zero(),
          "3 x m Jacobian in the world frame of a point on `link` (given in the link frame).")
      .def("__repr__", [](const RobotModel& model) {
        return "RobotModel('" + model.name() + "', joints=" + std::to_string(model.numJoints()) +
               ", links=" + std::to_string(model.links().size()) + ")";
      });

  py::class_<Kinematics>(m, "Kinematics",
                         "A kinematics workspace for one model, for loops that should not allocate: "
                         "update(q), then read poses and Jacobians.")
      .def(py::init<const RobotModel&>(), py::arg("model"), py::keep_alive<1, 2>(), "A workspace sized for model.")
      .def("update", &Kinematics::update, py::arg("q"), "Forward kinematics at q.")
      .def_property_readonly("q", [](const Kinematics& k) { return Eigen::VectorXd(k.data.q()); })
      .def(
          "link_pose",
          [](const Kinematics& k, const py::handle& link) {
            k.requireValid();
            return poseArray(linkPose(k.data, linkArg(*k.model, link)));
          },
          py::arg("link"), "4x4 pose in the world frame of a link (name or index) at the last update.")
      .def_property_readonly("joint_axes", [](const Kinematics& k) { return Eigen::Matrix3Xd(k.data.jointAxes()); },
                             "3 x m: the world-frame axis of each joint.")
      .def_property_readonly("joint_origins",
                             [](const Kinematics& k) { return Eigen::Matrix3Xd(k.data.jointOrigins()); })
      .def(
          "frame_jacobian",
          [](const Kinematics& k, const py::handle& link, const py::handle& offset) {
            k.requireValid();
            return jacobian(*k.model, k.data, 6, linkArg(*k.model, link), vector3Arg(offset, "offset"), &frameJacobian);
          },
          py::arg("link"), py::arg("offset") = Eigen::Vector3d::Zero(),
          "6 x m Jacobian [linear; angular] of the frame on link at offset (link frame), at the last update.")
      .def(
          "point_jacobian",
          [](const Kinematics& k, const py::handle& link, const py::handle& point) {
            k.requireValid();
            return jacobian(*k.model, k.data, 3, linkArg(*k.model, link), vector3Arg(point, "point"), &pointJacobian);
          },
          py::arg("link"), py::arg("point") = Eigen::Vector3d::Zero(),
          "3 x m Jacobian of a point on link (given in the link frame), at the last update.")
      .def(
          "point_jacobian_world",
          [](const Kinematics& k, const py::handle& link, const py::handle& point) {
            k.requireValid();
            return jacobian(*k.model, k.data, 3, linkArg(*k.model, link), vector3Arg(point, "point"), &pointJacobianWorld);
          },
          py::arg("link"), py::arg("point"), "As point_jacobian, the point given in the world frame.");
}

}  // namespace irk::python
