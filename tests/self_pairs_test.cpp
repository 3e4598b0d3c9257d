// The self-collision pairs irk skips without an SRDF (computed as MoveIt's Setup Assistant does),
// their SRDF round trip, and a real arm run with self_collision on: the task is not relaxed by pairs
// that were always near, and summary.json reports the links' clearance to each other apart.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "irk/errors.hpp"
#include "irk/geometry/proximity.hpp"
#include "irk/geometry/self_pairs.hpp"
#include "irk/kinematics.hpp"
#include "irk/model.hpp"
#include "support/run_command.hpp"
#include "support/test_support.hpp"

namespace irk {
namespace {

using namespace irk::geometry;
using ::testing::HasSubstr;

// A cylinder of radius 0.05 and `length` along z, centred at z = `z` in its link's frame.
std::string cylinder(double length, double z) {
  return "<collision><origin xyz=\"0 0 " + std::to_string(z) + "\"/><geometry><cylinder radius=\"0.05\" length=\"" +
         std::to_string(length) + "\"/></geometry></collision>";
}

std::string joint(const std::string& name, const std::string& type, const std::string& parent, const std::string& child,
                  double z, const std::string& axis) {
  return "<joint name=\"" + name + "\" type=\"" + type + "\"><parent link=\"" + parent + "\"/><child link=\"" + child +
         "\"/><origin xyz=\"0 0 " + std::to_string(z) + "\"/><axis xyz=\"" + axis +
         "\"/><limit lower=\"-0.5\" upper=\"0.5\" velocity=\"1\" effort=\"1\"/></joint>";
}

// A column: base (z 0..0.1), l1 (0.1..0.3) turning about z, then about x into "wrist" (no geometry)
// and about y into l2 (0.3..0.5), and l3 about y at 0.5 whose small cylinder hangs down to z 0.2,
// inside l1 at q = 0 (two links apart). Every joint within ±0.5 rad.
std::string columnUrdf() {
  return "<robot name=\"column\">"
         "<link name=\"base\">" + cylinder(0.1, 0.05) + "</link>" +
         joint("j1", "revolute", "base", "l1", 0.1, "0 0 1") + "<link name=\"l1\">" + cylinder(0.2, 0.1) + "</link>" +
         joint("j2a", "revolute", "l1", "wrist", 0.2, "1 0 0") + "<link name=\"wrist\"/>" +
         joint("j2", "revolute", "wrist", "l2", 0.0, "0 1 0") + "<link name=\"l2\">" + cylinder(0.2, 0.1) + "</link>" +
         joint("j3", "revolute", "l2", "l3", 0.2, "0 1 0") + "<link name=\"l3\">" + cylinder(0.05, -0.3) + "</link>" +
         "</robot>";
}

DisableReason reasonOf(const std::vector<DisabledPair>& pairs, const std::string& a, const std::string& b) {
  for (const DisabledPair& p : pairs) {
    if ((p.link1 == a && p.link2 == b) || (p.link1 == b && p.link2 == a)) return p.reason;
  }
  throw std::runtime_error(a + " / " + b + " is not disabled");
}

bool disabled(const std::vector<DisabledPair>& pairs, const std::string& a, const std::string& b) {
  return std::any_of(pairs.begin(), pairs.end(), [&](const DisabledPair& p) {
    return (p.link1 == a && p.link2 == b) || (p.link1 == b && p.link2 == a);
  });
}

struct Column : ::testing::Test {
  test::TempFolder folder{"irk_self_pairs"};
  RobotModel model = RobotModel::fromUrdfFile(folder.write("column.urdf", columnUrdf()), ModelOptions{});
  ProximityOptions options = [] {
    ProximityOptions o;
    o.self_collision_distance = 0.05;
    return o;
  }();
};

TEST_F(Column, PairsAreDisabledForTheReasonsMoveItGives) {
  const std::vector<DisabledPair> pairs = generateDisabledPairs(model, options);
  // Parent and child, and across the link without geometry.
  EXPECT_EQ(reasonOf(pairs, "base", "l1"), DisableReason::kAdjacent);
  EXPECT_EQ(reasonOf(pairs, "l2", "l3"), DisableReason::kAdjacent);
  EXPECT_EQ(reasonOf(pairs, "l1", "l2"), DisableReason::kAdjacent);
  // Two links apart and overlapping at q = 0 (the neutral configuration here).
  EXPECT_EQ(reasonOf(pairs, "l1", "l3"), DisableReason::kDefault);
  // The base and l2 are never within 5 cm: l2's capsule starts 10 cm above the base's.
  EXPECT_EQ(reasonOf(pairs, "base", "l2"), DisableReason::kNever);
  EXPECT_EQ(linkPairCount(model), 6);
  // The same on every call (a fixed seed).
  const std::vector<DisabledPair> again = generateDisabledPairs(model, options);
  EXPECT_EQ(pairNames(again), pairNames(pairs));
}

TEST_F(Column, AProximityWithoutGivenPairsSkipsTheGeneratedOnesAndNoPairIsInsideDsAtTheStart) {
  Proximity proximity(model, {}, options);
  EXPECT_EQ(proximity.disabledPairs(), pairNames(generateDisabledPairs(model, options)));
  KinematicsData data(model);
  forwardKinematics(model, data, model.neutralConfiguration());
  std::vector<Witness> out;
  proximity.compute(data, 0.0, out);
  for (const Witness& w : out) {
    EXPECT_GE(w.distance, options.self_collision_distance)
        << model.links()[w.link].name << " / " << model.links()[w.other_link].name;
  }
  // Asked not to generate them: every pair more than one joint apart, l1 / l3 inside.
  ProximityOptions all = options;
  all.generate_disabled_pairs = false;
  Proximity every(model, {}, all);
  EXPECT_GT(every.selfPairs().size(), proximity.selfPairs().size());
  out.clear();
  every.compute(data, 0.0, out);
  EXPECT_TRUE(std::any_of(out.begin(), out.end(), [](const Witness& w) { return w.distance < 0.0; }));
}

TEST_F(Column, TheSrdfWrittenReadsBackAsTheSamePairs) {
  const std::vector<DisabledPair> pairs = generateDisabledPairs(model, options);
  const std::string text = srdfText(model.name(), pairs);
  EXPECT_EQ(text.rfind(kSrdfMarker, 0), 0u);
  EXPECT_THAT(text, HasSubstr("link1=\"l1\" link2=\"l3\" reason=\"Default\""));
  const std::string path = folder.write("column.srdf", text);
  EXPECT_EQ(readSrdfDisabledPairs(path, model), pairNames(pairs));
  EXPECT_EQ(readSrdfDisabledPairs(path), pairNames(pairs));
}

TEST_F(Column, AnSrdfLinkTheModelDoesNotKnowIsAnErrorNamingFileLineAndLink) {
  const std::string path = folder.write("bad.srdf", "<robot name=\"column\">\n  <disable_collisions link1=\"l1\" link2=\"l2\"/>\n"
                                                    "  <disable_collisions link1=\"l1\" link2=\"elbow\"/>\n</robot>\n");
  try {
    readSrdfDisabledPairs(path, model);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(path));
    EXPECT_THAT(e.what(), HasSubstr("#2 (line 3)"));
    EXPECT_THAT(e.what(), HasSubstr("no link 'elbow'"));
  }
}

TEST_F(Column, ADefaultConfigurationOfAnotherSizeOrWithANaNIsAnErrorNamingIt) {
  options.default_configuration = Eigen::VectorXd::Zero(3);
  EXPECT_THROW(generateDisabledPairs(model, options), InputError);
  options.default_configuration = Eigen::VectorXd::Zero(4);
  options.default_configuration[1] = std::nan("");
  try {
    generateDisabledPairs(model, options);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("ProximityOptions.default_configuration"));
  }
}

