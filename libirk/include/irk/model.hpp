#pragma once
/// @file
/// RobotModel: the immutable kinematic chain of a robot arm, loaded from URDF.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace irk {

/// Kind of an actuated joint of the chain. Fixed joints are folded into link transforms; mimic,
/// floating and planar joints are rejected when they lie inside the chosen chain.
enum class JointType { kRevolute, kContinuous, kPrismatic };

/// "revolute", "continuous" or "prismatic".
const char* to_string(JointType type);

/// Limits of one actuated joint, in rad (rad/s, rad/s², N·m) or m (m/s, m/s², N).
struct JointLimits {
  double lower = -std::numeric_limits<double>::infinity();  ///< −inf for a continuous joint.
  double upper = std::numeric_limits<double>::infinity();   ///< +inf for a continuous joint.
  double velocity = std::numeric_limits<double>::infinity();  ///< max |q̇| > 0.
  /// max |τ|; informational (irk commands velocities). +inf for the URDF's effort="0"
  /// (ROS-Industrial's "unknown") and for a joint without <limit>.
  double effort = std::numeric_limits<double>::infinity();
  /// max |q̈| > 0. URDF has none: +inf unless supplied through ModelOptions::acceleration_limits.
  double acceleration = std::numeric_limits<double>::infinity();
  /// max |q⃛| > 0 (rad/s³ or m/s³). URDF has none: +inf unless supplied through
  /// ModelOptions::jerk_limits.
  double jerk = std::numeric_limits<double>::infinity();
};

/// One actuated joint of the chain, in chain order (joint i moves body i).
struct Joint {
  std::string name;
  JointType type = JointType::kRevolute;
  /// Unit axis in the joint frame.
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  /// Pose of this joint's frame (at q_i = 0) in the frame of body i−1 (the base frame for i = 0);
  /// the fixed joints between the two are folded in.
  Eigen::Isometry3d X_parent_joint = Eigen::Isometry3d::Identity();
  JointLimits limits;
  /// The URDF's <dynamics>: viscous damping (N·m·s/rad or N·s/m) and dry friction (N·m or N); 0
  /// when it gives none (or a negative value). Informational: the MuJoCo plant applies them.
  double damping = 0.0, friction = 0.0;
  /// True when the joint has finite position limits (never for a continuous joint).
  bool hasPositionLimits() const { return type != JointType::kContinuous; }
};

/// Shape kind of a URDF collision element.
enum class GeometryType { kSphere, kBox, kCylinder, kMesh };

/// "sphere", "box", "cylinder" or "mesh".
const char* to_string(GeometryType type);

/// One URDF <collision> element of a link, in that link's frame.
struct CollisionElement {
  std::string name;  ///< The element's name attribute; may be empty.
  GeometryType type = GeometryType::kSphere;
  Eigen::Isometry3d X_link_geometry = Eigen::Isometry3d::Identity();
  /// sphere: (radius, 0, 0); box: (x, y, z) full sizes; cylinder: (radius, length, 0), axis z.
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  std::string mesh_uri;   ///< The filename attribute as written in the URDF (mesh only).
  std::string mesh_path;  ///< Resolved path on disk (mesh only; empty when not resolved).
  Eigen::Vector3d mesh_scale = Eigen::Vector3d::Ones();
};

/// One URDF <visual> element of a link: its geometry, as a collision element's (a mesh that does
/// not resolve to a file has an empty mesh_path: visuals are drawn, never used by the controller),
/// and its material colour.
struct VisualElement {
  CollisionElement geometry;
  Eigen::Vector4d rgba = Eigen::Vector4d(0.7, 0.7, 0.72, 1.0);  ///< <material><color>, else grey.
  bool has_color = false;  ///< The URDF gave the colour.
};

/// A link rigidly attached to the base or to one body of the chain.
/// A link's URDF <inertial>, in the link's frame. Informational: the MuJoCo plant's bodies have them.
struct LinkInertial {
  double mass = 0.0;                                  ///< kg; 0 when the URDF gives none.
  Eigen::Vector3d com = Eigen::Vector3d::Zero();      ///< Centre of mass (m).
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  ///< About the centre of mass, in the link's axes (kg·m²).
};

struct Link {
  std::string name;
  /// Index of the chain joint whose motion carries this link (−1: attached to the base).
  int body = -1;
  /// Pose of the link frame in the frame of its body (joint `body` after its motion, or the base).
  Eigen::Isometry3d X_body_link = Eigen::Isometry3d::Identity();
  std::vector<CollisionElement> collisions;
  std::vector<VisualElement> visuals;
  LinkInertial inertial;
};

