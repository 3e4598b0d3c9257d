// The plant: the MuJoCo model irk builds has irk's kinematics; the physics-in-the-loop run tracks
// the kinematic one with a stiff servo and sees what latency does.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <fstream>
#include <iterator>
#include <map>
#include <random>

#include "../plant/src/mujoco_scene.hpp"
#include "irk/kinematics.hpp"
#include "irk/plant/mjcf.hpp"
#include "irk/plant/mujoco_plant.hpp"
#include "support/test_support.hpp"

namespace irk {
namespace {

// At random q within the limits, every link frame of MuJoCo's model (its site) is where irk's
// forward kinematics puts it, to 1e-9.
void expectSameKinematics(const RobotModel& model) {
  const plant::Mjcf mjcf = plant::buildMjcf(model, {});
  MujocoScene scene = MujocoScene::fromXml(mjcf.xml, mjcf.files);
  const mjModel* m = scene.model.get();
  mjData* d = scene.data.get();
  KinematicsData data(model);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd q(model.numJoints());
    for (int i = 0; i < model.numJoints(); ++i) {
      const JointLimits& l = model.joints()[static_cast<std::size_t>(i)].limits;
      const double lo = std::isfinite(l.lower) ? l.lower : -3.0, hi = std::isfinite(l.upper) ? l.upper : 3.0;
      q[i] = lo + (hi - lo) * u(rng);
      const int j = mj_name2id(m, mjOBJ_JOINT, plant::mjcfJointName(model, i).c_str());
      ASSERT_GE(j, 0);
      d->qpos[m->jnt_qposadr[j]] = q[i];
    }
    mj_kinematics(m, d);
    forwardKinematics(model, data, q);
    for (std::size_t l = 0; l < model.links().size(); ++l) {
      const int s = mj_name2id(m, mjOBJ_SITE, plant::mjcfLinkSiteName(model, static_cast<int>(l)).c_str());
      ASSERT_GE(s, 0);
      const Eigen::Isometry3d& X = data.linkPoses()[l];
      const Eigen::Map<const Eigen::Vector3d> p(d->site_xpos + 3 * s);
      const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(d->site_xmat + 9 * s);
      EXPECT_TRUE(test::CompareMatrices(p, X.translation(), 1e-9)) << model.links()[l].name;
      EXPECT_TRUE(test::CompareMatrices(R, X.linear(), 1e-9)) << model.links()[l].name;
    }
  }
}

TEST(MjcfBuilder, MujocoKinematicsEqualIrksOnIrk7) {
  expectSameKinematics(RobotModel::fromUrdfFile(test::projectDir() + "/robots/irk7/irk7.urdf"));
}

TEST(MjcfBuilder, MujocoKinematicsEqualIrksOnPandaAndUr5) {
  IRK_REQUIRE_SHARED();
  const std::string r = test::sharedDir() + "/robots/";
  ModelOptions panda;
  panda.tip_link = "panda_hand_tcp";
  expectSameKinematics(RobotModel::fromUrdfFile(r + "panda/panda.urdf", panda));
  expectSameKinematics(RobotModel::fromUrdfFile(r + "ur5/ur5_robot.urdf"));
}

}  // namespace
}  // namespace irk

namespace irk {
namespace {

RobotModel irk7() { return RobotModel::fromUrdfFile(test::projectDir() + "/robots/irk7/irk7.urdf"); }

// A constant joint velocity command, held by the stiff velocity servo: the physics' q follows the
// command's integral (gravity compensated), within a little of the servo's lag.
TEST(MujocoPlant, VelocityServoFollowsAConstantCommand) {
  const RobotModel model = irk7();
  plant::MujocoPlant plant(model, {});
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(model.numJoints());
  q0[1] = -0.6;
  q0[3] = 1.4;
  plant.reset(q0, 0.001);
  Eigen::VectorXd command = Eigen::VectorXd::Constant(model.numJoints(), 0.2);
  for (int k = 0; k < 1000; ++k) plant.apply(command, k * 0.001);
  const Eigen::VectorXd expected = q0 + command * 1.0;
  EXPECT_TRUE(test::CompareMatrices(plant.physicsQ(), expected, 0.01));
  EXPECT_LT(plant.metrics().tracking_error_max, 0.01);
}

}  // namespace
}  // namespace irk