// The UR5 of shared_ur5_circle starts with its forearm 36 mm from wrist_3 (d_S 5 cm): "default" is
// the start (the scenario's initial_q), where the neutral configuration has them apart, so that no
// pair is inside d_S when the run begins.
TEST(SelfPairs, TheDefaultConfigurationIsTheStartGiven) {
  IRK_REQUIRE_SHARED();
  ModelOptions mo;
  mo.tip_link = "tool0";
  const RobotModel ur5 = RobotModel::fromUrdfFile(test::sharedDir() + "/robots/ur5/ur5_robot.urdf", mo);
  ProximityOptions options;
  options.self_collision_distance = 0.05;
  EXPECT_FALSE(disabled(generateDisabledPairs(ur5, options), "forearm_link", "wrist_3_link"));
  Eigen::VectorXd start(6);
  start << 0, -1.2, 1.4, -1.8, -1.57, 0;
  options.default_configuration = start;
  const std::vector<DisabledPair> pairs = generateDisabledPairs(ur5, options);
  EXPECT_EQ(reasonOf(pairs, "forearm_link", "wrist_3_link"), DisableReason::kDefault);
  Proximity proximity(ur5, {}, options);
  KinematicsData data(ur5);
  forwardKinematics(ur5, data, start);
  std::vector<Witness> out;
  proximity.compute(data, 0.0, out);
  for (const Witness& w : out) EXPECT_GE(w.distance, 0.05) << ur5.links()[w.link].name << " / " << ur5.links()[w.other_link].name;
}

// The shared Panda with self_collision on and no SRDF: before, link pairs inside d_S at every
// configuration of the circle relaxed the task on every step (and were reported as its clearance).
TEST(SelfCollisionRun, ThePandaTracksWithSelfCollisionOnAndSummaryReportsSelfClearanceApart) {
  IRK_REQUIRE_SHARED();
  test::TempFolder folder("irk_self_run");
  std::ifstream in(test::projectDir() + "/data/scenarios/shared_panda_circle.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string scenarios = test::projectDir() + "/data/scenarios/";
  for (const char* key : {"urdf: ", "joint_limits: "}) {
    const std::size_t at = text.find(key) + std::string(key).size();
    text.insert(at, scenarios);
  }
  const std::string file = folder.write("panda.yaml", text + "self_collision: true\n");
  const auto r = test::irk({"run", file, "-o", folder.path("out"), "--methods", "irk", "--jobs", "1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("link pairs of panda disabled"));
  EXPECT_THAT(r.err, HasSubstr("  default: "));
  EXPECT_THAT(r.out, HasSubstr("self clr"));
  std::ifstream summary(folder.path("out") + "/summary.json");
  const nlohmann::json m = nlohmann::json::parse(summary)["methods"]["irk"];
  const double steps = m["steps"].get<double>();
  EXPECT_LT(m["steps_per_rung"]["task_relaxed"].get<double>() / steps, 0.05) << m.dump();
  EXPECT_LT(m["position_error_rms"].get<double>(), 0.002);
  // The ball never comes within reach; the links' distance to each other is reported apart.
  EXPECT_TRUE(m["min_clearance"].is_null()) << m["min_clearance"];
  ASSERT_TRUE(m["min_self_clearance"].is_number()) << m.dump();
  EXPECT_GT(m["min_self_clearance"].get<double>(), 0.05);
  EXPECT_EQ(m["min_self_clearance_pair"].size(), 2u);
}

}  // namespace
}  // namespace irk
