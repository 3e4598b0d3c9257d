// RobotModel from URDF: chains, joint types, limits, collision elements, and every error path.

#include "irk/model.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <future>

#include <sys/stat.h>
#include <unistd.h>

#include "irk/errors.hpp"
#include "irk/files.hpp"
#include "robots.hpp"

namespace irk {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

// Expects `body` to throw InputError whose message contains every one of `parts`.
template <typename F>
void expectInputError(F body, std::initializer_list<const char*> parts) {
  try {
    body();
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    for (const char* part : parts) EXPECT_THAT(e.what(), HasSubstr(part));
  }
}

std::string twoLinkUrdf(const std::string& joint_type, const std::string& extra = "",
                        const std::string& limit =
                            R"(<limit lower="-1" upper="1" velocity="2" effort="3"/>)") {
  return R"(<robot name="two">
  <link name="a"/>
  <joint name="j1" type=")" +
         joint_type + R"(">
    <parent link="a"/><child link="b"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/><axis xyz="0 0 2"/>)" +
         limit + extra + R"(
  </joint>
  <link name="b"/>
</robot>)";
}

TEST(RobotModel, EveryProjectAndSharedRobotLoads) {
  for (const test::RobotCase& c : test::allRobots()) {
    SCOPED_TRACE(c.name);
    ModelOptions options;
    options.base_link = c.base;
    options.tip_link = c.tip;
    const RobotModel model = RobotModel::fromUrdfFile(c.urdf, options);
    EXPECT_EQ(model.numJoints(), c.joints);
    EXPECT_EQ(model.links()[model.tipLink()].name, c.tip);
    for (const Joint& j : model.joints()) {
      EXPECT_NEAR(j.axis.norm(), 1.0, 1e-12) << j.name;
      EXPECT_GT(j.limits.velocity, 0.0) << j.name;
      EXPECT_LE(j.limits.lower, j.limits.upper) << j.name;
    }
    for (const Link& link : model.links()) {
      for (const CollisionElement& col : link.collisions) {
        if (col.type == GeometryType::kMesh) {
          EXPECT_TRUE(fs::is_regular_file(col.mesh_path)) << link.name << ": " << col.mesh_uri;
        }
      }
    }
  }
  if (test::sharedDir().empty()) {
    GTEST_SKIP() << "../shared absent: only the project's robots were loaded";
  }
}

TEST(RobotModel, ProjectPlanarArmsHaveThePapersParameters) {
  const std::string r = test::projectDir() + "/robots/";
  ModelOptions options;
  options.tip_link = "tip";
  const RobotModel four = RobotModel::fromUrdfFile(r + "planar4/planar4.urdf", options);
  ASSERT_EQ(four.numJoints(), 4);
  EXPECT_TRUE(four.velocityLimits().isApprox(Eigen::Vector4d(0.9, 1, 1.2, 1.5)));
  EXPECT_TRUE(four.upperPositionLimits().isApprox(Eigen::Vector4d::Constant(3)));
  EXPECT_TRUE(four.lowerPositionLimits().isApprox(Eigen::Vector4d::Constant(-3)));
  const RobotModel six = RobotModel::fromUrdfFile(r + "planar6/planar6.urdf", options);
  ASSERT_EQ(six.numJoints(), 6);
  Eigen::VectorXd v(6);
  v << 0.8, 1, 1.2, 1.2, 1.5, 1.8;
  EXPECT_TRUE(six.velocityLimits().isApprox(v));
  for (const RobotModel* model : {&four, &six}) {
    for (const Link& link : model->links()) {
      if (link.name.rfind("link", 0) == 0) EXPECT_EQ(link.collisions.size(), 1u) << link.name;
    }
  }
}

TEST(RobotModel, DefaultTipIsTheChildOfTheLastActuatedJoint) {
  IRK_REQUIRE_SHARED();
  // UR5: ee_link and tool0 hang off wrist_3_link by fixed joints: one actuated chain.
  const RobotModel ur5 = RobotModel::fromUrdfFile(test::sharedDir() + "/robots/ur5/ur5_robot.urdf");
  EXPECT_EQ(ur5.links()[ur5.tipLink()].name, "wrist_3_link");
  EXPECT_EQ(ur5.links()[ur5.baseLink()].name, "world");
  EXPECT_EQ(ur5.numJoints(), 6);
  // Links hanging off the chain by fixed joints are modelled and carried by the wrist.
  const Link& tool0 = ur5.links()[ur5.requireLink("tool0")];
  EXPECT_EQ(tool0.body, 5);
}