#include "irk/geometry/proximity.hpp"
#include "irk/scenario/run.hpp"
#include "irk/scenario/scenario.hpp"

namespace irk {
namespace {

Scenario boxes() { return readScenario(test::projectDir() + "/data/scenarios/irk7_boxes.yaml"); }

ScenarioRun runIt(const Scenario& s) {
  geometry::Proximity proximity(*s.model, s.obstacles, s.proximity);
  return runScenarioMethods(s, proximityWitnesses(proximity));
}

const nlohmann::json& physicsOf(const ScenarioRun& run, const std::string& method) {
  return run.summary.at("methods").at(method).at("physics");
}

// A stiff velocity servo without latency: the arm in MuJoCo is where the kinematic run puts it.
TEST(MujocoPlant, StiffVelocityServoTracksTheKinematicRun) {
  Scenario s = boxes();
  s.methods = {"irk"};
  const ScenarioRun kinematic = runIt(s);
  s.plant = "mujoco";
  s.plant_options.velocity_gain = 1000;
  const ScenarioRun physics = runIt(s);
  ASSERT_EQ(kinematic.results[0].log.size(), physics.results[0].log.size());
  double worst = 0;
  for (std::size_t k = 0; k < kinematic.results[0].log.size(); ++k)
    worst = std::max(worst, (kinematic.results[0].log[k].q - physics.results[0].log[k].q).cwiseAbs().maxCoeff());
  EXPECT_LT(worst, 0.01);
  EXPECT_LT(physicsOf(physics, "irk").at("tracking_error_max").get<double>(), 0.005);
  EXPECT_FALSE(kinematic.summary.at("methods").at("irk").contains("physics"));
}

// Between the boxes the plain QP's arm (no smoothing) and the gradient baseline touch a box in the
// physics; irk's does not.
TEST(MujocoPlant, ThePlainQpsArmTouchesABoxInThePhysicsAndIrksDoesNot) {
  Scenario s = boxes();
  s.methods = {"irk", "irk_plain"};
  s.plant = "mujoco";
  const ScenarioRun run = runIt(s);
  EXPECT_EQ(physicsOf(run, "irk").at("contacts").get<int>(), 0);
  EXPECT_GT(physicsOf(run, "irk").at("min_clearance").get<double>(), 0.0);
  EXPECT_GT(physicsOf(run, "irk_plain").at("contact_steps").get<int>(), 0);
  EXPECT_GT(physicsOf(run, "irk_plain").at("max_penetration").get<double>(), 0.0);
}

// Paper example 1's d_S (0.2 m) is beyond the default reach of MuJoCo's near pairs (0.1 m): the run
// measures out to 2 d_S, so irk's clearance near d_S is a distance, not "none near" (null, as it
// was); a reach the file gives is kept.
TEST(MujocoPlant, TheClearanceIsMeasuredOutToTwiceTheSafetyDistance) {
  Scenario s = readScenario(test::projectDir() + "/data/scenarios/paper_example1.yaml");
  s.methods = {"irk"};
  s.plant = "mujoco";
  const nlohmann::json clearance = physicsOf(runIt(s), "irk").at("min_clearance");
  ASSERT_TRUE(clearance.is_number()) << clearance;
  EXPECT_GT(clearance.get<double>(), 0.1);
  s.plant_options.clearance_reach = 0.1;
  s.plant_clearance_reach_given = true;
  EXPECT_TRUE(physicsOf(runIt(s), "irk").at("min_clearance").is_null());
}

// The moving sphere comes at the arm: with the physics, irk keeps clear of it and the plain QP is hit.
TEST(MujocoPlant, TheMovingSphereHitsThePlainQpsArmAndNotIrks) {
  Scenario s = readScenario(test::projectDir() + "/data/scenarios/irk7_moving_sphere.yaml");
  s.methods = {"irk", "irk_plain"};
  s.plant = "mujoco";
  const ScenarioRun run = runIt(s);
  EXPECT_EQ(physicsOf(run, "irk").at("contacts").get<int>(), 0);
  EXPECT_GT(physicsOf(run, "irk_plain").at("contacts").get<int>(), 0);
}

// irk7's URDF gives no <inertial>: each moving body gets the stated one, and inspect's line says so.
TEST(MujocoPlant, ALinkWithoutInertiaGetsTheStatedOne) {
  const RobotModel model = irk7();
  const std::vector<std::string> stated = plant::statedInertias(model);
  ASSERT_EQ(stated.size(), static_cast<std::size_t>(model.numJoints()));
  EXPECT_NE(stated[0].find("0.01 kg"), std::string::npos) << stated[0];
  const plant::Mjcf mjcf = plant::buildMjcf(model, {});
  MujocoScene scene = MujocoScene::fromXml(mjcf.xml, mjcf.files);
  for (int b = 1; b < scene.model->nbody; ++b) EXPECT_DOUBLE_EQ(scene.model->body_mass[b], plant::kStatedMass);
}

TEST(MujocoPlant, TheUrdfsInertiasAreKeptWhereGiven) {
  IRK_REQUIRE_SHARED();
  ModelOptions options;
  options.tip_link = "panda_hand_tcp";
  const RobotModel panda = RobotModel::fromUrdfFile(test::sharedDir() + "/robots/panda/panda.urdf", options);
  EXPECT_TRUE(plant::statedInertias(panda).empty());
}

// A slider along x (effort `effort` N) whose carriage link holds `carriage` (URDF elements); `joint`
// adds elements to its joint.
RobotModel slider(const std::string& carriage, double effort = 100, const std::string& joint = "") {
  return RobotModel::fromUrdfString(R"(<robot name="slider"><link name="base"/>
    <joint name="slide" type="prismatic"><parent link="base"/><child link="carriage"/><axis xyz="1 0 0"/>
      <limit lower="-10" upper="10" effort=")" + std::to_string(effort) + R"(" velocity="1"/>)" + joint +
                                    "</joint><link name=\"carriage\">" + carriage + "</link></robot>");
}

// The mass of each body of MuJoCo's Panda is the sum of the URDF's <mass> of the links it carries
// (read here from the file's text), as the model carries them: 16.8 kg in all (link0's 0.63 kg is the base's).
TEST(MujocoPlant, TheMjcfsMassesAreTheUrdfs) {
  IRK_REQUIRE_SHARED();
  ModelOptions options;
  options.tip_link = "panda_hand_tcp";
  const std::string path = test::sharedDir() + "/robots/panda/panda.urdf";
  const RobotModel panda = RobotModel::fromUrdfFile(path, options);
  std::ifstream file(path);
  const std::string text((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  std::map<std::string, double> urdf_mass;
  for (std::size_t at = text.find("<link name=\""); at != std::string::npos; at = text.find("<link name=\"", at + 1)) {
    const std::size_t name_at = at + 12, next = text.find("<link name=\"", name_at);
    const std::string name = text.substr(name_at, text.find('"', name_at) - name_at);
    const std::size_t mass_at = text.find("<mass value=\"", name_at);
    if (mass_at < next) urdf_mass[name] = std::stod(text.substr(mass_at + 13));
  }
  const plant::Mjcf mjcf = plant::buildMjcf(panda, {});
  MujocoScene scene = MujocoScene::fromXml(mjcf.xml, mjcf.files);
  double total = 0;
  for (int i = 0; i < panda.numJoints(); ++i) {
    double expected = 0;
    for (const Link& link : panda.links())
      if (link.body == i) expected += urdf_mass.at(link.name);
    const int j = mj_name2id(scene.model.get(), mjOBJ_JOINT, plant::mjcfJointName(panda, i).c_str());
    EXPECT_NEAR(scene.model->body_mass[scene.model->jnt_bodyid[j]], expected, 1e-12) << panda.joints()[i].name;
    total += scene.model->body_mass[scene.model->jnt_bodyid[j]];
  }
  EXPECT_NEAR(total, 16.79, 0.01);
}

// A model from URDF text has its links' inertias too (it had the stated 10 g: the text was not read
// again): the slider's 2.5 kg carriage, its centre of mass and its inertia turned by the origin's yaw.
TEST(MujocoPlant, AModelFromAUrdfStringHasItsInertias) {
  const RobotModel model = slider(R"(<inertial><origin xyz="0.1 0 0" rpy="0 0 1.5707963267948966"/><mass value="2.5"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.03"/></inertial>)",
                                   10, R"(<dynamics damping="0.5" friction="0.25"/>)");
  EXPECT_TRUE(plant::statedInertias(model).empty());
  const LinkInertial& inertial = model.links()[1].inertial;
  EXPECT_EQ(inertial.mass, 2.5);
  EXPECT_TRUE(test::CompareMatrices(inertial.inertia, Eigen::Vector3d(0.02, 0.01, 0.03).asDiagonal().toDenseMatrix(), 1e-15));
  const plant::Mjcf mjcf = plant::buildMjcf(model, {});
  MujocoScene scene = MujocoScene::fromXml(mjcf.xml, mjcf.files);
  const mjModel* m = scene.model.get();
  EXPECT_DOUBLE_EQ(m->body_mass[1], 2.5);
  EXPECT_TRUE(test::CompareMatrices(Eigen::Map<const Eigen::Vector3d>(m->body_ipos + 3), Eigen::Vector3d(0.1, 0, 0), 1e-12));
  Eigen::Vector3d principal(m->body_inertia[3], m->body_inertia[4], m->body_inertia[5]);
  std::sort(principal.data(), principal.data() + 3);
  EXPECT_TRUE(test::CompareMatrices(principal, Eigen::Vector3d(0.01, 0.02, 0.03), 1e-12));
  EXPECT_DOUBLE_EQ(m->dof_damping[0], 0.5);
  EXPECT_DOUBLE_EQ(m->dof_frictionloss[0], 0.25);
}

// Under measurement latency the controller sees q and q̇ of the same past cycle: the measured q̇ is
// the physics' q̇ of `measurement_latency` cycles ago (it was the physics' q̇ now), with or without
// the finite difference (whose q is late already).
TEST(MujocoPlant, TheMeasuredVelocityIsAsLateAsTheMeasuredPosition) {
  const RobotModel model = irk7();
  for (bool difference : {false, true}) {
    plant::MujocoPlantOptions o;
    o.measurement_latency = 4;
    o.finite_difference_velocity = difference;
    plant::MujocoPlant plant(model, {}, o);
    Eigen::VectorXd q0 = Eigen::VectorXd::Zero(model.numJoints());
    q0[3] = 1.4;
    plant.reset(q0, 0.001);
    std::vector<Eigen::VectorXd> q_was, qdot_was;
    for (int k = 0; k < 40; ++k) {
      plant.apply(Eigen::VectorXd::Constant(model.numJoints(), 0.01 * k), k * 0.001);
      q_was.push_back(plant.physicsQ());
      qdot_was.push_back(plant.physicsQdot());
      if (k < 5) continue;
      EXPECT_TRUE(test::CompareMatrices(plant.q(), q_was[static_cast<std::size_t>(k - 4)], 1e-12)) << k;
      const Eigen::VectorXd expected =
          difference ? Eigen::VectorXd((q_was[static_cast<std::size_t>(k - 4)] - q_was[static_cast<std::size_t>(k - 5)]) / 0.001)
                     : qdot_was[static_cast<std::size_t>(k - 4)];
      EXPECT_TRUE(test::CompareMatrices(plant.qdot(), expected, 1e-9)) << k << (difference ? " difference" : "");
    }
  }
}

}  // namespace
}  // namespace irk

