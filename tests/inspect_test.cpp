// End-to-end tests of `irk inspect`, run as a user would: the real binary, its output and exit code.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "robots.hpp"
#include "support/collada_file.hpp"
#include "support/run_command.hpp"

namespace irk {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
namespace fs = std::filesystem;

using test::irk;

// A bad input: exit code 2, one line on stderr containing every part, nothing on stdout.
void expectBadInput(const test::CommandResult& r, std::initializer_list<const char*> parts) {
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_TRUE(r.out.empty()) << "stdout: " << r.out;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  for (const char* part : parts) EXPECT_THAT(r.err, HasSubstr(part));
}

const std::string kIrk7 = test::projectDir() + "/robots/irk7/irk7.urdf";
const std::string kIrk7Limits = test::projectDir() + "/robots/irk7/joint_limits.yaml";

TEST(InspectCommand, PrintsJointsLinksCollisionsAndTipPose) {
  const auto r = irk({"inspect", kIrk7, "--limits", kIrk7Limits, "--tip", "irk7_tool0", "--q",
                      "0,0,0,0,0,0,0", "--jacobian"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_THAT(r.out, HasSubstr("chain irk7_link0 -> irk7_tool0: 7 actuated joints"));
  EXPECT_THAT(r.out, HasSubstr("irk7_joint4"));
  EXPECT_THAT(r.out, HasSubstr("collision cylinder r=0.0650"));
  // Straight up at q = 0: the flange is 0.36 + 0.42 + 0.40 + 0.126 m above the base.
  EXPECT_THAT(r.out, HasSubstr("position    (0.000000, 0.000000, 1.306000) m"));
  EXPECT_THAT(r.out, HasSubstr("singular values:"));
  EXPECT_THAT(r.out, HasSubstr("link shapes: capsule"));
  // The acceleration limits from the file (joint 1: 8 rad/s^2) appear in the joint table.
  EXPECT_THAT(r.out, HasSubstr("8.00"));
}

TEST(InspectCommand, RealRobotWithMeshes) {
  IRK_REQUIRE_SHARED();
  const auto r = irk({"inspect", test::sharedDir() + "/robots/ur5/ur5_robot.urdf", "--tip", "tool0"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("collision mesh meshes/collision/upperarm.stl"));
  EXPECT_THAT(r.out, HasSubstr("volume/hull"));
  EXPECT_THAT(r.out, HasSubstr("upper_arm_link"));
  EXPECT_THAT(r.out, HasSubstr("(neutral configuration)"));
  // No acceleration limit anywhere: said, and the table prints none, not a number.
  EXPECT_THAT(r.out, HasSubstr("no joint has an acceleration limit"));
  EXPECT_THAT(r.out, HasSubstr("      none      none"));
}

TEST(InspectCommand, EveryLinkGeometryListsItsVolumeAgainstTheHull) {
  IRK_REQUIRE_SHARED();
  const std::string urdf = test::sharedDir() + "/robots/panda/panda.urdf";
  for (const std::string kind : {"capsule", "capsules", "convex", "mesh", "convex_parts"}) {
    const auto r = irk({"inspect", urdf, "--tip", "panda_hand", "--link-geometry", kind});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_THAT(r.out, HasSubstr("link shapes: " + kind + " ("));
    EXPECT_THAT(r.out, HasSubstr("panda_link3"));
  }
  // convex is the hull itself: every ratio is 1.00.
  const auto convex = irk({"inspect", urdf, "--tip", "panda_hand", "--link-geometry", "convex"});
  EXPECT_THAT(convex.out, HasSubstr("1.00\n"));
  // Several capsules: some link gets more than one.
  EXPECT_THAT(irk({"inspect", urdf, "--tip", "panda_hand", "--link-geometry", "capsules"}).out, HasSubstr("      capsule r"));
  const auto bad = irk({"inspect", urdf, "--tip", "panda_hand", "--link-geometry", "cone"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("--link-geometry: link geometry 'cone': expected capsule, capsules, convex, convex_parts or mesh"));
  // convex_parts: each link's part count and how far its parts reach outside the mesh, within the
  // tolerance (the Panda's collision meshes are convex: one part each, its hull).
  const auto parts = irk({"inspect", urdf, "--tip", "panda_hand", "--link-geometry", "convex_parts", "--part-tolerance", "0.004"});
  ASSERT_EQ(parts.exit_code, 0) << parts.err;
  EXPECT_THAT(parts.out, HasSubstr("reach at most 4.00 mm outside it"));
  EXPECT_THAT(parts.out, HasSubstr("      1 convex parts: outside the mesh by at most "));
}

TEST(InspectCommand, AmbiguousTipIsBadInput) {
  IRK_REQUIRE_SHARED();
  expectBadInput(irk({"inspect", test::sharedDir() + "/robots/panda/panda.urdf"}),
                 {"panda.urdf", "ambiguous", "panda_leftfinger"});
}

TEST(InspectCommand, BadInputsGetOneLineAndExitCode2) {
  expectBadInput(irk({"inspect", "/no/such/robot.urdf"}), {"/no/such/robot.urdf", "no such file"});
  expectBadInput(irk({"inspect", kIrk7, "--tip", "irk7_link99"}), {"irk7.urdf", "irk7_link99"});
  expectBadInput(irk({"inspect", kIrk7, "--q", "1,2,3"}), {"--q", "expected 7 values", "got 3"});
  expectBadInput(irk({"inspect", kIrk7, "--q", "0,0,0,nan,0,0,0"}), {"--q", "item 4", "nan"});
  expectBadInput(irk({"inspect", kIrk7, "--q", "0,0,x,0,0,0,0"}), {"--q", "item 3", "'x'"});
  expectBadInput(irk({"inspect"}), {"urdf"});
  expectBadInput(irk({"inspect", kIrk7, "--frobnicate"}), {"frobnicate"});

  const fs::path dir = fs::temp_directory_path() / "irk_inspect_test";
  fs::create_directories(dir);
  const std::string malformed = (dir / "malformed.urdf").string();
  std::ofstream(malformed) << "<robot name='x'><link name='a'></robot>";
  expectBadInput(irk({"inspect", malformed}), {"malformed.urdf", "malformed URDF"});

  const std::string mesh = (dir / "mesh.urdf").string();
  std::ofstream(mesh) << R"(<robot name="m"><link name="a"><collision><geometry>
      <mesh filename="package://nowhere/x.stl"/></geometry></collision></link>
      <joint name="j" type="continuous"><parent link="a"/><child link="b"/></joint><link name="b"/></robot>)";
  expectBadInput(irk({"inspect", mesh}),
                 {"mesh.urdf", "link 'a'", "package://nowhere/x.stl", "does not resolve"});

  std::ofstream(dir / "garbage.stl") << "this is not a mesh";
  const std::string garbage = (dir / "garbage.urdf").string();
  std::ofstream(garbage) << R"(<robot name="g"><link name="a"/>
      <joint name="j" type="continuous"><parent link="a"/><child link="b"/></joint>
      <link name="b"><collision><geometry><mesh filename="garbage.stl"/></geometry></collision></link></robot>)";
  expectBadInput(irk({"inspect", garbage}), {"garbage.urdf", "link 'b'", "garbage.stl"});

  const std::string limits = (dir / "limits.yaml").string();
  std::ofstream(limits) << "joint_limits:\n  irk7_joint1:\n    max_acceleration: fast\n";
  expectBadInput(irk({"inspect", kIrk7, "--limits", limits}),
                 {"limits.yaml", "joint_limits.irk7_joint1.max_acceleration", "line 3", "fast"});
  fs::remove_all(dir);
}

// What a vendor's files carry that irk reads its own way is said in the output: effort="0"
// (ROS-Industrial's "unknown") shows as none with a note (it was "inf" without a word), COLLADA's
// reading (axes as written, as ROS reads them), a DAE whose cameras assimp refuses (a warning naming
// the file: the robot was refused), and the Setup Assistant's scaling factors (not applied).
TEST(InspectCommand, SaysHowVendorFilesAreRead) {
  const test::TempFolder dir("irk_inspect_vendor_test");
  dir.write("cameras.dae", test::collada::file("Y_UP", "1", {{0, 0, 0}, {0.1, 0, 0}, {0, 0.1, 0}, {0, 0, 0.1}}, 2));
  const std::string urdf = dir.write("vendor.urdf", R"(<robot name="v"><link name="base"/>
<joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
<limit lower="-3" upper="3" velocity="2" effort="0"/></joint>
<link name="l1"><visual><geometry><mesh filename="cameras.dae"/></geometry></visual>
<collision><geometry><mesh filename="cameras.dae"/></geometry></collision></link>
<joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0 0 0.3"/><axis xyz="0 1 0"/>
<limit lower="-3" upper="3" velocity="2" effort="150"/></joint><link name="l2"/></robot>)");
  const std::string limits = dir.write("joint_limits.yaml", "default_velocity_scaling_factor: 0.1\njoint_limits:\n  j1:\n    max_velocity: 1\n");
  const auto r = irk({"inspect", urdf, "--limits", limits});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("      none\n"));  // j1's effort column
  EXPECT_THAT(r.out, HasSubstr("150.0\n"));
  EXPECT_THAT(r.out, HasSubstr("note: effort none (j1): the URDF gives effort=\"0\" (ROS-Industrial's \"unknown\")"));
  EXPECT_THAT(r.out, Not(HasSubstr("inf")));
  EXPECT_THAT(r.out, HasSubstr("note: COLLADA (.dae) meshes are read as ROS reads them: in the file's own axes whatever its <up_axis>"));
  EXPECT_THAT(r.out, HasSubstr("warning: link 'l1': " + dir.path("cameras.dae") + ": assimp refused what is not its geometry"));
  EXPECT_THAT(r.out, HasSubstr("note: " + limits + ": default_velocity_scaling_factor (line 1): 0.1 is not applied"));
}

TEST(InspectCommand, HelpAndVersion) {
  auto r = irk({"--help"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_THAT(r.out, HasSubstr("inspect"));
  r = irk({"inspect", "--help"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_THAT(r.out, HasSubstr("--tip"));
  // Every command has its help, exit 0, naming its own options.
  const std::vector<std::pair<const char*, const char*>> commands = {
      {"run", "--params"}, {"replay", "--stale-after"}, {"tune", "--held-out"}, {"soak", "--cycles"}, {"bench", "--json"}};
  for (const auto& [command, option] : commands) {
    r = irk({command, "--help"});
    EXPECT_EQ(r.exit_code, 0) << command;
    EXPECT_THAT(r.out, HasSubstr(option)) << command;
    EXPECT_THAT(irk({"--help"}).out, HasSubstr(command));
  }
  r = irk({"--version"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_THAT(r.out, HasSubstr("irk "));
}

}  // namespace
}  // namespace irk