TEST(RobotModel, AmbiguousTipListsTheCandidates) {
  IRK_REQUIRE_SHARED();
  expectInputError(
      [] { RobotModel::fromUrdfFile(test::sharedDir() + "/robots/panda/panda.urdf"); },
      {"panda.urdf", "ambiguous", "panda_leftfinger", "panda_rightfinger", "a tool frame?): panda_hand_tcp"});
}

// A vendor's tool frame fixed to the arm's last link beside its gripper's fingers (a Jaco's
// end_effector, an xArm's link_tcp) is what a user wants as the tip: the ambiguous-tip error offers
// it with the candidates, and only the fixed leaves (not the fixed link carrying the fingers).
TEST(RobotModel, AmbiguousTipOffersTheFixedToolFrames) {
  const std::string limit = R"(<limit lower="-1" upper="1" velocity="1" effort="1"/>)";
  const std::string urdf = R"(<robot name="r"><link name="base"/><link name="arm"/><link name="hand"/><link name="tcp"/>
<link name="finger_a"/><link name="finger_b"/>
<joint name="j1" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>)" + limit + R"(</joint>
<joint name="mount" type="fixed"><parent link="arm"/><child link="hand"/></joint>
<joint name="tool" type="fixed"><parent link="arm"/><child link="tcp"/></joint>
<joint name="fa" type="prismatic"><parent link="hand"/><child link="finger_a"/><axis xyz="0 1 0"/>)" + limit + R"(</joint>
<joint name="fb" type="prismatic"><parent link="hand"/><child link="finger_b"/><axis xyz="0 1 0"/>)" + limit + R"(</joint>
</robot>)";
  try {
    RobotModel::fromUrdfString(urdf, {}, "gripper.urdf");
    ADD_FAILURE() << "an ambiguous tip was chosen";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_THAT(what, HasSubstr("candidate tips below base link 'base' are finger_a, finger_b; links fixed at the end of a "
                                "branch (a tool frame?): tcp; choose one"));
  }
  ModelOptions options;
  options.tip_link = "tcp";
  EXPECT_EQ(RobotModel::fromUrdfString(urdf, options, "gripper.urdf").numJoints(), 1);
}

TEST(RobotModel, MimicJointInsideTheChainIsRejectedByName) {
  IRK_REQUIRE_SHARED();
  ModelOptions options;
  options.tip_link = "panda_rightfinger";
  expectInputError(
      [&] { RobotModel::fromUrdfFile(test::sharedDir() + "/robots/panda/panda.urdf", options); },
      {"panda_finger_joint2", "mimic"});
  // The left finger is not a mimic joint: a chain of 8 (7 revolute + 1 prismatic).
  options.tip_link = "panda_leftfinger";
  const RobotModel model =
      RobotModel::fromUrdfFile(test::sharedDir() + "/robots/panda/panda.urdf", options);
  ASSERT_EQ(model.numJoints(), 8);
  EXPECT_EQ(model.joints().back().type, JointType::kPrismatic);
  EXPECT_DOUBLE_EQ(model.joints().back().limits.upper, 0.04);
}

TEST(RobotModel, ContinuousJointsHaveNoPositionLimitWhateverTheFileSays) {
  IRK_REQUIRE_SHARED();
  const RobotModel jaco = RobotModel::fromUrdfFile(
      test::sharedDir() + "/robots/kinova_jaco2_j2s7s300/j2s7s300_arm.urdf");
  int continuous = 0;
  for (const Joint& j : jaco.joints()) {
    if (j.type != JointType::kContinuous) continue;
    ++continuous;
    EXPECT_FALSE(j.hasPositionLimits());
    EXPECT_TRUE(std::isinf(j.limits.lower) && j.limits.lower < 0) << j.name;
    EXPECT_TRUE(std::isinf(j.limits.upper) && j.limits.upper > 0) << j.name;
    EXPECT_GT(j.limits.velocity, 0.0);
  }
  EXPECT_EQ(continuous, 4);
  EXPECT_TRUE(jaco.jointsOutsideLimits(Eigen::VectorXd::Constant(7, 1.0)).empty());
  // Joint 2's range is [0.52, 5.76]: 0 is outside, so the neutral configuration takes the middle.
  EXPECT_NEAR(jaco.neutralConfiguration()[1], 0.5 * (0.523598775598 + 5.75958653158), 1e-12);
}

