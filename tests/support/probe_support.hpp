#pragma once
// The probe suite's sandbox and its kinds of probe: hostile inputs through the real `irk` binary
// (IRK_CLI_PATH, set by the probe test's CMake target). Each probe runs in a fresh sandbox folder
// and asserts one of two outcomes: exit code 2 with one line on stderr naming the culprit, nothing
// on stdout, and the sandbox exactly as it was; or a complete, correct output.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "irk/geometry/occupancy_map.hpp"
#include "support/run_command.hpp"
#include "support/test_support.hpp"

namespace irk::probe {

namespace fs = std::filesystem;

// The scenario every probe starts from: the paper's planar arm, 50 steps, one sphere.
inline const std::string kBase = R"(name: probe
robot:
  urdf: robot/planar4.urdf
  tip: tip
  joint_limits: robot/joint_limits.yaml
  initial_q: [-1.2763, 1.1927, 0.7517, 0.4086]
task:
  axes: [x, y]
  position_gain: 5
  trajectory: {type: circle, center: [1.8, 0, 0], radius: 0.6, period: 12}
obstacles:
  - name: disc
    shape: sphere
    radius: 0.1
    pose: {position: [3.1, -0.65, 0]}
controller:
  dt: 0.001
  duration: 0.05
  safety_distance: 0.2
  sigma1: 0.2
  sigma2: 0.4
methods: [irk]
)";

inline const std::string kDisc = R"(  - name: disc
    shape: sphere
    radius: 0.1
    pose: {position: [3.1, -0.65, 0]}
)";

inline std::string readFile(const fs::path& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// The base scenario with `from` replaced by `to` (which must be there).
inline std::string edited(const std::string& from, const std::string& to, std::string text = kBase) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "the base scenario has no '" << from << "'";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// Every entry below `root`: its type, size and contents (files up to 1 MiB), for "nothing changed".
std::map<std::string, std::string> snapshot(const fs::path& root) {
  std::map<std::string, std::string> out;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(root, ec); it != fs::recursive_directory_iterator(); it.increment(ec)) {
    const fs::path& p = it->path();
    const fs::file_status st = fs::symlink_status(p, ec);
    std::string what;
    if (fs::is_symlink(st)) {
      what = "link " + fs::read_symlink(p, ec).string();
    } else if (fs::is_regular_file(st)) {
      const auto size = fs::file_size(p, ec);
      what = "file " + std::to_string(size) + " " + (size <= (1u << 20) ? readFile(p) : std::string("(large)"));
    } else if (fs::is_directory(st)) {
      what = "folder";
    } else {
      what = "other";
    }
    out[fs::relative(p, root, ec).string()] = what;
  }
  return out;
}

// The names in `folder`, sorted.
inline std::vector<std::string> namesIn(const fs::path& folder) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(folder)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

inline int g_sandboxes = 0;

// The bytes of a literal, NULs included.
template <std::size_t N>
inline std::string bytes(const char (&literal)[N]) {
  return std::string(literal, N - 1);
}

// A fresh folder with the planar arm, the base scenario, a mesh, a cloud, replay frames, and a
// folder `work` (the probes' current folder) holding a user's file.
class Sandbox {
 public:
  Sandbox() : root(fs::temp_directory_path() / ("irk_probe_" + std::to_string(::getpid()) + "_" + std::to_string(g_sandboxes++))) {
    fs::remove_all(root);
    fs::create_directories(root / "robot");
    fs::create_directories(root / "work");
    fs::create_directories(root / "clouds");
    const std::string robots = test::projectDir() + "/robots/planar4/";
    fs::copy_file(robots + "planar4.urdf", root / "robot/planar4.urdf");
    fs::copy_file(robots + "joint_limits.yaml", root / "robot/joint_limits.yaml");
    fs::copy_file(test::projectDir() + "/data/meshes/triangle_prism.obj", root / "mesh.obj");
    write("base.yaml", kBase);
    write("work/mine.txt", "a user's notes\n");
    write("cloud.xyz", "3.0 -1.0 0.0\n3.02 -1.0 0.0\n3.04 -1.0 0.0\n");
    write("clouds/f0.xyz", "3.0 -1.0 0.0\n");
    write("clouds/f1.xyz", "3.0 -1.02 0.0\n");
  }
  ~Sandbox() {
    std::error_code ec;
    fs::permissions(root, fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(root, ec);
  }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(root / name, std::ios::binary) << text;
    return (root / name).string();
  }
  std::string path(const std::string& name) const { return (root / name).string(); }
  // "@x" in an argument names sandbox/x.
  // IRK_PROBE_CLI runs the probes against another irk binary (to show which an older one fails).
  std::vector<std::string> expand(const std::vector<std::string>& args) const {
    const char* other = std::getenv("IRK_PROBE_CLI");
    std::vector<std::string> out = {other != nullptr ? other : IRK_CLI_PATH};
    for (const std::string& a : args) out.push_back(!a.empty() && a[0] == '@' ? path(a.substr(1)) : a);
    return out;
  }
  fs::path root;
};

