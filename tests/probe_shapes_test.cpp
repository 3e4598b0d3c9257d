// Probes of the convex_parts link shape through the real binary: robot.part_tolerance out of its
// range, not a number, or given with another link shape; inspect's --part-tolerance the same
// (support/probe_support.hpp has the sandbox).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/probe_support.hpp"

namespace irk {
namespace {

using namespace irk::probe;

// The base scenario with robot.link_geometry `shape` and robot.part_tolerance `tolerance`.
std::string withParts(const std::string& shape, const std::string& tolerance) {
  return edited("  initial_q:", "  link_geometry: " + shape + "\n  part_tolerance: " + tolerance + "\n  initial_q:");
}

std::vector<Refused> shapeProbes() {
  std::vector<Refused> p;
  for (const char* value : {"0", "-0.005", "0.5", "0.00001", "0.0005"}) {
    p.push_back({std::string("robot.part_tolerance ") + value, {"run", "@s.yaml", "-o", "@out"},
                 {"s.yaml", "robot.part_tolerance", "expected a distance in [0.001, 0.1] m"},
                 scenario(withParts("convex_parts", value))});
  }
  for (const char* value : {".nan", ".inf"}) {
    p.push_back({std::string("robot.part_tolerance ") + value, {"run", "@s.yaml", "-o", "@out"},
                 {"s.yaml", "robot.part_tolerance", "expected a finite number"}, scenario(withParts("convex_parts", value))});
  }
  p.push_back({"robot.part_tolerance not a number", {"run", "@s.yaml", "-o", "@out"},
               {"s.yaml", "robot.part_tolerance", "5mm"}, scenario(withParts("convex_parts", "5mm"))});
  p.push_back({"robot.part_tolerance with convex", {"run", "@s.yaml", "-o", "@out"},
               {"s.yaml", "robot.part_tolerance", "only link_geometry: convex_parts", "link_geometry is convex"},
               scenario(withParts("convex", "0.005"))});
  p.push_back({"inspect --part-tolerance 0", {"inspect", "@robot/planar4.urdf", "--tip", "tip", "--link-geometry", "convex_parts", "--part-tolerance", "0"},
               {"--part-tolerance", "expected a distance in [0.001, 0.1] m, got 0"}});
  p.push_back({"inspect --part-tolerance with capsule", {"inspect", "@robot/planar4.urdf", "--tip", "tip", "--part-tolerance", "0.01"},
               {"--part-tolerance", "only --link-geometry convex_parts"}});
  p.push_back({"inspect --link-geometry unknown", {"inspect", "@robot/planar4.urdf", "--tip", "tip", "--link-geometry", "parts"},
               {"--link-geometry", "'parts'", "convex_parts"}});
  return p;
}

class ProbeShapes : public ::testing::TestWithParam<Refused> {};

TEST_P(ProbeShapes, IsRefusedWithOneLineNamingTheCulpritAndNothingChanges) { expectRefused(GetParam()); }

INSTANTIATE_TEST_SUITE_P(Hostile, ProbeShapes, ::testing::ValuesIn(shapeProbes()), probeTestName);

}  // namespace
}  // namespace irk
