// Probes of link shapes against point clouds through the real binary: `mesh` measures a cloud
// through FCL's octree (hundreds of milliseconds a query), so it is refused before the run with the
// cost of one query measured, whatever else the scene holds (support/probe_support.hpp has the
// sandbox and the kinds of probe).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>

#include "support/probe_support.hpp"

namespace irk {
namespace {

using namespace irk::probe;

// A wall of 20 × 20 × 5 points 2 cm apart at x (about a thousand 2 cm voxels).
Setup wall(double x) {
  return [=](Sandbox& b) {
    std::ostringstream cloud;
    for (int i = 0; i < 20; ++i) {
      for (int j = 0; j < 20; ++j) {
        for (int k = 0; k < 5; ++k) cloud << x + 0.02 * i << " " << -0.2 + 0.02 * j << " " << 0.02 * k << "\n";
      }
    }
    b.write("wall.xyz", cloud.str());
  };
}

const std::string kWall = "  - {name: wall, shape: point_cloud, file: wall.xyz, resolution: 0.02}\n";

std::string withMesh(const std::string& obstacles) {
  return edited(kDisc, obstacles, edited("  initial_q:", "  link_geometry: mesh\n  initial_q:"));
}

std::vector<Refused> cloudProbes() {
  const std::vector<std::string> culprit = {"link_geometry mesh", "point cloud obstacle 'wall' (",
                                            "hundreds of ms a query on thousands (here one proximity query took ", " ms at the neutral configuration)",
                                            "use convex_parts, convex, capsules or capsule"};
  std::vector<Refused> p;
  p.push_back({"mesh against a cloud beside the arm", {"run", "@s.yaml", "-o", "@out"}, culprit,
               both(scenario(withMesh(kWall)), wall(1.0))});
  p.push_back({"mesh against a cloud beyond the reach", {"run", "@s.yaml", "-o", "@out"}, culprit,
               both(scenario(withMesh(kWall)), wall(3.5))});
  p.push_back({"mesh against a sphere and a cloud", {"run", "@s.yaml", "-o", "@out"}, culprit,
               both(scenario(withMesh(kDisc + kWall)), wall(1.0))});
  // A replay's map starts empty: refused all the same (the camera's frames fill it), unmeasured.
  p.push_back({"mesh against a replayed camera", {"replay", "@s.yaml", "--clouds", "@clouds", "-o", "@out"},
               {"link_geometry mesh", "point cloud obstacle 'replay' (0 voxels)", "not measured: its map is empty"},
               scenario(withMesh(kDisc))});
  return p;
}

class ProbeCloudSpeed : public ::testing::TestWithParam<Refused> {};

TEST_P(ProbeCloudSpeed, IsRefusedWithOneLineNamingTheCulpritAndNothingChanges) { expectRefused(GetParam()); }

INSTANTIATE_TEST_SUITE_P(Hostile, ProbeCloudSpeed, ::testing::ValuesIn(cloudProbes()), probeTestName);

// The shapes that measure clouds through the voxel tree still run against the same wall.
TEST(ProbeCloudSpeed, EveryOtherLinkShapeRunsAgainstTheCloud) {
  for (const std::string kind : {"capsule", "capsules", "convex", "convex_parts"}) {
    Sandbox box;
    wall(1.0)(box);
    box.write("s.yaml", edited(kDisc, kWall, edited("  initial_q:", "  link_geometry: " + kind + "\n  initial_q:")));
    const auto r = irkIn(box, {"run", "@s.yaml", "-o", "@out"});
    EXPECT_EQ(r.exit_code, 0) << kind << ": " << r.err;
  }
}

}  // namespace
}  // namespace irk
