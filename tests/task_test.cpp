// Task axes, pose error and the trajectory references.

#include "irk/task.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "irk/errors.hpp"
#include "irk/rotation.hpp"
#include "support/test_support.hpp"

namespace irk {
namespace {

using test::CompareMatrices;

// The twist of a trajectory against central differences of its poses.
void expectTwistIsTheDerivative(const Trajectory& trajectory, double t) {
  const double h = 1e-6;
  const TaskReference a = trajectory.sample(t - h), b = trajectory.sample(t + h), mid = trajectory.sample(t);
  Vector6d fd;
  fd.head<3>() = (b.pose.translation() - a.pose.translation()) / (2 * h);
  fd.tail<3>() = logSO3(b.pose.linear() * a.pose.linear().transpose()) / (2 * h);
  EXPECT_TRUE(CompareMatrices(mid.twist, fd, 1e-6)) << "t = " << t;
}

TEST(Task, AxesParseAndReportErrors) {
  const TaskAxes axes = TaskAxes::parse("x, y,rz");
  EXPECT_EQ(axes.count(), 3);
  EXPECT_EQ(axes.axis(2), 5);
  EXPECT_EQ(axes.toString(), "x,y,rz");
  EXPECT_THROW(TaskAxes::parse("x,w"), InputError);
  EXPECT_THROW(TaskAxes::parse("x,x"), InputError);
  EXPECT_THROW(TaskAxes::parse(""), InputError);
}

// One reading of comma lists for every option and key: spaces around a name are dropped; an empty
// name anywhere (a ',' at either end too, which getline used to swallow), a name given twice and
// an empty list are errors that quote the list.
TEST(Task, NameListsAreReadOneWay) {
  EXPECT_EQ(splitNames(" irk ,\tdls", "--methods"), (std::vector<std::string>{"irk", "dls"}));
  EXPECT_EQ(splitNames("a", "x"), (std::vector<std::string>{"a"}));
  const auto message = [](const std::string& text) {
    try {
      splitNames(text, "--methods");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message("irk,"), "--methods 'irk,': name 2 is empty");
  EXPECT_EQ(message(",irk"), "--methods ',irk': name 1 is empty");
  EXPECT_EQ(message("a,,b"), "--methods 'a,,b': name 2 is empty");
  EXPECT_EQ(message(" "), "--methods ' ': expected at least one name, got none");
  EXPECT_EQ(message(""), "--methods '': expected at least one name, got none");
  EXPECT_EQ(message("a, b,a"), "--methods 'a, b,a': 'a' is listed twice");
  EXPECT_EQ(message(","), "--methods ',': name 1 is empty");
  EXPECT_THROW(TaskAxes::parse("x,y,"), InputError);
}

TEST(Task, PoseErrorIsTranslationAndRotationLog) {
  Eigen::Isometry3d A = Eigen::Isometry3d::Identity(), B = A;
  B.translation() << 1, 2, 3;
  B.linear() = expSO3(Eigen::Vector3d(0.1, -0.2, 0.3));
  const Vector6d e = poseError(B, A);
  EXPECT_TRUE(CompareMatrices(e.head<3>(), Eigen::Vector3d(1, 2, 3), 1e-15));
  EXPECT_TRUE(CompareMatrices(e.tail<3>(), Eigen::Vector3d(0.1, -0.2, 0.3), 1e-12));
}

TEST(Task, CircleHasTheRadiusPeriodAndDirection) {
  const CircleTrajectory circle({1.8, 0, 0}, 0.6, 12.0, Eigen::Vector3d::UnitZ(),
                                Eigen::Vector3d::UnitX(), 0.0, true, Eigen::Matrix3d::Identity(), 12.0);
  EXPECT_TRUE(CompareMatrices(circle.sample(0).pose.translation(), Eigen::Vector3d(2.4, 0, 0), 1e-12));
  // A quarter period later, counter-clockwise: the top of the circle.
  EXPECT_TRUE(CompareMatrices(circle.sample(3).pose.translation(), Eigen::Vector3d(1.8, 0.6, 0), 1e-12));
  for (double t : {0.5, 4.0, 11.0}) {
    expectTwistIsTheDerivative(circle, t);
    EXPECT_NEAR((circle.sample(t).pose.translation() - Eigen::Vector3d(1.8, 0, 0)).norm(), 0.6, 1e-12);
  }
  EXPECT_TRUE(circle.sample(13).twist.isZero());
  EXPECT_THROW(CircleTrajectory({0, 0, 0}, -1, 1, Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX(),
                                0, true, Eigen::Matrix3d::Identity(), 1),
               InputError);
}

TEST(Task, WaypointsMoveOnLinesAndGeodesicsWithBellShapedSpeed) {
  Eigen::Isometry3d A = Eigen::Isometry3d::Identity(), B = A, C = A;
  B.translation() << 0.3, 0.1, -0.2;
  B.linear() = expSO3(Eigen::Vector3d(0.0, 0.0, 1.2));
  C.translation() << 0.0, 0.4, 0.1;
  C.linear() = expSO3(Eigen::Vector3d(0.5, -0.4, 0.2)) * B.linear();
  const WaypointTrajectory path({0.0, 2.0, 5.0}, {A, B, C});
  EXPECT_DOUBLE_EQ(path.duration(), 5.0);
  EXPECT_TRUE(path.sample(2.0).pose.isApprox(B, 1e-12));
  EXPECT_TRUE(path.sample(5.0).pose.isApprox(C, 1e-12));
  for (double t : {0.3, 1.0, 1.7, 2.5, 4.2}) expectTwistIsTheDerivative(path, t);
  // At rest at every waypoint; fastest halfway (bell-shaped velocity); on the straight line.
  EXPECT_LT(path.sample(2.0).twist.norm(), 1e-12);
  EXPECT_GT(path.sample(1.0).twist.norm(), path.sample(0.5).twist.norm());
  const Eigen::Vector3d p = path.sample(0.7).pose.translation();
  EXPECT_NEAR(p.cross(B.translation()).norm(), 0.0, 1e-12);
  EXPECT_THROW(WaypointTrajectory({0.0, 1.0, 1.0}, {A, B, C}), InputError);
  EXPECT_THROW(WaypointTrajectory({0.5, 1.0}, {A, B}), InputError);
  double s, ds;
  minimumJerk(0.5, s, ds);
  EXPECT_DOUBLE_EQ(s, 0.5);
  EXPECT_DOUBLE_EQ(ds, 1.875);
}

}  // namespace
}  // namespace irk