TEST(RobotModel, RevolutePrismaticAndFixedJointsFromAString) {
  const std::string urdf = R"(<robot name="mixed">
  <link name="base"/>
  <joint name="f0" type="fixed"><parent link="base"/><child link="plate"/>
    <origin xyz="0 0 1" rpy="0 0 1.5707963267948966"/></joint>
  <link name="plate"><collision><geometry><box size="0.1 0.2 0.3"/></geometry></collision></link>
  <joint name="r1" type="revolute"><parent link="plate"/><child link="l1"/>
    <origin xyz="1 0 0"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" velocity="1" effort="5"/></joint>
  <link name="l1"/>
  <joint name="p2" type="prismatic"><parent link="l1"/><child link="l2"/>
    <axis xyz="1 0 0"/><limit lower="0" upper="0.5" velocity="0.3" effort="50"/></joint>
  <link name="l2"/>
  <joint name="c3" type="continuous"><parent link="l2"/><child link="l3"/><axis xyz="0 0 1"/></joint>
  <link name="l3"><collision><origin xyz="0 0 0.1"/><geometry><cylinder radius="0.05" length="0.2"/></geometry></collision></link>
</robot>)";
  const RobotModel model = RobotModel::fromUrdfString(urdf);
  ASSERT_EQ(model.numJoints(), 3);
  EXPECT_EQ(model.joints()[0].type, JointType::kRevolute);
  EXPECT_EQ(model.joints()[1].type, JointType::kPrismatic);
  EXPECT_EQ(model.joints()[2].type, JointType::kContinuous);
  EXPECT_TRUE(std::isinf(model.joints()[2].limits.velocity));
  // The fixed joint f0 is folded into r1's parent transform: rotation about z by 90° then (1,0,0).
  EXPECT_TRUE(model.joints()[0].X_parent_joint.translation().isApprox(Eigen::Vector3d(0, 1, 1)));
  EXPECT_EQ(model.links().size(), 5u);
  EXPECT_EQ(model.links()[model.requireLink("plate")].body, -1);
  const CollisionElement& box = model.links()[model.requireLink("plate")].collisions.at(0);
  EXPECT_EQ(box.type, GeometryType::kBox);
  EXPECT_TRUE(box.size.isApprox(Eigen::Vector3d(0.1, 0.2, 0.3)));
  const CollisionElement& cyl = model.links()[model.requireLink("l3")].collisions.at(0);
  EXPECT_EQ(cyl.type, GeometryType::kCylinder);
  EXPECT_TRUE(cyl.X_link_geometry.translation().isApprox(Eigen::Vector3d(0, 0, 0.1)));
  EXPECT_EQ(model.tipLink(), model.requireLink("l3"));
}

