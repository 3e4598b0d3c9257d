#pragma once
/// @file
/// Forward kinematics and Jacobians of a RobotModel, written into a pre-sized KinematicsData.
///
/// Conventions: the world frame W is the base link's frame; twists and Jacobians are
/// [linear; angular] and expressed in W. None of these functions allocates on the heap.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "irk/model.hpp"

namespace irk {

/// Mutable workspace for kinematics, sized once from a model.
class KinematicsData {
 public:
  explicit KinematicsData(const RobotModel& model);

  /// The configuration of the last forwardKinematics call (size m).
  const Eigen::VectorXd& q() const { return q_; }
  /// Pose of every link of model.links() in W, valid after forwardKinematics.
  const std::vector<Eigen::Isometry3d>& linkPoses() const { return X_W_link_; }
  /// World-frame axis (column i, unit) and origin of joint i after forwardKinematics.
  const Eigen::Matrix3Xd& jointAxes() const { return axis_W_; }
  const Eigen::Matrix3Xd& jointOrigins() const { return origin_W_; }
  /// Pose in W of body i (the frame that joint i moves), after forwardKinematics.
  const std::vector<Eigen::Isometry3d>& bodyPoses() const { return X_W_body_; }
  /// True once forwardKinematics has run.
  bool valid() const { return valid_; }
  /// True when this data was sized from a model with this many joints and links.
  bool fits(const RobotModel& model) const;

 private:
  friend void forwardKinematics(const RobotModel&, KinematicsData&,
                                const Eigen::Ref<const Eigen::VectorXd>&);
  Eigen::VectorXd q_;
  std::vector<Eigen::Isometry3d> X_W_body_;
  std::vector<Eigen::Isometry3d> X_W_link_;
  Eigen::Matrix3Xd axis_W_;
  Eigen::Matrix3Xd origin_W_;
  // Derived once from the model: per joint, the unit axis it turns about (0, 1, 2 for ±x, ±y, ±z,
  // −1 for a general axis) with its sign, and whether the joint origin has no rotation.
  std::vector<int> axis_index_;
  std::vector<double> axis_sign_;
  std::vector<char> origin_rotation_is_identity_;
  bool valid_ = false;
};

/// Forward kinematics of every body and link at q.
/// @param[in] model the robot.
/// @param[in,out] data sized from `model`; receives the poses.
/// @param[in] q joint positions (size m, finite).
/// @throws InputError when data does not match the model, or q is no configuration of it
///         ("q: " + RobotModel::configurationProblem(q), naming the joint of a NaN or an infinity).
void forwardKinematics(const RobotModel& model, KinematicsData& data,
                       const Eigen::Ref<const Eigen::VectorXd>& q);

/// Pose of link `link` in W. @pre forwardKinematics.
const Eigen::Isometry3d& linkPose(const KinematicsData& data, int link);

/// Geometric Jacobian (6×m, [linear; angular], in W) of the frame rigidly attached to `link` at
/// `p_L` (an offset in the link frame; the frame's velocity reference point). Columns of joints that
/// do not move the link are zero.
/// @param[out] J_W 6×m. @pre forwardKinematics. @throws InputError on a bad index or size, or a point (offset) that is not finite.
void frameJacobian(const RobotModel& model, const KinematicsData& data, int link,
                   const Eigen::Vector3d& p_L, Eigen::Ref<Eigen::MatrixXd> J_W);

/// Jacobian (3×m, in W) of the point p_L (in the link frame) rigidly attached to `link`.
/// @param[out] J_W 3×m. @pre forwardKinematics. @throws InputError on a bad index or size, or a point (offset) that is not finite.
void pointJacobian(const RobotModel& model, const KinematicsData& data, int link,
                   const Eigen::Vector3d& p_L, Eigen::Ref<Eigen::MatrixXd> J_W);

/// As pointJacobian, with the point given in W (e.g. a witness point from a distance query).
void pointJacobianWorld(const RobotModel& model, const KinematicsData& data, int link,
                        const Eigen::Vector3d& p_W, Eigen::Ref<Eigen::MatrixXd> J_W);

}  // namespace irk
