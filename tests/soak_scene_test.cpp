// The soak's scene on small arms (one and three joints, links of 15 cm): its moving obstacles start
// beyond d_S + sigma2 of every link, measured by a Proximity of its own, and a soak on them passes.

#include "soak.hpp"
#include "soak_scene.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "irk/scenario/scenario.hpp"

namespace irk::apps {
namespace {

namespace fs = std::filesystem;

struct Arm {
  int joints;
  bool along_axis;  // one joint about z with its link along z: it cannot move out of the way
};
void PrintTo(const Arm& arm, std::ostream* os) {
  *os << arm.joints << " joints" << (arm.along_axis ? ", link on its axis" : "");
}

// A serial arm of `joints` revolute joints (about z, y, z, ...), links of 15 cm along x (or z),
// each a 2 cm cylinder, 5 cm above the base; and a scenario for it with the controller of irk7's.
std::string writeSmallArm(const fs::path& dir, const Arm& arm) {
  const int joints = arm.joints;
  const char* along = arm.along_axis ? "0 0 0.15" : "0.15 0 0";
  std::ostringstream urdf;
  urdf << "<?xml version=\"1.0\"?>\n<robot name=\"small" << joints << "\">\n  <link name=\"base_link\"/>\n";
  std::string parent = "base_link";
  for (int i = 0; i < joints; ++i) {
    const std::string link = "l" + std::to_string(i);
    urdf << "  <joint name=\"j" << i << "\" type=\"revolute\"><parent link=\"" << parent << "\"/><child link=\"" << link
         << "\"/><origin xyz=\"" << (i == 0 ? "0 0 0.05" : along) << "\"/><axis xyz=\""
         << (i % 2 == 0 ? "0 0 1" : "0 1 0")
         << "\"/><limit lower=\"-2.5\" upper=\"2.5\" velocity=\"1.5\" effort=\"10\"/></joint>\n"
         << "  <link name=\"" << link << "\"><collision>"
         << (arm.along_axis ? "<origin xyz=\"0 0 0.075\"/>"
                            : "<origin xyz=\"0.075 0 0\" rpy=\"0 1.5707963267948966 0\"/>")
         << "<geometry><cylinder radius=\"0.02\" length=\"0.15\"/></geometry></collision></link>\n";
    parent = link;
  }
  urdf << "  <joint name=\"tip_joint\" type=\"fixed\"><parent link=\"" << parent
       << "\"/><child link=\"tip\"/><origin xyz=\"" << along << "\"/></joint>\n  <link name=\"tip\"/>\n</robot>\n";
  const std::string name = "small" + std::to_string(joints) + (arm.along_axis ? "z" : "x");
  std::ofstream(dir / (name + ".urdf")) << urdf.str();
  std::string q = "0.3";
  for (int i = 1; i < joints; ++i) q += ", 0.3";
  std::ofstream(dir / (name + ".yaml"))
      << "name: " << name << "\nrobot:\n  urdf: " << name << ".urdf\n  tip: tip\n  initial_q: [" << q
      << "]\ntask:\n  axes: [x, y, z]\n  position_gain: 10\n"
      << "  trajectory: {type: circle, center: [0.1, 0, 0.3], radius: 0.02, period: 6}\n"
      << "controller:\n  dt: 0.001\n  duration: 1\n  safety_distance: 0.05\n  sigma1: 0.1\n"
      << "  sigma2: 0.2\nmethods: [irk]\n";
  return (dir / (name + ".yaml")).string();
}

class SmallArm : public ::testing::TestWithParam<Arm> {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("irk_soak_scene_" + std::to_string(::getpid()) + "_" +
                                        std::to_string(GetParam().joints) + (GetParam().along_axis ? "z" : "x"));
    fs::create_directories(dir_);
    file_ = writeSmallArm(dir_, GetParam());
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
  std::string file_;
};

// The scene as the soak builds it, for several seeds: at t = 0, with the arm at its start, every
// moving obstacle is farther than d_S + sigma2 from every link, by the distances of an independent
// Proximity (every pair within 10 m), and by the scene's own bound.
TEST_P(SmallArm, TheSoaksObstaclesStartBeyondTheMethodsReachOfEveryLink) {
  const Scenario s = readScenario(file_);
  const RobotModel& model = *s.model;
  const double reach_of_rows = s.controller.vpcm.reach();
  for (unsigned seed = 1; seed <= 20; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937_64 rng(seed);
    KinematicsData at_start(model);
    forwardKinematics(model, at_start, s.initial_q);
    const Eigen::Vector3d base = at_start.jointOrigins().col(0);
    const double reach = tipReach(model, base, rng);
    SoakScene scene(model, s, base, reach, armExtent(model, s.initial_q, base), 10.0, rng);
    std::vector<geometry::Obstacle> moving;
    for (const geometry::Obstacle& o : scene.obstacles()) {
      if (o.shape != geometry::ObstacleShape::kPointCloud) moving.push_back(o);
    }
    ASSERT_EQ(moving.size(), 4u);
    geometry::ProximityOptions po;
    po.query_distance = 10.0;
    po.self_collision = false;
    geometry::Proximity all(model, moving, po);
    std::vector<Witness> w;
    all.compute(at_start, 0.0, w);
    ASSERT_EQ(w.size(), moving.size() * all.capsules().size()) << "every (link, obstacle) pair measured";
    for (const Witness& x : w) EXPECT_GE(x.distance, reach_of_rows) << "link " << x.link;
    EXPECT_GE(scene.clearanceBound(at_start, 0.0), reach_of_rows);
  }
}

// The soak itself: not failed, and its report says where the obstacles started. (The arm whose
// link lies on its joint's axis failed when the obstacles started inside d_S of it: its first step
// inside d_S could not be reported by a row, since no row moves that link.)
TEST_P(SmallArm, ASoakPassesAndReportsTheObstaclesStartClearance) {
  for (unsigned seed = 1; seed <= 3; ++seed) {
    SoakArgs args;
    args.scenario = file_;
    args.cycles = 20000;
    args.seed = seed;
    std::ostringstream out;
    const SoakReport r = runSoak(args, out);
    EXPECT_TRUE(r.passed()) << out.str();
    EXPECT_EQ(r.steps_inside_safety_unreported, 0) << out.str();
    const nlohmann::json j = r.toJson();
    EXPECT_DOUBLE_EQ(j["obstacle_reach"].get<double>(), 0.25);
    EXPECT_GE(j["obstacles_start_clearance"].get<double>(), 0.25) << out.str();
  }
}

INSTANTIATE_TEST_SUITE_P(Joints, SmallArm, ::testing::Values(Arm{1, false}, Arm{3, false}, Arm{1, true}),
                         [](const ::testing::TestParamInfo<Arm>& p) {
                           return std::to_string(p.param.joints) + "Joints" +
                                  (p.param.along_axis ? "LinkOnItsAxis" : "");
                         });

}  // namespace
}  // namespace irk::apps