TEST(RobotModel, VisualElementsKeepTheirShapeAndColourAndAMissingVisualMeshDoesNotStopTheModel) {
  const std::string urdf = R"(<robot name="painted">
  <material name="blue"><color rgba="0 0 0.8 1"/></material>
  <link name="base">
    <visual><origin xyz="0 0 0.05"/><geometry><box size="0.1 0.2 0.3"/></geometry><material name="blue"/></visual>
    <visual name="cap"><geometry><sphere radius="0.04"/></geometry>
      <material name="own"><color rgba="1 0.5 0 0.5"/></material></visual>
  </link>
  <joint name="j" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <link name="arm">
    <visual><geometry><mesh filename="package://nowhere/arm.dae" scale="2 2 2"/></geometry></visual>
    <collision><geometry><cylinder radius="0.03" length="0.4"/></geometry></collision>
  </link>
</robot>)";
  const RobotModel model = RobotModel::fromUrdfString(urdf, {}, "painted.urdf");
  const Link& base = model.links()[model.requireLink("base")];
  ASSERT_EQ(base.visuals.size(), 2u);
  EXPECT_EQ(base.visuals[0].geometry.type, GeometryType::kBox);
  EXPECT_TRUE(base.visuals[0].geometry.X_link_geometry.translation().isApprox(Eigen::Vector3d(0, 0, 0.05)));
  EXPECT_TRUE(base.visuals[0].has_color);  // the robot's material, by name
  EXPECT_LT((base.visuals[0].rgba - Eigen::Vector4d(0, 0, 0.8, 1)).norm(), 1e-6);  // urdfdom keeps floats
  EXPECT_EQ(base.visuals[1].geometry.name, "cap");
  EXPECT_LT((base.visuals[1].rgba - Eigen::Vector4d(1, 0.5, 0, 0.5)).norm(), 1e-6);
  EXPECT_TRUE(base.collisions.empty());
  const Link& arm = model.links()[model.requireLink("arm")];
  ASSERT_EQ(arm.visuals.size(), 1u);
  EXPECT_FALSE(arm.visuals[0].has_color);
  EXPECT_EQ(arm.visuals[0].geometry.mesh_uri, "package://nowhere/arm.dae");
  EXPECT_EQ(arm.visuals[0].geometry.mesh_path, "");  // drawn from its collision shapes instead
  EXPECT_TRUE(arm.visuals[0].geometry.mesh_scale.isApprox(Eigen::Vector3d(2, 2, 2)));
  // An element urdfdom cannot read is an error naming its link and line, not an element gone.
  for (const char* kind : {"visual", "collision"}) {
    std::string bad = urdf;
    if (std::string(kind) == "visual") {
      bad.replace(bad.find("radius=\"0.04\""), 13, "radius=\"nan\"");
    } else {
      bad.replace(bad.find("radius=\"0.03\""), 13, "radius=\"1e\"");
    }
    expectInputError([&] { RobotModel::fromUrdfString(bad, {}, "painted.urdf"); },
                     {"painted.urdf", "malformed URDF", kind == std::string("visual") ? "(line 3, link 'base')" : "(line 10, link 'arm')",
                      kind == std::string("visual") ? "radius [nan]" : "radius [1e]", kind});
  }
  // A negative size urdfdom takes is refused here, for a visual as for a collision element.
  std::string negative = urdf;
  negative.replace(negative.find("radius=\"0.04\""), 13, "radius=\"-1\"");
  expectInputError([&] { RobotModel::fromUrdfString(negative, {}, "painted.urdf"); },
                   {"painted.urdf", "link 'base'", "<visual> #2 ('cap')", "<sphere radius>", "-1"});
}

TEST(RobotModel, FloatingAndPlanarJointsInsideTheChainAreRejected) {
  for (const char* type : {"floating", "planar"}) {
    expectInputError([&] { RobotModel::fromUrdfString(twoLinkUrdf(type), {}, "mem.urdf"); },
                     {"mem.urdf", "j1", type});
  }
}

// Found by fuzz_urdf: urdfdom accepts a joint whose parent is its child (and its shared pointers
// then keep the tree alive); we reject it by name, and the loop leaks nothing (the fuzz run's
// LeakSanitizer would say so).
TEST(RobotModel, AJointThatIsItsOwnParentIsRejectedByName) {
  try {
    RobotModel::fromUrdfString(R"(<robot name="loop"><link name="a"/><link name="b"/><link name="c"/>
      <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
        <limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
      <joint name="self" type="fixed"><parent link="c"/><child link="c"/></joint></robot>)");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("joint 'self'"));
    EXPECT_THAT(e.what(), HasSubstr("same link 'c'"));
  }
}

TEST(RobotModel, ContradictingAndNonFiniteLimitsAreErrors) {
  expectInputError(
      [] {
        RobotModel::fromUrdfString(
            twoLinkUrdf("revolute", "", R"(<limit lower="1" upper="-1" velocity="1" effort="1"/>)"));
      },
      {"j1", "lower 1 is above upper -1"});
  expectInputError(
      [] {
        RobotModel::fromUrdfString(
            twoLinkUrdf("revolute", "", R"(<limit lower="-1" upper="1" velocity="0" effort="1"/>)"));
      },
      {"j1", "velocity", "got 0"});
  expectInputError(
      [] {
        RobotModel::fromUrdfString(twoLinkUrdf(
            "revolute", "", R"(<limit lower="-1" upper="nan" velocity="1" effort="1"/>)"));
      },
      {"j1", "upper"});
}

