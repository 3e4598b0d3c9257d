// Probes of link and obstacle meshes through the real binary: meshes that are not solids (all
// vertices at one point, on one line, a plate), scales of 0 and −1, and a scene too slow for the
// control rate (support/probe_support.hpp has the sandbox and the kinds of probe).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "support/big_mesh.hpp"
#include "support/probe_support.hpp"

namespace irk {
namespace {

using ::testing::HasSubstr;
using namespace irk::probe;

// The sandbox's planar arm with link4's collision element replaced by `geometry` (URDF text).
Setup link4Collision(const std::string& geometry) {
  return [=](Sandbox& b) {
    std::string urdf = readFile(b.path("robot/planar4.urdf"));
    const std::size_t link = urdf.find("<link name=\"link4\">");
    const std::size_t from = urdf.find("<collision>", link), to = urdf.find("</collision>", link);
    ASSERT_NE(to, std::string::npos);
    urdf.replace(from, to - from, "<collision><geometry>" + geometry + "</geometry>");
    b.write("robot/planar4.urdf", urdf);
  };
}

Setup mesh(const std::string& name, const std::string& obj) {
  return [=](Sandbox& b) { b.write(name, obj); };
}

const std::string kPoint = "v 0.3 0 0\nv 0.3 0 0\nv 0.3 0 0\nf 1 2 3\n";
const std::string kLine = "v 0 0 0\nv 0.3 0 0\nv 0.6 0 0\nf 1 2 3\n";
const std::string kPlate = "v 0 -0.05 0\nv 0.6 -0.05 0\nv 0.3 0.05 0\nf 1 2 3\n";

// The base scenario with robot.link_geometry `kind`, and the disc at `disc` (x, y).
std::string withShape(const std::string& kind, const std::string& disc = "3.1, -0.65") {
  return edited("pose: {position: [3.1, -0.65, 0]}", "pose: {position: [" + disc + ", 0]}",
                edited("  initial_q:", "  link_geometry: " + kind + "\n  initial_q:"));
}

std::vector<Refused> meshProbes() {
  std::vector<Refused> p;
  for (const std::string kind : {"capsule", "capsules", "convex", "mesh"}) {
    for (const auto& [what, obj] : {std::pair<std::string, std::string>{"point", kPoint}, {"line", kLine}}) {
      p.push_back({"a link mesh on one " + what + " with " + kind, {"run", "@s.yaml", "-o", "@out"},
                   {"planar4.urdf", "link 'link4'", "<collision> #1", what + ".obj", "no surface"},
                   both(scenario(withShape(kind)),
                        both(mesh("robot/" + what + ".obj", obj), link4Collision("<mesh filename=\"" + what + ".obj\"/>")))});
    }
  }
  p.push_back({"inspect a link mesh at one point", {"inspect", "@robot/planar4.urdf", "--tip", "tip"},
               {"planar4.urdf", "link 'link4'", "point.obj", "lies at one point"},
               both(mesh("robot/point.obj", kPoint), link4Collision("<mesh filename=\"point.obj\"/>"))});
  p.push_back({"a link box of no surface", {"run", "@s.yaml", "-o", "@out"}, {"link 'link4'", "box of size 0 0 0.3", "none of its collision elements has a surface"},
               both(scenario(withShape("mesh")), link4Collision("<box size=\"0 0 0.3\"/>"))});
  p.push_back({"a link sphere of radius 0", {"run", "@s.yaml", "-o", "@out"}, {"link 'link4'", "sphere of radius 0;", "none of its collision elements has a surface"},
               both(scenario(withShape("convex")), link4Collision("<sphere radius=\"0\"/>"))});
  p.push_back({"a URDF mesh scaled by zero", {"inspect", "@robot/planar4.urdf", "--tip", "tip"}, {"<mesh scale> x", "got 0"},
               both(mesh("robot/plate.obj", kPlate), link4Collision("<mesh filename=\"plate.obj\" scale=\"0 1 1\"/>"))});
  p.push_back({"a mesh obstacle on one line", {"run", "@s.yaml", "-o", "@out"}, {"obstacles[0].file", "line.obj", "no surface"},
               both(scenario(edited(kDisc, "  - {name: m, shape: mesh, file: line.obj}\n")), mesh("line.obj", kLine))});
  p.push_back({"a mesh obstacle scaled by -1", {"run", "@s.yaml", "-o", "@out"}, {"obstacles[0].scale (line ", "): y: expected a finite value > 0, got -1"},
               scenario(edited(kDisc, "  - {name: m, shape: mesh, file: mesh.obj, scale: [1, -1, 1]}\n"))});
  p.push_back({"a mesh obstacle with a NaN vertex (binary STL)", {"run", "@s.yaml", "-o", "@out"},
               {"obstacles[0].file", "nan.stl", "vertex 2", "expected finite coordinates, got (nan, 1, 0)"},
               both(scenario(edited(kDisc, "  - {name: m, shape: mesh, file: nan.stl}\n")), [](Sandbox& b) {
                 std::string stl(80, '\0');
                 const std::uint32_t one = 1;
                 stl.append(reinterpret_cast<const char*>(&one), 4);
                 const float record[12] = {0, 0, 0, 0, 0, 0, 1, 0, 0, NAN, 1, 0};
                 stl.append(reinterpret_cast<const char*>(record), sizeof record);
                 stl.append(2, '\0');
                 b.write("nan.stl", stl);
               })});
  return p;
}

class ProbeMesh : public ::testing::TestWithParam<Refused> {};

TEST_P(ProbeMesh, IsRefusedWithOneLineNamingTheCulpritAndNothingChanges) { expectRefused(GetParam()); }

INSTANTIATE_TEST_SUITE_P(Hostile, ProbeMesh, ::testing::ValuesIn(meshProbes()), probeTestName);

// The values of a CSV column.
std::vector<double> column(const std::string& csv, const std::string& name) {
  std::istringstream in(csv);
  std::string header, line;
  std::getline(in, header);
  std::vector<std::string> names;
  std::stringstream h(header);
  for (std::string n; std::getline(h, n, ',');) names.push_back(n);
  const auto at = std::find(names.begin(), names.end(), name) - names.begin();
  std::vector<double> out;
  while (std::getline(in, line)) {
    std::stringstream l(line);
    std::string cell;
    for (long k = 0; k <= at; ++k) std::getline(l, cell, ',');
    out.push_back(std::stod(cell));
  }
  return out;
}

// A flat link mesh (one triangle) is a surface: every link shape runs, and the clearance of link4
// is a distance (the disc 0.1 m beside the plate's edge at the start), never −0 or a penetration.
TEST(ProbeMesh, AFlatLinkMeshRunsWithEveryShapeAndMeasuresTheRightClearance) {
  for (const std::string kind : {"capsule", "capsules", "convex", "mesh"}) {
    Sandbox box;
    both(mesh("robot/plate.obj", kPlate), link4Collision("<mesh filename=\"plate.obj\"/>"))(box);
    box.write("s.yaml", withShape(kind, "2.078, -0.383"));
    const auto r = irkIn(box, {"run", "@s.yaml", "-o", "@out"});
    ASSERT_EQ(r.exit_code, 0) << kind << ": " << r.err;
    const std::vector<double> clearance = column(readFile(box.path("out/irk.csv")), "clearance_link4");
    ASSERT_FALSE(clearance.empty());
    EXPECT_NEAR(clearance.front(), 0.1, 0.002) << kind;  // 0.25 from the plate's axis, less 0.05 and the radius
    EXPECT_GT(*std::min_element(clearance.begin(), clearance.end()), 0.05) << kind;
  }
}

// `mesh` against a mesh obstacle of 20 000 triangles goes through FCL's BVH distance, tens of
// microseconds a query or more; at dt = 10 µs the run cannot keep the rate, and the warning says so
// before the run with the measured cost. (`mesh` against a cloud is refused outright:
// probe_cloudspeed_test.cpp.)
TEST(ProbeMesh, ASceneSlowerThanTheControlRateIsSaidBeforeTheRun) {
  Sandbox box;
  both(mesh("robot/plate.obj", kPlate), link4Collision("<mesh filename=\"plate.obj\"/>"))(box);
  test::writeBumpyEllipsoidStl(box.path("wall.stl"), 100);
  std::string text = edited("dt: 0.001", "dt: 0.00001", withShape("mesh"));
  text = edited("duration: 0.05", "duration: 0.001", text);
  text = edited(kDisc, kDisc + "  - {name: wall, shape: mesh, file: wall.stl, pose: {position: [1.5, 0.8, 0]}}\n", text);
  box.write("s.yaml", text);
  const auto r = irkIn(box, {"run", "@s.yaml", "-o", "@out"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("one proximity query takes"));
  EXPECT_THAT(r.out, HasSubstr("more than the control step (controller.dt 0.01 ms)"));
}

// A link mesh above the budget (180 000 triangles, 9 MB): inspect prints what stands for it, with
// the simplified mesh's error bound; progress goes to stderr only when it is a terminal.
TEST(ProbeMesh, ALargeLinkMeshIsSimplifiedAndItsProgressShownOnlyOnATerminal) {
  Sandbox box;
  test::writeBumpyEllipsoidStl(box.path("robot/big.stl"), 300);
  link4Collision("<mesh filename=\"big.stl\"/>")(box);
  const std::vector<std::string> args = {"inspect", "@robot/planar4.urdf", "--tip", "tip", "--link-geometry", "mesh"};
  const auto piped = irkIn(box, args);
  ASSERT_EQ(piped.exit_code, 0) << piped.err;
  EXPECT_EQ(piped.err, "");
  EXPECT_THAT(piped.out, HasSubstr("big.stl: 180000 triangles, more than 50000: simplified to "));
  EXPECT_THAT(piped.out, HasSubstr("mm), error bound "));
  // The same through a terminal (script(1) gives the command a pseudo-terminal).
  std::string command;
  for (const std::string& a : box.expand(args)) command += "'" + a + "' ";
  const auto terminal = test::runCommand({"/usr/bin/script", "-qec", command, "/dev/null"}, box.path("work"), 120);
  ASSERT_EQ(terminal.exit_code, 0) << terminal.out << terminal.err;
  EXPECT_THAT(terminal.out, HasSubstr("irk: reading "));
  EXPECT_THAT(terminal.out, HasSubstr("irk: simplifying a mesh of 180000 triangles to at most 50000: done in "));
}

}  // namespace
}  // namespace irk
