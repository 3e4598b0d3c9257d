// Probes of vendor robot files through the irk binary (issue 23): a robot with no collision geometry
// run against obstacles, a DAE obstacle whose cameras assimp refuses, and MoveIt's joint_limits.yaml
// as the Setup Assistant writes it. Each runs to the end with one line saying what irk does, or is
// refused naming the file, the key and the line.

#include <regex>

#include "support/collada_file.hpp"
#include "support/probe_support.hpp"

namespace irk::probe {
namespace {

using ::testing::HasSubstr;

// The base scenario run to the end in a sandbox prepared by `setup`: its stdout.
std::string runs(const std::string& scenario_text, const Setup& setup = nullptr) {
  Sandbox box;
  if (setup) setup(box);
  box.write("s.yaml", scenario_text);
  const auto r = irkIn(box, {"run", "@s.yaml", "-o", "@out"});
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_TRUE(fs::exists(box.root / "out/summary.json"));
  return r.out;
}

// The planar arm without its <collision> elements ran against the disc with clearance "-" and no word.
TEST(RobotFilesProbe, ObstaclesWithARobotOfNoCollisionGeometryGetAWarning) {
  const std::string out = runs(edited("robot/planar4.urdf", "robot/bare.urdf"), [](Sandbox& b) {
    const std::string urdf = readFile(b.path("robot/planar4.urdf"));
    b.write("robot/bare.urdf", std::regex_replace(urdf, std::regex("<collision>[\\s\\S]*?</collision>"), ""));
  });
  EXPECT_THAT(out, HasSubstr("warning: "));
  EXPECT_THAT(out, HasSubstr("s.yaml: obstacles: no link of planar4 that moves has collision geometry"));
  EXPECT_THAT(out, HasSubstr("irk cannot keep the arm away from the 1 obstacle with this model"));
  // With its collision elements, no such word.
  EXPECT_THAT(runs(kBase), ::testing::Not(HasSubstr("has collision geometry")));
}

// A gripper finger beyond a joint off the chain (a Jaco's, an xArm's) with collision geometry is not
// in the model: the run avoided obstacles as if it were not there, and only inspect said so. Now the
// run names it.
TEST(RobotFilesProbe, ObstaclesWithCollisionGeometryOffTheChainGetAWarningNamingIt) {
  const std::string out = runs(edited("robot/planar4.urdf", "robot/finger.urdf"), [](Sandbox& b) {
    std::string urdf = readFile(b.path("robot/planar4.urdf"));
    const std::string finger = R"(<link name="finger"><collision><geometry><box size="0.1 0.02 0.02"/></geometry></collision></link>
  <joint name="grip" type="prismatic"><parent link="link4"/><child link="finger"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" velocity="0.1" effort="10"/></joint>
</robot>)";
    urdf.replace(urdf.rfind("</robot>"), std::string("</robot>").size(), finger);
    b.write("robot/finger.urdf", urdf);
  });
  EXPECT_THAT(out, HasSubstr("s.yaml: obstacles: 1 link of"));
  EXPECT_THAT(out, HasSubstr("with collision geometry is not in the model (above the base or beyond a joint off the chain, "
                             "such as a gripper's fingers): finger; irk does not keep the obstacles from them"));
  EXPECT_THAT(runs(kBase), ::testing::Not(HasSubstr("not in the model")));
}

// A vendor's DAE with two cameras of one name was refused by assimp's validation; as an obstacle it
// is read, with a warning naming the file.
TEST(RobotFilesProbe, AnObstacleDaeWithCamerasOfOneNameRunsWithAWarning) {
  const std::string out = runs(
      edited(kDisc, kDisc + "  - name: part\n    shape: mesh\n    file: part.dae\n"
                            "    pose: {position: [3.2, 1.2, 0]}\n"),
      [](Sandbox& b) {
        b.write("part.dae", test::collada::file("Z_UP", "1", {{0, 0, 0}, {0.1, 0, 0}, {0, 0.1, 0}, {0, 0, 0.1}}, 2));
      });
  EXPECT_THAT(out, HasSubstr("warning: obstacle 'part': "));
  EXPECT_THAT(out, HasSubstr("part.dae: assimp refused what is not its geometry"));
}

// MoveIt 2's Setup Assistant file: accepted, its scaling factors said not to be applied.
TEST(RobotFilesProbe, ASetupAssistantJointLimitsFileRuns) {
  const std::string out = runs(edited("robot/joint_limits.yaml", "robot/msa.yaml"), [](Sandbox& b) {
    std::string text =
        "default_velocity_scaling_factor: 0.1\ndefault_acceleration_scaling_factor: 0.1\njoint_limits:\n";
    for (int j = 1; j <= 4; ++j) {
      text += "  joint" + std::to_string(j) +
              ":\n    has_velocity_limits: true\n    max_velocity: 0.5\n    has_acceleration_limits: true\n    "
              "max_acceleration: 8\n";
    }
    b.write("robot/msa.yaml", text);
  });
  EXPECT_THAT(out, HasSubstr("msa.yaml: default_velocity_scaling_factor (line 1): 0.1 is not applied"));
  EXPECT_THAT(out, HasSubstr("msa.yaml: default_acceleration_scaling_factor (line 2): 0.1 is not applied"));
}

std::vector<Refused> limitProbes() {
  const auto limits = [](const std::string& text) {
    return both(scenario(edited("robot/joint_limits.yaml", "robot/l.yaml")),
                [text](Sandbox& b) { b.write("robot/l.yaml", text); });
  };
  return {
      {"a key MoveIt does not know",
       {"run", "@s.yaml", "-o", "@out"},
       {"l.yaml: joint_limits.joint2.has_soft_limits (line 3): unknown key"},
       limits("joint_limits:\n  joint2:\n    has_soft_limits: true\n")},
      {"a scaling factor of 2",
       {"run", "@s.yaml", "-o", "@out"},
       {"l.yaml: default_acceleration_scaling_factor (line 1): expected a value in (0, 1], got 2"},
       limits("default_acceleration_scaling_factor: 2\njoint_limits:\n  joint2: {}\n")},
      {"a position limit beyond the URDF's",
       {"run", "@s.yaml", "-o", "@out"},
       {"upper position limit for joint 'joint2'", "is outside the URDF's"},
       limits("joint_limits:\n  joint2:\n    max_position: 100\n")},
      {"an unknown top-level key",
       {"run", "@s.yaml", "-o", "@out"},
       {"l.yaml: cartesian_limits (line 1): unknown key"},
       limits("cartesian_limits: {}\njoint_limits:\n  joint2: {}\n")},
  };
}

class LimitsProbe : public ::testing::TestWithParam<Refused> {};

TEST_P(LimitsProbe, IsRefusedNamingTheFileKeyAndLine) { expectRefused(GetParam()); }

INSTANTIATE_TEST_SUITE_P(RobotFiles, LimitsProbe, ::testing::ValuesIn(limitProbes()), probeTestName);

}  // namespace
}  // namespace irk::probe
