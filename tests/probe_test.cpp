// The probe suite: hostile inputs through the real `irk` binary (the sandbox and the kinds of probe
// are in support/probe_support.hpp; further classes have files probe_<class>_test.cpp). Classes
// here: output paths, run sizes, file kinds and sizes, encodings, YAML features, numbers at and
// beyond every range, obstacles, replay, tune and soak outputs, signals.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <thread>

#include "irk/geometry/occupancy_map.hpp"
#include "support/probe_support.hpp"
#include "support/run_command.hpp"
#include "support/test_support.hpp"

namespace irk {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using namespace irk::probe;

std::vector<Refused> refusedProbes() {
  const std::string cloud_obstacle = "  - name: pts\n    shape: point_cloud\n    file: cloud.xyz\n";
  const auto obstacle = [&](const std::string& text) { return scenario(edited(kDisc, text)); };
  const auto controller = [&](const std::string& from, const std::string& to) { return scenario(edited(from, to)); };
  std::vector<Refused> p;
  // --- Output paths: nothing irk did not write is ever deleted or replaced.
  p.push_back({"output is the current folder", {"run", "@base.yaml", "-o", "."}, {"-o", "current folder"}});
  p.push_back({"output is the current folder, forced", {"run", "@base.yaml", "-o", ".", "--force"}, {"current folder"}});
  p.push_back({"output is the current folder with a slash", {"run", "@base.yaml", "-o", "./", "--force"}, {"current folder"}});
  p.push_back({"output is the parent of the current folder", {"run", "@base.yaml", "-o", "..", "--force"}, {"current folder or one of its ancestors"}});
  p.push_back({"output is an ancestor by ../..", {"run", "@base.yaml", "-o", "../..", "--force"}, {"ancestors"}});
  p.push_back({"output is the root", {"run", "@base.yaml", "-o", "/", "--force"}, {"-o /"}});
  p.push_back({"output is the scenario file", {"run", "@base.yaml", "-o", "@base.yaml", "--force"}, {"is an input", "base.yaml"}});
  p.push_back({"output is the URDF", {"run", "@base.yaml", "-o", "@robot/planar4.urdf", "--force"}, {"is an input", "planar4.urdf"}});
  p.push_back({"output is the joint limits", {"run", "@base.yaml", "-o", "@robot/joint_limits.yaml", "--force"}, {"joint_limits.yaml"}});
  p.push_back({"output holds the URDF", {"run", "@base.yaml", "-o", "@robot", "--force"}, {"holds an input", "planar4.urdf"}});
  p.push_back({"output holds the URDF, by a trailing slash", {"run", "@base.yaml", "-o", "@robot/", "--force"}, {"holds an input"}});
  p.push_back({"output holds the URDF, by ..", {"run", "@base.yaml", "-o", "@work/../robot", "--force"}, {"holds an input"}});
  p.push_back({"output holds the URDF, by a link", {"run", "@base.yaml", "-o", "@linked", "--force"}, {"holds an input"},
               [](Sandbox& b) { fs::create_directory_symlink(b.path("robot"), b.path("linked")); }});
  p.push_back({"output inside a file", {"run", "@base.yaml", "-o", "@base.yaml/x"}, {"lies inside an input"}});
  p.push_back({"output holds the mesh obstacle", {"run", "@s.yaml", "-o", "@meshes", "--force"}, {"holds an input", "prism.obj"},
               both(obstacle("  - name: m\n    shape: mesh\n    file: meshes/prism.obj\n"), [](Sandbox& b) {
                 fs::create_directories(b.path("meshes"));
                 fs::copy_file(b.path("mesh.obj"), b.path("meshes/prism.obj"));
               })});
  p.push_back({"output is the point-cloud file", {"run", "@s.yaml", "-o", "@cloud.xyz", "--force"}, {"is an input", "cloud.xyz"},
               obstacle(cloud_obstacle)});
  p.push_back({"output is the parameter file", {"run", "@base.yaml", "--params", "@p.yaml", "-o", "@p.yaml", "--force"},
               {"is an input", "p.yaml"}, scenario("controller:\n  sigma1: 0.1\n", "p.yaml")});
  p.push_back({"output is a user's folder", {"run", "@base.yaml", "-o", "@mine", "--force"}, {"not written by irk"},
               [](Sandbox& b) { fs::create_directories(b.path("mine")), b.write("mine/thesis.tex", "\\section{}\n"); }});
  p.push_back({"output is a user's empty folder", {"run", "@base.yaml", "-o", "@empty", "--force"}, {"not written by irk"},
               [](Sandbox& b) { fs::create_directories(b.path("empty")); }});
  p.push_back({"output is a user's file", {"run", "@base.yaml", "-o", "@work/mine.txt", "--force"}, {"not written by irk"}});
  p.push_back({"output is a link to a user's file", {"run", "@base.yaml", "-o", "@l", "--force"}, {"not written by irk"},
               [](Sandbox& b) { fs::create_symlink(b.path("work/mine.txt"), b.path("l")); }});
  p.push_back({"output is a dangling link", {"run", "@base.yaml", "-o", "@dangling", "--force"}, {"dangling", "link to nothing"},
               [](Sandbox& b) { fs::create_symlink(b.path("nowhere/x"), b.path("dangling")); }});
  p.push_back({"output below a user's file", {"run", "@base.yaml", "-o", "@work/mine.txt/out"}, {"is a file, not a folder"}});
  p.push_back({"output of a forged marker file name in a user's folder",
               {"run", "@base.yaml", "-o", "@forged", "--force"}, {"not written by irk"},
               [](Sandbox& b) { fs::create_directories(b.path("forged/.irk-output")); }});
  p.push_back({"a result of irk without --force", {"run", "@base.yaml", "-o", "@res"}, {"exists already", "--force"}, result("res")});
  p.push_back({"a user's folder at NAME.partial", {"run", "@base.yaml", "-o", "@res", "--force"}, {"res.partial", "not written by irk"},
               [](Sandbox& b) { fs::create_directories(b.path("res.partial")), b.write("res.partial/data.csv", "1,2\n"); }});
  p.push_back({"an incomplete result of irk without --force", {"run", "@base.yaml", "-o", "@res"}, {"incomplete result", "--force"},
               [](Sandbox& b) {
                 result("res")(b);
                 fs::rename(b.path("res"), b.path("res.partial"));
                 b.write("res.partial/INCOMPLETE", "interrupted\n");
               }});
  p.push_back({"a name over 255 bytes", {"run", "@base.yaml", "-o", "@" + std::string(256, 'n')}, {"256 bytes long"}});
  p.push_back({"an empty output name", {"run", "@base.yaml", "-o", ""}, {"-o"}});
  p.push_back({"an output in /proc", {"run", "@base.yaml", "-o", "/proc/irk_probe_out"}, {"/proc"}});
  p.push_back({"an output larger than the free space",
               {"run", "@s.yaml", "-o", "@big", "--max-steps", "1000000000000", "--methods",
                "irk,irk_plain,pinv,dls,adaptive_dls,weighted_sum"},
               {"free"},
               controller("  dt: 0.001\n  duration: 0.05", "  dt: 0.00001\n  duration: 3600")});
  // --- Run sizes and options.
  p.push_back({"3.6e8 steps", {"run", "@s.yaml", "-o", "@out"}, {"dt 1e-05", "duration 3600", "3.6e+08", "--max-steps"},
               controller("  dt: 0.001\n  duration: 0.05", "  dt: 0.00001\n  duration: 3600")});
  p.push_back({"more steps than --max-steps says", {"run", "@base.yaml", "-o", "@out", "--max-steps", "10"}, {"over the limit of 10"}});
  p.push_back({"--max-steps 0", {"run", "@base.yaml", "-o", "@out", "--max-steps", "0"}, {"--max-steps"}});
  p.push_back({"--max-steps a word", {"run", "@base.yaml", "-o", "@out", "--max-steps", "many"}, {"--max-steps"}});
  p.push_back({"zero steps", {"run", "@s.yaml", "-o", "@out"}, {"no control step"},
               controller("  dt: 0.001\n  duration: 0.05", "  dt: 0.1\n  duration: 0.001")});
  for (const char* d : {"nan", "-5", "0", "inf", "-inf", "1e400", "4294968", "3600.5", "0.0005"}) {
    p.push_back({std::string("--duration ") + d, {"run", "@base.yaml", "-o", "@out", "--duration", d}, {"--duration"}});
  }
  for (const char* d : {"abc", "", "1s", "0x"}) {
    p.push_back({std::string("--duration '") + d + "'", {"run", "@base.yaml", "-o", "@out", "--duration", d}, {"--duration"}});
  }
  p.push_back({"methods: []", {"run", "@s.yaml", "-o", "@out"}, {"methods", "at least one"}, controller("methods: [irk]", "methods: []")});
  p.push_back({"a method twice", {"run", "@s.yaml", "-o", "@out"}, {"methods", "'irk' is listed twice"},
               controller("methods: [irk]", "methods: [irk, dls, irk]")});
  p.push_back({"--methods with a method twice", {"run", "@base.yaml", "-o", "@out", "--methods", "dls,dls"}, {"--methods", "twice"}});
  p.push_back({"--methods with an empty name", {"run", "@base.yaml", "-o", "@out", "--methods", ",irk"}, {"--methods", "empty"}});
  // A list is read one way everywhere (splitNames): a ',' at either end is an empty name, not
  // nothing; and a text option given "" is an error, not the option left out (it was ignored).
  p.push_back({"--methods with a trailing comma", {"run", "@base.yaml", "-o", "@out", "--methods", "irk,"}, {"--methods 'irk,'", "name 2 is empty"}});
  p.push_back({"--methods ''", {"run", "@base.yaml", "-o", "@out", "--methods", ""}, {"--methods", "empty"}});
  p.push_back({"--params ''", {"run", "@base.yaml", "-o", "@out", "--params", ""}, {"--params", "empty"}});
  p.push_back({"replay --pose ''", {"replay", "@base.yaml", "--clouds", "@clouds", "-o", "@out", "--pose", ""}, {"--pose", "empty"}});
  p.push_back({"inspect --html ''", {"inspect", "@robot/planar4.urdf", "--html", ""}, {"--html", "empty"}});
  p.push_back({"tune --params with a trailing comma", {"tune", "@base.yaml", "-o", "@p.yaml", "--params", "sigma1,"}, {"--params 'sigma1,'", "empty"}});
  p.push_back({"tune --jobs 0", {"tune", "@base.yaml", "-o", "@p.yaml", "--jobs", "0"}, {"--jobs", "0", "1 to 256"}});
  p.push_back({"--methods unknown", {"run", "@base.yaml", "-o", "@out", "--methods", "irk,magic"}, {"magic"}});
  p.push_back({"an unknown option", {"run", "@base.yaml", "-o", "@out", "--colour"}, {"--colour"}});
  // --- File kinds and sizes: only regular files, of a bounded size.
  p.push_back({"a FIFO as the scenario", {"run", "@f.yaml", "-o", "@out"}, {"f.yaml", "FIFO"}, fifo("f.yaml")});
  p.push_back({"a folder as the scenario", {"run", "@robot", "-o", "@out"}, {"robot", "folder"}});
  p.push_back({"/dev/zero as the scenario", {"run", "/dev/zero", "-o", "@out"}, {"/dev/zero", "device"}});
  p.push_back({"/dev/null as the scenario", {"run", "/dev/null", "-o", "@out"}, {"/dev/null", "device"}});
  p.push_back({"a dangling link as the scenario", {"run", "@d.yaml", "-o", "@out"}, {"d.yaml", "no such file"},
               [](Sandbox& b) { fs::create_symlink(b.path("gone.yaml"), b.path("d.yaml")); }});
  p.push_back({"a missing scenario", {"run", "@none.yaml", "-o", "@out"}, {"none.yaml", "no such file"}});
  p.push_back({"a scenario over 1 MiB", {"run", "@big.yaml", "-o", "@out"}, {"big.yaml", "over the limit"}, sized("big.yaml", 42u << 20)});
  p.push_back({"a FIFO as the URDF", {"run", "@s.yaml", "-o", "@out"}, {"fifo.urdf", "FIFO"},
               both(controller("robot/planar4.urdf", "robot/fifo.urdf"), fifo("robot/fifo.urdf"))});
  p.push_back({"/dev/zero as the URDF", {"run", "@s.yaml", "-o", "@out"}, {"/dev/zero", "device"},
               controller("robot/planar4.urdf", "/dev/zero")});
  p.push_back({"a URDF over 32 MiB", {"run", "@s.yaml", "-o", "@out"}, {"huge.urdf", "over the limit"},
               both(controller("robot/planar4.urdf", "huge.urdf"), sized("huge.urdf", 33u << 20))});
  p.push_back({"inspect a FIFO", {"inspect", "@f.urdf"}, {"f.urdf", "FIFO"}, fifo("f.urdf")});
  p.push_back({"a FIFO as the joint limits", {"run", "@s.yaml", "-o", "@out"}, {"limits.yaml", "FIFO"},
               both(controller("robot/joint_limits.yaml", "limits.yaml"), fifo("limits.yaml"))});
  p.push_back({"a FIFO as a mesh obstacle", {"run", "@s.yaml", "-o", "@out"}, {"obstacles[0].file", "FIFO"},
               both(obstacle("  - name: m\n    shape: mesh\n    file: m.obj\n"), fifo("m.obj"))});
  p.push_back({"a FIFO as a point cloud", {"run", "@s.yaml", "-o", "@out"}, {"obstacles[0].file", "FIFO"},
               both(obstacle("  - name: c\n    shape: point_cloud\n    file: c.xyz\n"), fifo("c.xyz"))});
  p.push_back({"a folder as the parameter file", {"run", "@base.yaml", "-o", "@out", "--params", "@robot"}, {"robot", "folder"}});
  p.push_back({"an empty URDF", {"run", "@s.yaml", "-o", "@out"}, {"e.urdf", "malformed URDF"},
               both(controller("robot/planar4.urdf", "e.urdf"), scenario("", "e.urdf"))});
  p.push_back({"a URDF of binary bytes", {"run", "@s.yaml", "-o", "@out"}, {"b.urdf"},
               both(controller("robot/planar4.urdf", "b.urdf"), scenario(bytes("\x89PNG\r\n\x1a\n\0\0\xff"), "b.urdf"))});
  p.push_back({"a URDF of 20000 joints in one chain", {"run", "@s.yaml", "-o", "@out"}, {"20000 actuated joints", "256"},
               both(controller("robot/planar4.urdf\n  tip: tip\n  joint_limits: robot/joint_limits.yaml\n  initial_q: [-1.2763, 1.1927, 0.7517, 0.4086]",
                               "long.urdf"),
                    [](Sandbox& b) {
                      std::string text = "<robot name='long'>";
                      for (int i = 0; i <= 20000; ++i) text += "<link name='l" + std::to_string(i) + "'/>";
                      for (int i = 0; i < 20000; ++i) {
                        text += "<joint name='j" + std::to_string(i) + "' type='revolute'><parent link='l" + std::to_string(i) +
                                "'/><child link='l" + std::to_string(i + 1) +
                                "'/><axis xyz='0 0 1'/><limit lower='-1' upper='1' velocity='1' effort='1'/></joint>";
                      }
                      b.write("long.urdf", text + "</robot>");
                    })});
  p.push_back({"a URDF nested 100000 deep", {"inspect", "@n.urdf"}, {"n.urdf", "nested deeper"},
               scenario("<robot name='n'>" + [] {
                 std::string s;
                 for (int i = 0; i < 100000; ++i) s += "<a>";
                 for (int i = 0; i < 100000; ++i) s += "</a>";
                 return s;
               }() + "</robot>", "n.urdf")});
  p.push_back({"a URDF link name that is not UTF-8", {"inspect", "@u.urdf"}, {"u.urdf", "not valid UTF-8"},
               scenario("<robot name='r'><link name='b\xff'/><link name='c'/><joint name='j' type='revolute'><parent link='b\xff'/>"
                        "<child link='c'/><axis xyz='0 0 1'/><limit lower='-1' upper='1' velocity='1' effort='1'/></joint></robot>",
                        "u.urdf")});
  // --- Encodings and YAML features.
  p.push_back({"a scenario that is not UTF-8", {"run", "@s.yaml", "-o", "@out"}, {"s.yaml", "line 1", "not valid UTF-8"},
               scenario(edited("name: probe", "name: \"caf\xe9\""))});
  p.push_back({"a scenario in UTF-16", {"run", "@s.yaml", "-o", "@out"}, {"s.yaml", "UTF-8"},
               scenario(bytes("\xff\xfen\0a\0m\0e\0:\0 \0x\0\n\0"))});
  p.push_back({"an overlong UTF-8 form", {"run", "@s.yaml", "-o", "@out"}, {"not valid UTF-8"},
               scenario(edited("name: probe", "name: \"\xc0\xaf\""))});
  p.push_back({"an empty scenario", {"run", "@s.yaml", "-o", "@out"}, {"s.yaml"}, scenario("")});
  p.push_back({"a scenario that is a list", {"run", "@s.yaml", "-o", "@out"}, {"s.yaml", "expected a map"}, scenario("- 1\n- 2\n")});
  p.push_back({"a duplicate duration", {"run", "@s.yaml", "-o", "@out"}, {"controller.duration", "line 19", "duplicate key"},
               controller("  duration: 0.05\n", "  duration: 0.05\n  duration: 5\n")});
  p.push_back({"a duplicate controller section", {"run", "@s.yaml", "-o", "@out"}, {"controller", "duplicate key"},
               scenario(kBase + "controller:\n  dt: 0.002\n")});
  p.push_back({"a duplicate key in an obstacle", {"run", "@s.yaml", "-o", "@out"}, {"obstacles[0].radius", "duplicate key"},
               obstacle(kDisc + "    radius: 0.5\n")});
  p.push_back({"a duplicate key in a flow map", {"run", "@s.yaml", "-o", "@out"}, {"pose.position", "duplicate key"},
               controller("pose: {position: [3.1, -0.65, 0]}", "pose: {position: [3.1, -0.65, 0], position: [9, 9, 9]}")});
  p.push_back({"a joint twice in joint_limits.yaml", {"run", "@s.yaml", "-o", "@out"}, {"jl.yaml", "joint_limits.joint1", "duplicate key"},
               both(controller("robot/joint_limits.yaml", "jl.yaml"),
                    scenario("joint_limits:\n  joint1: {has_acceleration_limits: true, max_acceleration: 5}\n"
                             "  joint1: {has_acceleration_limits: true, max_acceleration: 50}\n",
                             "jl.yaml"))});
  p.push_back({"a merge key", {"run", "@s.yaml", "-o", "@out"}, {"controller.<<", "merge keys"},
               scenario(edited("controller:\n", "defaults: &d {dt: 0.002}\ncontroller:\n  <<: *d\n"))});
  p.push_back({"a second document", {"run", "@s.yaml", "-o", "@out"}, {"s.yaml", "second YAML document"},
               scenario(kBase + "---\nname: other\n")});
  p.push_back({"a key with no value", {"run", "@s.yaml", "-o", "@out"}, {"controller.sigma1", "no value"},
               controller("  sigma1: 0.2", "  sigma1:")});
  p.push_back({"a null value", {"run", "@s.yaml", "-o", "@out"}, {"controller.dt", "no value"}, controller("  dt: 0.001", "  dt: ~")});
  p.push_back({"obstacles: with nothing", {"run", "@s.yaml", "-o", "@out"}, {"obstacles", "no value"},
               scenario(edited("obstacles:\n" + kDisc, "obstacles:\n"))});
  p.push_back({"an unknown key", {"run", "@s.yaml", "-o", "@out"}, {"controller.Duration", "unknown key"},
               controller("  duration: 0.05", "  Duration: 0.05")});
  p.push_back({"a key that is a list", {"run", "@s.yaml", "-o", "@out"}, {"a key must be a name"}, scenario(kBase + "[1, 2]: 3\n")});
  p.push_back({"YAML nested 100000 deep", {"run", "@s.yaml", "-o", "@out"}, {"s.yaml", "malformed YAML"},
               scenario("name: " + std::string(100000, '[') + std::string(100000, ']') + "\n")});
  p.push_back({"an alias that repeats an obstacle", {"run", "@s.yaml", "-o", "@out"}, {"obstacles[1].name", "'disc'"},
               scenario(edited("obstacles:\n" + kDisc, "obstacles:\n  - &o {name: disc, shape: sphere, radius: 0.1, pose: {position: [3.1, -0.65, 0]}}\n  - *o\n"))});
  // yaml-cpp 0.7's LoadAll never ends on a stray ',' in block context, filling memory (found by
  // fuzzing): the reader counts documents itself.
  p.push_back({"a stray comma", {"run", "@s.yaml", "-o", "@out"}, {"s.yaml", "malformed YAML", "line 1", "unexpected ','"},
               scenario(",\n")});
  p.push_back({"a stray comma before the keys", {"run", "@s.yaml", "-o", "@out"}, {"s.yaml", "malformed YAML", "line 2", "','"},
               scenario("# a comment\n ,\n" + kBase)});
  p.push_back({"a stray comma in a second document", {"run", "@s.yaml", "-o", "@out"}, {"s.yaml", "line 4", "second YAML document"},
               scenario("name: a\nrobot: b\ncontroller: {}\n---\n,\n")});
  p.push_back({"malformed YAML", {"run", "@s.yaml", "-o", "@out"}, {"s.yaml", "malformed YAML"}, scenario("name: [unclosed\n")});
  p.push_back({"1001 obstacles", {"run", "@s.yaml", "-o", "@out"}, {"obstacles", "1001", "1000"},
               scenario(edited("obstacles:\n" + kDisc, "obstacles:\n" + [] {
                 std::string s;
                 for (int i = 0; i < 1001; ++i) {
                   s += "  - {name: s" + std::to_string(i) + ", shape: sphere, radius: 0.01, pose: {position: [5, " +
                        std::to_string(i) + ", 0]}}\n";
                 }
                 return s;
               }()))});
  // --- Numbers at and beyond every range.
  for (const auto& [from, to, key] : std::vector<std::tuple<std::string, std::string, std::string>>{
           {"  dt: 0.001", "  dt: .nan", "controller.dt"},
           {"  dt: 0.001", "  dt: .inf", "controller.dt"},
           {"  dt: 0.001", "  dt: 0", "controller.dt"},
           {"  dt: 0.001", "  dt: -0.001", "controller.dt"},
           {"  dt: 0.001", "  dt: 0.000001", "controller.dt"},
           {"  dt: 0.001", "  dt: 0.2", "controller.dt"},
           {"  dt: 0.001", "  dt: 1e-400", "controller.dt"},
           {"  dt: 0.001", "  dt: fast", "controller.dt"},
           {"  dt: 0.001", "  dt: [0.001]", "controller.dt"},
           {"  duration: 0.05", "  duration: 3600.001", "controller.duration"},
           {"  duration: 0.05", "  duration: 1e308", "controller.duration"},
           {"  duration: 0.05", "  duration: -1", "controller.duration"},
           {"  duration: 0.05", "  duration: 0.05\n  settle_time: 1", "controller.settle_time"},
           {"  duration: 0.05", "  duration: 0.05\n  settle_time: -1", "controller.settle_time"},
           {"  sigma2: 0.4", "  sigma2: 0.1", "sigma"},
           {"  safety_distance: 0.2", "  safety_distance: -0.2", "controller.safety_distance"},
           {"  safety_distance: 0.2", "  safety_distance: 11", "controller.safety_distance"},
           {"    radius: 0.1", "    radius: 0", "obstacles[0].radius"},
           {"    radius: 0.1", "    radius: 1e-7", "obstacles[0].radius"},
           {"    radius: 0.1", "    radius: 1001", "obstacles[0].radius"},
           {"  initial_q: [-1.2763, 1.1927, 0.7517, 0.4086]", "  initial_q: [1, 2]", "robot.initial_q"},
           {"  initial_q: [-1.2763, 1.1927, 0.7517, 0.4086]", "  initial_q: [1, .nan, 0, 0]", "robot.initial_q"},
           {"  initial_q: [-1.2763, 1.1927, 0.7517, 0.4086]", "  initial_q: [1, x, 0, 0]", "robot.initial_q"},
           {"  position_gain: 5", "  position_gain: -5", "task.position_gain"},
           {"radius: 0.6, period: 12}", "radius: 0.6, period: 0}", "task.trajectory.period"},
           {"radius: 0.6, period: 12}", "radius: 0.6, period: 12, normal: [0, 0, 0]}", "task.trajectory.normal"},
           {"radius: 0.6, period: 12}", "radius: 0.6, period: 12, x_axis: [0, 0, 2]}", "task.trajectory.x_axis"},
           {"radius: 0.6, period: 12}", "radius: 0.6, period: 12, normal: [0, 0, 1, 0]}", "task.trajectory.normal"},
           {"  axes: [x, y]", "  axes: [\"x,y\"]", "task.axes"},
           {"  axes: [x, y]", "  axes: [x, x]", "task.axes"},
           {"  axes: [x, y]", "  axes: []", "task.axes"},
           {"  axes: [x, y]", "  axes: [\"\"]", "task.axes"},
       }) {
    p.push_back({"'" + to + "'", {"run", "@s.yaml", "-o", "@out"}, {key}, controller(from, to)});
  }
  p.push_back({"waypoints out of order", {"run", "@s.yaml", "-o", "@out"}, {"task.trajectory.points"},
               controller("trajectory: {type: circle, center: [1.8, 0, 0], radius: 0.6, period: 12}",
                          "trajectory: {type: waypoints, points: [{time: 1, position: [2, 0, 0]}, {time: 0.5, position: [2, 0.1, 0]}]}")});
  // --- Obstacles: every key changes the run or is an error.
  p.push_back({"a capsule with size", {"run", "@s.yaml", "-o", "@out"}, {"obstacles[0].size", "a capsule takes radius and length"},
               obstacle("  - {name: c, shape: capsule, size: [1, 1, 1], pose: {position: [3, 0, 0]}}\n")});
  p.push_back({"a sphere with a length", {"run", "@s.yaml", "-o", "@out"}, {"obstacles[0].length", "a sphere takes radius"},
               obstacle(kDisc + "    length: 2\n")});
  p.push_back({"a box with a radius", {"run", "@s.yaml", "-o", "@out"}, {"obstacles[0].radius", "a box takes size"},
               obstacle("  - {name: b, shape: box, size: [1, 1, 1], radius: 1, pose: {position: [5, 0, 0]}}\n")});
  p.push_back({"a box with a zero size", {"run", "@s.yaml", "-o", "@out"}, {"obstacles[0].size"},
               obstacle("  - {name: b, shape: box, size: [1, 0, 1], pose: {position: [5, 0, 0]}}\n")});
  p.push_back({"a mesh that is missing", {"run", "@s.yaml", "-o", "@out"}, {"obstacles[0].file", "line 12", "no such file"},
               obstacle("  - {name: m, shape: mesh, file: gone.obj}\n")});
  p.push_back({"a mesh that is not a mesh", {"run", "@s.yaml", "-o", "@out"}, {"obstacles[0].file", "line 12", "notes.obj"},
               both(obstacle("  - {name: m, shape: mesh, file: notes.obj}\n"), scenario("just some text\n", "notes.obj"))});
  p.push_back({"a mesh scaled by zero", {"run", "@s.yaml", "-o", "@out"}, {"obstacles[0].scale"},
               obstacle("  - {name: m, shape: mesh, file: mesh.obj, scale: [1, 0, 1]}\n")});
  p.push_back({"an empty point cloud", {"run", "@s.yaml", "-o", "@out"}, {"obstacles[0].file", "no valid point"},
               both(obstacle("  - {name: c, shape: point_cloud, file: e.xyz}\n"), scenario("", "e.xyz"))});
  p.push_back({"an all-NaN point cloud", {"run", "@s.yaml", "-o", "@out"}, {"obstacles[0].file", "no valid point"},
               both(obstacle("  - {name: c, shape: point_cloud, file: n.xyz}\n"), scenario("nan nan nan\nnan 1 2\n", "n.xyz"))});
  p.push_back({"a point cloud that is garbage", {"run", "@s.yaml", "-o", "@out"}, {"obstacles[0].file", "g.pcd"},
               both(obstacle("  - {name: c, shape: point_cloud, file: g.pcd}\n"), scenario("VERSION x\n", "g.pcd"))});
  p.push_back({"a point cloud in millimetres", {"run", "@s.yaml", "-o", "@out"},
               {"obstacles[0].file", "mm.xyz", "obstacle 'c': 2 of 3 points lie beyond the map's reach", "point 2"},
               both(obstacle("  - {name: c, shape: point_cloud, file: mm.xyz}\n"),
                    scenario("3.0 -1.0 0.0\n3000 -1000 0\n3020 -1000 0\n", "mm.xyz"))});
  p.push_back({"a point cloud placed 1000 km away", {"run", "@s.yaml", "-o", "@out"}, {"obstacles[0].file", "3 of 3 points"},
               obstacle("  - {name: c, shape: point_cloud, file: cloud.xyz, pose: {position: [1e6, 0, 0]}}\n")});
  p.push_back({"a cloud's rays cast from beyond the reach", {"run", "@s.yaml", "-o", "@out"},
               {"obstacles[0].file", "v.pcd", "sensor origin (0, 0, 9000) m"},
               both(obstacle("  - {name: c, shape: point_cloud, file: v.pcd, insert: ray_casting}\n"),
                    scenario("VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\n"
                             "VIEWPOINT 0 0 9000 1 0 0 0\nPOINTS 1\nDATA ascii\n3.0 -1.0 0.0\n",
                             "v.pcd"))});
  p.push_back({"a cloud resolution of 1e-300", {"run", "@s.yaml", "-o", "@out"}, {"obstacles[0].resolution"},
               obstacle("  - {name: c, shape: point_cloud, file: cloud.xyz, resolution: 1e-300}\n")});
  p.push_back({"an OctoMap with a resolution", {"run", "@s.yaml", "-o", "@out"}, {"obstacles[0].resolution", "fixes its own resolution"},
               both(obstacle("  - {name: c, shape: point_cloud, file: map.bt, resolution: 0.02, pose: {position: [3, -1, 0]}}\n"),
                    octomapFile("map.bt"))});
  p.push_back({"an OctoMap with insert", {"run", "@s.yaml", "-o", "@out"}, {"obstacles[0].insert"},
               both(obstacle("  - {name: c, shape: point_cloud, file: map.bt, insert: ray_casting, pose: {position: [3, -1, 0]}}\n"),
                    octomapFile("map.bt"))});
  p.push_back({"an OctoMap placed inside a link", {"run", "@s.yaml", "-o", "@out"}, {"obstacles[0] 'c'", "inside link"},
               both(obstacle("  - {name: c, shape: point_cloud, file: map.bt}\n"), octomapFile("map.bt"))});
  p.push_back({"two obstacles of one name", {"run", "@s.yaml", "-o", "@out"}, {"obstacles[1].name", "'disc'"},
               obstacle(kDisc + kDisc)});
  p.push_back({"an unknown shape", {"run", "@s.yaml", "-o", "@out"}, {"obstacles[0].shape", "'cone'"},
               obstacle("  - {name: c, shape: cone}\n")});
  p.push_back({"a motion of an unknown type", {"run", "@s.yaml", "-o", "@out"}, {"obstacles[0].motion.type"},
               obstacle(kDisc + "    motion: {type: teleport}\n")});
  // --- Replay.
  p.push_back({"replay --resolution 1e-300", {"replay", "@base.yaml", "--clouds", "@clouds", "-o", "@out", "--resolution", "1e-300"},
               {"--resolution"}});
  p.push_back({"replay --resolution 2", {"replay", "@base.yaml", "--clouds", "@clouds", "-o", "@out", "--resolution", "2"}, {"--resolution"}});
  p.push_back({"replay --rate 0", {"replay", "@base.yaml", "--clouds", "@clouds", "-o", "@out", "--rate", "0"}, {"--rate"}});
  p.push_back({"replay --rate nan", {"replay", "@base.yaml", "--clouds", "@clouds", "-o", "@out", "--rate", "nan"}, {"--rate"}});
  p.push_back({"replay --stale-after -1", {"replay", "@base.yaml", "--clouds", "@clouds", "-o", "@out", "--stale-after", "-1"},
               {"--stale-after"}});
  p.push_back({"replay --pose of 5 values", {"replay", "@base.yaml", "--clouds", "@clouds", "-o", "@out", "--pose", "1,2,3,4,5"}, {"--pose"}});
  p.push_back({"replay --clouds a file", {"replay", "@base.yaml", "--clouds", "@cloud.xyz", "-o", "@out"}, {"cloud.xyz"}});
  p.push_back({"replay --clouds an empty folder", {"replay", "@base.yaml", "--clouds", "@work", "-o", "@out"}, {"no point-cloud frames"},
               [](Sandbox& b) { fs::remove(b.path("work/mine.txt")); }});
  p.push_back({"replay -o inside the clouds", {"replay", "@base.yaml", "--clouds", "@clouds", "-o", "@clouds/out"}, {"lies inside an input"}});
  p.push_back({"replay -o the clouds", {"replay", "@base.yaml", "--clouds", "@clouds", "-o", "@clouds", "--force"}, {"is an input"}});
  // --- tune and soak outputs.
  p.push_back({"tune -o the scenario", {"tune", "@base.yaml", "-o", "@base.yaml", "--force"}, {"is an input"}});
  p.push_back({"tune -o a user's file", {"tune", "@base.yaml", "-o", "@work/mine.txt", "--force"}, {"not written by irk"}});
  p.push_back({"tune -o a folder", {"tune", "@base.yaml", "-o", "@robot/", "--force"}, {"-o"}});
  p.push_back({"tune -o into a missing folder", {"tune", "@base.yaml", "-o", "@no/such/p.yaml"}, {"does not exist"}});
  p.push_back({"tune --duration nan", {"tune", "@base.yaml", "-o", "@p.yaml", "--duration", "nan"}, {"--duration"}});
  p.push_back({"tune --iterations 0", {"tune", "@base.yaml", "-o", "@p.yaml", "--iterations", "0"}, {"--iterations"}});
  p.push_back({"soak --json the scenario", {"soak", "@base.yaml", "--cycles", "100", "--json", "@base.yaml", "--force"}, {"is an input"}});
  p.push_back({"soak --json a user's file", {"soak", "@base.yaml", "--cycles", "100", "--json", "@work/mine.txt", "--force"},
               {"not written by irk"}});
  p.push_back({"soak --json a folder", {"soak", "@base.yaml", "--cycles", "100", "--json", "@robot"}, {"--json"}});
  p.push_back({"soak --cycles 5", {"soak", "@base.yaml", "--cycles", "5"}, {"--cycles"}});
  return p;
}

class Probe : public ::testing::TestWithParam<Refused> {};

TEST_P(Probe, IsRefusedWithOneLineNamingTheCulpritAndNothingChanges) { expectRefused(GetParam()); }

INSTANTIATE_TEST_SUITE_P(Hostile, Probe, ::testing::ValuesIn(refusedProbes()), probeTestName);

TEST(ProbeSuite, HasAtLeastAHundredHostileInputs) { EXPECT_GE(refusedProbes().size(), 100u); }

// --- Probes whose answer is a complete, correct output.

// A finished result: marker, no INCOMPLETE, a summary that parses, a CSV row per step.
void expectCompleteResult(const fs::path& out, const std::string& method = "irk") {
  ASSERT_TRUE(fs::is_directory(out)) << out;
  EXPECT_TRUE(fs::exists(out / ".irk-output"));
  EXPECT_FALSE(fs::exists(out / "INCOMPLETE"));
  const nlohmann::json summary = nlohmann::json::parse(readFile(out / "summary.json"));
  std::ifstream csv(out / (method + ".csv"));
  std::string line;
  long rows = -1;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, summary["methods"][method]["steps"].get<long>());
  EXPECT_GT(rows, 0);
}

