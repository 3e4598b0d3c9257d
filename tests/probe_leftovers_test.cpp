// Probes of issue 22's leftovers, through the real binary: irk's lock file and its partial folder
// are irk's only by irk's own marks (a user's empty lock file or empty NAME.partial is refused and
// left alone), and a run killed at every step of its output leaves something the next run takes
// over; the two readers of a marker's first line are one (firstLineIsIrks); replay's --pose in
// degrees is refused with the scenario file's words; a start far outside the joint limits is
// refused by every door, one slightly outside is said.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <filesystem>
#include <regex>
#include <string>
#include <vector>

#include "irk/errors.hpp"
#include "irk/scenario/checks.hpp"
#include "irk/scenario/scenario.hpp"
#include "output_files.hpp"
#include "support/probe_support.hpp"

namespace irk {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using namespace irk::probe;

inline Setup file(const std::string& name, const std::string& text) {
  return [=](Sandbox& b) { b.write(name, text); };
}
inline Setup folder(const std::string& name) {
  return [=](Sandbox& b) { fs::create_directories(b.path(name)); };
}
std::string withStart(const std::string& q) {
  return edited("initial_q: [-1.2763, 1.1927, 0.7517, 0.4086]", "initial_q: " + q);
}

const std::vector<std::string> kReplay = {"replay", "@base.yaml", "--clouds", "@clouds", "-o", "@out", "--pose"};
std::vector<std::string> replayPose(const std::string& pose) {
  std::vector<std::string> args = kReplay;
  args.push_back(pose);
  return args;
}

std::vector<Refused> refusedProbes() {
  std::vector<Refused> p;
  const std::vector<std::string> run_res = {"run", "@base.yaml", "-o", "@res"};
  const std::vector<std::string> force_res = {"run", "@base.yaml", "-o", "@res", "--force"};
  // --- irk's lock file starts with its line from the moment it has its name: an empty one is a user's.
  p.push_back({"a user's empty file at the lock file's name",
               run_res,
               {".res.irk-lock", "not irk's lock file"},
               file(".res.irk-lock", "")});
  p.push_back({"a user's empty file at the partial folder's lock file's name",
               force_res,
               {".res.partial.irk-lock", "not irk's lock file"},
               file(".res.partial.irk-lock", "")});
  p.push_back({"a user's file quoting irk's lock line below its first",
               run_res,
               {".res.irk-lock", "not irk's lock file"},
               file(".res.irk-lock", "my notes\nirk lock: pid 1, irk run writing res\n")});
  p.push_back({"a user's empty file at tune's lock file's name",
               {"tune", "@base.yaml", "-o", "@p.yaml"},
               {".p.yaml.irk-lock", "not irk's lock file"},
               file(".p.yaml.irk-lock", "")});
  // --- An empty NAME.partial is irk's only when irk's lock file of that name says a run was making it.
  p.push_back({"a user's empty folder named NAME.partial",
               force_res,
               {"res.partial", "not written by irk"},
               folder("res.partial")});
  p.push_back({"a user's empty folder named NAME.partial, without --force",
               run_res,
               {"res.partial", "not written by irk"},
               folder("res.partial")});
  p.push_back({"a user's folder NAME.partial holding an empty file named as irk's marker",
               force_res,
               {"res.partial", "not written by irk"},
               both(folder("res.partial"), file("res.partial/.irk-output", ""))});
  p.push_back(
      {"a user's folder NAME.partial holding an empty marker and INCOMPLETE",
       force_res,
       {"res.partial", "not written by irk"},
       both(folder("res.partial"), both(file("res.partial/.irk-output", ""), file("res.partial/INCOMPLETE", "")))});
  // --- replay --pose: rpy in radians, checked as the scenario file checks a pose's rpy.
  p.push_back({"replay --pose with a roll of 90 (degrees)",
               replayPose("0,0,0,90,0,0"),
               {"--pose 0,0,0,90,0,0", "item 1: 90 is beyond ±2π rad (degrees? rpy is in radians)"}});
  p.push_back({"replay --pose with a yaw of 180 (degrees)",
               replayPose("0,0,0,0,0,180"),
               {"--pose", "item 3: 180 is beyond ±2π rad (degrees? rpy is in radians)"}});
  p.push_back({"replay --pose with a pitch of -7", replayPose("1,2,3,0,-7,0"), {"--pose", "item 2: -7 is beyond ±2π"}});
  // --- A start farther outside a joint's limits than their width (±3 rad: 6).
  for (const char* q : {"100", "1e300", "-9.1"}) {
    p.push_back({std::string("initial_q ") + q + " on a joint of limits [-3, 3]",
                 {"run", "@s.yaml", "-o", "@out"},
                 {"robot.initial_q", "line 6", "item 1 (joint 'joint1')", "at most their width (6)"},
                 scenario(withStart(std::string("[") + q + ", 1.1927, 0.7517, 0.4086]"))});
  }
  p.push_back({"initial_q 20000 on a continuous joint",
               {"run", "@s.yaml", "-o", "@out"},
               {"robot.initial_q", "item 2 (joint 'joint2')", "[-10000, 10000] (the joint has no limits), got 20000"},
               [](Sandbox& b) {
                 const std::string urdf = readFile(b.root / "robot/planar4.urdf");
                 b.write("robot/c.urdf", std::regex_replace(urdf, std::regex("name=\"joint2\" type=\"revolute\""),
                                                            "name=\"joint2\" type=\"continuous\""));
                 b.write("s.yaml",
                         edited("robot/planar4.urdf", "robot/c.urdf", withStart("[-1.2763, 20000, 0.7517, 0.4086]")));
               }});
  p.push_back({"initial_q in degrees on the last joint",
               {"run", "@s.yaml", "-o", "@out"},
               {"robot.initial_q", "item 4 (joint 'joint4')", "got 90"},
               scenario(withStart("[-1.2763, 1.1927, 0.7517, 90]"))});
  return p;
}

class ProbeLeftoversRefused : public ::testing::TestWithParam<Refused> {};

TEST_P(ProbeLeftoversRefused, IsRefusedWithOneLineNamingTheCulpritAndNothingChanges) { expectRefused(GetParam()); }

INSTANTIATE_TEST_SUITE_P(Hostile, ProbeLeftoversRefused, ::testing::ValuesIn(refusedProbes()), probeTestName);

// What the sandbox holds before any probe writes (Sandbox), with `more`, sorted.
std::vector<std::string> sandboxWith(const std::vector<std::string>& more) {
  std::vector<std::string> names = {"base.yaml", "cloud.xyz", "clouds", "mesh.obj", "robot", "work"};
  names.insert(names.end(), more.begin(), more.end());
  std::sort(names.begin(), names.end());
  return names;
}

// A whole result at `res`: the marker's first line, no INCOMPLETE, the summary of `steps` steps.
void expectWholeResult(const fs::path& res, long steps) {
  EXPECT_EQ(readFile(res / ".irk-output").rfind("irk run\n", 0), 0u);
  EXPECT_FALSE(fs::exists(res / "INCOMPLETE"));
  EXPECT_EQ(nlohmann::json::parse(readFile(res / "summary.json"))["methods"]["irk"]["steps"].get<long>(), steps);
}

// An irk lock file left by a killed irk that was not making its partial folder: an empty folder of
// that name is still a user's, refused and kept (the lock file, irk's, is taken over and removed).
TEST(ProbeLeftovers, AnEmptyPartialFolderBesideALockFileThatDoesNotSaySoIsKept) {
  Sandbox box;
  fs::create_directories(box.root / "res.partial");
  box.write(".res.partial.irk-lock", "irk lock: pid 999999999, irk run writing res.partial\n");
  const auto r = irkIn(box, {"run", "@base.yaml", "-o", "@res", "--force"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("res.partial exists and was not written by irk"));
  EXPECT_TRUE(fs::is_directory(box.root / "res.partial"));
  EXPECT_EQ(namesIn(box.root), sandboxWith({"res.partial"}));
}

// A lock file that says a killed run left its partial folder unmarked does not make a user's file
// in that folder irk's: refused, naming it, and kept.
TEST(ProbeLeftovers, AUsersFileInAPartialFolderALockFileSaysIsUnmarkedIsKept) {
  Sandbox box;
  box.write(".res.partial.irk-lock",
            "irk lock: pid 999999999, irk run writing res.partial\nunmarked: res.partial ...\n");
  fs::create_directories(box.root / "res.partial");
  box.write("res.partial/notes.txt", "mine\n");
  const auto r = irkIn(box, {"run", "@base.yaml", "-o", "@res", "--force"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("res.partial"));
  EXPECT_EQ(readFile(box.root / "res.partial/notes.txt"), "mine\n");
  EXPECT_FALSE(fs::exists(box.root / "res"));
}

// The lock file of a killed irk that was making its partial folder says so: the empty folder (or
// one with an empty marker) it left is taken over with --force, and the lock file removed at the end.
TEST(ProbeLeftovers, AnEmptyPartialFolderALockFileSaysAKilledRunWasMakingIsReusedWithForce) {
  for (const bool empty_marker : {false, true}) {
    Sandbox box;
    fs::create_directories(box.root / "res.partial");
    if (empty_marker) box.write("res.partial/.irk-output", "");
    box.write(".res.partial.irk-lock",
              "irk lock: pid 999999999, irk run writing res.partial\nunmarked: res.partial ...\n");
    auto r = irkIn(box, {"run", "@base.yaml", "-o", "@res"});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_THAT(r.err, HasSubstr("use --force"));
    EXPECT_TRUE(fs::exists(box.root / ".res.partial.irk-lock"));  // still says so, for the next
    r = irkIn(box, {"run", "@base.yaml", "-o", "@res", "--force"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    expectWholeResult(box.root / "res", 50);
    EXPECT_EQ(namesIn(box.root), sandboxWith({"res"}));
  }
}

// strace, found on PATH ("" when it is not there).
std::string strace() {
  const char* path = std::getenv("PATH");
  std::stringstream folders(path != nullptr ? path : "/usr/bin");
  for (std::string folder; std::getline(folders, folder, ':');) {
    if (::access((folder + "/strace").c_str(), X_OK) == 0) return folder + "/strace";
  }
  return "";
}

// strace's fault injection: irk killed (SIGKILL) as it enters its Nth call that changes a file
// (`when`), or, with when = 0, not at all. The exit code, −1 when killed.
const char* const kChanges =
    "mkdir,rmdir,unlink,unlinkat,rename,renameat,renameat2,link,linkat,ftruncate,pwrite64,write";
int runKilledAt(const Sandbox& box, int when, const std::vector<std::string>& args) {
  std::vector<std::string> argv = {
      strace(), "-f",        "-qq",
      "-o",     "/dev/null", std::string("-einject=") + kChanges + ":signal=SIGKILL:when=" + std::to_string(when)};
  for (const std::string& a : box.expand(args)) argv.push_back(a);
  return test::runCommand(argv, box.path("work"), 120).exit_code;
}

bool straceInjects() {
  if (strace().empty()) return false;
  const auto r = test::runCommand(
      {strace(), "-f", "-qq", "-o", "/dev/null", "-einject=getpid:error=EPERM", IRK_CLI_PATH, "--version"});
  return r.exit_code == 0;
}

// A run killed as it enters each of its file changes in turn (its lock files, its partial folder,
// the marker, every file of the result, the swap, the deletion of the old result), over an old
// result and then again over what that left: the next run with --force takes over whatever was
// left and writes a whole result, nothing of irk's is left beside it, the user's files are
// untouched, and a kill never leaves the old result or anything else refused as a user's.
TEST(ProbeLeftovers, ARunKilledAtEveryFileChangeLeavesWhatTheNextRunTakesOver) {
  if (!straceInjects()) GTEST_SKIP() << "strace with fault injection is not available here (or ptrace is not allowed)";
  Sandbox box;
  result("res")(box);
  const auto users = snapshot(box.root / "work");
  const std::vector<std::string> force = {"run", "@base.yaml", "-o", "@res", "--force"};
  int kills = 0;
  for (int when = 1; when < 400; ++when) {
    const int first = runKilledAt(box, when, force);
    if (first == 0) break;  // the run has fewer changes than `when`: every one was tried
    ASSERT_EQ(first, -1) << "at change " << when;
    ++kills;
    // Killed again at the same change, now taking over what the first kill left.
    const int second = runKilledAt(box, when, force);
    ASSERT_TRUE(second == -1 || second == 0) << "at change " << when;
    const auto next = irkIn(box, force);
    ASSERT_EQ(next.exit_code, 0) << "after a kill at change " << when << ": " << next.err;
    expectWholeResult(box.root / "res", 50);
    ASSERT_EQ(namesIn(box.root), sandboxWith({"res"})) << "after a kill at change " << when;
    EXPECT_EQ(snapshot(box.root / "work"), users);
  }
  EXPECT_GT(kills, 30);  // the lock files, the folder, the marker, the result's files, the swap
}

// The same into a new name (the rename without a swap): a kill at each change leaves nothing the
// next run refuses.
TEST(ProbeLeftovers, ARunIntoANewNameKilledAtEveryFileChangeLeavesWhatTheNextRunTakesOver) {
  if (!straceInjects()) GTEST_SKIP() << "strace with fault injection is not available here (or ptrace is not allowed)";
  Sandbox box;
  const std::vector<std::string> force = {"run", "@base.yaml", "-o", "@res", "--force"};
  for (int when = 1; when < 400; ++when) {
    fs::remove_all(box.root / "res");  // the test's own: irk wrote it in the round before
    const int first = runKilledAt(box, when, force);
    if (first == 0) break;
    ASSERT_EQ(first, -1) << "at change " << when;
    const auto next = irkIn(box, force);
    ASSERT_EQ(next.exit_code, 0) << "after a kill at change " << when << ": " << next.err;
    expectWholeResult(box.root / "res", 50);
    ASSERT_EQ(namesIn(box.root), sandboxWith({"res"})) << "after a kill at change " << when;
  }
}

// One reader of a marker's first line, with the two rules its callers need: a folder's marker up to
// 1 MiB and never empty (irkWrote), a killed run's marks up to 4 KiB and possibly empty.
TEST(ProbeLeftovers, FirstLineIsIrksReadsTheFirstLineWithinTheBoundAndTakesAnEmptyFileOnlyWhenAsked) {
  Sandbox box;
  const fs::path f = box.root / "m";
  box.write("m", "irk run\nmore\n");
  EXPECT_TRUE(detail::firstLineIsIrks(f, 1u << 20, false));
  EXPECT_TRUE(detail::firstLineIsIrks(f, 4096, true));
  box.write("m", "");
  EXPECT_FALSE(detail::firstLineIsIrks(f, 1u << 20, false));
  EXPECT_TRUE(detail::firstLineIsIrks(f, 4096, true));
  box.write("m", "my notes\nirk run\n");
  EXPECT_FALSE(detail::firstLineIsIrks(f, 4096, true));
  box.write("m", "irkrun\n");
  EXPECT_FALSE(detail::firstLineIsIrks(f, 4096, true));
  box.write("m", "\nirk run\n");
  EXPECT_FALSE(detail::firstLineIsIrks(f, 4096, true));
  box.write("m", "irk run\n" + std::string(5000, 'x'));
  EXPECT_TRUE(detail::firstLineIsIrks(f, 1u << 20, false));
  EXPECT_FALSE(detail::firstLineIsIrks(f, 4096, true));  // over its bound
  fs::create_symlink(box.root / "m", box.root / "link");
  EXPECT_FALSE(detail::firstLineIsIrks(box.root / "link", 1u << 20, false));
  EXPECT_FALSE(detail::firstLineIsIrks(box.root / "work", 1u << 20, true));
  EXPECT_FALSE(detail::firstLineIsIrks(box.root / "missing", 1u << 20, true));
  // The marks of a killed run: nothing, or a marker and INCOMPLETE each empty or irk's, only.
  fs::create_directories(box.root / "p");
  EXPECT_TRUE(detail::holdsOnlyMarks(box.root / "p"));
  box.write("p/.irk-output", "");
  box.write("p/INCOMPLETE", "irk run was interrupted\n");
  EXPECT_TRUE(detail::holdsOnlyMarks(box.root / "p"));
  box.write("p/INCOMPLETE", "mine\n");
  EXPECT_FALSE(detail::holdsOnlyMarks(box.root / "p"));
  fs::remove(box.root / "p/INCOMPLETE");
  box.write("p/x", "");
  EXPECT_FALSE(detail::holdsOnlyMarks(box.root / "p"));
}

// replay --pose and a pose in the scenario file say the same words after their own names.
TEST(ProbeLeftovers, ReplayPoseAndTheScenarioFileRefuseDegreesInTheSameWords) {
  Sandbox box;
  box.write("s.yaml",
            edited("pose: {position: [3.1, -0.65, 0]}", "pose: {position: [3.1, -0.65, 0], rpy: [0, 0, 180]}"));
  const auto file = irkIn(box, {"run", "@s.yaml", "-o", "@out"});
  const auto pose = irkIn(box, replayPose("0,0,0,0,0,180"));
  const std::string words = "item 3: 180 is beyond ±2π rad (degrees? rpy is in radians)\n";
  EXPECT_THAT(file.err, HasSubstr("rpy (line ")) << file.err;
  EXPECT_EQ(file.err.substr(file.err.size() - std::min(file.err.size(), words.size())), words) << file.err;
  EXPECT_EQ(pose.err.substr(pose.err.size() - std::min(pose.err.size(), words.size())), words) << pose.err;
  // 2π itself, and the same in replay, are angles.
  EXPECT_EQ(irkIn(box, replayPose("0,0,0,6.28,-6.28,0")).exit_code, 0);
}

// A start slightly outside the limits runs (the bounds bring the joint back) and is said among the
// warnings, naming the joint, its value and its limits.
TEST(ProbeLeftovers, AStartSlightlyOutsideTheLimitsRunsAndIsSaid) {
  Sandbox box;
  box.write("s.yaml", withStart("[-3.1, 1.1927, 0.7517, 0.4086]"));
  const auto r = irkIn(box, {"run", "@s.yaml", "-o", "@out"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("robot.initial_q: joint 'joint1' starts at -3.1, outside its limits [-3, 3]: the joint "
                               "bounds bring it back first (step status limits_recovering)"));
  // Within the width outside: -9 is 6 below -3.
  box.write("s.yaml", withStart("[-9, 1.1927, 0.7517, 0.4086]"));
  EXPECT_EQ(irkIn(box, {"run", "@s.yaml", "-o", "@out2"}).exit_code, 0);
}

// The C++ door: checkScenario refuses what the file refuses, in the same words after the field.
TEST(ProbeLeftovers, CheckScenarioRefusesAStartFarOutsideTheLimitsInTheFilesWords) {
  Sandbox box;
  box.write("s.yaml", withStart("[100, 1.1927, 0.7517, 0.4086]"));
  const auto file = irkIn(box, {"run", "@s.yaml", "-o", "@out"});
  Scenario s = readScenario(box.path("base.yaml"));
  EXPECT_NO_THROW(checkScenario(s));
  s.initial_q[0] = 100.0;
  try {
    checkScenario(s);
    ADD_FAILURE() << "checkScenario took initial_q[0] = 100";
  } catch (const InputError& e) {
    const std::string what = e.what();
    ASSERT_EQ(what.rfind("initial_q: ", 0), 0u) << what;
    EXPECT_THAT(file.err, HasSubstr(what.substr(std::string("initial_q: ").size()))) << file.err;
  }
  s.initial_q[0] = 1e300;
  EXPECT_THROW(checkScenario(s), InputError);
  s.initial_q[0] = -3.1;  // outside, within the bound: said, not refused
  EXPECT_NO_THROW(checkScenario(s));
  EXPECT_THAT(initialQOutsideNote(*s.model, s.initial_q), HasSubstr("joint 'joint1' starts at -3.1"));
}

}  // namespace
}  // namespace irk