TEST(RobotModel, MalformedAndMissingFilesNameTheFile) {
  expectInputError([] { RobotModel::fromUrdfFile("/nonexistent/robot.urdf"); },
                   {"/nonexistent/robot.urdf", "no such file"});
  expectInputError([] { RobotModel::fromUrdfString("<robot name='x'><link name='a'>", {}, "bad.urdf"); },
                   {"bad.urdf", "malformed URDF"});
  expectInputError([] { RobotModel::fromUrdfString("not xml at all", {}, "junk.urdf"); },
                   {"junk.urdf", "malformed URDF"});
  // A joint whose child link does not exist.
  expectInputError(
      [] {
        RobotModel::fromUrdfString(R"(<robot name="x"><link name="a"/>
          <joint name="j" type="fixed"><parent link="a"/><child link="ghost"/></joint></robot>)",
                                   {}, "ghost.urdf");
      },
      {"ghost.urdf", "malformed URDF"});
}

TEST(RobotModel, UnknownLinksListTheKnownOnes) {
  ModelOptions options;
  options.tip_link = "nope";
  expectInputError([&] { RobotModel::fromUrdfString(twoLinkUrdf("revolute"), options, "m.urdf"); },
                   {"m.urdf", "tip link 'nope'", "links: a, b"});
  options.tip_link = "";
  options.base_link = "zzz";
  expectInputError([&] { RobotModel::fromUrdfString(twoLinkUrdf("revolute"), options); },
                   {"base link 'zzz'"});
  options.base_link = "b";
  options.tip_link = "a";
  expectInputError([&] { RobotModel::fromUrdfString(twoLinkUrdf("revolute"), options); },
                   {"tip link 'a' is not below base link 'b'"});
  const RobotModel model = RobotModel::fromUrdfString(twoLinkUrdf("revolute"));
  expectInputError([&] { model.requireLink("c"); }, {"link 'c'", "links: a, b"});
}

TEST(RobotModel, MeshPathsResolveOrFailNamingTheElement) {
  const fs::path dir = fs::temp_directory_path() / "irk_model_test_meshes";
  fs::remove_all(dir);
  fs::create_directories(dir / "my_pkg" / "meshes");
  fs::create_directories(dir / "urdf");
  std::ofstream(dir / "my_pkg" / "meshes" / "m.stl") << "solid x\nendsolid x\n";
  auto write = [&](const std::string& filename) {
    const std::string text = R"(<robot name="m"><link name="a">
      <collision name="shell"><geometry><mesh filename=")" +
                             filename + R"(" scale="2 2 2"/></geometry></collision></link>
      <joint name="j" type="continuous"><parent link="a"/><child link="b"/></joint><link name="b"/></robot>)";
    std::ofstream(dir / "urdf" / "r.urdf") << text;
    return (dir / "urdf" / "r.urdf").string();
  };
  // Relative to the URDF's folder.
  RobotModel model = RobotModel::fromUrdfFile(write("../my_pkg/meshes/m.stl"));
  const CollisionElement& c = model.links()[0].collisions.at(0);
  EXPECT_EQ(fs::path(c.mesh_path), (dir / "my_pkg" / "meshes" / "m.stl").lexically_normal());
  EXPECT_TRUE(c.mesh_scale.isApprox(Eigen::Vector3d::Constant(2)));
  // package:// through an explicit root, and through the URDF's ancestors.
  ModelOptions options;
  options.package_paths = {dir.string()};
  model = RobotModel::fromUrdfFile(write("package://my_pkg/meshes/m.stl"), options);
  EXPECT_FALSE(model.links()[0].collisions.at(0).mesh_path.empty());
  fs::create_directories(dir / "my_pkg" / "urdf");
  std::ofstream(dir / "my_pkg" / "urdf" / "r.urdf")
      << R"(<robot name="m"><link name="a"><collision><geometry><mesh filename="package://my_pkg/meshes/m.stl"/></geometry></collision></link>
      <joint name="j" type="continuous"><parent link="a"/><child link="b"/></joint><link name="b"/></robot>)";
  model = RobotModel::fromUrdfFile((dir / "my_pkg" / "urdf" / "r.urdf").string());
  EXPECT_FALSE(model.links()[0].collisions.at(0).mesh_path.empty());
  // file://
  model = RobotModel::fromUrdfFile(write("file://" + (dir / "my_pkg/meshes/m.stl").string()));
  EXPECT_FALSE(model.links()[0].collisions.at(0).mesh_path.empty());
  // Missing files and unsupported schemes name the link, the element and the value.
  const std::string missing = write("meshes/missing.stl");
  expectInputError([&] { RobotModel::fromUrdfFile(missing); },
                   {"r.urdf", "link 'a'", "<collision> #1 ('shell')", "meshes/missing.stl",
                    "does not resolve"});
  expectInputError([&] { RobotModel::fromUrdfFile(write("http://example.org/m.stl")); },
                   {"unsupported URI scheme"});
  expectInputError([&] { RobotModel::fromUrdfFile(write("package://other_pkg/m.stl")); },
                   {"package://other_pkg/m.stl", "does not resolve"});
  // With require_mesh_files off, an unresolved mesh loads with an empty path.
  options.require_mesh_files = false;
  model = RobotModel::fromUrdfFile(missing, options);
  EXPECT_TRUE(model.links()[0].collisions.at(0).mesh_path.empty());
  fs::remove_all(dir);
}

