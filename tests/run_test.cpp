// End-to-end tests of `irk run` on the shipped scenarios: the paper's example 1 through the files,
// the outputs a user reads, bad scenario files, the shipped scenarios, tune and soak. (Replay:
// replay_command_test; the golden runs and the jobs' bit-for-bit results: run_golden_test.)

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <thread>

#include "irk/scenario/raster.hpp"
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
                          "proximity: 10k voxels, voxel tree", "proximity: 10k voxels, voxel tree (binary walk)",
                          "proximity: 10k voxels, convex, voxel tree",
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
  EXPECT_THAT(r.err, HasSubstr("--cycles '5': expected a whole number from 100"));
  EXPECT_EQ(irk({"soak", "/no/such.yaml"}).exit_code, 2);
}

}  // namespace
}  // namespace irk