/// How to build a RobotModel from URDF. All fields are optional.
struct ModelOptions {
  /// Base link of the chain; its frame is the world frame. Empty: the URDF root link.
  std::string base_link;
  /// Tip link of the chain. Empty: the single tip of the actuated chain; an error lists the
  /// candidates when there are several.
  std::string tip_link;
  /// Acceleration limits by joint name (> 0). Joints of the URDF outside the chain are ignored;
  /// a name the URDF does not have is an error.
  std::map<std::string, double> acceleration_limits;
  /// Jerk limits by joint name (> 0), as acceleration_limits.
  std::map<std::string, double> jerk_limits;
  /// Velocity limits by joint name that tighten the URDF's (0 < value ≤ URDF's velocity).
  std::map<std::string, double> velocity_limits;
  /// Position limits by joint name that tighten the URDF's (finite, within its [lower, upper]; a
  /// continuous joint has none to tighten: an error).
  std::map<std::string, double> lower_position_limits, upper_position_limits;
  /// Where each override above was written, for its error: by "KIND JOINT" (KIND one of
  /// acceleration, jerk, velocity, lower_position, upper_position), e.g. "limits.yaml:
  /// joint_limits.j2.max_velocity (line 3)". An error of an override without one names the URDF.
  std::map<std::string, std::string> limit_origins;
  /// Folder against which relative mesh paths resolve. Empty: the URDF file's folder (or the
  /// current directory for a URDF given as a string).
  std::string mesh_base_dir;
  /// Extra roots searched for package://NAME/... (each root holds a folder NAME), before the
  /// ROS_PACKAGE_PATH and IRK_PACKAGE_PATH environment variables and the URDF's own ancestors.
  std::vector<std::string> package_paths;
  /// When true, a mesh that does not resolve to an existing file is an error.
  bool require_mesh_files = true;
};

/// An immutable serial kinematic chain from a base link to a tip link.
///
/// Built once from URDF; kinematics algorithms take it by const reference together with a mutable
/// KinematicsData sized from it. Twists are [linear; angular], expressed in the base (world) frame.
class RobotModel {
 public:
  /// The most actuated joints a chain may have (the QP is dense in them).
  static constexpr int kMaxJoints = 256;
  /// The deepest nesting of XML elements a URDF may have (real files have 4 or 5; the XML parser
  /// recurses once per level).
  static constexpr int kMaxXmlDepth = 64;

  /// Loads a URDF file.
  /// @throws InputError naming the file, the element and the value when the file is missing or
  ///         malformed, a link is unknown, a mesh does not resolve or limits contradict each other.
  static RobotModel fromUrdfFile(const std::string& path, const ModelOptions& options = {});

  /// Loads URDF text; `source_name` is used in error messages in place of a file path.
  /// @throws InputError as fromUrdfFile.
  static RobotModel fromUrdfString(const std::string& urdf_xml, const ModelOptions& options = {},
                                   const std::string& source_name = "<urdf string>");

  /// The robot name attribute.
  const std::string& name() const { return name_; }
  /// The file path, or the source name given for a string.
  const std::string& source() const { return source_; }

  /// Number of actuated joints m (the size of q).
  int numJoints() const { return static_cast<int>(joints_.size()); }
  /// Actuated joints in chain order, base to tip.
  const std::vector<Joint>& joints() const { return joints_; }
  /// Every link rigidly attached to the base or to a body of the chain, in URDF tree order.
  const std::vector<Link>& links() const { return links_; }
  /// Links of the URDF that are not modelled (above the base, or beyond a joint off the chain).
  const std::vector<std::string>& unmodelledLinks() const { return unmodelled_links_; }
  /// Those of unmodelledLinks() that have a <collision> element: geometry obstacles are not kept
  /// from (a gripper's fingers beyond a joint off the chain).
  const std::vector<std::string>& unmodelledCollisionLinks() const { return unmodelled_collision_links_; }

  /// Index into links() of a link, or −1 when there is none of that name.
  int linkIndex(const std::string& name) const;
  /// Index into links() of a link.
  /// @throws InputError listing the known links when there is none of that name.
  int requireLink(const std::string& name) const;
  /// Index into joints() of a joint, or −1.
  int jointIndex(const std::string& name) const;

  int baseLink() const { return base_link_; }  ///< Index of the base link in links().
  int tipLink() const { return tip_link_; }    ///< Index of the tip link in links().

  /// Position, velocity, acceleration and jerk limit vectors (size m).
  Eigen::VectorXd lowerPositionLimits() const;
  Eigen::VectorXd upperPositionLimits() const;
  Eigen::VectorXd velocityLimits() const;
  Eigen::VectorXd accelerationLimits() const;
  Eigen::VectorXd jerkLimits() const;

  /// A sample configuration: each joint at 0, or at the middle of its range when 0 is outside it.
  Eigen::VectorXd neutralConfiguration() const;

  /// Names of the joints whose position in q lies outside its limits (empty when none).
  /// @throws InputError when q has the wrong size.
  std::vector<std::string> jointsOutsideLimits(const Eigen::Ref<const Eigen::VectorXd>& q) const;

  /// What makes q no configuration of this model: "expected 7 numbers, got 5", or "item 3 (joint
  /// 'elbow'): expected a finite number, got nan" (items count from 1, as in a scenario file); ""
  /// when it is one. The one check of a configuration, whichever door it comes through (a
  /// scenario's initial_q, forward kinematics, the Python module); allocates only for a bad q.
  std::string configurationProblem(const Eigen::Ref<const Eigen::VectorXd>& q) const;

 private:
  friend class UrdfLoader;
  RobotModel() = default;

  std::string name_;
  std::string source_;
  std::vector<Joint> joints_;
  std::vector<Link> links_;
  std::vector<std::string> unmodelled_links_;
  std::vector<std::string> unmodelled_collision_links_;
  int base_link_ = 0;
  int tip_link_ = 0;
};

/// The mesh files `model` read or will read (its collision and visual elements' resolved paths, in
/// link order): inputs that no output may be, hold or replace.
std::vector<std::string> meshFiles(const RobotModel& model);

/// The options that load `model`'s chain again from its URDF with the limits it has now: its base
/// and tip links, and every joint's velocity and finite acceleration and jerk limits (to be changed
/// before loading, as irk soak and the tests do).
ModelOptions chainAndLimitOptions(const RobotModel& model);

}  // namespace irk