TEST(RobotModel, AccelerationAndVelocityLimitOptions) {
  ModelOptions options;
  options.acceleration_limits = {{"j1", 4.0}};
  options.velocity_limits = {{"j1", 1.5}};
  const RobotModel model = RobotModel::fromUrdfString(twoLinkUrdf("revolute"), options);
  EXPECT_DOUBLE_EQ(model.joints()[0].limits.acceleration, 4.0);
  EXPECT_DOUBLE_EQ(model.joints()[0].limits.velocity, 1.5);
  EXPECT_TRUE(std::isinf(RobotModel::fromUrdfString(twoLinkUrdf("revolute"))
                             .joints()[0]
                             .limits.acceleration));

  options.velocity_limits = {{"j1", 2.5}};  // the URDF says 2
  expectInputError([&] { RobotModel::fromUrdfString(twoLinkUrdf("revolute"), options); },
                   {"velocity limit for joint 'j1'", "2.5", "above the URDF's 2"});
  options.velocity_limits.clear();
  options.acceleration_limits = {{"j9", 4.0}};
  expectInputError([&] { RobotModel::fromUrdfString(twoLinkUrdf("revolute"), options); },
                   {"joint 'j9'", "no such joint"});
  options.acceleration_limits = {{"j1", -1.0}};
  expectInputError([&] { RobotModel::fromUrdfString(twoLinkUrdf("revolute"), options); },
                   {"joint 'j1'", "got -1"});
}

TEST(RobotModel, DrakeAccelerationLimitsAreReadAndOptionsOverrideThem) {
  const std::string drake = R"(<limit lower="-1" upper="1" velocity="2" effort="3" drake:acceleration="7.5"/>)";
  EXPECT_DOUBLE_EQ(RobotModel::fromUrdfString(twoLinkUrdf("revolute", "", drake)).joints()[0].limits.acceleration, 7.5);
  ModelOptions options;
  options.acceleration_limits = {{"j1", 4.0}};
  EXPECT_DOUBLE_EQ(RobotModel::fromUrdfString(twoLinkUrdf("revolute", "", drake), options).joints()[0].limits.acceleration,
                   4.0);
  expectInputError([&] {
    RobotModel::fromUrdfString(twoLinkUrdf("revolute", "", R"(<limit lower="-1" upper="1" velocity="2" effort="3" drake:acceleration="-2"/>)"));
  }, {"joint 'j1'", "drake:acceleration=\"-2\"", "got -2", "line 5"});
  expectInputError([&] {
    RobotModel::fromUrdfString(twoLinkUrdf("revolute", "", R"(<limit lower="-1" upper="1" velocity="2" effort="3" drake:acceleration="fast"/>)"));
  }, {"joint 'j1'", "expected a number"});
  expectInputError([&] {
    RobotModel::fromUrdfString(twoLinkUrdf("revolute", "", R"(<limit lower="-1" upper="1" velocity="2" effort="3" drake:acceleration="0"/>)"));
  }, {"joint 'j1'", "got 0"});
  expectInputError([&] {
    RobotModel::fromUrdfString(twoLinkUrdf("revolute", "", R"(<limit lower="-1" upper="1" velocity="2" effort="3" drake:acceleration="1e999"/>)"));
  }, {"joint 'j1'", "drake:acceleration"});
}