namespace irk {
namespace {

// The physics step allocates nothing after its first cycle, with latency, noise and an obstacle.
TEST(MujocoPlant, ApplyAllocatesNothingAfterTheFirstCycle) {
  IRK_REQUIRE_ALLOCATION_COUNTER();
  const Scenario s = boxes();
  plant::MujocoPlantOptions o;
  o.command_latency = 3;
  o.measurement_latency = 2;
  o.encoder_noise = 1e-4;
  o.finite_difference_velocity = true;
  plant::MujocoPlant plant(*s.model, s.obstacles, o);
  plant.reset(s.initial_q, 0.001);
  const Eigen::VectorXd command = Eigen::VectorXd::Constant(s.model->numJoints(), 0.05);
  plant.apply(command, 0.0);
  test::beginCountingAllocations();
  for (int k = 1; k < 200; ++k) plant.apply(command, k * 0.001);
  EXPECT_EQ(test::endCountingAllocations(), 0);
}

}  // namespace
}  // namespace irk

#include "irk/scenario/mjcf_output.hpp"

namespace irk {
namespace {

// The written model opens in MuJoCo from disk, its meshes found beside it (Panda's are meshes).
TEST(MjcfOutput, TheWrittenModelCompilesFromDiskWithItsMeshes) {
  IRK_REQUIRE_SHARED();
  ModelOptions options;
  options.tip_link = "panda_hand_tcp";
  const RobotModel panda = RobotModel::fromUrdfFile(test::sharedDir() + "/robots/panda/panda.urdf", options);
  test::TempFolder folder("irk_mjcf_output");
  const std::vector<std::string> files =
      MjcfOutput(panda, {}, folder.path("panda.xml"), "--write-mjcf", false, {}).write();
  ASSERT_GT(files.size(), 1u);
  const MujocoScene scene = MujocoScene::fromFile(files[0]);
  EXPECT_EQ(scene.model->njnt, panda.numJoints());
  EXPECT_EQ(scene.model->nmesh, static_cast<int>(files.size()) - 1);
}

}  // namespace
}  // namespace irk

