#include "irk/scenario/joint_limits_file.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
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

// A file as MoveIt 2's Setup Assistant writes it (its comments, the scaling factors, a flag that is
// false with a 0 beside it), and the keys of ros2_control's joint_limits MoveIt's files carry. Every
// key is read: the limits apply, the scaling factors and the keys irk does not use come back as one
// note each naming the file, and the URDF's velocity limit stays under has_velocity_limits: false.
TEST_F(JointLimitsFile, ReadsASetupAssistantFileAndSaysWhatItDoesNotApply) {
  const std::string text =
      "# joint_limits.yaml allows the dynamics properties specified in the URDF to be overwritten or augmented as needed\n"
      "\n"
      "# For beginners, we downscale velocity and acceleration limits.\n"
      "# You can always specify higher scaling factors (<= 1.0) in your motion requests.  # Increase the values below to 1.0 to always move at maximum speed.\n"
      "default_velocity_scaling_factor: 0.1\n"
      "default_acceleration_scaling_factor: 0.1\n"
      "\n"
      "# Specific joint properties can be changed with the keys [max_position, min_position, max_velocity, max_acceleration]\n"
      "# Joint limits can be turned off with [has_velocity_limits, has_acceleration_limits]\n"
      "joint_limits:\n"
      "  a:\n"
      "    has_velocity_limits: true\n"
      "    max_velocity: 2.1750000000000003\n"
      "    has_acceleration_limits: false\n"
      "    max_acceleration: 0\n"
      "  b:\n"
      "    has_position_limits: true\n"
      "    min_position: -1.5\n"
      "    max_position: 1.25\n"
      "    has_velocity_limits: false\n"
      "    max_velocity: 0\n"
      "    has_acceleration_limits: true\n"
      "    max_acceleration: 5.0\n"
      "    has_deceleration_limits: true\n"
      "    max_deceleration: -7.5\n"
      "    has_jerk_limits: true\n"
      "    max_jerk: 100.0\n"
      "    has_effort_limits: true\n"
      "    max_effort: 87\n"
      "  c:\n"
      "    has_position_limits: false\n"
      "    min_position: -9\n"
      "    angle_wraparound: true\n"
      "    max_position: 3\n";
  ModelOptions options;
  const std::string file = write(text);
  const std::vector<std::string> notes = readJointLimitsFile(file, options);
  EXPECT_DOUBLE_EQ(options.velocity_limits.at("a"), 2.1750000000000003);
  EXPECT_EQ(options.acceleration_limits.count("a"), 0u);
  EXPECT_EQ(options.velocity_limits.count("b"), 0u);  // false: the URDF's stays
  EXPECT_DOUBLE_EQ(options.lower_position_limits.at("b"), -1.5);
  EXPECT_DOUBLE_EQ(options.upper_position_limits.at("b"), 1.25);
  EXPECT_DOUBLE_EQ(options.acceleration_limits.at("b"), 5.0);
  EXPECT_DOUBLE_EQ(options.jerk_limits.at("b"), 100.0);
  EXPECT_EQ(options.lower_position_limits.count("c") + options.upper_position_limits.count("c"), 0u);
  auto noteWith = [&](const std::string& words) {
    return std::count_if(notes.begin(), notes.end(), [&](const std::string& n) { return n.find(words) != std::string::npos; });
  };
  EXPECT_EQ(noteWith(file + ": default_velocity_scaling_factor (line 5): 0.1 is not applied"), 1);
  EXPECT_EQ(noteWith(file + ": default_acceleration_scaling_factor (line 6): 0.1 is not applied"), 1);
  EXPECT_EQ(noteWith(file + ": joint_limits.b.has_velocity_limits (line 20): false: irk keeps the URDF's velocity limit of b"), 1);
  EXPECT_EQ(noteWith(file + ": max_effort (b) is read and not used"), 1);
  EXPECT_EQ(noteWith(file + ": max_deceleration (b) is read and not used"), 1);
  EXPECT_EQ(noteWith(file + ": angle_wraparound (c) is read and not used"), 1);
  EXPECT_EQ(notes.size(), 6u);
  for (const std::string& note : notes) EXPECT_EQ(note.find('\n'), std::string::npos) << note;
}