TEST(RobotModel, ZeroAxisIsAnError) {
  const std::string urdf = R"(<robot name="z"><link name="a"/>
    <joint name="j" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 0 0"/></joint>
    <link name="b"/></robot>)";
  try {
    const RobotModel model = RobotModel::fromUrdfString(urdf);
    // urdfdom may itself reject the zero axis; if it passes one through, we must.
    ADD_FAILURE() << "zero axis accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("'j'"));
  }
}

TEST(RobotModel, QSizeAndLimitChecks) {
  const RobotModel model = RobotModel::fromUrdfString(twoLinkUrdf("revolute"));
  EXPECT_THROW(model.jointsOutsideLimits(Eigen::VectorXd::Zero(2)), InputError);
  EXPECT_TRUE(model.jointsOutsideLimits(Eigen::VectorXd::Constant(1, 0.5)).empty());
  EXPECT_EQ(model.jointsOutsideLimits(Eigen::VectorXd::Constant(1, 1.5)).size(), 1u);
  EXPECT_EQ(model.jointsOutsideLimits(Eigen::VectorXd::Constant(1, NAN)).size(), 1u);
}

}  // namespace
}  // namespace irk

namespace irk {
namespace {

// Found by fuzz_urdf: urdfdom accepts a link that is the child of two joints (a loop l2 → l3 → l2),
// and the tip search then recursed until the stack overflowed. A loop the root cannot reach, with
// the base inside it, would have made the walks run forever.
TEST(RobotModel, LoopsOfJointsAreRejectedByName) {
  const std::string head = R"(<robot name="loop"><link name="base"/><link name="l1"/><link name="l2"/><link name="l3"/>
    <joint name="a" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
      <limit lower="-1" upper="1" velocity="1" effort="1"/></joint>)";
  const std::string revolute = R"(" type="revolute"><axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="1" effort="1"/>)";
  const std::string two_parents = head + R"(<joint name="b)" + revolute + R"(<parent link="l1"/><child link="l2"/></joint>
    <joint name="c)" + revolute + R"(<parent link="l2"/><child link="l3"/></joint>
    <joint name="m)" + revolute + R"(<parent link="l3"/><child link="l2"/></joint></robot>)";
  try {
    RobotModel::fromUrdfString(two_parents);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("link 'l2' is the child of two joints"));
  }
  // l2 ↔ l3 apart from the tree (each has one parent), the base inside the loop.
  const std::string island = head + R"(<joint name="c)" + revolute + R"(<parent link="l2"/><child link="l3"/></joint>
    <joint name="m)" + revolute + R"(<parent link="l3"/><child link="l2"/></joint></robot>)";
  ModelOptions o;
  o.base_link = "l2";
  try {
    RobotModel::fromUrdfString(island, o);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("in a loop of joints"));
  }
}

}  // namespace
}  // namespace irk

