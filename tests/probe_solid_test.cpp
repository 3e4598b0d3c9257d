// Probes of link meshes as solids through the real binary: an obstacle wholly inside a closed link
// mesh is refused at the start by every link shape (FCL, measuring to the mesh's surface, saw it
// apart with `mesh`), on the sandbox's planar arm and on the Panda's elbow (../shared); an open
// link mesh is said to be open by inspect (support/probe_support.hpp has the sandbox).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "support/probe_support.hpp"

namespace irk {
namespace {

using ::testing::HasSubstr;
using namespace irk::probe;

// A box 0.4 × 0.08 × 0.08 m along link4's x axis, from 0.1 to 0.5: closed, 12 triangles.
const std::string kBoxVertices =
    "v 0.1 -0.04 -0.04\nv 0.5 -0.04 -0.04\nv 0.1 0.04 -0.04\nv 0.5 0.04 -0.04\n"
    "v 0.1 -0.04 0.04\nv 0.5 -0.04 0.04\nv 0.1 0.04 0.04\nv 0.5 0.04 0.04\n";
const std::string kOpenBox = kBoxVertices +
                             "f 1 2 4\nf 1 4 3\nf 5 7 8\nf 5 8 6\nf 1 5 6\nf 1 6 2\n"
                             "f 3 4 8\nf 3 8 7\nf 1 3 7\nf 1 7 5\n";  // no face at x = 0.5
const std::string kClosedBox = kOpenBox + "f 2 6 8\nf 2 8 4\n";

// The sandbox's planar arm with link4's collision element the box mesh `obj`.
Setup link4Box(const std::string& obj) {
  return [=](Sandbox& b) {
    b.write("robot/box.obj", obj);
    std::string urdf = readFile(b.path("robot/planar4.urdf"));
    const std::size_t link = urdf.find("<link name=\"link4\">");
    const std::size_t from = urdf.find("<collision>", link), to = urdf.find("</collision>", link);
    ASSERT_NE(to, std::string::npos);
    urdf.replace(from, to - from, "<collision><geometry><mesh filename=\"box.obj\"/></geometry>");
    b.write("robot/planar4.urdf", urdf);
  };
}

// The base scenario with robot.link_geometry `kind` and a ball of radius 0.01 at (0.3, 0, 0) in
// link4's frame at the base's initial_q (inside the box, 0.04 m from its sides).
std::string ballInsideLink4(const std::string& kind) {
  const std::string text = edited("  initial_q:", "  link_geometry: " + kind + "\n  initial_q:");
  return edited(kDisc, "  - {name: ball, shape: sphere, radius: 0.01, pose: {position: [1.8577, -0.2642, 0]}}\n", text);
}

std::vector<Refused> solidProbes() {
  std::vector<Refused> p;
  for (const std::string kind : {"capsule", "capsules", "convex", "mesh"}) {
    p.push_back({"a ball inside a closed link mesh, " + kind, {"run", "@s.yaml", "-o", "@out"},
                 {"s.yaml: obstacles[0] 'ball' is inside link 'link4' at robot.initial_q (depth "},
                 [=](Sandbox& b) {
                   link4Box(kClosedBox)(b);
                   b.write("s.yaml", ballInsideLink4(kind));
                 }});
  }
  // Every obstacle shape wholly inside the box, with `mesh`, and the box's faces turned inward (the
  // parity does not care): FCL's nearest points of a mesh against a shape were put in order by
  // which lay deeper in the link's capsule, which took the obstacle's point for the link's.
  const std::string at = "pose: {position: [1.8577, -0.2642, 0]}";
  const std::vector<std::pair<std::string, std::string>> inside = {
      {"a box", "{name: cube, shape: box, size: [0.02, 0.02, 0.02], " + at + "}"},
      {"a cylinder", "{name: cube, shape: cylinder, radius: 0.01, length: 0.02, " + at + "}"},
      {"a capsule", "{name: cube, shape: capsule, radius: 0.01, length: 0.02, " + at + "}"},
      {"a mesh", "{name: cube, shape: mesh, file: tetra.obj, " + at + "}"}};
  std::string inward = kBoxVertices;
  for (std::size_t at_face = kClosedBox.find("f "); at_face != std::string::npos; at_face = kClosedBox.find("f ", at_face + 1)) {
    std::istringstream face(kClosedBox.substr(at_face + 2, kClosedBox.find('\n', at_face) - at_face - 2));
    int a, b, c;
    face >> a >> b >> c;
    inward += "f " + std::to_string(c) + " " + std::to_string(b) + " " + std::to_string(a) + "\n";
  }
  for (const auto& [what, obstacle] : inside) {
    p.push_back({what + " inside a closed link mesh turned inward, mesh", {"run", "@s.yaml", "-o", "@out"},
                 {"s.yaml: obstacles[0] 'cube' is inside link 'link4' at robot.initial_q (depth "},
                 [=](Sandbox& b) {
                   link4Box(inward)(b);
                   b.write("tetra.obj", "v 0 0 0\nv 0.01 0 0\nv 0 0.01 0\nv 0 0 0.01\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
                   b.write("s.yaml", edited(kDisc, "  - " + obstacle + "\n", edited("  initial_q:", "  link_geometry: mesh\n  initial_q:")));
                 }});
  }
  return p;
}

class ProbeSolid : public ::testing::TestWithParam<Refused> {};

TEST_P(ProbeSolid, IsRefusedWithOneLineNamingTheCulpritAndNothingChanges) { expectRefused(GetParam()); }

INSTANTIATE_TEST_SUITE_P(Hostile, ProbeSolid, ::testing::ValuesIn(solidProbes()), probeTestName);

// The depth `mesh` reports for the ball inside the box is the box's (as convex, whose hull is the
// box): 0.04 m from its centre to the sides, and its radius.
TEST(ProbeSolid, TheDepthOfABallInsideAClosedLinkMeshIsTheSolidsDepth) {
  for (const std::string kind : {"convex", "mesh"}) {
    Sandbox box;
    link4Box(kClosedBox)(box);
    box.write("s.yaml", ballInsideLink4(kind));
    const auto r = irkIn(box, {"run", "@s.yaml", "-o", "@out"});
    ASSERT_EQ(r.exit_code, 2) << kind << ": " << r.out;
    const std::size_t at = r.err.find("(depth ");
    ASSERT_NE(at, std::string::npos) << r.err;
    EXPECT_NEAR(std::stod(r.err.substr(at + 7)), 0.05, 2e-3) << kind << ": " << r.err;
  }
}

// An open link mesh is a surface: inspect says so for the `mesh` shape (an obstacle wholly inside
// it is not seen), and says nothing of a closed one.
TEST(ProbeSolid, InspectSaysWhichLinkMeshesAreOpen) {
  for (const bool closed : {false, true}) {
    Sandbox box;
    link4Box(closed ? kClosedBox : kOpenBox)(box);
    const auto r = irkIn(box, {"inspect", "@robot/planar4.urdf", "--tip", "tip", "--link-geometry", "mesh"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string open = "collision #1 box.obj: open (not watertight)";
    if (closed) {
      EXPECT_THAT(r.out, ::testing::Not(HasSubstr(open)));
    } else {
      EXPECT_THAT(r.out, HasSubstr(open));
    }
  }
}

// A link mesh at scale 1e5 has a volume of 13 digits before the point: the columns of inspect's
// link table stay apart (they ran together), each a number that reads back as the volume.
TEST(ProbeSolid, InspectKeepsTheVolumeColumnsApartForALargeScale) {
  Sandbox box;
  link4Box(kClosedBox)(box);
  std::string urdf = readFile(box.path("robot/planar4.urdf"));
  const std::string file = "filename=\"box.obj\"";
  urdf.replace(urdf.find(file), file.size(), file + " scale=\"1e5 1e5 1e5\"");
  box.write("robot/planar4.urdf", urdf);
  for (const std::string kind : {"convex", "mesh"}) {
    const auto r = irkIn(box, {"inspect", "@robot/planar4.urdf", "--tip", "tip", "--link-geometry", kind});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::size_t at = r.out.find("\n  link4 ", r.out.find("link shapes: "));
    ASSERT_NE(at, std::string::npos) << r.out;
    std::istringstream row(r.out.substr(at + 1, r.out.find('\n', at + 1) - at - 1));
    std::string name, shapes, volume, hull, ratio, more;
    row >> name >> shapes >> volume >> hull >> ratio;
    EXPECT_FALSE(row >> more) << kind << ": " << more;
    EXPECT_NEAR(std::stod(volume), 0.4 * 0.08 * 0.08 * 1e15, 1e10) << kind << ": " << volume;
    EXPECT_NEAR(std::stod(hull), 0.4 * 0.08 * 0.08 * 1e15, 1e10) << kind << ": " << hull;
    EXPECT_EQ(ratio, "1.00") << kind;
  }
}

// The Panda's elbow (../shared): a ball of radius 0.01 inside panda_link3 at the start of
// data/scenarios/shared_panda_circle.yaml, still; every link shape refuses the scene, naming both.
TEST(ProbeSolid, ABallInsideThePandasElbowIsRefusedByEveryShape) {
  IRK_REQUIRE_SHARED();
  std::string text = readFile(test::projectDir() + "/data/scenarios/shared_panda_circle.yaml");
  auto replace = [&](const std::string& from, const std::string& to) {
    const std::size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  };
  replace("../../../shared", test::sharedDir());
  replace("../limits/", test::projectDir() + "/data/limits/");
  replace("    radius: 0.05\n    pose: {position: [0.6, -0.5, 0.4]}\n    motion: {type: constant_velocity, linear: [0, 0.2, 0.05]}\n",
          "    radius: 0.01\n    pose: {position: [-0.165, 0, 0.6148]}\n");
  for (const std::string kind : {"capsule", "capsules", "convex", "mesh"}) {
    Sandbox box;
    std::string scene = text;
    scene.replace(scene.find("  tip: panda_hand_tcp\n"), 22, "  tip: panda_hand_tcp\n  link_geometry: " + kind + "\n");
    box.write("s.yaml", scene);
    const auto r = irkIn(box, {"run", "@s.yaml", "-o", "@out"});
    EXPECT_EQ(r.exit_code, 2) << kind << ": " << r.out;
    EXPECT_THAT(r.err, HasSubstr("s.yaml: obstacles[0] 'ball' is inside link 'panda_link3' at robot.initial_q (depth "))
        << kind;
  }
}

}  // namespace
}  // namespace irk
