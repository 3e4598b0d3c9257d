// Probes of the camera's doors: on the command line, irk replay's self-filter (a padding out of the
// range table's [0, 1] m, not a number, or with a unit is one line naming --self-filter and the
// value; a padding of 0, the bare collision shapes, and of 1 m are taken); in a scenario file,
// perception:, camera: and self_filter: (each bad value one line naming the file, the key, the line
// and the value), and a camera scenario where only the MuJoCo plant or irk run can take it.

#include "support/probe_support.hpp"

namespace irk::probe {
namespace {

using ::testing::HasSubstr;

Refused replay(const std::string& name, std::vector<std::string> extra, std::vector<std::string> culprit) {
  std::vector<std::string> args = {"replay", "@base.yaml", "--clouds", "@clouds", "-o", "@out"};
  args.insert(args.end(), extra.begin(), extra.end());
  return {name, std::move(args), std::move(culprit)};
}

// kBase ends at line 22 ("methods: [irk]"): plant is line 23, perception line 24, camera: line 25.
const std::string kCamera = kBase + "plant: mujoco\nperception: camera\n";

Refused file(const std::string& name, const std::string& more, std::vector<std::string> culprit,
             const std::string& head = kCamera) {
  return {name, {"run", "@s.yaml", "-o", "@out"}, std::move(culprit), scenario(head + more)};
}

std::vector<Refused> fileProbes() {
  const std::string fov = "camera.horizontal_fov (line 25): expected a value in [0.001, 3.1], got ";
  return {
      file("an unknown perception", "", {"s.yaml", "perception", "(line 24)", "lidar"},
           kBase + "plant: mujoco\nperception: lidar\n"),
      file("the camera on the kinematic plant", "", {"s.yaml", "perception (line 23)", "plant: mujoco", "kinematic"},
           kBase + "perception: camera\n"),
      file("a camera section without the camera", "", {"s.yaml", "camera (line 23)", "perception: camera"},
           kBase + "camera: {width: 10}\n"),
      file("a self-filter without the camera", "", {"s.yaml", "self_filter (line 23)", "perception: camera"},
           kBase + "self_filter: {padding: 0.1}\n"),
      file("an unknown camera key", "camera:\n  zoom: 2\n", {"s.yaml", "camera.zoom", "(line 26)", "unknown"}),
      file("a duplicate camera key", "camera:\n  width: 10\n  width: 20\n", {"s.yaml", "camera", "width"}),
      file("a field of view of nan", "camera: {horizontal_fov: .nan}\n",
           {"s.yaml", "camera.horizontal_fov (line 25)", "expected a finite number, got '.nan'"}),
      file("a field of view past the range", "camera: {horizontal_fov: 3.2}\n", {"s.yaml", fov + "3.2"}),
      file("a field of view in degrees", "camera: {horizontal_fov: 60}\n", {"s.yaml", fov + "60"}),
      file("a width of half a pixel", "camera: {width: 10.5}\n",
           {"s.yaml", "camera.width (line 25)", "expected a whole number, got 10.5"}),
      file("a height of 0", "camera: {height: 0}\n",
           {"s.yaml", "camera.height (line 25)", "expected a value in [1, 4096], got 0"}),
      file("a rate with a unit", "camera: {rate: 30Hz}\n", {"s.yaml", "camera.rate (line 25)", "30Hz"}),
      file("a max range below the min range", "camera: {min_range: 2, max_range: 1}\n",
           {"s.yaml", "camera.max_range (line 25)", "expected more than min_range (2 m), got 1"}),
      file("a negative noise", "camera: {noise: -0.001}\n",
           {"s.yaml", "camera.noise (line 25)", "expected a value in [0, 1], got -0.001"}),
      file("look_at at the camera's position", "camera: {position: [1, 1, 1], look_at: [1, 1, 1]}\n",
           {"s.yaml", "camera.look_at (line 25)", "(1, 1, 1)", "the camera's own position"}),
      file("both rpy and look_at", "camera: {rpy: [0, 0, 0], look_at: [1, 1, 1]}\n",
           {"s.yaml", "camera.look_at (line 25)", "not both"}),
      file("an rpy in degrees", "camera: {rpy: [0, 90, 0]}\n", {"s.yaml", "camera.rpy (line 25)", "90"}),
      file("a position of two numbers", "camera: {position: [1, 2]}\n", {"s.yaml", "camera.position (line 25)"}),
      file("a position of inf", "camera: {position: [1, .inf, 2]}\n", {"s.yaml", "camera.position (line 25)", "inf"}),
      file("a map resolution of 0", "camera: {resolution: 0}\n",
           {"s.yaml", "camera.resolution (line 25)", "expected a value in [0.001, 1], got 0"}),
      file("a stale limit of 0", "camera: {stale_after: 0}\n", {"s.yaml", "camera.stale_after (line 25)", "got 0"}),
      file("a stale limit below dt", "camera: {stale_after: 0.0001}\n",
           {"s.yaml", "camera.stale_after (line 25)", "shorter than one control period", "0.0001"}),
      file("a negative seed", "camera: {seed: -1}\n", {"s.yaml", "camera.seed (line 25)", "-1"}),
      file("a self-filter padding past the range", "self_filter: {padding: 2}\n",
           {"s.yaml", "self_filter.padding (line 25)", "expected a value in [0, 1], got 2"}),
      file("a self-filter of maybe", "self_filter: maybe\n", {"s.yaml", "self_filter (line 25)", "maybe"}),
      file("an unknown self-filter key", "self_filter: {scale: 2}\n", {"s.yaml", "self_filter.scale"}),
      file("a perception in capitals", "", {"s.yaml", "perception (line 24)", "'Camera'"},
           kBase + "plant: mujoco\nperception: Camera\n"),
      file("a camera of a list", "camera: [1, 2]\n", {"s.yaml", "camera (line 25)", "list"}),
      file("a camera with nothing after it", "camera:\n", {"s.yaml", "camera (line", "no value given"}),
      file("a self-filter padding of nan", "self_filter: {padding: .nan}\n",
           {"s.yaml", "self_filter.padding (line 25)", "'.nan'"}),
      {"--plant kinematic over a camera scenario", {"run", "@s.yaml", "-o", "@out", "--plant", "kinematic"},
       {"s.yaml", "perception: camera needs plant: mujoco", "kinematic"}, scenario(kCamera)},
      {"irk replay of a camera scenario", {"replay", "@s.yaml", "--clouds", "@clouds", "-o", "@out"},
       {"s.yaml", "perception: camera", "--clouds"}, scenario(kCamera)},
  };
}

std::vector<Refused> cameraProbes() {
  const std::string range = "--self-filter: expected a value in [0, 1], got ";
  std::vector<Refused> probes = fileProbes();
  const std::vector<Refused> options = {
      replay("--self-filter 2", {"--self-filter", "2"}, {range + "2 (m, the padding of the arm's links)"}),
      replay("--self-filter negative", {"--self-filter", "-0.01"}, {range + "-0.01"}),
      replay("--self-filter nan", {"--self-filter", "nan"}, {"--self-filter: expected a finite number, got nan"}),
      replay("--self-filter inf", {"--self-filter", "inf"}, {"--self-filter: expected a finite number, got inf"}),
      replay("--self-filter with a unit", {"--self-filter", "3cm"}, {"--self-filter '3cm': expected a number"}),
      replay("--self-filter empty", {"--self-filter", ""}, {"--self-filter"}),
  };
  probes.insert(probes.end(), options.begin(), options.end());
  return probes;
}

// A camera scenario runs: the planar arm's disc seen through the camera, the perception objects in
// summary.json and the table after the physics one.
TEST(ProbeCamera, ACameraRunWritesWhatTheCameraGave) {
  Sandbox box;
  box.write("s.yaml", kCamera + "camera: {position: [1.5, -0.65, 3], look_at: [1.5, -0.65, 0], width: 40, height: 30}\n");
  const auto r = irkIn(box, {"run", "@s.yaml", "-o", "@out"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("perception (camera)"));
  const std::string summary = readFile(box.path("out/summary.json"));
  EXPECT_THAT(summary, HasSubstr("\"points_removed_by_self_filter_per_frame\""));
  EXPECT_THAT(summary, HasSubstr("\"look_at\""));
}

// A camera whose rays would make the run far slower than real time is said so before the run.
TEST(ProbeCamera, AnExpensiveCameraIsWarnedOf) {
  Sandbox box;
  box.write("s.yaml", edited("  duration: 0.05\n", "  duration: 0.005\n", kCamera) +
                          "camera: {width: 1000, height: 1000, rate: 100}\n");
  const auto r = irkIn(box, {"run", "@s.yaml", "-o", "@out"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("camera: 1000x1000 rays at 100 frames a second: the rays alone make the run about 57 "
                               "times slower than real time"));
}

// self_filter: false runs with the filter off: the table says so, and summary.json's filter is null.
TEST(ProbeCamera, TheSelfFilterTurnedOffIsSaidSo) {
  Sandbox box;
  box.write("s.yaml", kCamera + "camera: {width: 20, height: 15}\nself_filter: false\n");
  const auto r = irkIn(box, {"run", "@s.yaml", "-o", "@out"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, ::testing::ContainsRegex("irk +[0-9]+ +0 +[0-9]+ / [0-9]+ +off"));
  EXPECT_THAT(readFile(box.path("out/summary.json")), HasSubstr("\"self_filter\": null"));
}

class CameraProbe : public ::testing::TestWithParam<Refused> {};

TEST_P(CameraProbe, IsRefusedNamingTheOptionAndTheValue) { expectRefused(GetParam()); }

INSTANTIATE_TEST_SUITE_P(Camera, CameraProbe, ::testing::ValuesIn(cameraProbes()), probeTestName);

// The ends of the range are taken, and the summary says what was applied.
TEST(ProbeCamera, TheEndsOfTheSelfFilterRangeAreTaken) {
  for (const std::string padding : {"0", "1"}) {
    Sandbox box;
    const auto r = irkIn(box, {"replay", "@base.yaml", "--clouds", "@clouds", "-o", "@out", "--self-filter", padding});
    EXPECT_EQ(r.exit_code, 0) << padding << ": " << r.err;
    EXPECT_THAT(r.out, HasSubstr("self-filter (padding " + padding + " m)"));
    const std::string summary = readFile(box.path("out") + "/summary.json");
    EXPECT_THAT(summary, HasSubstr("\"padding_m\": " + padding));
  }
}

}  // namespace
}  // namespace irk::probe
