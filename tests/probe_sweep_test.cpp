// Probes of irk run's list options (--latency 0,1,2 and --velocity-gain 5,50: a run per value, a
// sweep) through the real binary: each bad list or item one line naming the option and the value,
// and nothing written; the sweep folder follows the output rules of any run folder.

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "support/probe_support.hpp"

namespace irk::probe {
namespace {

const std::string kMujoco = kBase + "plant: mujoco\n";

Refused flag(const std::string& name, std::vector<std::string> extra, std::vector<std::string> culprit,
             const std::string& text = kMujoco) {
  std::vector<std::string> args{"run", "@s.yaml", "-o", "@out"};
  args.insert(args.end(), extra.begin(), extra.end());
  return {name, args, std::move(culprit), scenario(text)};
}

std::vector<Refused> sweepProbes() {
  return {
      flag("an empty item", {"--latency", "0,,4"}, {"--latency", "'0,,4'", "item 2 is empty"}),
      flag("a trailing comma", {"--latency", "0,4,"}, {"--latency", "item 3 is empty"}),
      flag("a leading comma", {"--velocity-gain", ",5"}, {"--velocity-gain ',5'", "item 1 is empty"}),
      flag("a latency given twice", {"--latency", "0,4,4"}, {"--latency", "'0,4,4'", "4 is given twice"}),
      flag("a gain given twice in two spellings", {"--velocity-gain", "5,5.0"}, {"--velocity-gain '5,5.0'", "5.0 is given twice"}),
      flag("a negative latency in a list", {"--latency", "0,-1"}, {"--latency", "'-1'", "from 0 to 1000"}),
      flag("half a cycle in a list", {"--latency", "0,1.5"}, {"--latency", "'1.5'", "not a whole number"}),
      flag("a latency past the range in a list", {"--latency", "0,1001"}, {"--latency", "'1001'"}),
      flag("a latency with a unit", {"--latency", "0,2ms"}, {"--latency", "'2ms'"}),
      flag("a gain of nan", {"--velocity-gain", "5,nan"}, {"--velocity-gain 'nan'", "finite"}),
      flag("a gain of zero", {"--velocity-gain", "0,5"}, {"--velocity-gain '0'", "[0.001, 100000]"}),
      flag("a gain of inf", {"--velocity-gain", "5,inf"}, {"--velocity-gain 'inf'", "finite"}),
      flag("a gain beyond a double", {"--velocity-gain", "5,1e400"}, {"--velocity-gain '1e400'", "a double holds"}),
      flag("a gain with a space", {"--velocity-gain", "5, 50"}, {"--velocity-gain ' 50'", "expected a number"}),
      flag("two lists at once", {"--latency", "0,1", "--velocity-gain", "5,50"},
           {"--latency and --velocity-gain are both lists"}),
      flag("a latency list on the kinematic plant", {"--latency", "0,1"}, {"--latency", "kinematic"}, kBase),
      flag("a gain on the kinematic plant", {"--velocity-gain", "5"}, {"--velocity-gain: the kinematic plant"}, kBase),
      flag("a gain for a position servo", {"--velocity-gain", "5,50"}, {"--velocity-gain: the plant's actuation is position", "s.yaml"},
           kBase + "plant: {actuation: position}\n"),
      flag("a camera rate without a camera", {"--camera-rate", "5,30"}, {"--camera-rate", "s.yaml", "has no camera"}),
      flag("a camera rate of zero", {"--camera-rate", "0,30"}, {"--camera-rate '0'", "[0.001, 10000]"}),
      flag("a camera rate of nan", {"--camera-rate", "nan"}, {"--camera-rate 'nan'", "finite"}),
      flag("a sweep over the step limit", {"--latency", "0,1,2", "--max-steps", "100"},
           {"--latency", "3 runs", "over the limit of 100"}),
      {"a sweep onto a user's folder", {"run", "@s.yaml", "-o", "@clouds", "--latency", "0,1"},
       {"clouds", "not written by irk"}, scenario(kMujoco)},
  };
}

class SweepProbe : public ::testing::TestWithParam<Refused> {};

TEST_P(SweepProbe, IsRefusedNamingTheOptionAndTheValue) { expectRefused(GetParam()); }

INSTANTIATE_TEST_SUITE_P(Sweep, SweepProbe, ::testing::ValuesIn(sweepProbes()), probeTestName);

// A sweep writes its folder whole; --force replaces it only while it holds nothing but irk's files.
TEST(ProbeSweep, TheSweepFolderIsReplacedOnlyWhenItIsIrksWhole) {
  Sandbox box;
  box.write("s.yaml", kMujoco);
  const std::vector<std::string> sweep = {"run", "@s.yaml", "-o", "@out", "--latency", "0,2"};
  const auto first = irkIn(box, sweep);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  EXPECT_EQ(namesIn(box.root / "out"), (std::vector<std::string>{".irk-output", "latency_0", "latency_2", "sweep.json",
                                                                 "sweep.png"}));
  EXPECT_FALSE(fs::exists(box.root / "out.partial"));
  // Without --force: refused, nothing changed.
  auto before = snapshot(box.root);
  EXPECT_EQ(irkIn(box, sweep).exit_code, 2);
  EXPECT_EQ(snapshot(box.root), before);
  // A user's file inside one of the runs: not even --force replaces the sweep.
  box.write("out/latency_2/notes.txt", "mine\n");
  before = snapshot(box.root);
  std::vector<std::string> forced = sweep;
  forced.push_back("--force");
  const auto refused = irkIn(box, forced);
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_THAT(refused.err, ::testing::HasSubstr("latency_2/notes.txt"));
  EXPECT_EQ(snapshot(box.root), before);
  // Once it is gone, --force replaces the sweep by another one (other values: the old runs go).
  fs::remove(box.root / "out/latency_2/notes.txt");
  forced[5] = "1,3";
  const auto replaced = irkIn(box, forced);
  ASSERT_EQ(replaced.exit_code, 0) << replaced.err;
  EXPECT_EQ(namesIn(box.root / "out"), (std::vector<std::string>{".irk-output", "latency_1", "latency_3", "sweep.json",
                                                                 "sweep.png"}));
}

// irk run on the MuJoCo base scenario (s.yaml in `box`) into out, with `extra`.
test::CommandResult runMujoco(Sandbox& box, const std::vector<std::string>& extra) {
  box.write("s.yaml", kMujoco);
  std::vector<std::string> args{"run", "@s.yaml", "-o", "@out"};
  args.insert(args.end(), extra.begin(), extra.end());
  return irkIn(box, args);
}

// One value is no sweep: the ordinary run folder, as before the lists.
TEST(ProbeSweep, OneValueIsAnOrdinaryRun) {
  Sandbox box;
  const auto r = runMujoco(box, {"--latency", "3"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(box.root / "out/summary.json"));
  EXPECT_FALSE(fs::exists(box.root / "out/sweep.json"));
  EXPECT_THAT(readFile(box.path("out/summary.json")), ::testing::HasSubstr("\"command_latency\": 3"));
}

// -0 is the latency 0 (its folder latency_0, not latency_-0), and so a repeat of 0.
TEST(ProbeSweep, MinusZeroIsZero) {
  Sandbox box;
  const auto r = runMujoco(box, {"--latency", "-0,1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(box.root / "out/latency_0/summary.json"));
  expectRefused({"-0 after 0", {"run", "@s.yaml", "-o", "@out2", "--latency", "0,-0"}, {"-0 is given twice"},
                 scenario(kMujoco)});
}

// What a killed sweep leaves (its folder unfinished: a run whole, one half-written, the lock files of
// their names) is irk's: --force reuses the folder; a user's file in it still stops that.
TEST(ProbeSweep, AKilledSweepsFolderIsReusedWithForce) {
  Sandbox box;
  box.write("s.yaml", kMujoco);
  fs::create_directories(box.root / "out.partial/latency_0/plots");
  fs::create_directories(box.root / "out.partial/latency_1.partial");
  const std::string unfinished = "irk run\nThis folder is an unfinished result of irk; `irk run --force` may replace it.\n";
  for (const char* marker : {"out.partial/.irk-output", "out.partial/latency_1.partial/.irk-output"})
    box.write(marker, unfinished);
  for (const char* incomplete : {"out.partial/INCOMPLETE", "out.partial/latency_1.partial/INCOMPLETE"})
    box.write(incomplete, "irk run was interrupted or failed, or is still running: this folder is not a result.\n");
  box.write("out.partial/latency_0/.irk-output", "irk run\nfiles:\n");
  for (const char* file : {"latency_0/summary.json", "latency_0/irk.csv", "latency_0/plots/clearance.png",
                           "latency_1.partial/irk.csv", ".latency_1.irk-lock", ".latency_1.partial.irk-lock"})
    box.write(std::string("out.partial/") + file, "irk lock: pid 999999\n");
  box.write("out.partial/latency_0/mine.txt", "a user's\n");
  const std::vector<std::string> sweep = {"run", "@s.yaml", "-o", "@out", "--latency", "0,1", "--force"};
  const auto refused = irkIn(box, sweep);
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_THAT(refused.err, ::testing::HasSubstr("latency_0/mine.txt"));
  fs::remove(box.root / "out.partial/latency_0/mine.txt");
  const auto r = irkIn(box, sweep);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(fs::exists(box.root / "out.partial"));
  EXPECT_TRUE(fs::exists(box.root / "out/latency_1/summary.json"));
}

// Starts a long sweep (`irk run s.yaml -o res --latency 0,1 --duration 600`) as a real process and
// waits until its first run's CSV is being written.
pid_t startLongSweep(const Sandbox& box) {
  const pid_t pid = fork();
  if (pid == 0) {
    freopen("/dev/null", "w", stdout);
    freopen(box.path("stderr.txt").c_str(), "w", stderr);
    const std::string cli = box.expand({})[0], file = box.path("s.yaml"), out = box.path("res");
    execl(cli.c_str(), cli.c_str(), "run", file.c_str(), "-o", out.c_str(), "--latency", "0,1", "--duration", "600",
          "--jobs", "1", nullptr);
    _exit(127);
  }
  for (int k = 0; k < 1000 && !fs::exists(box.root / "res.partial/latency_0.partial/irk.csv"); ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return pid;
}

// A sweep stopped in its first run, by SIGTERM (cleanly) or SIGKILL (its lock files left behind),
// leaves res.partial, which the next sweep with --force reuses.
TEST(ProbeSweep, AStoppedSweepIsKeptUnfinishedAndReusedWithForce) {
  for (const int signal : {SIGTERM, SIGKILL}) {
    Sandbox box;
    box.write("s.yaml", kMujoco);
    const pid_t pid = startLongSweep(box);
    ASSERT_TRUE(fs::exists(box.root / "res.partial/latency_0.partial/irk.csv")) << "the sweep did not start";
    kill(pid, signal);
    int status = 0;
    waitpid(pid, &status, 0);
    if (signal == SIGTERM) {
      ASSERT_TRUE(WIFEXITED(status));
      EXPECT_EQ(WEXITSTATUS(status), 130);
      EXPECT_THAT(readFile(box.root / "stderr.txt"), ::testing::HasSubstr("the sweep kept"));
    }
    EXPECT_TRUE(fs::exists(box.root / "res.partial/INCOMPLETE")) << signal;
    EXPECT_FALSE(fs::exists(box.root / "res")) << signal;
    const auto again = irkIn(box, {"run", "@s.yaml", "-o", "@res", "--latency", "0,1", "--force"});
    EXPECT_EQ(again.exit_code, 0) << signal << ": " << again.err;
    EXPECT_EQ(namesIn(box.root / "res"),
              (std::vector<std::string>{".irk-output", "latency_0", "latency_1", "sweep.json", "sweep.png"}));
    EXPECT_FALSE(fs::exists(box.root / "res.partial")) << signal;
  }
}

}  // namespace
}  // namespace irk::probe
