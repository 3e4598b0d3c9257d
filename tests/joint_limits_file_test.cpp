#include "irk/scenario/joint_limits_file.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "irk/errors.hpp"
#include "support/test_support.hpp"

namespace irk::apps {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

class JointLimitsFile : public ::testing::Test {
 protected:
  std::string write(const std::string& text) {
    std::ofstream(path_) << text;
    return path_.string();
  }
  void TearDown() override { fs::remove(path_); }
  // One file per process: ctest runs the tests of this file in parallel processes.
  const fs::path path_ = fs::temp_directory_path() / ("irk_joint_limits_test_" + std::to_string(::getpid()) + ".yaml");
  std::string errorOf(const std::string& text) {
    ModelOptions options;
    try {
      readJointLimitsFile(write(text), options);
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  }
};

TEST_F(JointLimitsFile, ReadsMoveItStyleLimits) {
  ModelOptions options;
  readJointLimitsFile(write("joint_limits:\n"
                            "  a:\n    has_acceleration_limits: true\n    max_acceleration: 6.5\n"
                            "  b:\n    has_velocity_limits: true\n    max_velocity: 0.5\n"
                            "    has_acceleration_limits: false\n    max_acceleration: 99\n"
                            "  c:\n    has_jerk_limits: true\n    max_jerk: 3750\n"),
                      options);
  EXPECT_DOUBLE_EQ(options.jerk_limits.at("c"), 3750.0);
  EXPECT_DOUBLE_EQ(options.acceleration_limits.at("a"), 6.5);
  EXPECT_DOUBLE_EQ(options.velocity_limits.at("b"), 0.5);
  EXPECT_EQ(options.acceleration_limits.count("b"), 0u);  // has_acceleration_limits: false
}

TEST_F(JointLimitsFile, ProjectRobotsFilesLoadAndApply) {
  for (const char* robot : {"planar4", "planar6", "irk7"}) {
    ModelOptions options;
    const std::string dir = test::projectDir() + "/robots/" + robot + "/";
    readJointLimitsFile(dir + "joint_limits.yaml", options);
    const RobotModel model = RobotModel::fromUrdfFile(dir + robot + ".urdf", options);
    EXPECT_TRUE(model.accelerationLimits().allFinite()) << robot;
  }
  ModelOptions options;
  readJointLimitsFile(test::projectDir() + "/robots/planar4/joint_limits.yaml", options);
  const RobotModel four =
      RobotModel::fromUrdfFile(test::projectDir() + "/robots/planar4/planar4.urdf", options);
  EXPECT_TRUE(four.accelerationLimits().isApprox(Eigen::Vector4d(6, 7, 8, 9)));
  ModelOptions options6;
  readJointLimitsFile(test::projectDir() + "/robots/planar6/joint_limits.yaml", options6);
  const RobotModel six =
      RobotModel::fromUrdfFile(test::projectDir() + "/robots/planar6/planar6.urdf", options6);
  Eigen::VectorXd a(6);
  a << 6, 6, 8, 10, 12, 12;
  EXPECT_TRUE(six.accelerationLimits().isApprox(a));
}

TEST_F(JointLimitsFile, ErrorsNameTheKeyPathLineAndValue) {
  EXPECT_THAT(errorOf("joint_limits:\n  a:\n    max_acceleration: -2\n"),
              HasSubstr("joint_limits.a.max_acceleration (line 3): expected a finite value > 0, got -2"));
  EXPECT_THAT(errorOf("joint_limits:\n  a:\n    max_jerk: 0\n"),
              HasSubstr("joint_limits.a.max_jerk (line 3): expected a finite value > 0, got 0"));
  EXPECT_THAT(errorOf("joint_limits:\n  a:\n    max_jerk: .inf\n"),
              HasSubstr("joint_limits.a.max_jerk (line 3): expected a finite value > 0, got inf"));
  EXPECT_THAT(errorOf("joint_limits:\n  a:\n    min_jerk: 2\n"),
              HasSubstr("joint_limits.a.min_jerk (line 3): unknown key"));
  EXPECT_THAT(errorOf("joint_limits:\n  a:\n    has_jerk_limits: true\n"),
              HasSubstr("joint_limits.a.max_jerk"));
  EXPECT_THAT(errorOf("limits:\n  a: {}\n"), HasSubstr("limits (line 1): unknown key"));
  EXPECT_THAT(errorOf("joint_limits:\n  a:\n    has_acceleration_limits: maybe\n"),
              HasSubstr("expected true or false, got 'maybe'"));
  EXPECT_THAT(errorOf("joint_limits:\n  a:\n    has_acceleration_limits: true\n"),
              HasSubstr("joint_limits.a.max_acceleration"));
  EXPECT_THAT(errorOf("joint_limits: [1, 2\n"), HasSubstr("malformed YAML"));
  EXPECT_THAT(errorOf("joint_limits:\n  a: 3\n"), HasSubstr("joint_limits.a"));
  ModelOptions options;
  EXPECT_THROW(readJointLimitsFile("/no/such/limits.yaml", options), InputError);
}

}  // namespace
}  // namespace irk::apps
