// End-to-end tests of `irk run` on the shipped scenarios: the paper's example 1 through the files,
// the outputs a user reads, and bad scenario files.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <filesystem>
#include <fstream>
#include <regex>
#include <thread>

#include "irk/geometry/proximity.hpp"
#include "irk/kinematics.hpp"
#include "irk/scenario/raster.hpp"
#include "irk/scenario/scenario.hpp"
#include "support/run_command.hpp"
#include "support/test_support.hpp"

namespace irk {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

using test::irk;

class RunCommand : public ::testing::Test {
 protected:
  RunCommand() : dir(fs::temp_directory_path() / ("irk_run_test_" + std::to_string(::getpid()))) {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~RunCommand() override { fs::remove_all(dir); }
  std::string scenario(const std::string& name) const { return test::projectDir() + "/data/scenarios/" + name; }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  }
  fs::path dir;
};

TEST_F(RunCommand, FiguresComeAsPngSvgOrBothAndAnotherFormatIsRefused) {
  const std::string out = (dir / "svg").string();
  const auto r = irk({"run", scenario("paper_example1.yaml"), "-o", out, "--duration", "0.3", "--figures", "svg"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(fs::path(out) / "plots")) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"joint_velocities.svg", "rung.svg", "sigma_min.svg", "stroboscope.svg",
                                             "tracking_error.svg"}));  // no clearance yet in 0.3 s
  std::ifstream svg(fs::path(out) / "plots" / "rung.svg");
  std::string head(200, '\0');
  svg.read(head.data(), 200);
  EXPECT_THAT(head, HasSubstr("<svg"));
  for (const char* bad : {"pdf", "png,png", "", "png,", ",svg", "PNG"}) {
    const std::string none = (dir / "none").string();
    const auto refused = irk({"run", scenario("paper_example1.yaml"), "-o", none, "--figures", bad});
    EXPECT_EQ(refused.exit_code, 2) << bad;
    EXPECT_THAT(refused.err, HasSubstr("--figures")) << bad;
    EXPECT_EQ(std::count(refused.err.begin(), refused.err.end(), '\n'), 1) << refused.err;
    EXPECT_FALSE(fs::exists(none)) << bad;
  }
}