TEST(ProbeOutput, ATrailingSlashWritesTheFolderItselfAndForceReplacesOnlyThat) {
  Sandbox box;
  auto r = irkIn(box, {"run", "@base.yaml", "-o", "@out/x/"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expectCompleteResult(box.root / "out/x");
  EXPECT_EQ(fs::directory_iterator(box.root / "out/x") != fs::directory_iterator(), true);
  EXPECT_FALSE(fs::exists(box.root / "out/x/.partial"));
  EXPECT_FALSE(fs::exists(box.root / "out/x.partial"));
  // Again with --force over the good result: replaced, nothing else left.
  r = irkIn(box, {"run", "@base.yaml", "-o", "@out/x/", "--force", "--duration", "0.02"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expectCompleteResult(box.root / "out/x");
  EXPECT_EQ(nlohmann::json::parse(readFile(box.root / "out/x/summary.json"))["methods"]["irk"]["steps"].get<int>(), 20);
  std::vector<std::string> entries;
  for (const auto& e : fs::directory_iterator(box.root / "out")) entries.push_back(e.path().filename().string());
  EXPECT_EQ(entries, std::vector<std::string>{"x"});
}

TEST(ProbeOutput, ALegal250ByteNameIsWritten) {
  Sandbox box;
  const std::string name(250, 'a');
  const auto r = irkIn(box, {"run", "@base.yaml", "-o", "@" + name});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expectCompleteResult(box.root / name);
  EXPECT_EQ(std::distance(fs::directory_iterator(box.root), fs::directory_iterator()), 7);  // nothing else left
}

TEST(ProbeOutput, AnIncompleteFolderOfIrkIsReusedWithForce) {
  Sandbox box;
  result("res")(box);
  fs::rename(box.root / "res", box.root / "res.partial");
  box.write("res.partial/INCOMPLETE", "interrupted\n");
  const auto r = irkIn(box, {"run", "@base.yaml", "-o", "@res", "--force"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expectCompleteResult(box.root / "res");
  EXPECT_FALSE(fs::exists(box.root / "res.partial"));
}

TEST(ProbeOutput, RelativeDotDotAndLinkedParentsAreNormalised) {
  Sandbox box;
  fs::create_directory_symlink(box.root / "work", box.root / "here");
  const auto r = irkIn(box, {"run", "../base.yaml", "-o", "../here/../work/./sub/run1/"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expectCompleteResult(box.root / "work/sub/run1");
}

TEST(ProbeOutput, AScenarioWhoseNameIsNotUtf8WritesAValidSummary) {
  Sandbox box;
  const std::string name = "sc\xff\xfe.yaml";
  box.write(name, kBase);
  const auto r = irkIn(box, {"run", "@" + name, "-o", "@out"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expectCompleteResult(box.root / "out");  // summary.json parses: the bad bytes became U+FFFD
  const nlohmann::json summary = nlohmann::json::parse(readFile(box.root / "out/summary.json"));
  EXPECT_THAT(summary["file"].get<std::string>(), HasSubstr("sc\xef\xbf\xbd"));
}

TEST(ProbeOutput, Utf8NamesCrlfLineEndsAndAByteOrderMarkAreRead) {
  Sandbox box;
  std::string text = "\xef\xbb\xbf" + edited("name: disc", "name: \"Kugel \xc3\xb6 \xe7\x90\x83\"");
  std::string crlf;
  for (char c : text) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  box.write("s.yaml", crlf);
  const auto r = irkIn(box, {"run", "@s.yaml", "-o", "@out"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expectCompleteResult(box.root / "out");
}

TEST(ProbeOutput, AnOctoMapObstacleIsPlacedByItsPose) {
  Sandbox box;
  octomapFile("map.bt")(box);
  // Unplaced, the map's voxels at the origin are inside the first link (a probe above); placed
  // 3 m away, the run is clean and its nearest clearance is that of the posed voxels.
  box.write("s.yaml", edited(kDisc, "  - {name: c, shape: point_cloud, file: map.bt, pose: {position: [0, -0.9, 0]}}\n"));
  const auto r = irkIn(box, {"run", "@s.yaml", "-o", "@out"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json summary = nlohmann::json::parse(readFile(box.root / "out/summary.json"));
  EXPECT_TRUE(summary["methods"]["irk"]["min_clearance"].is_number());  // within reach: the pose applied
  EXPECT_GT(summary["methods"]["irk"]["min_clearance"].get<double>(), 0.0);
}

// Ctrl-C, SIGTERM and SIGKILL during a run that replaces an older result: the old result stays
// whole, and at most a clearly named incomplete folder is left (never neither).
class ProbeSignal : public ::testing::TestWithParam<int> {};

TEST_P(ProbeSignal, MidRunLeavesTheOldResultWholeAndAClearlyNamedIncompleteFolder) {
  const int signal_number = GetParam();
  Sandbox box;
  result("res")(box);
  const std::string old_csv = readFile(box.root / "res/irk.csv");
  const pid_t pid = fork();
  if (pid == 0) {
    freopen("/dev/null", "w", stdout);
    freopen(box.path("stderr.txt").c_str(), "w", stderr);
    const std::string cli = box.expand({})[0], file = box.path("base.yaml"), out = box.path("res");
    execl(cli.c_str(), cli.c_str(), "run", file.c_str(), "-o", out.c_str(), "--force", "--duration", "3600", nullptr);
    _exit(127);
  }
  // Wait until the run is under way (its CSV is being written), then signal it.
  for (int k = 0; k < 500 && !fs::exists(box.root / "res.partial/irk.csv"); ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  kill(pid, signal_number);
  int status = 0;
  waitpid(pid, &status, 0);
  if (signal_number == SIGKILL) {
    EXPECT_TRUE(WIFSIGNALED(status));
  } else {
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 130);
    EXPECT_THAT(readFile(box.root / "stderr.txt"), HasSubstr("interrupted: kept"));
  }
  EXPECT_EQ(readFile(box.root / "res/irk.csv"), old_csv);
  expectCompleteResult(box.root / "res");
  EXPECT_TRUE(fs::exists(box.root / "res.partial/INCOMPLETE"));
  // The incomplete folder is not deleted by a later run without --force; with it, it is reused.
  EXPECT_EQ(irkIn(box, {"run", "@base.yaml", "-o", "@res"}).exit_code, 2);
  EXPECT_TRUE(fs::exists(box.root / "res.partial/INCOMPLETE"));
  const auto again = irkIn(box, {"run", "@base.yaml", "-o", "@res", "--force"});
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_FALSE(fs::exists(box.root / "res.partial"));
}

INSTANTIATE_TEST_SUITE_P(Signals, ProbeSignal, ::testing::Values(SIGINT, SIGTERM, SIGHUP, SIGKILL),
                         [](const ::testing::TestParamInfo<int>& info) { return "signal" + std::to_string(info.param); });

// Memory stays flat in the duration: the per-step log is streamed to the CSV. 5x the steps may
// not add more than a few MiB of resident memory (the rows alone would be ~50 MiB). Both runs are
// long enough for the viewer's frames to be at their cap (3000 a method, at most 50 a second), so
// that the page, which is bounded, does not count as growth.
TEST(ProbeRunSize, ResidentMemoryIsFlatInTheDuration) {
  Sandbox box;
  const auto short_run = irkIn(box, {"run", "@base.yaml", "-o", "@short", "--duration", "60"});
  ASSERT_EQ(short_run.exit_code, 0) << short_run.err;
  const auto long_run = irkIn(box, {"run", "@base.yaml", "-o", "@long", "--duration", "300"});
  ASSERT_EQ(long_run.exit_code, 0) << long_run.err;
  expectCompleteResult(box.root / "long");
  EXPECT_EQ(nlohmann::json::parse(readFile(box.root / "long/summary.json"))["methods"]["irk"]["steps"].get<long>(), 300000);
  EXPECT_LT(long_run.max_rss_kib - short_run.max_rss_kib, 8 * 1024)
      << "short " << short_run.max_rss_kib << " KiB, long " << long_run.max_rss_kib << " KiB";
}

}  // namespace
}  // namespace irk