// The position limits of a file tighten the URDF's, as its velocity limits do: one beyond them, or
// on a continuous joint, is an error naming the joint (MoveIt widens them, and logs and skips a
// continuous joint's).
TEST_F(JointLimitsFile, PositionLimitsTightenTheUrdfsAndNoMore) {
  const std::string urdf = (fs::temp_directory_path() / ("irk_joint_limits_test_" + std::to_string(::getpid()) + ".urdf")).string();
  std::ofstream(urdf) << R"(<robot name="r"><link name="base"/>
<joint name="a" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
<limit lower="-2" upper="2" velocity="1" effort="0"/></joint><link name="l1"/>
<joint name="w" type="continuous"><parent link="l1"/><child link="l2"/><axis xyz="0 0 1"/>
<limit velocity="1" effort="0"/></joint><link name="l2"/></robot>)";
  auto load = [&](const std::string& text) {
    ModelOptions options;
    readJointLimitsFile(write(text), options);
    return RobotModel::fromUrdfFile(urdf, options);
  };
  const RobotModel model = load("joint_limits:\n  a:\n    has_position_limits: true\n    min_position: -1\n    max_position: 1.5\n");
  EXPECT_DOUBLE_EQ(model.joints()[0].limits.lower, -1.0);
  EXPECT_DOUBLE_EQ(model.joints()[0].limits.upper, 1.5);
  EXPECT_DOUBLE_EQ(load("joint_limits:\n  a:\n    max_position: 0.5\n").joints()[0].limits.upper, 0.5);
  auto errorLoading = [&](const std::string& text) {
    try {
      load(text);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(errorLoading("joint_limits:\n  a:\n    max_position: 2.5\n"),
              HasSubstr("upper position limit for joint 'a': 2.5 is outside the URDF's [-2, 2] (an override may only tighten it)"));
  // An override the URDF refuses is named where it was written: the file, its key and line (it was
  // named as the URDF's, which the user did not write).
  EXPECT_THAT(errorLoading("joint_limits:\n  a:\n    max_position: 2.5\n"),
              HasSubstr(path_.string() + ": joint_limits.a.max_position (line 3): upper position limit"));
  EXPECT_THAT(errorLoading("joint_limits:\n  a: {has_velocity_limits: true, max_velocity: 3}\n"),
              HasSubstr(path_.string() + ": joint_limits.a.max_velocity (line 2): velocity limit for joint 'a': 3 is "
                                         "above the URDF's 1 (an override may only tighten it) (the URDF: " + urdf + ")"));
  EXPECT_THAT(errorLoading("joint_limits:\n  b: {max_velocity: 3}\n"),
              HasSubstr(path_.string() + ": joint_limits.b.max_velocity (line 2): velocity limit for joint 'b': no such joint"));
  EXPECT_THAT(errorLoading("joint_limits:\n  a:\n    min_position: 1\n    max_position: 0\n"),
              HasSubstr("position limits for joint 'a': lower 1 is above upper 0"));
  EXPECT_THAT(errorLoading("joint_limits:\n  w:\n    min_position: -1\n"),
              HasSubstr("lower position limit for joint 'w': the joint is continuous"));
  EXPECT_THAT(errorOf("joint_limits:\n  a:\n    has_position_limits: true\n    min_position: -1\n"),
              HasSubstr("joint_limits.a.max_position (line 3): missing, but its has_position_limits flag is true"));
  EXPECT_THAT(errorOf("joint_limits:\n  a:\n    min_position: .nan\n"),
              HasSubstr("joint_limits.a.min_position (line 3): expected a finite number, got nan"));
  EXPECT_THAT(errorOf("default_velocity_scaling_factor: 1.5\njoint_limits:\n  a: {}\n"),
              HasSubstr("default_velocity_scaling_factor (line 1): expected a value in (0, 1], got 1.5"));
  EXPECT_THAT(errorOf("default_jerk_scaling_factor: 0.5\njoint_limits:\n  a: {}\n"),
              HasSubstr("default_jerk_scaling_factor (line 1): unknown key"));
  EXPECT_THAT(errorOf("joint_limits:\n  a:\n    has_soft_limits: true\n"),
              HasSubstr("joint_limits.a.has_soft_limits (line 3): unknown key"));
  EXPECT_THAT(errorOf("joint_limits:\n  a:\n    has_effort_limits: true\n"),
              HasSubstr("joint_limits.a.max_effort (line 3): missing, but its has_effort_limits flag is true"));
  EXPECT_THAT(errorOf("joint_limits:\n  a:\n    max_deceleration: 0\n"),
              HasSubstr("joint_limits.a.max_deceleration (line 3): expected a finite value other than 0, got 0"));
  EXPECT_THAT(errorOf("joint_limits:\n  a:\n    angle_wraparound: sometimes\n"),
              HasSubstr("joint_limits.a.angle_wraparound (line 3): expected true or false, got 'sometimes'"));
  fs::remove(urdf);
}

}  // namespace
}  // namespace irk::apps
