// Probes of the smaller commands' edges through the real binary: an interrupted `irk tune` speaks
// once, `irk replay` orders frames by their stamps, and every shipped scenario starts on its
// trajectory.

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

#include "irk/scenario/scenario.hpp"
#include "irk/scenario/tune.hpp"
#include "support/probe_support.hpp"

namespace irk::probe {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

// A child running irk with `args`, its stdout and stderr in files.
struct Child {
  pid_t pid = -1;
  fs::path out, err;
};

Child spawnIrk(const Sandbox& box, const std::vector<std::string>& args, const std::string& tag) {
  Child c{-1, box.root / (tag + ".out"), box.root / (tag + ".err")};
  const std::vector<std::string> argv = box.expand(args);
  c.pid = ::fork();
  if (c.pid == 0) {
    const int in = ::open("/dev/null", O_RDONLY), out = ::open(c.out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644),
              err = ::open(c.err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(in, 0), ::dup2(out, 1), ::dup2(err, 2);
    if (::chdir(box.path("work").c_str()) != 0) ::_exit(127);
    std::vector<char*> raw;
    for (const std::string& a : argv) raw.push_back(const_cast<char*>(a.c_str()));
    raw.push_back(nullptr);
    ::execv(raw[0], raw.data());
    ::_exit(127);
  }
  return c;
}

// Waits (up to a minute, however loaded the machine) until the child's stdout holds `text`.
bool waitForOutput(const Child& c, const std::string& text) {
  for (int k = 0; k < 12000; ++k) {
    if (readFile(c.out).find(text) != std::string::npos) return true;
    int status = 0;
    if (::waitpid(c.pid, &status, WNOHANG) == c.pid) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

int exitCodeOf(const Child& c) {
  int status = 0;
  ::waitpid(c.pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::vector<std::string> linesOf(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream s(text);
  for (std::string line; std::getline(s, line);) out.push_back(line);
  return out;
}

// Ctrl-C during `irk tune`: stderr holds irk's one line and nothing of Ceres or glog (a cancelled
// first evaluation made Ceres log "Terminating: Residual and Jacobian evaluation failed." through
// an uninitialised glog), stdout no iteration of the cancelled evaluation (Ceres reports it as a
// rejected step of cost DBL_MAX), exit 130 (README, "How irk writes"), nothing written. The
// signal comes ever later after the fit's first line, doubling the delay until the fit has printed
// an iteration: the delays cover the "before" run, the first evaluation (13 runs of the 1 of the
// "before" run: a window wider than a doubling) and later ones.
TEST(ProbeTune, AnInterruptedFitSaysOneLineAndNothingOfCeres) {
  Sandbox box;
  const std::string scenario = test::projectDir() + "/data/scenarios/irk7_moving_sphere.yaml";
  bool first_evaluation = false, past_it = false;
  for (int delay_ms = 10; !past_it && delay_ms <= 20000; delay_ms *= 2) {
    SCOPED_TRACE("SIGINT " + std::to_string(delay_ms) + " ms after the first line");
    const Child c =
        spawnIrk(box, {"tune", scenario, "-o", "@work/P.yaml", "--iterations", "3", "--duration", "3", "--jobs", "1"},
                 "tune" + std::to_string(delay_ms));
    ASSERT_TRUE(waitForOutput(c, "fitting ")) << readFile(c.err);
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    const bool had_iteration = readFile(c.out).find("iteration 0") != std::string::npos;
    ::kill(c.pid, SIGINT);
    const int code = exitCodeOf(c);
    const std::string out = readFile(c.out), err = readFile(c.err);
    if (code == 0) break;  // the fit ended before the signal: nothing more to learn
    EXPECT_EQ(code, 130) << err;
    const std::vector<std::string> lines = linesOf(err);
    ASSERT_EQ(lines.size(), 1u) << err;
    EXPECT_THAT(lines[0], ::testing::MatchesRegex("irk: interrupted (before|during|after) the fit: nothing written"));
    EXPECT_THAT(out, Not(HasSubstr("1797693134862315")));  // DBL_MAX as an objective
    EXPECT_FALSE(fs::exists(box.root / "work/P.yaml"));
    first_evaluation = first_evaluation || (!had_iteration && lines[0].find("during") != std::string::npos);
    past_it = had_iteration;
  }
  EXPECT_TRUE(first_evaluation) << "no delay landed in the fit's first evaluation";
}

// A cancel that comes in the runs with the fitted values (after Ceres is done) stops the fit as one
// before or during it does: those runs were cut short, so their table and the file would be
// wrong. The cancel is placed by counting its polls (one a simulation step, the same in every fit
// on one thread): the last 500 of a whole fit are in the last "after" run.
TEST(ProbeTune, ACancelInTheRunsAfterTheFitIsAnInterruptedFit) {
  TuneOptions options;
  options.scenarios = {test::projectDir() + "/data/scenarios/paper_example2.yaml"};
  options.iterations = 1;
  options.duration = 1.0;
  options.params = "position_gain";
  long polls = 0;
  TuneHooks count;
  count.cancelled = [&] { return ++polls < 0; };
  TunePlan(options).fit(count);
  ASSERT_GT(polls, 2000);
  long left = polls - 500;
  TuneHooks late;
  late.cancelled = [&] { return --left < 0; };
  const TuneResult r = TunePlan(options).fit(late);
  EXPECT_EQ(r.interrupted, "after the fit");
}

}  // namespace
}  // namespace irk::probe

namespace irk::probe {
namespace {

// A frame name with a stamp t seconds after 2026-01-01 00:00:00 (PCL's grabber form).
std::string stamped(const std::string& prefix, double t, const std::string& ext = ".xyz") {
  char b[64];
  std::snprintf(b, sizeof b, "%s_20260101T0000%02d.%06d%s", prefix.c_str(), static_cast<int>(t),
                static_cast<int>(std::lround((t - std::floor(t)) * 1e6)), ext.c_str());
  return b;
}

// Two cameras' frames interleave in time but not by name (a_… sort before b_…): replay takes them
// in the order of their stamps, all of them. Of two frames with one stamp the first by name is
// used and the other skipped as `same_stamp`; a file without a stamp among stamped ones is no
// frame, and the run says which.
TEST(ProbeReplay, FramesAreOrderedByTheirStampsNotTheirNames) {
  Sandbox box;
  fs::create_directories(box.root / "cams");
  for (int k = 0; k < 6; ++k) box.write("cams/" + stamped(k % 2 == 0 ? "a" : "b", 0.1 * k), "3.0 -1.0 0.0\n");
  box.write("cams/" + stamped("a", 0.6), "3.0 -1.0 0.0\n");
  box.write("cams/" + stamped("b", 0.6), "3.0 -1.02 0.0\n");
  box.write("cams/notes.txt", "what the cameras saw\n");
  const auto r = irkIn(box, {"replay", "@base.yaml", "--clouds", "@cams", "-o", "@work/out", "--duration", "0.8"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("replaying 7 frames over 0.600 s"));
  EXPECT_THAT(r.out, HasSubstr("not frames (no time stamp in the name, where others have one): 1 file(s), notes.txt"));
  const nlohmann::json s = nlohmann::json::parse(readFile(box.root / "work/out/summary.json"));
  EXPECT_EQ(s["replay"]["frames"].get<int>(), 7);
  EXPECT_EQ(s["replay"]["loads"].get<int>(), 7);  // one method, every frame
  EXPECT_EQ(s["replay"]["unstamped_files"], nlohmann::json::array({"notes.txt"}));
  ASSERT_EQ(s["replay"]["faults"].size(), 1u) << s["replay"]["faults"].dump(1);
  const nlohmann::json& f = s["replay"]["faults"][0];
  EXPECT_EQ(f["kind"], "same_stamp");
  EXPECT_EQ(f["frame"], stamped("b", 0.6));
  EXPECT_THAT(f["what"].get<std::string>(), HasSubstr(stamped("a", 0.6)));
  EXPECT_NEAR(f["t"].get<double>(), 0.6, 1e-9);
}

// A frame's kind is read from its extension whatever its case: a stamped "q_....XYZ" among ".xyz"
// frames is a frame (it was left out without a word).
TEST(ProbeReplay, AFrameWithAnUpperCaseExtensionIsAFrame) {
  Sandbox box;
  fs::create_directories(box.root / "cams");
  box.write("cams/" + stamped("a", 0.0), "3.0 -1.0 0.0\n");
  box.write("cams/" + stamped("a", 0.2), "3.0 -1.0 0.0\n");
  box.write("cams/" + stamped("q", 0.1, ".XYZ"), "3.0 -1.02 0.0\n");
  const auto r = irkIn(box, {"replay", "@base.yaml", "--clouds", "@cams", "-o", "@work/out", "--duration", "0.3"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("replaying 3 frames over 0.200 s"));
}

// --rate sets the times of frames without stamps; given for stamped frames it would change nothing,
// so it is refused naming it (it was silently ignored), and the sandbox is left as it was.
TEST(ProbeReplay, ARateGivenForStampedFramesIsAnError) {
  Refused probe{"--rate with stamped frames",
                {"replay", "@base.yaml", "--clouds", "@cams", "-o", "@work/out", "--rate", "30"},
                {"--rate 30", "cams", "time stamps", "leave it out"},
                [](Sandbox& box) {
                  fs::create_directories(box.root / "cams");
                  for (int k = 0; k < 3; ++k) box.write("cams/" + stamped("a", 0.1 * k), "3.0 -1.0 0.0\n");
                }};
  expectRefused(probe);
  // Frames without stamps take it.
  Sandbox box;
  const auto r = irkIn(box, {"replay", "@base.yaml", "--clouds", "@clouds", "-o", "@work/out", "--rate", "20"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("replaying 2 frames over 0.050 s"));
}

}  // namespace
}  // namespace irk::probe

namespace irk::probe {
namespace {

std::vector<std::string> shippedScenarios() {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(test::projectDir() + "/data/scenarios")) {
    if (entry.path().extension() == ".yaml") names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

// The paper's examples keep its stated start, which is not on its stated circle (each file says
// so): they reproduce the paper's run, which begins by closing that 0.4 m gap.
bool startsOffByTheBook(const std::string& name) { return name.rfind("paper_example1", 0) == 0; }

class ShippedScenario : public ::testing::TestWithParam<std::string> {};

// Every shipped scenario starts on its trajectory: reading it warns of no start off the first pose
// (a new scenario that starts off fails here). The paper's first example is the one exception, and
// it must still say so.
TEST_P(ShippedScenario, StartsOnItsTrajectory) {
  const std::string name = GetParam();
  if (name.rfind("shared_", 0) == 0) IRK_REQUIRE_SHARED();
  const Scenario s = readScenario(test::projectDir() + "/data/scenarios/" + name + ".yaml");
  const auto off = std::find_if(s.warnings.begin(), s.warnings.end(), [](const std::string& w) {
    return w.find("robot.initial_q puts the tip") != std::string::npos;
  });
  if (startsOffByTheBook(name)) {
    EXPECT_NE(off, s.warnings.end());
  } else {
    EXPECT_EQ(off, s.warnings.end()) << *off;
  }
}

INSTANTIATE_TEST_SUITE_P(Data, ShippedScenario, ::testing::ValuesIn(shippedScenarios()),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

// The default job (scripts/run-default.sh's last command) prints no warning on a fresh clone.
TEST(ProbeDefaultJob, RunsWithoutAWarning) {
  Sandbox box;
  const auto r = irkIn(box, {"run", test::projectDir() + "/data/scenarios/irk7_moving_sphere.yaml", "-o", "@work/out"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out + r.err, Not(HasSubstr("warning")));
}

}  // namespace
}  // namespace irk::probe