TEST_F(RunCommand, PaperExample1ThroughTheFilesKeepsTheSafetyDistanceWhileThePlainQpCollides) {
  const std::string out = (dir / "example1").string();
  const auto r = irk({"run", scenario("paper_example1.yaml"), "-o", out, "--methods", "irk,irk_plain"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, ::testing::AnyOf(HasSubstr("running irk ... "), HasSubstr("ran irk: ")));
  EXPECT_THAT(r.out, HasSubstr("wrote"));
  const nlohmann::json summary = nlohmann::json::parse(std::ifstream(fs::path(out) / "summary.json"));
  const auto& irk_m = summary["methods"]["irk"];
  const auto& plain = summary["methods"]["irk_plain"];
  EXPECT_GE(irk_m["min_clearance"].get<double>(), 0.2 - 1e-3);
  EXPECT_LT(plain["min_clearance"].get<double>(), 0.0);
  EXPECT_LE(irk_m["max_position_violation"].get<double>(), 1e-9);
  EXPECT_LE(irk_m["max_velocity_ratio"].get<double>(), 1.0 + 1e-9);
  EXPECT_LE(irk_m["max_acceleration_ratio"].get<double>(), 1.0 + 1e-6);
  EXPECT_GT(irk_m["steps_per_rung"]["task_relaxed"].get<int>(), 0);  // the task gives way, and says so
  EXPECT_EQ(irk_m["steps_per_rung"]["brake"].get<int>(), 0);
  // One CSV per method: a header and one row per step, every row as wide as the header.
  std::ifstream csv(fs::path(out) / "irk.csv");
  std::string header, line;
  std::getline(csv, header);
  EXPECT_THAT(header, HasSubstr("t,q0,q1,q2,q3,qdot0"));
  const auto columns = std::count(header.begin(), header.end(), ',');
  int rows = 0;
  while (std::getline(csv, line)) {
    ++rows;
    ASSERT_EQ(std::count(line.begin(), line.end(), ','), columns) << "row " << rows;
  }
  EXPECT_EQ(rows, summary["methods"]["irk"]["steps"].get<int>());
  EXPECT_FALSE(fs::exists(fs::path(out) / "INCOMPLETE"));
  // The figures: each a readable PNG with drawing on it; the planar arm also gets its stroboscope.
  EXPECT_THAT(r.out, HasSubstr("plots: " + (fs::path(out) / "plots").string()));
  for (const char* name : {"joint_velocities", "tracking_error", "clearance", "sigma_min", "rung", "stroboscope"}) {
    const Image png = Image::readPng((fs::path(out) / "plots" / (std::string(name) + ".png")).string());
    int coloured = 0;  // pixels of a method's colour (not grey, not white)
    for (int y = 0; y < png.height(); y += 2) {
      for (int x = 0; x < png.width(); x += 2) {
        const Rgb c = png.at(x, y);
        coloured += (std::max({c.r, c.g, c.b}) - std::min({c.r, c.g, c.b}) > 60) ? 1 : 0;
      }
    }
    EXPECT_GT(coloured, 200) << name;
  }
  // The folder exists now: a second run without --force refuses and leaves it alone.
  const auto again = irk({"run", scenario("paper_example1.yaml"), "-o", out, "--duration", "0.1"});
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_THAT(again.err, HasSubstr("exists already"));
  EXPECT_TRUE(fs::exists(fs::path(out) / "irk_plain.csv"));
}

TEST_F(RunCommand, CtrlCStopsTheRunAndKeepsAnIncompleteFolderThatSaysSo) {
  const std::string out = (dir / "interrupted").string();
  const std::string err = (dir / "stderr.txt").string();
  const pid_t pid = fork();
  if (pid == 0) {
    freopen("/dev/null", "w", stdout);
    freopen(err.c_str(), "w", stderr);
    const std::string cli = IRK_CLI_PATH, file = scenario("paper_example1.yaml");
    execl(cli.c_str(), cli.c_str(), "run", file.c_str(), "-o", out.c_str(), "--duration", "3600", nullptr);
    _exit(127);
  }
  // Signal once the run is under way (its partial folder exists), however loaded the machine is.
  for (int k = 0; k < 400 && !fs::exists(out + ".partial/INCOMPLETE"); ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_FALSE(fs::exists(out));  // never a folder that looks finished
  EXPECT_TRUE(fs::exists(out + ".partial/INCOMPLETE"));
  std::ifstream e(err);
  const std::string message((std::istreambuf_iterator<char>(e)), std::istreambuf_iterator<char>());
  EXPECT_THAT(message, HasSubstr("interrupted: kept"));
  fs::remove_all(out + ".partial");
}

TEST_F(RunCommand, TheSpatialScenarioRunsEveryMethod) {
  const std::string out = (dir / "spatial").string();
  const auto r = irk({"run", scenario("irk7_moving_sphere.yaml"), "-o", out, "--duration", "1.0"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json summary = nlohmann::json::parse(std::ifstream(fs::path(out) / "summary.json"));
  EXPECT_EQ(summary["methods"].size(), 3u);
  EXPECT_EQ(summary["methods"]["irk"]["steps"].get<int>(), 1000);
  EXPECT_TRUE(fs::exists(fs::path(out) / "plots" / "clearance.png"));
  EXPECT_FALSE(fs::exists(fs::path(out) / "plots" / "stroboscope.png"));  // not a planar arm
  // The whole run: irk keeps d_S while the baselines hit the sphere.
  const std::string full = (dir / "spatial_full").string();
  ASSERT_EQ(irk({"run", scenario("irk7_moving_sphere.yaml"), "-o", full}).exit_code, 0);
  const nlohmann::json all = nlohmann::json::parse(std::ifstream(fs::path(full) / "summary.json"));
  EXPECT_GE(all["methods"]["irk"]["min_clearance"].get<double>(), 0.05 - 1e-3);
  EXPECT_LT(all["methods"]["irk_plain"]["min_clearance"].get<double>(), 0.0);
  EXPECT_LT(all["methods"]["dls"]["min_clearance"].get<double>(), 0.0);
  EXPECT_LE(all["methods"]["irk"]["max_position_violation"].get<double>(), 1e-9);
}

TEST(BenchCommand, JsonHasEveryStageAndThePeers) {
  const auto r = irk({"bench", "--json", "--seconds", "0.002"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* key : {"kinematics: FK + tip Jacobian", "OTMM (6x7)", "QP: hard rung, 8 primitives (warm start)",
                          "proximity: 8 primitives", "proximity: 10k voxels, voxel index",
                          "proximity: 10k voxels, FCL octree", "controller step, 8 primitives",
                          "full cycle (proximity + step), 10k voxels", "KDL ChainIkSolverVel_pinv (unconstrained)",
                          "KDL ChainIkSolverVel_wdls (unconstrained)"}) {
    ASSERT_TRUE(j["median_ns"].contains(key)) << key;
    EXPECT_GT(j["median_ns"][key].get<double>(), 0.0) << key;
  }
  EXPECT_EQ(j["rung"]["8 primitives"], "hard");
  EXPECT_EQ(j["qp_status"], "optimal");
  EXPECT_GT(j["obstacle_rows"]["8 primitives"].get<int>(), 0);
  EXPECT_EQ(irk({"bench", "--seconds", "0"}).exit_code, 2);
}

TEST_F(RunCommand, BenchGrowthTimesTheStepAgainstJointsAndRowsAndWritesItsChartsIntoAFolder) {
  const fs::path out = dir / "growth";
  const auto r = irk({"bench", "--growth", "--seconds", "0.001", "-o", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("exponent (time ~ joints^exponent): irk "));
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(out / "growth.json"));
  EXPECT_EQ(j["joints"]["joints"], nlohmann::json({6, 12, 18, 24, 30}));
  EXPECT_EQ(j["obstacle_rows"]["rows"], nlohmann::json({0, 8, 16, 32, 64})) << "each witness within reach is a row";
  for (const char* curve : {"joints", "obstacle_rows"}) {
    for (const nlohmann::json& c : j[curve]["costs"]) {
      // Times only: positive and finite (no comparison of two times: a loaded machine reorders them).
      for (const char* key : {"step_ns", "qp_alone_ns"}) {
        EXPECT_GT(c[key].get<double>(), 0.0) << key;
        EXPECT_TRUE(std::isfinite(c[key].get<double>())) << key;
      }
    }
  }
  EXPECT_TRUE(std::isfinite(j["joints"]["exponent_irk"].get<double>()));
  EXPECT_TRUE(std::isfinite(j["obstacle_rows"]["exponent_8_to_64"].get<double>()));
  for (const char* png : {"growth_joints.png", "growth_rows.png"}) {
    const Image image = Image::readPng((out / png).string());
    EXPECT_EQ(image.width(), 900) << png;
  }
  // Again without --force: refused; -o without --growth: refused.
  EXPECT_EQ(irk({"bench", "--growth", "--seconds", "0.001", "-o", out.string()}).exit_code, 2);
  const auto bad = irk({"bench", "-o", (dir / "x").string()});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("only with --growth"));
}

TEST_F(RunCommand, BadScenariosNameTheKeyPathLineAndValueAndWriteNothing) {
  const std::string robot = "robot:\n  urdf: " + test::projectDir() + "/robots/planar4/planar4.urdf\n  tip: tip\n";
  const std::string task = "task:\n  axes: [x, y]\n  trajectory: {type: circle, center: [1.8, 0, 0], radius: 0.6, period: 12}\n";
  const std::string controller = "controller:\n  duration: 1\n";
  struct Case {
    std::string text;
    std::vector<const char*> parts;
  };
  const std::vector<Case> cases = {
      {robot + task + controller + "colour: red\n", {"colour", "unknown key"}},
      {robot + "  initial_q: [1, 2]\n" + task + controller, {"robot.initial_q", "expected 4 numbers, got 2"}},
      {robot + task + "controller:\n  duration: 1\n  sigma1: fast\n", {"controller.sigma1", "line", "'fast'"}},
      {robot + task + "controller:\n  duration: 1\n  dt: 5\n", {"controller.dt", "expected a value in"}},
      {robot + task + "controller:\n  duration: 1\n  smoothing: magic\n", {"controller.smoothing", "'magic'"}},
      {robot + "task:\n  axes: [x, w]\n  trajectory: {type: circle, center: [1, 0, 0], radius: 1, period: 1}\n" + controller,
       {"task.axes", "'w'"}},
      {robot + task + controller + "obstacles:\n  - {name: b, shape: box, size: [1, -1, 1]}\n",
       {"obstacles[0].size", "> 0"}},
      {robot + task + controller + "methods: [irk, magic]\n", {"method 'magic'"}},
      {"robot:\n  urdf: nowhere.urdf\n" + task + controller, {"nowhere.urdf", "no such file"}},
      {robot + task, {"controller", "missing"}},
      // Found by fuzz_scenario: a key that is a list made yaml-cpp throw past the reader.
      {robot + task + controller + "[1, 2]: 3\n", {"a key must be a name"}},
      // The planar arm's first link lies along +x from the origin at q = 0: a sphere on it.
      {robot + "  initial_q: [0, 0, 0, 0]\n" + task + controller +
           "obstacles:\n  - {name: rock, shape: sphere, radius: 0.1, pose: {position: [0.3, 0, 0]}}\n",
       {"obstacles[0] 'rock'", "inside link", "robot.initial_q", "depth"}},
      // Degrees where radians belong.
      {robot + task + controller + "obstacles:\n  - {name: b, shape: box, size: [1, 1, 1], pose: {position: [9, 0, 0], rpy: [0, 0, 90]}}\n",
       {"obstacles[0].pose.rpy", "item 3: 90 is beyond ±2π rad"}},
      {robot + "task:\n  axes: [x, y]\n  trajectory: {type: line, from: [2, 0, 0], to: [2, 1, 0], hold: 1}\n" + controller,
       {"task.trajectory.hold", "not shorter than controller.duration"}},
      {robot + task + controller + "baselines:\n  damping: -1\n", {"baselines.damping", "-1"}},
      {robot + task + controller + "baselines:\n  gain: 2\n", {"baselines.gain", "unknown key"}},
      // The method's name (gpm_obstacle, gpm_manipulability) picks the criterion: no key for it.
      {robot + task + controller + "baselines:\n  gpm_criterion: manipulability\n", {"baselines.gpm_criterion", "unknown key"}},
      {robot + "  link_geometry: spheres\n" + task + controller, {"robot.link_geometry", "'spheres'"}},
      {robot + "  initial_q: AUTO\n" + task + controller, {"robot.initial_q", "expected a list of 4 numbers or auto, got 'AUTO'"}},
      {robot + "task:\n  axes: [x, y]\n  trajectory: {type: circle, center: [1.8, 0, 0], radius: 0.6, period: 12, hold: 1}\n" +
           controller,
       {"task.trajectory.hold", "unknown key"}},
      // A first pose out of the arm's reach (4 links of 1 m): no start on it.
      {robot + "  initial_q: auto\n" + "task:\n  axes: [x, y]\n  trajectory: {type: line, from: [9, 0, 0], to: [2, 1, 0]}\n" +
           controller,
       {"robot.initial_q", "auto: no start found", "first pose"}},
  };
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const std::string file = write("bad" + std::to_string(k) + ".yaml", cases[k].text);
    const std::string out = (dir / ("out" + std::to_string(k))).string();
    const auto r = irk({"run", file, "-o", out});
    EXPECT_EQ(r.exit_code, 2) << cases[k].text << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    for (const char* part : cases[k].parts) EXPECT_THAT(r.err, HasSubstr(part)) << cases[k].text;
    EXPECT_FALSE(fs::exists(out)) << cases[k].text;
    EXPECT_FALSE(fs::exists(out + ".partial")) << cases[k].text;
  }
}

}  // namespace
}  // namespace irk

namespace irk {
namespace {

// Every shipped scenario reads and runs (briefly) with every method it lists, without a brake or a
// NaN; the ones that use ../shared skip without it.
TEST_F(RunCommand, AStartOnTheTrajectoryIsSolvedForAndAStartOffItIsSaid) {
  const std::string robot = "robot:\n  urdf: " + test::projectDir() + "/robots/planar4/planar4.urdf\n  tip: tip\n";
  const std::string rest = "task:\n  axes: [x, y]\n  trajectory: {type: line, from: [2.2, 0.3, 0], to: [2.0, -0.4, 0], hold: 0.5}\n"
                           "controller:\n  duration: 1.5\n  settle_time: 0.1\nbaselines:\n  damping: 0.05\nmethods: [irk, dls]\n";
  const std::string solved = (dir / "auto").string(), off = (dir / "off").string();
  const auto a = irk({"run", write("auto.yaml", robot + "  initial_q: auto\n" + rest), "-o", solved});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_THAT(a.out, Not(HasSubstr("puts the tip")));
  EXPECT_THAT(a.out, HasSubstr("warning: " ));  // planar4 without its joint_limits.yaml: no acceleration limit
  EXPECT_THAT(a.out, HasSubstr("has an acceleration limit (URDF has none)"));
  const nlohmann::json sa = nlohmann::json::parse(std::ifstream(fs::path(solved) / "summary.json"));
  // On the first pose from the first step: the error stays that of tracking (the line's start is at rest).
  EXPECT_LT(sa["methods"]["irk"]["position_error_max"].get<double>(), 1e-3);
  // The last 0.5 s hold the end of the line: the tip is there at the end.
  EXPECT_LT(sa["methods"]["irk"]["position_error_max_after_settle"].get<double>(), 1e-3);
  const auto b = irk({"run", write("off.yaml", robot + "  initial_q: [0.1, 0.2, 0.3, 0.4]\n" + rest), "-o", off});
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_THAT(b.out, HasSubstr("warning: "));
  EXPECT_THAT(b.out, HasSubstr("robot.initial_q puts the tip"));
  EXPECT_THAT(b.out, HasSubstr("from the trajectory's first pose"));
  // The baselines section reaches DLS: another damping, another run.
  const std::string more = (dir / "damped").string();
  ASSERT_EQ(irk({"run", write("damped.yaml", robot + "  initial_q: auto\n" +
                                                  std::regex_replace(rest, std::regex("damping: 0.05"), "damping: 0.5")),
                 "-o", more}).exit_code, 0);
  const nlohmann::json sm = nlohmann::json::parse(std::ifstream(fs::path(more) / "summary.json"));
  EXPECT_NE(sm["methods"]["dls"]["position_error_rms"].get<double>(), sa["methods"]["dls"]["position_error_rms"].get<double>());
}

TEST(ShippedScenarios, AllReadAndRun) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(test::projectDir()) / "data" / "scenarios";
  const fs::path out = fs::temp_directory_path() / ("irk_shipped_" + std::to_string(::getpid()));
  int ran = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (entry.path().extension() != ".yaml") continue;
    if (name.rfind("shared_", 0) == 0 && test::sharedDir().empty()) continue;
    SCOPED_TRACE(name);
    const auto r = irk({"run", entry.path().string(), "-o", (out / name).string(), "--duration", "0.3"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json summary = nlohmann::json::parse(std::ifstream(out / name / "summary.json"));
    for (const auto& [method, m] : summary["methods"].items()) {
      EXPECT_EQ(m["steps_per_rung"]["brake"].get<int>(), 0) << method;
      EXPECT_EQ(m["invalid_input_steps"].get<int>(), 0) << method;
      EXPECT_LE(m["max_position_violation"].get<double>(), 1e-9) << method;
    }
    ++ran;
  }
  fs::remove_all(out);
  EXPECT_GE(ran, 7);
  IRK_SKIPPED_WITHOUT_SHARED("the shared_ scenarios");
}

// The spatial scenarios keep their safety distance with irk where the plain QP does not.
TEST(ShippedScenarios, IrkKeepsTheSafetyDistanceWhereThePlainQpDoesNot) {
  namespace fs = std::filesystem;
  const fs::path out = fs::temp_directory_path() / ("irk_shipped_full_" + std::to_string(::getpid()));
  for (const auto& [file, d_s] : {std::pair<std::string, double>{"irk7_boxes.yaml", 0.03},
                                  {"irk7_shelf.yaml", 0.05},
                                  {"paper_example2.yaml", 0.2 - 0.02}}) {  // capsules of 2 cm links
    SCOPED_TRACE(file);
    const auto r = irk({"run", test::projectDir() + "/data/scenarios/" + file, "-o", (out / file).string(),
                        "--methods", "irk,irk_plain"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json s = nlohmann::json::parse(std::ifstream(out / file / "summary.json"));
    EXPECT_GE(s["methods"]["irk"]["min_clearance"].get<double>(), d_s - 1e-3);
    EXPECT_LT(s["methods"]["irk_plain"]["min_clearance"].get<double>(), d_s - 0.01);
  }
  fs::remove_all(out);
}

}  // namespace
}  // namespace irk

namespace irk {
namespace {

TEST(ReplayCommand, RealGrabberSequenceInFrontOfTheArm) {
  IRK_REQUIRE_SHARED();
  namespace fs = std::filesystem;
  const fs::path out = fs::temp_directory_path() / ("irk_replay_" + std::to_string(::getpid()));
  const auto r = irk({"replay", test::projectDir() + "/data/scenarios/irk7_replay.yaml", "--clouds",
                      test::sharedDir() + "/pointclouds/pcl_grabber_sequence", "--pose",
                      "-0.5,0,2.0,3.14159265,0,0", "-o", out.string(), "--methods", "irk"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("replaying 3 frames"));  // the uncompressed copy shares a time stamp
  EXPECT_THAT(r.out, HasSubstr("frame updates"));
  const nlohmann::json s = nlohmann::json::parse(std::ifstream(out / "summary.json"));
  EXPECT_EQ(s["replay"]["frames"].get<int>(), 3);
  // The one fault is the duplicate stamp; the recording's last map is held, so nothing brakes.
  ASSERT_EQ(s["replay"]["faults"].size(), 1u) << s["replay"]["faults"].dump(1);
  EXPECT_EQ(s["replay"]["faults"][0]["kind"], "same_stamp");
  EXPECT_EQ(s["methods"]["irk"]["steps_per_rung"]["brake"].get<int>(), 0);
  EXPECT_GT(s["replay"]["frame_update_ms"]["median"].get<double>(), 0.0);
  // The cloud is within reach of the arm: witnesses came from it, and irk kept d_S.
  EXPECT_LT(s["methods"]["irk"]["min_clearance"].get<double>(), 0.3);
  EXPECT_GE(s["methods"]["irk"]["min_clearance"].get<double>(), 0.05 - 1e-3);
  fs::remove_all(out);
}

// Replays irk7_replay.yaml with `frames` (unstamped names f0.xyz, f1.xyz, ...: 10 frames per
// second) for 0.5 s, irk only, in a fresh folder below /tmp named by `name`, removed afterwards.
struct FrameReplay {
  test::CommandResult result;
  nlohmann::json summary;
};
FrameReplay replayFrames(const std::string& name, const std::vector<std::string>& frames) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("irk_replay_" + name + "_" + std::to_string(::getpid()));
  const fs::path clouds = dir / "clouds";
  fs::create_directories(clouds);
  for (std::size_t k = 0; k < frames.size(); ++k) std::ofstream(clouds / ("f" + std::to_string(k) + ".xyz")) << frames[k];
  const fs::path out = dir / "out";
  FrameReplay r;
  r.result = irk({"replay", test::projectDir() + "/data/scenarios/irk7_replay.yaml", "--clouds", clouds.string(), "-o",
                  out.string(), "--methods", "irk", "--duration", "0.5"});
  if (r.result.exit_code == 0) r.summary = nlohmann::json::parse(std::ifstream(out / "summary.json"));
  fs::remove_all(dir);
  return r;
}

TEST(ReplayCommand, ABadFrameKeepsTheLastGoodMapAndIsReported) {
  // Frame 1 is corrupt.
  const auto [r, s] = replayFrames("frames", {"-0.75 -0.3 0.6\n-0.75 -0.28 0.6\n", "garbage\n", "-0.76 -0.3 0.6\n"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("[unreadable] f1.xyz"));
  EXPECT_EQ(s["replay"]["faults"].size(), 1u);
  EXPECT_EQ(s["methods"]["irk"]["steps_per_rung"]["brake"].get<int>(), 0);
  const std::string none = (std::filesystem::temp_directory_path() / "irk_replay_none").string();
  EXPECT_EQ(irk({"replay", test::projectDir() + "/data/scenarios/irk7_replay.yaml", "--clouds", "/no/such/dir",
                 "-o", none}).exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(none));
}

// A frame with points beyond the map's reach (a sensor's far sentinel, a wrong unit) is used
// without them and says how many it left out; a frame with nothing else is a bad frame.
TEST(ReplayCommand, PointsBeyondTheMapsReachAreReportedNotDroppedSilently) {
  const auto [r, s] =
      replayFrames("far", {"-0.75 -0.3 0.6\n9000 0 0\n-0.75 -0.28 0.6\n", "0 -9000 0\n", "-0.76 -0.3 0.6\n"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("[beyond_reach] f0.xyz: 1 of 3 points lie beyond the map's reach (655.36 m"));
  EXPECT_THAT(r.out, HasSubstr("[beyond_reach] f1.xyz"));
  EXPECT_THAT(r.out, HasSubstr("every point lies beyond the map's reach"));
  ASSERT_EQ(s["replay"]["faults"].size(), 2u) << s["replay"]["faults"].dump(1);
  EXPECT_EQ(s["replay"]["loads"].get<int>(), 2) << s["replay"].dump(1);  // f0 and f2
}

}  // namespace
}  // namespace irk

namespace irk {
namespace {

// `irk tune` on a short training run with one held-out scenario: progress per iteration, a
// parameter file that `irk run --params` accepts and that changes the run, an objective that did
// not grow on the training scenario, and bad parameter files rejected by name.
TEST_F(RunCommand, TuneWritesAParameterFileThatRunAcceptsAndThatDoesNotWorsenTheTrainingObjective) {
  const std::string params = (dir / "params.yaml").string();
  const auto r = irk({"tune", scenario("irk7_moving_sphere.yaml"), "--held-out", scenario("irk7_boxes.yaml"), "-o",
                      params, "--iterations", "3", "--duration", "3.5"});
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_THAT(r.out, HasSubstr("iteration 0"));
  EXPECT_THAT(r.out, HasSubstr("iteration 1"));
  EXPECT_THAT(r.out, HasSubstr("irk7_boxes (held out)"));
  EXPECT_THAT(r.out, HasSubstr("irk7_moving_sphere (train)"));
  // "objective A -> B" in the file's header: Ceres accepts only steps that lower it.
  std::ifstream in(params);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto at = text.find("# objective ");
  ASSERT_NE(at, std::string::npos) << text;
  double before = 0, after = 0;
  ASSERT_EQ(std::sscanf(text.c_str() + at, "# objective %lf -> %lf", &before, &after), 2) << text;
  EXPECT_LE(after, before);
  EXPECT_GT(before, 0.0);
  EXPECT_THAT(text, HasSubstr("controller:"));
  EXPECT_THAT(text, HasSubstr("sigma2:"));
  EXPECT_THAT(text, HasSubstr("position_gain:"));
  EXPECT_FALSE(fs::exists(params + ".partial"));

  // irk run accepts it; a parameter file with other gains changes the run.
  const std::string tuned = (dir / "tuned").string();
  ASSERT_EQ(irk({"run", scenario("irk7_moving_sphere.yaml"), "--params", params, "-o", tuned, "--methods", "irk", "--duration", "3.5"}).exit_code, 0);
  const std::string soft = write("soft.yaml", "task:\n  position_gain: 2.0\n  orientation_gain: 2.0\n");
  const std::string base = (dir / "base").string(), slow = (dir / "slow").string();
  ASSERT_EQ(irk({"run", scenario("irk7_moving_sphere.yaml"), "-o", base, "--methods", "irk", "--duration", "2"}).exit_code, 0);
  ASSERT_EQ(irk({"run", scenario("irk7_moving_sphere.yaml"), "--params", soft, "-o", slow, "--methods", "irk", "--duration", "2"}).exit_code, 0);
  const auto rms = [](const std::string& folder) {
    return nlohmann::json::parse(std::ifstream(fs::path(folder) / "summary.json"))["methods"]["irk"]
        ["position_error_rms_after_settle"].get<double>();
  };
  // Gain 2 instead of 10 tracks the moving circle visibly worse once the start is behind (settle
  // 1 s; the first 0.3 s are bound by the acceleration limits whatever the gain).
  EXPECT_GT(rms(slow), 1.5 * rms(base));

  // Bad parameter files: named key, value, and no output.
  const std::string unknown = write("unknown.yaml", "controller:\n  sigma3: 0.1\n");
  auto bad = irk({"run", scenario("irk7_moving_sphere.yaml"), "--params", unknown, "-o", (dir / "x").string()});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("controller.sigma3"));
  const std::string crossed = write("crossed.yaml", "controller:\n  sigma1: 0.5\n  sigma2: 0.2\n");
  bad = irk({"run", scenario("irk7_moving_sphere.yaml"), "--params", crossed, "-o", (dir / "x").string()});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("sigma2"));
  const std::string gains = write("gains.yaml", "task:\n  position_gain: 3\n");
  std::ifstream example(scenario("paper_example1.yaml"));
  std::string paper((std::istreambuf_iterator<char>(example)), std::istreambuf_iterator<char>());
  const std::string robots = test::projectDir() + "/robots/";
  for (std::size_t at = paper.find("../../robots/"); at != std::string::npos; at = paper.find("../../robots/")) paper.replace(at, 13, robots);
  paper.replace(paper.find("  position_gain: 5\n"), 19, "  velocity: paper\n");
  bad = irk({"run", write("paper_velocity.yaml", paper), "--params", gains, "-o", (dir / "x").string()});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("paper's task velocity"));
  EXPECT_FALSE(fs::exists(dir / "x"));
  // tune itself: an unknown parameter, an existing output.
  bad = irk({"tune", scenario("irk7_moving_sphere.yaml"), "-o", params, "--force", "--params", "sigma9"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("sigma9"));
  bad = irk({"tune", scenario("irk7_moving_sphere.yaml"), "-o", params});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("exists already"));
}

}  // namespace
}  // namespace irk

namespace irk {
namespace {

// Every fault of a recorded sequence at once: a missing frame (a dangling link), a truncated PCD,
// a corrupt PLY, a frame with no valid points, a duplicate stamp, and a long gap. The run keeps the
// last good map through the bad frames, brakes while the map is stale, resumes on the next good
// frame, reports each fault with its time in the log and the summary, and never moves a joint
// beyond its limits.
TEST(ReplayCommand, FaultsKeepTheLastGoodMapAndStaleDataBrakesTheArm) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("irk_replay_faults_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "frames");
  const fs::path f = dir / "frames";
  const std::string good = "-0.75 -0.3 0.6\n-0.75 -0.28 0.6\n-0.73 -0.3 0.6\n";
  const auto name = [](double t) {  // cloud_20260101T0000SS.ffffff.ext
    char b[64];
    std::snprintf(b, sizeof b, "cloud_20260101T0000%02d.%06d", static_cast<int>(t), static_cast<int>(std::lround((t - std::floor(t)) * 1e6)));
    return std::string(b);
  };
  std::ofstream(f / (name(0.0) + ".xyz")) << good;
  std::ofstream(f / (name(0.1) + ".xyz")) << good;
  fs::create_symlink(dir / "gone.xyz", f / (name(0.2) + ".xyz"));  // missing
  std::ofstream(f / (name(0.3) + ".pcd")) << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                                            "WIDTH 100\nHEIGHT 1\nPOINTS 100\nDATA binary\n\x01\x02";  // truncated
  std::ofstream(f / (name(0.4) + ".ply")) << "ply\nformat ascii 1.0\nelement vertex two\n";  // corrupt
  std::ofstream(f / (name(0.5) + ".txt")) << "nan nan nan\nnan 1 2\n";  // no valid points
  std::ofstream(f / (name(0.5) + ".xyz")) << good;  // the same stamp again (sorted after .txt)
  // Then nothing until 2.5 s: a gap longer than the 0.5 s limit.
  std::ofstream(f / (name(2.5) + ".xyz")) << good;
  std::ofstream(f / (name(2.6) + ".xyz")) << good;
  const fs::path out = dir / "out";
  const auto r = irk({"replay", test::projectDir() + "/data/scenarios/irk7_replay.yaml", "--clouds", f.string(),
                      "-o", out.string(), "--methods", "irk,irk_plain", "--duration", "3.0"});
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const nlohmann::json s = nlohmann::json::parse(std::ifstream(out / "summary.json"));
  std::map<std::string, int> kinds;
  for (const auto& fault : s["replay"]["faults"]) ++kinds[fault["kind"].get<std::string>()];
  EXPECT_EQ(kinds["unreadable"], 3) << s["replay"]["faults"].dump(1);  // missing, truncated, corrupt
  EXPECT_EQ(kinds["empty"], 1);
  EXPECT_EQ(kinds["same_stamp"], 1);
  EXPECT_EQ(kinds["gap"], 1);
  EXPECT_EQ(kinds["stale"], 1);  // once, not once per method
  EXPECT_EQ(kinds["fresh"], 1);
  EXPECT_THAT(r.out, HasSubstr("[stale]"));
  EXPECT_DOUBLE_EQ(s["replay"]["stale_after_s"].get<double>(), 0.5);
  // The last good map is from 0.1 s: stale from 0.6 s to 2.5 s, about 1900 steps of braking per method.
  for (const char* method : {"irk", "irk_plain"}) {
    const int braked = s["replay"]["braking_steps"][method].get<int>();
    EXPECT_NEAR(braked, 1900, 5) << method;
    EXPECT_EQ(s["methods"][method]["steps_per_rung"]["brake"].get<int>(), braked) << method;
    EXPECT_LE(s["methods"][method]["max_position_violation"].get<double>(), 1e-9);
    EXPECT_LE(s["methods"][method]["max_acceleration_ratio"].get<double>(), 1.0 + 1e-9);
  }
  // While braking the arm comes to rest: the speed in the CSV falls to zero before 2.5 s.
  std::ifstream csv(out / "irk.csv");
  std::string header, line;
  std::getline(csv, header);
  double max_speed_late_in_stale = 0.0;
  while (std::getline(csv, line)) {
    std::stringstream cells(line);
    std::vector<double> v;
    for (std::string c; std::getline(cells, c, ',');) v.push_back(std::atof(c.c_str()));
    if (v[0] > 2.0 && v[0] < 2.49) {
      for (int i = 0; i < 7; ++i) max_speed_late_in_stale = std::max(max_speed_late_in_stale, std::abs(v[8 + i]));
    }
  }
  EXPECT_LT(max_speed_late_in_stale, 1e-9);
  EXPECT_FALSE(fs::exists(out / "INCOMPLETE"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace irk

namespace irk {
namespace {

// The short soak: 100 000 cycles (100 s simulated) of random reachable targets and random moving
// obstacles on irk7 and on the Panda of ../shared. The full million is a documented command.
nlohmann::json expectSoakPasses(const std::string& scenario, const std::string& json,
                                std::vector<std::string> extra = {}) {
  std::vector<std::string> args = {"soak", scenario, "--cycles", "100000", "--seed", "5", "--json", json};
  args.insert(args.end(), extra.begin(), extra.end());
  // The name holds the test's pid, which a later run can get again: a file left by a run that
  // stopped early would make this soak refuse to replace it.
  std::filesystem::remove(json);
  const auto r = irk(args);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  if (r.exit_code != 0) return {};
  const nlohmann::json s = nlohmann::json::parse(std::ifstream(json));
  std::filesystem::remove(json);
  EXPECT_TRUE(s["passed"].get<bool>());
  EXPECT_EQ(s["cycles"].get<long>(), 100000);
  EXPECT_LE(s["max_jerk_excess"].get<double>(), 1e-6);
  EXPECT_EQ(s["nan_commands"].get<long>(), 0);
  EXPECT_LE(s["max_position_excess"].get<double>(), 1e-9);
  EXPECT_LE(s["max_velocity_excess"].get<double>(), 1e-9);
  EXPECT_LE(s["max_acceleration_excess"].get<double>(), 1e-9);
  EXPECT_EQ(s["steps_inside_safety_unreported"].get<long>(), 0);
  EXPECT_GT(s["steps_inside_safety"].get<long>(), 0);  // the obstacles did come close: a real test
  EXPECT_GT(s["targets"].get<long>(), 20);
  // Flat after warm-up. Not in sanitizer builds (the same ones where allocations cannot be
  // counted): ASan holds freed memory in quarantine, so the resident set grows there by design;
  // LeakSanitizer checks the soak's process for leaks instead.
  if (test::allocationCountingAvailable()) EXPECT_LT(s["resident_mib"]["growth"].get<double>(), 1.0);
  EXPECT_GT(s["step_us"]["max"].get<double>(), 0.0);
  EXPECT_LE(s["step_us"]["median"].get<double>(), s["step_us"]["p99"].get<double>());
  return s;
}

TEST(SoakCommand, ShortSoakOnTheSevenJointArm) {
  expectSoakPasses(test::projectDir() + "/data/scenarios/irk7_moving_sphere.yaml",
                   (std::filesystem::temp_directory_path() / ("irk_soak_irk7_" + std::to_string(::getpid()) + ".json")).string());
}

TEST(SoakCommand, ShortSoakOnThePandaKeepsItsDocumentedJerkLimits) {
  IRK_REQUIRE_SHARED();
  const nlohmann::json s =
      expectSoakPasses(test::projectDir() + "/data/scenarios/shared_panda_circle.yaml",
                       (std::filesystem::temp_directory_path() / ("irk_soak_panda_" + std::to_string(::getpid()) + ".json")).string());
  ASSERT_FALSE(s.is_null());
  EXPECT_FALSE(s["jerk_limit_added"].get<bool>());  // data/limits/panda_joint_limits.yaml carries them
  EXPECT_LE(s["jerk_max"].get<double>(), 10000.0 * (1.0 + 1e-6));  // the largest, joints 6 and 7
  EXPECT_EQ(s["acceleration_reversals"].get<long>(), 0);
}

TEST(SoakCommand, WithAJerkLimitEveryCommandKeepsIt) {
  const nlohmann::json s = expectSoakPasses(
      test::projectDir() + "/data/scenarios/irk7_moving_sphere.yaml",
      (std::filesystem::temp_directory_path() / ("irk_soak_jerk_" + std::to_string(::getpid()) + ".json")).string(),
      {"--jerk", "3000"});
  ASSERT_FALSE(s.is_null());
  EXPECT_TRUE(s["jerk_limit_added"].get<bool>());
  EXPECT_LE(s["jerk_max"].get<double>(), 3000.0 * (1.0 + 1e-6));
  EXPECT_EQ(s["acceleration_reversals"].get<long>(), 0);
}

TEST(SoakCommand, BadArgumentsAreInputErrors) {
  const auto r = irk({"soak", test::projectDir() + "/data/scenarios/irk7_moving_sphere.yaml", "--cycles", "5"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--cycles 5"));
  EXPECT_EQ(irk({"soak", "/no/such.yaml"}).exit_code, 2);
}

}  // namespace
}  // namespace irk

namespace irk {
namespace {

// Stamps are read whole (date and time): frames across a year's end are in order, and the faults
// of the listing (a gap) and of the run (an unreadable frame, stale, fresh) come in time order.
TEST(ReplayCommand, StampsAcrossAYearAreInOrderAndFaultsAreListedInTimeOrder) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("irk_replay_year_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "frames");
  const std::string good = "-0.75 -0.3 0.6\n-0.75 -0.28 0.6\n";
  std::ofstream(dir / "frames/f_20251231T235959.900000.xyz") << good;
  std::ofstream(dir / "frames/f_20260101T000000.000000.xyz") << "garbage\n";  // at 0.1 s
  std::ofstream(dir / "frames/f_20260101T000000.100000.xyz") << good;         // at 0.2 s
  std::ofstream(dir / "frames/f_20260101T000002.900000.xyz") << good;         // at 3.0 s: a gap
  const fs::path out = dir / "out";
  const auto r = irk({"replay", test::projectDir() + "/data/scenarios/irk7_replay.yaml", "--clouds",
                      (dir / "frames").string(), "-o", out.string(), "--methods", "irk", "--duration", "3.5"});
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const nlohmann::json s = nlohmann::json::parse(std::ifstream(out / "summary.json"));
  EXPECT_EQ(s["replay"]["frames"].get<int>(), 4);
  std::vector<std::string> kinds;
  double previous = -1.0;
  for (const auto& fault : s["replay"]["faults"]) {
    kinds.push_back(fault["kind"].get<std::string>());
    EXPECT_GE(fault["t"].get<double>(), previous) << s["replay"]["faults"].dump(1);
    previous = fault["t"].get<double>();
  }
  EXPECT_EQ(kinds, (std::vector<std::string>{"unreadable", "gap", "stale", "fresh"})) << s["replay"]["faults"].dump(1);
  EXPECT_NEAR(s["replay"]["faults"][1]["t"].get<double>(), 0.2, 1e-9);  // the gap after the frame at 0.2 s
  // The printout lists them in the same order.
  EXPECT_LT(r.out.find("[unreadable]"), r.out.find("[gap]"));
  fs::remove_all(dir);
}

// A point cloud with a motion is a rigid body: its voxels move with it, and each witness carries
// the exact velocity of its obstacle point (v + w x (p - origin)), so a cloud on a conveyor works.
TEST(ScenarioFile, AMovingCloudIsARigidBodyWithTheExactPointVelocity) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("irk_moving_cloud_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "c.xyz") << "0 0 0\n0.02 0 0\n0 0.02 0\n";
  const std::string robots = test::projectDir() + "/robots/planar4/";
  std::ofstream(dir / "s.yaml") << "robot:\n  urdf: " << robots << "planar4.urdf\n  tip: tip\n"
                                << "  initial_q: [0, 0, 0, 0]\n"
                                << "task:\n  axes: [x, y]\n  trajectory: {type: circle, center: [1.8, 0, 0], radius: 0.6, period: 12}\n"
                                << "obstacles:\n  - name: crate\n    shape: point_cloud\n    file: c.xyz\n    resolution: 0.02\n"
                                << "    pose: {position: [1.0, 0.5, 0]}\n"
                                << "    motion: {type: constant_velocity, linear: [0.1, -0.05, 0], angular: [0, 0, 0.2]}\n"
                                << "controller:\n  duration: 2\n  safety_distance: 0.05\n  sigma1: 0.1\n  sigma2: 0.6\n";
  Scenario s = readScenario((dir / "s.yaml").string());
  ASSERT_EQ(s.obstacles.size(), 1u);
  const geometry::Motion& motion = s.obstacles[0].motion;
  EXPECT_FALSE(motion.isStatic());
  geometry::Proximity proximity(*s.model, s.obstacles, s.proximity);
  KinematicsData data(*s.model);
  forwardKinematics(*s.model, data, s.initial_q);
  for (const double t : {0.0, 0.7, 1.5}) {
    std::vector<Witness> w;
    proximity.compute(data, t, w);
    ASSERT_FALSE(w.empty()) << "t = " << t;
    for (const Witness& x : w) {
      EXPECT_TRUE(test::CompareMatrices(x.obstacle_velocity_W, motion.pointVelocity(x.p_obstacle_W, t), 1e-12)) << "t = " << t;
      EXPECT_GT(x.obstacle_velocity_W.norm(), 0.05);
      // The witness lies on a voxel of the moved cloud: within a voxel of a moved point.
      double nearest = 1e9;
      for (const Eigen::Vector3d& p : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.02, 0, 0), Eigen::Vector3d(0, 0.02, 0)}) {
        nearest = std::min(nearest, (x.p_obstacle_W - motion.pose(t) * p).norm());
      }
      EXPECT_LT(nearest, 0.02 * std::sqrt(3.0)) << "t = " << t;
    }
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace irk

namespace irk {
namespace {

// A CSV cell as the CSV wrote it before it held every digit: a number in 9 significant digits.
std::string nineDigits(const std::string& cell) {
  char* end = nullptr;
  const double v = std::strtod(cell.c_str(), &end);
  if (cell.empty() || *end != '\0') return cell;  // text (rung, binding, status, the header)
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", v);
  return buffer;
}

// FNV-1a (64 bits) of a CSV's text without its last column (solve_time_us, the only timing one),
// its numbers in 9 significant digits: the digests span the change to round-trip numbers.
std::uint64_t digestWithoutTiming(const std::filesystem::path& csv) {
  std::ifstream in(csv);
  std::string line;
  std::uint64_t h = 0xcbf29ce484222325ull;
  while (std::getline(in, line)) {
    std::string kept;
    std::stringstream cells(line.substr(0, line.rfind(',')));
    std::string cell;
    for (bool first = true; std::getline(cells, cell, ','); first = false) kept += (first ? "" : ",") + nineDigits(cell);
    kept += "\n";
    for (const unsigned char c : kept) h = (h ^ c) * 0x100000001b3ull;
  }
  return h;
}

// The restructuring into kernels, layers and named formulations changed no number: the digests
// were those of the code before it (commit 67fa319, the same compiler and flags). A change of the
// method's numbers updates them deliberately, saying why in its commit: the smoothing of the
// relaxed rungs and of the hard rung's return (docs/method.md, "Smooth commands") changed the
// method's CSVs (irk, irk_plain); the QP's faster kernels (reflections instead of rotations, rows
// read in place) changed their last digits (≤ 1e-13 rad/s in q̇), and the weighted-sum baseline's
// binding column now comes from the QP's bound multipliers instead of the rounding of its clip;
// the voxel index now orders a cell's voxels by their coordinates (ties between equidistant voxels
// no longer depend on how OctoMap pruned the map), which moves irk7_shelf's irk run from step 1023
// on, where one witness of the shelf is thinned away one step later (same clearance to 1 mm);
// irk7_moving_sphere now starts on its circle (its initial_q put the tip 48 mm off it), which
// changes every method's run of it.
TEST(GoldenRuns, OutputsAreBitForBitThoseOfTheCodeBeforeTheRestructuringApartFromTiming) {
  namespace fs = std::filesystem;
#if defined(__clang__)
  GTEST_SKIP() << "the digests are of the gcc Release build";
#endif
  const fs::path dir = fs::temp_directory_path() / ("irk_golden_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const std::map<std::string, std::map<std::string, std::uint64_t>> expected = {
      {"paper_example1",
       {{"dls", 0x0a0920084f5b1b9cull}, {"irk", 0xc9533cb0e75f112eull}, {"irk_plain", 0x5835b252c117624bull},
        {"weighted_sum", 0x2165ad5b84e2be43ull}}},
      {"irk7_moving_sphere",
       {{"dls", 0xb4d4a7b8879c5b30ull}, {"irk", 0xf2e7e238f752effaull}, {"irk_plain", 0xb9d7a9f9c3bbef8dull}}},
      {"irk7_shelf", {{"irk", 0xa2d000c4cd35d3bbull}, {"irk_plain", 0x55c5584dbafbe979ull}}},
  };
  for (const auto& [name, methods] : expected) {
    const fs::path out = dir / name;
    const auto r = irk({"run", test::projectDir() + "/data/scenarios/" + name + ".yaml", "-o", out.string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    for (const auto& [method, digest] : methods) {
      EXPECT_EQ(digestWithoutTiming(out / (method + ".csv")), digest) << name << " " << method;
    }
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace irk

namespace irk {
namespace {

// The cells of a method's CSV without its timing column (solve_time_us, the last), line by line.
std::string csvWithoutTiming(const fs::path& path) {
  std::ifstream f(path);
  std::string line, out;
  while (std::getline(f, line)) out += line.substr(0, line.rfind(',')) + "\n";
  return out;
}

// summary.json without the solve times (wall-clock figures).
nlohmann::json summaryWithoutTiming(const fs::path& path) {
  nlohmann::json j = nlohmann::json::parse(std::ifstream(path));
  for (auto& [method, metrics] : j["methods"].items()) metrics.erase("solve_time_us");
  return j;
}

TEST(RunJobs, MethodsOnSeveralThreadsGiveTheSameResultsBitForBitAsOneAfterAnother) {
  const fs::path dir = fs::temp_directory_path() / ("irk_jobs_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const std::string file = test::projectDir() + "/data/scenarios/irk7_moving_sphere.yaml";
  std::map<int, test::CommandResult> runs;
  for (int jobs : {1, 3}) {
    const fs::path out = dir / std::to_string(jobs);
    runs[jobs] = irk({"run", file, "-o", out.string(), "--duration", "3", "--jobs", std::to_string(jobs)});
    ASSERT_EQ(runs[jobs].exit_code, 0) << runs[jobs].err;
  }
  EXPECT_THAT(runs[1].out, HasSubstr("running irk ... 3000 steps in"));
  EXPECT_THAT(runs[3].out, HasSubstr("running 3 methods, 3 at a time"));
  EXPECT_THAT(runs[3].out, HasSubstr("ran dls: 3000 steps in"));
  for (const char* method : {"irk", "irk_plain", "dls"}) {
    const std::string one = csvWithoutTiming(dir / "1" / (std::string(method) + ".csv"));
    EXPECT_EQ(std::count(one.begin(), one.end(), '\n'), 3001);
    EXPECT_TRUE(one == csvWithoutTiming(dir / "3" / (std::string(method) + ".csv"))) << method;
  }
  EXPECT_EQ(summaryWithoutTiming(dir / "1" / "summary.json"), summaryWithoutTiming(dir / "3" / "summary.json"));
  std::ifstream a(dir / "1" / "view.html"), b(dir / "3" / "view.html");
  const std::string page_one((std::istreambuf_iterator<char>(a)), {}), page_three((std::istreambuf_iterator<char>(b)), {});
  EXPECT_TRUE(page_one == page_three) << "the viewer pages differ";
  // A bad count is refused by name.
  const auto bad = irk({"run", file, "-o", (dir / "0").string(), "--jobs", "0"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("--jobs"));
  EXPECT_FALSE(fs::exists(dir / "0"));
  fs::remove_all(dir);
}

TEST(TuneJobs, TheFitOnSeveralThreadsIsTheFitOnOneBitForBit) {
  const fs::path dir = fs::temp_directory_path() / ("irk_tune_jobs_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string file = test::projectDir() + "/data/scenarios/irk7_moving_sphere.yaml";
  std::map<int, std::string> fitted;
  for (int jobs : {1, 2}) {
    const fs::path out = dir / ("p" + std::to_string(jobs) + ".yaml");
    const auto r = irk({"tune", file, "-o", out.string(), "--iterations", "2", "--duration", "1", "--params",
                        "position_gain,sigma2", "--jobs", std::to_string(jobs)});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    std::ifstream f(out);
    std::string line, text;
    while (std::getline(f, line)) {
      if (line.find("use with:") == std::string::npos) text += line + "\n";  // that line names the file
    }
    fitted[jobs] = text;
  }
  EXPECT_THAT(fitted[1], HasSubstr("position_gain: "));
  EXPECT_EQ(fitted[1], fitted[2]);
  const auto bad = irk({"tune", file, "-o", (dir / "p0.yaml").string(), "--jobs", "0"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("--jobs '0': expected a whole number from 1 to 256")) << "the same words as irk run's --jobs";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace irk