namespace irk {
namespace {

// What the physics says of a slider carrying a 6 cm box (its collision origin at `xyz`, turned by
// R) beside a 2 cm box at the world's origin (a cloud's voxel), after one cycle at rest at q = 0.
struct OneCycle {
  int contacts = 0;
  double penetration = 0.0, clearance = 0.0;
};

OneCycle boxBesideAVoxel(const Eigen::Vector3d& xyz, const Eigen::Matrix3d& R) {
  const Eigen::Vector3d ypr = R.eulerAngles(2, 1, 0);
  char origin[256];
  std::snprintf(origin, sizeof origin, "xyz=\"%.17g %.17g %.17g\" rpy=\"%.17g %.17g %.17g\"", xyz.x(), xyz.y(),
                xyz.z(), ypr[2], ypr[1], ypr[0]);
  const RobotModel model = slider(std::string("<collision><origin ") + origin +
                                  R"(/><geometry><box size="0.06 0.06 0.06"/></geometry></collision>)");
  const geometry::Obstacle voxel = geometry::Obstacle::box("voxel", Eigen::Vector3d::Constant(0.02),
                                                           geometry::Motion::fixed(Eigen::Isometry3d::Identity()));
  plant::MujocoPlant plant(model, {voxel});
  plant.reset(Eigen::VectorXd::Zero(1), 0.001);
  plant.apply(Eigen::VectorXd::Zero(1), 0.0);
  return {static_cast<int>(plant.metrics().contacts), plant.metrics().max_penetration, plant.clearanceNow()};
}

// A corner of the box points at the voxel's face from x: the clearance is x − 0.03√3 − 0.01 (MuJoCo's
// box–box collider, with the margin the clearance was read through, said half of it).
TEST(MujocoPlant, TheClearanceOfABoxsCornerIsTheAnalyticDistance) {
  const Eigen::Matrix3d corner_at_minus_x =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(-1, 0, 0)).toRotationMatrix();
  for (double x : {0.07, 0.1, 0.13}) {
    const OneCycle c = boxBesideAVoxel(Eigen::Vector3d(x, 0, 0), corner_at_minus_x);
    EXPECT_EQ(c.contacts, 0) << x;
    EXPECT_NEAR(c.clearance, x - 0.03 * std::sqrt(3.0) - 0.01, 1e-6) << x;
  }
}

// A face of the box 5 mm into the voxel: the physics' penetration is 5 mm (the box–box collider said
// 2.5 mm).
TEST(MujocoPlant, ThePenetrationOfAKnownOverlapIsItsDepth) {
  const OneCycle c = boxBesideAVoxel(Eigen::Vector3d(0.035, 0, 0), Eigen::Matrix3d::Identity());
  EXPECT_EQ(c.contacts, 1);
  EXPECT_NEAR(c.penetration, 0.005, 1e-4);
  EXPECT_NEAR(c.clearance, -0.005, 1e-4);
}

// The pose of irk7's tool box by a voxel of the shelf at which irk_plain's run in irk7_shelf.yaml went
// 13 cm "deep": the two are 7.6 cm apart (FCL's and MuJoCo's own convex collider agree), but MuJoCo's
// colliders, given the geom margin, reported a contact 11 cm deep, and it pushed the arm.
TEST(MujocoPlant, ANearPairIsNoContact) {
  const Eigen::Matrix3d R = Eigen::Quaterniond(0.779493, 0.304986, -0.514074, -0.187357).normalized().toRotationMatrix();
  const OneCycle c = boxBesideAVoxel(Eigen::Vector3d(0.0555, 0.1195, -0.05411), R);
  EXPECT_EQ(c.contacts, 0);
  EXPECT_EQ(c.penetration, 0.0);
  EXPECT_NEAR(c.clearance, 0.0764, 5e-4);
}

}  // namespace
}  // namespace irk

