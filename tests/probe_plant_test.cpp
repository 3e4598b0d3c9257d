// Probes of the plant's doors through the real binary: the scenario's plant key and section, and
// irk run's --plant, --latency and --write-mjcf; each bad value one line naming the file, the key,
// the line and the value, and nothing written.

#include "support/probe_support.hpp"

namespace irk::probe {
namespace {

Refused bad(const std::string& name, const std::string& plant, std::vector<std::string> culprit) {
  return {name, {"run", "@s.yaml", "-o", "@out"}, std::move(culprit), scenario(kBase + plant)};
}

Refused flag(const std::string& name, std::vector<std::string> extra, std::vector<std::string> culprit,
             const std::string& plant = "") {
  std::vector<std::string> args{"run", "@s.yaml", "-o", "@out"};
  args.insert(args.end(), extra.begin(), extra.end());
  return {name, args, std::move(culprit), scenario(kBase + plant)};
}

std::vector<Refused> plantProbes() {
  // kBase ends at line 22 ("methods: [irk]"): the plant key is line 23.
  return {
      bad("an unknown plant", "plant: quantum\n", {"s.yaml", "plant", "(line 23)", "quantum"}),
      bad("a negative kp", "plant: {kp: -1}\n", {"s.yaml", "plant.kp", "(line 23)", "expected a value in [0, 1e+08], got -1"}),
      bad("an unknown plant key", "plant:\n  kind: mujoco\n  gain: 3\n", {"s.yaml", "plant.gain", "(line 25)"}),
      bad("a duplicate plant key", "plant:\n  kp: 1\n  kp: 2\n", {"s.yaml", "kp"}),
      bad("an unknown actuation", "plant: {actuation: fast}\n", {"s.yaml", "plant.actuation", "fast"}),
      bad("a latency of half a cycle", "plant: {command_latency: 2.5}\n",
          {"s.yaml", "plant.command_latency", "whole number", "2.5"}),
      bad("a measurement latency past the range", "plant: {measurement_latency: 5000}\n",
          {"s.yaml", "plant.measurement_latency", "5000"}),
      bad("MuJoCo options for the kinematic plant", "plant: {kind: kinematic, kp: 3}\n",
          {"s.yaml", "plant.kp", "kinematic"}),
      bad("a timestep that does not divide dt", "plant: {timestep: 0.0007}\n",
          {"s.yaml", "plant.timestep", "0.0007", "controller.dt"}),
      bad("a timestep of nan", "plant: {timestep: .nan}\n", {"s.yaml", "plant.timestep", "nan"}),
      bad("a noise with a unit", "plant: {encoder_noise: 1mrad}\n", {"s.yaml", "plant.encoder_noise", "1mrad"}),
      flag("--plant quantum", {"--plant", "quantum"}, {"--plant", "quantum"}),
      flag("--latency on the kinematic plant", {"--latency", "2"}, {"--latency", "kinematic"}),
      flag("--latency -1", {"--latency", "-1"}, {"--latency", "-1"}),
      flag("--latency 1.5", {"--latency", "1.5"}, {"--latency", "1.5"}),
      flag("--write-mjcf over a user's file", {"--plant", "mujoco", "--write-mjcf", "@work/mine.txt"},
           {"mine.txt"}),
      flag("--write-mjcf onto the URDF", {"--write-mjcf", "@robot/planar4.urdf"}, {"planar4.urdf"}),
  };
}

class PlantProbe : public ::testing::TestWithParam<Refused> {};

TEST_P(PlantProbe, IsRefusedNamingTheKeyAndTheValue) { expectRefused(GetParam()); }

INSTANTIATE_TEST_SUITE_P(Plant, PlantProbe, ::testing::ValuesIn(plantProbes()), probeTestName);

// A good plant section runs, writes the physics of each method and the model irk built.
TEST(ProbePlant, AMujocoRunWritesThePhysicsAndTheModel) {
  Sandbox box;
  box.write("s.yaml", kBase + "plant: {kind: mujoco, actuation: position, command_latency: 2}\n");
  const auto r = irkIn(box, {"run", "@s.yaml", "-o", "@out", "--write-mjcf", "@model.xml"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(readFile(box.path("out/summary.json")), ::testing::HasSubstr("\"physics\""));
  EXPECT_THAT(readFile(box.path("model.xml")), ::testing::StartsWith("<!-- irk MuJoCo model"));
  EXPECT_THAT(r.out, ::testing::HasSubstr("physics (MuJoCo)"));
  // Written again with --force: irk's own file is replaced; without, refused.
  EXPECT_EQ(irkIn(box, {"run", "@s.yaml", "-o", "@out2", "--write-mjcf", "@model.xml"}).exit_code, 2);
  EXPECT_EQ(irkIn(box, {"run", "@s.yaml", "-o", "@out3", "--write-mjcf", "@model.xml", "--force"}).exit_code, 0);
}

}  // namespace
}  // namespace irk::probe