inline test::CommandResult irkIn(const Sandbox& box, const std::vector<std::string>& args, const std::string& cwd = "work") {
  return test::runCommand(box.expand(args), box.path(cwd), 120);
}

using Setup = std::function<void(Sandbox&)>;

// A probe whose answer is exit 2, one line naming the culprit, and nothing changed.
struct Refused {
  std::string name;
  std::vector<std::string> args;
  std::vector<std::string> culprit;  // substrings of the one line
  Setup setup = nullptr;
};

inline Setup scenario(const std::string& text, const std::string& name = "s.yaml") {
  return [=](Sandbox& b) { b.write(name, text); };
}
inline Setup both(Setup a, Setup b) {
  return [=](Sandbox& box) { a(box), b(box); };
}
inline Setup fifo(const std::string& name) {
  return [=](Sandbox& b) { ASSERT_EQ(::mkfifo(b.path(name).c_str(), 0644), 0); };
}
inline Setup sized(const std::string& name, std::uintmax_t bytes) {
  return [=](Sandbox& b) {
    std::ofstream(b.path(name)) << "name: x\n";
    fs::resize_file(b.path(name), bytes);  // sparse: no disk used
  };
}
// A finished result of `irk run` at `name` (made by irk itself).
inline Setup result(const std::string& name) {
  return [=](Sandbox& b) {
    const auto r = test::runCommand(b.expand({"run", "@base.yaml", "-o", "@" + name}), b.path("work"));
    ASSERT_EQ(r.exit_code, 0) << r.err;
  };
}
inline Setup octomapFile(const std::string& name) {
  return [=](Sandbox& b) {
    geometry::OccupancyMapOptions mo;
    mo.resolution = 0.05;
    mo.mode = geometry::InsertMode::kOccupiedOnly;
    geometry::OccupancyMap map(mo);
    geometry::PointCloud cloud;
    cloud.points = {Eigen::Vector3f(0.0f, 0.0f, 0.0f), Eigen::Vector3f(0.05f, 0.0f, 0.0f)};
    map.insert(cloud);
    map.save(b.path(name));
  };
}

// gtest prints a probe by its name.
inline void PrintTo(const Refused& probe, std::ostream* os) { *os << probe.name; }

// A probe's test name: its index and its name with every other character an underscore.
inline std::string probeTestName(const ::testing::TestParamInfo<Refused>& info) {
  std::string name = std::to_string(info.index) + "_";
  for (char c : info.param.name) name += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return name;
}

// Runs a refused probe: exit 2, one line "irk: error: ..." naming each culprit, nothing on stdout,
// the sandbox unchanged.
inline void expectRefused(const Refused& probe) {
  Sandbox box;
  if (probe.setup) probe.setup(box);
  const auto before = snapshot(box.root);
  const auto r = irkIn(box, probe.args);
  EXPECT_FALSE(r.timed_out) << "hung: " << probe.name;
  EXPECT_EQ(r.exit_code, 2) << probe.name << "\nstdout: " << r.out << "\nstderr: " << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << probe.name << ": " << r.err;
  EXPECT_EQ(r.err.rfind("irk: error: ", 0), 0u) << probe.name << ": " << r.err;
  EXPECT_EQ(r.out, "") << probe.name;
  for (const std::string& part : probe.culprit) EXPECT_THAT(r.err, ::testing::HasSubstr(part)) << probe.name;
  EXPECT_EQ(snapshot(box.root), before) << probe.name << ": the sandbox changed";
}

}  // namespace irk::probe