#include "irk/errors.hpp"
#include "irk/geometry/occupancy_map.hpp"
#include "irk/geometry/point_cloud.hpp"

namespace irk {
namespace {

// A flat cloud of `n` occupied 1 cm voxels (one point at each centre, a row of 200 at a time).
geometry::Obstacle flatCloud(int n) {
  geometry::PointCloud cloud;
  for (int k = 0; k < n; ++k) cloud.points.emplace_back(0.01f * (k % 200) + 0.005f, 0.01f * (k / 200) + 0.005f, 1.005f);
  geometry::OccupancyMapOptions options;
  options.resolution = 0.01;
  options.mode = geometry::InsertMode::kOccupiedOnly;
  return geometry::Obstacle::fromPoints("flat", cloud, options, Eigen::Isometry3d::Identity(), nullptr);
}

// A cloud becomes one box geom per occupied voxel, up to kMaxCloudVoxels; one more is an error that
// names the obstacle, its count and the cap.
TEST(MjcfBuilder, ACloudOfMoreThanTheCapsVoxelsIsRefused) {
  const RobotModel model = irk7();
  const geometry::Obstacle at_cap = flatCloud(static_cast<int>(plant::kMaxCloudVoxels));
  ASSERT_EQ(at_cap.cloud->numOccupied(), plant::kMaxCloudVoxels);
  const std::string xml = plant::buildMjcf(model, {at_cap}).xml;
  std::size_t boxes = 0;
  for (std::size_t at = xml.find("name=\"obstacle:flat:"); at != std::string::npos;
       at = xml.find("name=\"obstacle:flat:", at + 1))
    ++boxes;
  EXPECT_EQ(boxes, plant::kMaxCloudVoxels);
  const geometry::Obstacle past_cap = flatCloud(static_cast<int>(plant::kMaxCloudVoxels) + 1);
  try {
    plant::buildMjcf(model, {past_cap});
    ADD_FAILURE() << "a cloud of 20001 voxels was taken";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "obstacle 'flat': its point cloud has 20001 occupied voxels; the MuJoCo model takes at most 20000 "
              "(one box each): give it a coarser resolution");
  }
}

}  // namespace
}  // namespace irk