namespace irk {
namespace {

// A chain of `actuated` revolute joints, then `fixed` fixed joints (every link modelled).
std::string longChainUrdf(int actuated, int fixed) {
  std::string text = "<robot name='long'>";
  const int n = actuated + fixed;
  for (int i = 0; i <= n; ++i) text += "<link name='l" + std::to_string(i) + "'/>";
  for (int i = 0; i < n; ++i) {
    const bool revolute = i < actuated;
    text += "<joint name='j" + std::to_string(i) + "' type='" + (revolute ? "revolute" : "fixed") + "'><parent link='l" +
            std::to_string(i) + "'/><child link='l" + std::to_string(i + 1) + "'/>" +
            (revolute ? "<axis xyz='0 0 1'/><limit lower='-1' upper='1' velocity='1' effort='1'/>" : "") + "</joint>";
  }
  return text + "</robot>";
}

// The link tree is walked without recursion (its depth is the file's to choose): 20 000 links
// hanging off the tip by fixed joints load, and their order is depth first as before.
TEST(RobotModel, DeepTreesLoadWithoutRecursion) {
  const RobotModel model = RobotModel::fromUrdfString(longChainUrdf(3, 20000), {}, "long.urdf");
  EXPECT_EQ(model.numJoints(), 3);
  ASSERT_EQ(model.links().size(), 20004u);
  EXPECT_EQ(model.links().front().name, "l0");
  EXPECT_EQ(model.links().back().name, "l20003");
  EXPECT_EQ(model.links()[static_cast<std::size_t>(model.tipLink())].name, "l3");
}

TEST(RobotModel, ChainsLongerThanTheQpSupportsAreRefusedByCount) {
  expectInputError([] { RobotModel::fromUrdfString(longChainUrdf(20000, 0), {}, "long.urdf"); },
                   {"long.urdf", "20000 actuated joints", "256"});
}

TEST(RobotModel, DeeplyNestedXmlAndNamesThatAreNotUtf8AreRefused) {
  std::string nested = "<robot name='n'>";
  for (int i = 0; i < 100000; ++i) nested += "<a>";
  for (int i = 0; i < 100000; ++i) nested += "</a>";
  expectInputError([&] { RobotModel::fromUrdfString(nested + "</robot>", {}, "n.urdf"); }, {"n.urdf", "nested deeper than 64"});
  std::string text = twoLinkUrdf("revolute");
  text.replace(text.find("name=\"j1\""), 9, "name=\"j\xff\"");
  expectInputError([&] { RobotModel::fromUrdfString(text, {}, "u.urdf"); }, {"u.urdf", "joint 'j\\xFF'", "not valid UTF-8"});
}

// Only regular files are read: a FIFO would block forever, /dev/zero would fill memory.
TEST(RobotModel, FilesThatAreNotRegularAreRefusedByKind) {
  namespace fs = std::filesystem;
  const fs::path fifo = fs::temp_directory_path() / ("irk_model_fifo_" + std::to_string(::getpid()) + ".urdf");
  fs::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  auto load = std::async(std::launch::async, [&] {
    try {
      RobotModel::fromUrdfFile(fifo.string());
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("loaded");
  });
  if (load.wait_for(std::chrono::seconds(10)) != std::future_status::ready) {
    std::ofstream(fifo) << "";  // unblock the reader, then fail
    ADD_FAILURE() << "reading a FIFO blocked";
  }
  EXPECT_THAT(load.get(), ::testing::AllOf(::testing::HasSubstr(fifo.string()), ::testing::HasSubstr("FIFO")));
  fs::remove(fifo);
  expectInputError([] { RobotModel::fromUrdfFile("/dev/zero"); }, {"/dev/zero", "character device"});
  expectInputError([] { RobotModel::fromUrdfFile("/tmp"); }, {"/tmp", "folder"});
}

// Files are read whole and exactly, whatever their size, and the limit holds; reading costs the
// file's size, not the limit's (the reader once filled a buffer of the limit for every URDF).
TEST(ReadFileText, ReadsEveryByteOfFilesOfAnySizeAndHoldsTheLimit) {
  const fs::path dir = fs::temp_directory_path() / ("irk_read_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  for (const std::size_t size : {0u, 1u, 4095u, 4096u, 4097u, 300000u}) {
    std::string content(size, '\0');
    for (std::size_t i = 0; i < size; ++i) content[i] = static_cast<char>((i * 131 + 7) % 256);
    const fs::path path = dir / ("f" + std::to_string(size));
    std::ofstream(path, std::ios::binary).write(content.data(), static_cast<std::streamsize>(size));
    EXPECT_EQ(readFileText(path.string(), 300000, "a test"), content) << size;
    if (size > 0) {
      const std::string name = path.string();
      expectInputError([&] { readFileText(name, size - 1, "a test"); }, {name.c_str(), "over the limit", "a test"});
    }
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace irk
