// Probes of self-collision's disabled pairs through the real binary: robot.srdf that is missing,
// malformed, names a link the robot lacks or is given without self_collision, and inspect's
// --write-srdf onto a file irk did not write (support/probe_support.hpp has the sandbox).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/probe_support.hpp"

namespace irk {
namespace {

using ::testing::HasSubstr;
using namespace irk::probe;

// The base scenario with self-collision on and robot.srdf `srdf`.
std::string withSrdf(const std::string& srdf, bool self_collision = true) {
  return edited("  initial_q:", "  srdf: " + srdf + "\n  initial_q:") + (self_collision ? "self_collision: true\n" : "");
}

Setup srdfFile(const std::string& name, const std::string& text) {
  return [=](Sandbox& b) { b.write(name, text); };
}

std::vector<Refused> selfPairProbes() {
  std::vector<Refused> p;
  p.push_back({"robot.srdf that is not there", {"run", "@s.yaml", "-o", "@out"}, {"s.yaml", "robot.srdf", "none.srdf"},
               scenario(withSrdf("none.srdf"))});
  p.push_back({"robot.srdf of malformed XML", {"run", "@s.yaml", "-o", "@out"}, {"robot.srdf", "bad.srdf", "malformed XML"},
               both(scenario(withSrdf("bad.srdf")), srdfFile("bad.srdf", "<robot><disable_collisions"))});
  p.push_back({"robot.srdf naming a link the robot lacks", {"run", "@s.yaml", "-o", "@out"},
               {"robot.srdf", "r.srdf", "<disable_collisions> #2 (line 3)", "no link 'elbow'", "planar4.urdf"},
               both(scenario(withSrdf("r.srdf")),
                    srdfFile("r.srdf", "<robot name=\"planar4\">\n<disable_collisions link1=\"link1\" link2=\"link3\"/>\n"
                                       "<disable_collisions link1=\"link1\" link2=\"elbow\"/>\n</robot>\n"))});
  p.push_back({"robot.srdf without link2", {"run", "@s.yaml", "-o", "@out"}, {"r.srdf", "#1 (line 1)", "link1 and link2"},
               both(scenario(withSrdf("r.srdf")), srdfFile("r.srdf", "<robot><disable_collisions link1=\"link1\"/></robot>"))});
  p.push_back({"robot.srdf naming the URDF", {"run", "@s.yaml", "-o", "@out"}, {"robot.srdf", "planar4.urdf", "this is a URDF"},
               scenario(withSrdf("robot/planar4.urdf"))});
  p.push_back({"robot.srdf with self_collision false", {"run", "@s.yaml", "-o", "@out"},
               {"robot.srdf", "only read with self_collision: true"},
               both(scenario(withSrdf("r.srdf", false)), srdfFile("r.srdf", "<robot name=\"planar4\"/>"))});
  p.push_back({"robot.srdf empty", {"run", "@s.yaml", "-o", "@out"}, {"robot.srdf", "expected a file name"},
               scenario(withSrdf("''"))});
  p.push_back({"--write-srdf onto a user's file", {"inspect", "@robot/planar4.urdf", "--tip", "tip", "--write-srdf", "mine.txt", "--force"},
               {"mine.txt"}});
  p.push_back({"--write-srdf with --srdf", {"inspect", "@robot/planar4.urdf", "--tip", "tip", "--srdf", "@r.srdf", "--write-srdf", "new.srdf"},
               {"--write-srdf", "not with --srdf"}, srdfFile("r.srdf", "<robot name=\"planar4\"/>")});
  p.push_back({"--safety-distance negative", {"inspect", "@robot/planar4.urdf", "--tip", "tip", "--safety-distance", "-1"},
               {"--safety-distance", "self_collision_distance", "got -1"}});
  p.push_back({"--safety-distance nan", {"inspect", "@robot/planar4.urdf", "--tip", "tip", "--safety-distance", "nan"},
               {"--safety-distance", "got nan"}});
  p.push_back({"--safety-distance not a number", {"inspect", "@robot/planar4.urdf", "--tip", "tip", "--safety-distance", "5cm"},
               {"--safety-distance '5cm': expected a number"}});
  p.push_back({"inspect --srdf naming a link the robot lacks", {"inspect", "@robot/planar4.urdf", "--tip", "tip", "--srdf", "@r.srdf"},
               {"r.srdf", "#1 (line 1)", "no link 'elbow'"},
               srdfFile("r.srdf", "<robot><disable_collisions link1=\"link1\" link2=\"elbow\"/></robot>")});
  return p;
}

class ProbeSelfPairs : public ::testing::TestWithParam<Refused> {};

TEST_P(ProbeSelfPairs, IsRefusedWithOneLineNamingTheCulpritAndNothingChanges) { expectRefused(GetParam()); }

INSTANTIATE_TEST_SUITE_P(Hostile, ProbeSelfPairs, ::testing::ValuesIn(selfPairProbes()), probeTestName);

// --write-srdf writes a file that reads back as the pairs listed, and replaces it with --force
// (irk wrote it), never without.
TEST(ProbeSelfPairsWrite, WriteSrdfThenReplaceOnlyWithForce) {
  Sandbox box;
  const auto first = irkIn(box, {"inspect", "@robot/planar4.urdf", "--tip", "tip", "--write-srdf", "p.srdf"});
  ASSERT_EQ(first.exit_code, 0) << first.err;
  EXPECT_THAT(first.out, HasSubstr("wrote "));
  const std::string written = readFile(box.path("work/p.srdf"));
  EXPECT_EQ(written.rfind("<!-- written by irk inspect --write-srdf -->", 0), 0u) << written;
  const auto again = irkIn(box, {"inspect", "@robot/planar4.urdf", "--tip", "tip", "--write-srdf", "p.srdf"});
  EXPECT_EQ(again.exit_code, 2) << again.err;
  const auto forced = irkIn(box, {"inspect", "@robot/planar4.urdf", "--tip", "tip", "--write-srdf", "p.srdf", "--force"});
  EXPECT_EQ(forced.exit_code, 0) << forced.err;
  // The scenario that names it runs with those pairs, and prints no generated-pairs lines.
  box.write("s.yaml", withSrdf("work/p.srdf"));
  const auto run = irkIn(box, {"run", "@s.yaml", "-o", "@out"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.err, ::testing::Not(HasSubstr("link pairs of")));
}

}  // namespace
}  // namespace irk