namespace irk {
namespace {

// A 10 g slider (the stated inertia) with a 1 N effort: a velocity step of 0.5 m/s asks the servo
// for 0.01 kg · 200/s · 0.5 m/s = 1 N in one 1 ms step, ten times the rise a drive takes (1 N in
// kTorqueRiseTime); the same velocity reached over a second rises a thousand times slower.
TEST(MujocoPlant, TheTorqueRateCountsTheSpikeOfAStepAndNotOfARamp) {
  const RobotModel model = slider("", 1);
  for (bool step : {true, false}) {
    plant::MujocoPlant plant(model, {});
    plant.reset(Eigen::VectorXd::Zero(1), 0.001);
    for (int k = 0; k < 1100; ++k) {
      const double v = k < 100 ? 0.0 : step ? 0.5 : std::min(0.5, 0.5 * (k - 100) / 1000.0);
      plant.apply(Eigen::VectorXd::Constant(1, v), k * 0.001);
    }
    const plant::PhysicsMetrics m = plant.metrics();
    if (step) {
      EXPECT_NEAR(m.max_torque_rate_ratio, 10.0, 0.1);
      EXPECT_GE(m.torque_spike_steps, 1);
    } else {
      EXPECT_LT(m.max_torque_rate_ratio, 0.02);
      EXPECT_EQ(m.torque_spike_steps, 0);
    }
  }
}

}  // namespace
}  // namespace irk

