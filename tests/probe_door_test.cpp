// Probes of the values every door checks alike (scenario/include/irk/scenario/checks.hpp): through
// the irk binary, each is refused with the words the Python module and checkScenario give after
// the key (python/tests/test_door_validation.py compares the two doors).

#include "support/probe_support.hpp"

namespace irk::probe {
namespace {

// The base scenario with one line changed, as s.yaml.
Refused edit(const std::string& name, const std::string& from, const std::string& to, std::vector<std::string> culprit) {
  return {name, {"run", "@s.yaml", "-o", "@out"}, std::move(culprit), scenario(edited(from, to))};
}

const std::string kQ = "  initial_q: [-1.2763, 1.1927, 0.7517, 0.4086]";

std::vector<Refused> doorProbes() {
  return {
      // A NaN or an infinity in initial_q names its joint, as forward kinematics does.
      edit("initial_q with a NaN", kQ, "  initial_q: [1, .nan, 0, 0]",
           {"s.yaml: robot.initial_q (line 6): item 2 (joint 'joint2'): expected a finite number, got nan"}),
      edit("initial_q with -inf", kQ, "  initial_q: [1, 0, 0, -.inf]",
           {"robot.initial_q", "item 4 (joint 'joint4'): expected a finite number, got -inf"}),
      edit("initial_q all NaN", kQ, "  initial_q: [.nan, .nan, .nan, .nan]", {"robot.initial_q", "item 1 (joint 'joint1')"}),
      edit("initial_q too short", kQ, "  initial_q: [1, 2, 3]", {"robot.initial_q", "expected 4 numbers, got 3"}),
      // An unknown method is named with its key and line (it was "FILE: method 'magic': ...").
      edit("an unknown method", "methods: [irk]", "methods: [irk, magic]",
           {"s.yaml: methods (line 22): method 'magic': expected one of irk, irk_plain"}),
      edit("a method three times", "methods: [irk]", "methods: [dls, irk, dls]", {"methods", "'dls' is listed twice"}),
      // A settle time or a duration out of range, in the words of the other doors.
      edit("settle_time .nan", "  duration: 0.05", "  duration: 0.05\n  settle_time: .nan",
           {"controller.settle_time", "expected a finite number"}),
      edit("settle_time 1e9", "  duration: 0.05", "  duration: 0.05\n  settle_time: 1e9",
           {"controller.settle_time", "expected a value in [0, 3600], got 1e+09"}),
      edit("duration 0", "  duration: 0.05", "  duration: 0", {"controller.duration", "expected a value in [0.001, 3600], got 0"}),
      // A sphere without a radius: the key is required (it was read as 0 and refused without the file).
      edit("a sphere without a radius", "    radius: 0.1\n", "",
           {"s.yaml: obstacles[0].radius", "missing (required)"}),
      edit("a sphere of 10 km", "    radius: 0.1\n", "    radius: 1e4\n",
           {"obstacles[0].radius", "expected a value in [1e-06, 1000], got 10000"}),
      edit("a box of size 0", kDisc, kDisc + "  - name: crate\n    shape: box\n    size: [1, 0, 1]\n",
           {"obstacles[1].size", "expected three sizes > 0"}),
  };
}

class DoorProbe : public ::testing::TestWithParam<Refused> {};

TEST_P(DoorProbe, IsRefusedWithTheWordsOfEveryDoor) { expectRefused(GetParam()); }

INSTANTIATE_TEST_SUITE_P(Door, DoorProbe, ::testing::ValuesIn(doorProbes()), probeTestName);

}  // namespace
}  // namespace irk::probe
