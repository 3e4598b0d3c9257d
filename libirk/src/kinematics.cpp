#include "irk/kinematics.hpp"

#include <string>

#include "irk/errors.hpp"

namespace irk {

KinematicsData::KinematicsData(const RobotModel& model)
    : q_(Eigen::VectorXd::Zero(model.numJoints())),
      X_W_body_(model.joints().size(), Eigen::Isometry3d::Identity()),
      X_W_link_(model.links().size(), Eigen::Isometry3d::Identity()),
      axis_W_(Eigen::Matrix3Xd::Zero(3, model.numJoints())),
      origin_W_(Eigen::Matrix3Xd::Zero(3, model.numJoints())) {
  for (const Joint& joint : model.joints()) {
    int index = -1;
    double sign = 1.0;
    for (int k = 0; k < 3; ++k) {
      if (std::abs(std::abs(joint.axis[k]) - 1.0) == 0.0) {
        index = k;
        sign = joint.axis[k] > 0 ? 1.0 : -1.0;
      }
    }
    axis_index_.push_back(index);
    axis_sign_.push_back(sign);
    origin_rotation_is_identity_.push_back(joint.X_parent_joint.linear().isIdentity(0.0));
  }
}

bool KinematicsData::fits(const RobotModel& model) const {
  return q_.size() == model.numJoints() && X_W_link_.size() == model.links().size();
}

namespace {

void checkFits(const RobotModel& model, const KinematicsData& data) {
  if (!data.fits(model)) {
    throw InputError("KinematicsData: expected data sized for " + model.source() + " (" +
                     std::to_string(model.numJoints()) + " joints, " +
                     std::to_string(model.links().size()) + " links), got data of another model");
  }
}

void checkLink(const RobotModel& model, int link) {
  if (link < 0 || link >= static_cast<int>(model.links().size())) {
    throw InputError("link index: expected 0.." + std::to_string(model.links().size() - 1) +
                     ", got " + std::to_string(link));
  }
}

// A point of a Jacobian: a NaN or an infinity would fill the Jacobian with NaN without a word.
void checkPoint(const Eigen::Vector3d& p, const char* name) {
  if (!p.allFinite()) {
    throw InputError(std::string(name) + ": expected a finite point, got " + formatPoint(p));
  }
}

void checkJacobian(const Eigen::Ref<Eigen::MatrixXd>& J, int rows, int cols) {
  if (J.rows() != rows || J.cols() != cols) {
    throw InputError("Jacobian: expected a " + std::to_string(rows) + "x" + std::to_string(cols) +
                     " matrix, got " + std::to_string(J.rows()) + "x" + std::to_string(J.cols()));
  }
}

// R ← R·Rot(e_k, θ) for a coordinate axis e_k: only two columns change.
void rotateAboutCoordinateAxis(Eigen::Ref<Eigen::Matrix3d> R, int k, double theta) {
  const double s = std::sin(theta);
  const double c = std::cos(theta);
  const int a = (k + 1) % 3;  // Rot(e_k) turns column a towards column b
  const int b = (k + 2) % 3;
  const Eigen::Vector3d col_a = R.col(a);
  R.col(a) = c * col_a + s * R.col(b);
  R.col(b) = c * R.col(b) - s * col_a;
}

// Rotation about the unit axis a by angle θ (Rodrigues).
Eigen::Matrix3d axisRotation(const Eigen::Vector3d& a, double theta) {
  const double s = std::sin(theta);
  const double c = std::cos(theta);
  const double t = 1.0 - c;
  Eigen::Matrix3d R;
  R << t * a.x() * a.x() + c, t * a.x() * a.y() - s * a.z(), t * a.x() * a.z() + s * a.y(),
      t * a.x() * a.y() + s * a.z(), t * a.y() * a.y() + c, t * a.y() * a.z() - s * a.x(),
      t * a.x() * a.z() - s * a.y(), t * a.y() * a.z() + s * a.x(), t * a.z() * a.z() + c;
  return R;
}

// Writes the 3×m translational columns for a world point carried by `body` into J (rows 0..2), and
// the angular ones into rows 3..5 when `angular` is set.
void fillColumns(const RobotModel& model, const KinematicsData& data, int body,
                 const Eigen::Vector3d& p_W, Eigen::Ref<Eigen::MatrixXd> J, bool angular) {
  // Every entry once: the joints past `body` do not move it (zero columns), a prismatic joint
  // does not turn it (zero angular rows).
  J.rightCols(J.cols() - (body + 1)).setZero();
  const auto& joints = model.joints();
  for (int j = 0; j <= body; ++j) {
    const Eigen::Vector3d z = data.jointAxes().col(j);
    if (joints[j].type == JointType::kPrismatic) {
      J.block<3, 1>(0, j) = z;
      if (angular) J.block<3, 1>(3, j).setZero();
    } else {
      J.block<3, 1>(0, j) = z.cross(p_W - data.jointOrigins().col(j));
      if (angular) J.block<3, 1>(3, j) = z;
    }
  }
}

}  // namespace

void forwardKinematics(const RobotModel& model, KinematicsData& data,
                       const Eigen::Ref<const Eigen::VectorXd>& q) {
  if (const std::string problem = model.configurationProblem(q); !problem.empty()) throw InputError("q: " + problem);
  checkFits(model, data);
  data.q_ = q;
  const auto& joints = model.joints();
  for (int i = 0; i < model.numJoints(); ++i) {
    const Joint& joint = joints[i];
    Eigen::Isometry3d& X_W_body = data.X_W_body_[i];
    if (i == 0) {
      X_W_body = joint.X_parent_joint;
    } else if (data.origin_rotation_is_identity_[i]) {
      X_W_body.linear() = data.X_W_body_[i - 1].linear();
      X_W_body.translation().noalias() =
          data.X_W_body_[i - 1].linear() * joint.X_parent_joint.translation() +
          data.X_W_body_[i - 1].translation();
    } else {
      X_W_body.linear().noalias() = data.X_W_body_[i - 1].linear() * joint.X_parent_joint.linear();
      X_W_body.translation().noalias() =
          data.X_W_body_[i - 1].linear() * joint.X_parent_joint.translation() +
          data.X_W_body_[i - 1].translation();
    }
    // X_W_body is now the joint frame at q_i = 0; its axis and origin do not change with q_i.
    data.axis_W_.col(i).noalias() = X_W_body.linear() * joint.axis;
    data.origin_W_.col(i) = X_W_body.translation();
    if (joint.type == JointType::kPrismatic) {
      X_W_body.translation() += data.axis_W_.col(i) * q[i];
    } else if (data.axis_index_[i] >= 0) {
      rotateAboutCoordinateAxis(X_W_body.linear(), data.axis_index_[i], data.axis_sign_[i] * q[i]);
    } else {
      const Eigen::Matrix3d R_joint = X_W_body.linear() * axisRotation(joint.axis, q[i]);
      X_W_body.linear() = R_joint;
    }
  }
  const auto& links = model.links();
  for (std::size_t k = 0; k < links.size(); ++k) {
    const Link& link = links[k];
    Eigen::Isometry3d& X_W_link = data.X_W_link_[k];
    if (link.body < 0) {
      X_W_link = link.X_body_link;
    } else {
      const Eigen::Isometry3d& X_W_body = data.X_W_body_[link.body];
      X_W_link.linear().noalias() = X_W_body.linear() * link.X_body_link.linear();
      X_W_link.translation().noalias() =
          X_W_body.linear() * link.X_body_link.translation() + X_W_body.translation();
    }
  }
  data.valid_ = true;
}

const Eigen::Isometry3d& linkPose(const KinematicsData& data, int link) {
  if (link < 0 || static_cast<std::size_t>(link) >= data.linkPoses().size()) {
    throw InputError("linkPose: link " + std::to_string(link) + " is not a link of the model (0.." +
                     std::to_string(static_cast<long>(data.linkPoses().size()) - 1) + ")");
  }
  return data.linkPoses()[static_cast<std::size_t>(link)];
}

void frameJacobian(const RobotModel& model, const KinematicsData& data, int link,
                   const Eigen::Vector3d& p_L, Eigen::Ref<Eigen::MatrixXd> J_W) {
  checkLink(model, link);
  checkPoint(p_L, "offset");
  checkJacobian(J_W, 6, model.numJoints());
  const Eigen::Vector3d p_W = data.linkPoses()[link] * p_L;
  fillColumns(model, data, model.links()[link].body, p_W, J_W, true);
}

void pointJacobian(const RobotModel& model, const KinematicsData& data, int link,
                   const Eigen::Vector3d& p_L, Eigen::Ref<Eigen::MatrixXd> J_W) {
  checkLink(model, link);
  checkPoint(p_L, "point");
  pointJacobianWorld(model, data, link, data.linkPoses()[link] * p_L, J_W);
}

void pointJacobianWorld(const RobotModel& model, const KinematicsData& data, int link,
                        const Eigen::Vector3d& p_W, Eigen::Ref<Eigen::MatrixXd> J_W) {
  checkLink(model, link);
  checkPoint(p_W, "point");
  checkJacobian(J_W, 3, model.numJoints());
  fillColumns(model, data, model.links()[link].body, p_W, J_W, false);
}

}  // namespace irk