#include <filesystem>

namespace irk {
namespace {

// A shell of 1 cm voxels 2 to 9 cm from the slider's box: more near pairs than MuJoCo's contact
// buffer holds. The cycles say so (clearance_incomplete_steps), and MuJoCo's warning is neither
// printed on stdout nor appended to MUJOCO_LOG.TXT in the working directory (as it was).
TEST(MujocoPlant, AClearanceQueryBeyondTheContactBufferIsCountedAndSilent) {
  const RobotModel model = slider(R"(<collision><geometry><box size="0.06 0.06 0.06"/></geometry></collision>)");
  geometry::PointCloud cloud;
  for (int i = -12; i <= 12; ++i)
    for (int j = -12; j <= 12; ++j)
      for (int k = -12; k <= 12; ++k)
        if (std::max({std::abs(i), std::abs(j), std::abs(k)}) >= 5)
          cloud.points.emplace_back(0.01f * i + 0.005f, 0.01f * j + 0.005f, 0.01f * k + 0.005f);
  geometry::OccupancyMapOptions options;
  options.resolution = 0.01;
  options.mode = geometry::InsertMode::kOccupiedOnly;
  const geometry::Obstacle shell =
      geometry::Obstacle::fromPoints("shell", cloud, options, Eigen::Isometry3d::Identity(), nullptr);
  test::TempFolder folder("irk_plant_warning");
  const std::filesystem::path before = std::filesystem::current_path();
  std::filesystem::current_path(folder.path(""));
  testing::internal::CaptureStdout();
  plant::MujocoPlant plant(model, {shell});
  plant.reset(Eigen::VectorXd::Zero(1), 0.001);
  for (int k = 0; k < 3; ++k) plant.apply(Eigen::VectorXd::Zero(1), k * 0.001);
  const std::string printed = testing::internal::GetCapturedStdout();
  const bool log_written = std::filesystem::exists("MUJOCO_LOG.TXT");
  std::filesystem::current_path(before);
  EXPECT_EQ(plant.metrics().contacts, 0);
  EXPECT_EQ(plant.metrics().clearance_incomplete_steps, 3);
  EXPECT_EQ(printed, "");
  EXPECT_FALSE(log_written);
}

// A collision primitive of no surface (Drake's Jaco has spheres of radius 0) is a point: MuJoCo
// refuses a geom of size 0 ("sizes must be positive"), so the model leaves it out and compiles,
// with the link's other elements as geoms.
TEST(MjcfBuilder, APrimitiveOfNoSurfaceIsLeftOutAndTheModelCompiles) {
  const RobotModel model =
      slider(R"(<collision><geometry><sphere radius="0"/></geometry></collision>
                <collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision>)");
  const plant::Mjcf mjcf = plant::buildMjcf(model, {});
  EXPECT_EQ(mjcf.xml.find("arm:carriage:0"), std::string::npos) << mjcf.xml;
  EXPECT_NE(mjcf.xml.find("arm:carriage:1"), std::string::npos) << mjcf.xml;
  EXPECT_NO_THROW(MujocoScene::fromXml(mjcf.xml, mjcf.files));
}

}  // namespace
}  // namespace irk
