// One writer per output (OutputLock), with real concurrent processes of the irk binary: a second
// irk into the same output is refused at once naming the first one's pid, exit 2, and the first
// one's result is whole; a lock held by another process refuses every writing door; a killed irk
// leaves no lock that blocks the next; many irks started together leave one whole result. A
// writer is held still (SIGSTOP) while the other tries, so that no test depends on timing.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "irk/scenario/view.hpp"
#include "support/probe_support.hpp"

namespace irk {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using namespace irk::probe;

// Starts irk with `args` (as Sandbox::expand reads them) in sandbox/work; its stdout and stderr go
// to LOG.out and LOG.err beside the sandbox (not in it).
pid_t startIrk(const Sandbox& box, const std::vector<std::string>& args, const std::string& log) {
  const std::vector<std::string> argv = box.expand(args);
  const std::string out = box.root.string() + "." + log + ".out", err = box.root.string() + "." + log + ".err";
  const std::string cwd = box.path("work");
  const pid_t pid = fork();
  if (pid == 0) {
    if (chdir(cwd.c_str()) != 0) _exit(126);
    if (!freopen("/dev/null", "r", stdin) || !freopen(out.c_str(), "w", stdout) || !freopen(err.c_str(), "w", stderr)) {
      _exit(126);
    }
    std::vector<char*> c;
    for (const std::string& a : argv) c.push_back(const_cast<char*>(a.c_str()));
    c.push_back(nullptr);
    execv(c[0], c.data());
    _exit(127);
  }
  return pid;
}

// The logs of startIrk that no test read are removed when the tests end.
class RemoveLogs : public ::testing::Environment {
 public:
  void TearDown() override {
    const std::string mine = "irk_probe_" + std::to_string(::getpid()) + "_";
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(fs::temp_directory_path(), ec)) {
      const std::string name = e.path().filename().string();
      const bool log = name.size() > 4 && (name.substr(name.size() - 4) == ".out" || name.substr(name.size() - 4) == ".err");
      if (name.rfind(mine, 0) == 0 && log) fs::remove(e.path(), ec);
    }
  }
};
const auto* const kRemoveLogs = ::testing::AddGlobalTestEnvironment(new RemoveLogs);

std::string logOf(const Sandbox& box, const std::string& log, const char* stream) {
  const fs::path path = box.root.string() + "." + log + "." + stream;
  std::string text = readFile(path);
  std::error_code ec;
  fs::remove(path, ec);
  return text;
}

// The exit code (−1 for a signal).
int waitExit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The lock file irk keeps beside `target` while it writes there.
fs::path lockOf(const fs::path& target) { return target.parent_path() / ("." + target.filename().string() + ".irk-lock"); }

// Waits until `ready()`, then stops `pid` there (SIGSTOP). False when it ended first.
bool stopWhen(pid_t pid, const std::function<bool()>& ready) {
  for (int k = 0; k < 20000; ++k) {
    if (ready()) {
      kill(pid, SIGSTOP);
      return true;
    }
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) return false;
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  return false;
}

// Waits until `pid` holds the lock of `target` (the lock file names it), then stops it there.
bool stopWhenLocked(pid_t pid, const fs::path& target) {
  const std::string says = "irk lock: pid " + std::to_string(pid) + ",";
  return stopWhen(pid, [&] { return readFile(lockOf(target)).rfind(says, 0) == 0; });
}

// The refusal of a second writer: exit 2, one line naming the other's pid, nothing on stdout.
void expectBusy(int code, const std::string& out, const std::string& err, pid_t holder) {
  EXPECT_EQ(code, 2) << err;
  EXPECT_EQ(out, "");
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_THAT(err, HasSubstr("another irk is writing there (pid " + std::to_string(holder) + ")"));
}

// A whole result of one run: no INCOMPLETE, the steps of `steps` in the summary and the CSV, the
// view and the plots there, and exactly the files the marker lists, at the sizes it lists.
void expectWholeRun(const fs::path& out, long steps) {
  ASSERT_TRUE(fs::is_directory(out)) << out;
  EXPECT_FALSE(fs::exists(out / "INCOMPLETE"));
  const nlohmann::json summary = nlohmann::json::parse(readFile(out / "summary.json"));
  EXPECT_EQ(summary["methods"]["irk"]["steps"].get<long>(), steps);
  std::ifstream csv(out / "irk.csv");
  std::string line;
  long rows = -1;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, steps);
  EXPECT_TRUE(fs::exists(out / "plots/joint_velocities.png"));
  if (viewerAvailable()) EXPECT_THAT(readFile(out / "view.html"), HasSubstr("\"format\": \"irk-view 1\""));
  std::map<std::string, std::uintmax_t> listed, there;
  std::istringstream marker(readFile(out / ".irk-output"));
  while (std::getline(marker, line)) {
    std::istringstream in(line);
    std::string kind, path;
    std::uintmax_t size = 0;
    long long time = 0;
    if (in >> kind >> size >> time >> path && kind == "file") listed[path] = size;
  }
  for (const auto& e : fs::recursive_directory_iterator(out)) {
    const std::string rel = fs::relative(e.path(), out).string();
    if (e.is_regular_file() && rel != ".irk-output") there[rel] = e.file_size();
  }
  EXPECT_EQ(there, listed);
}

// Nothing of irk's is left beside `target`: no partial folder, no lock file.
void expectNothingBeside(const fs::path& target) {
  EXPECT_FALSE(fs::exists(target.string() + ".partial"));
  EXPECT_FALSE(fs::exists(lockOf(target)));
  EXPECT_FALSE(fs::exists(lockOf(target.string() + ".partial")));
}

// A result "res" (of 50 steps), and a run over it of `duration` s with --force, stopped while it
// holds the lock of `locked` (its output to LOG "first"); its pid, or 0 when it could not be stopped.
pid_t stoppedRunOverAResult(Sandbox& box, const std::string& duration, const std::string& locked = "res") {
  result("res")(box);
  const pid_t first = startIrk(box, {"run", "@base.yaml", "-o", "@res", "--force", "--duration", duration}, "first");
  if (stopWhenLocked(first, box.root / locked)) return first;
  ADD_FAILURE() << "the run ended before it was seen holding the lock: " << logOf(box, "first", "err");
  return 0;
}

// A run of `seconds` over "res", held still once it holds the lock of `locked`: a second irk into
// `output` is refused at once naming its pid, and the first then writes a whole result.
void expectASecondRunRefused(int seconds, const std::string& locked, const std::string& output) {
  Sandbox box;
  const pid_t first = stoppedRunOverAResult(box, std::to_string(seconds), locked);
  ASSERT_NE(first, 0);
  const auto second = irkIn(box, {"run", "@base.yaml", "-o", "@" + output, "--force", "--duration", "0.03"});
  expectBusy(second.exit_code, second.out, second.err, first);
  EXPECT_FALSE(second.timed_out);
  kill(first, SIGCONT);
  EXPECT_EQ(waitExit(first), 0) << logOf(box, "first", "err");
  expectWholeRun(box.root / "res", 1000L * seconds);
  expectNothingBeside(box.root / "res");
}

TEST(OutputLock, ASecondRunIntoTheSameFolderIsRefusedAtOnceAndTheFirstIsWhole) { expectASecondRunRefused(20, "res", "res"); }

// The partial folder of a run being written is not an output another irk may write by naming it:
// a run holds the lock of that name too.
TEST(OutputLock, ARunIntoTheNameOfAnotherRunsPartialFolderIsRefused) {
  expectASecondRunRefused(2, "res.partial", "res.partial");
}

TEST(OutputLock, ASecondTuneIntoTheSameFileIsRefusedAndTheFirstWritesItsFile) {
  Sandbox box;
  const fs::path params = box.root / "p.yaml";
  const pid_t first = startIrk(box, {"tune", "@base.yaml", "-o", "@p.yaml", "--iterations", "1", "--jobs", "1"}, "first");
  ASSERT_TRUE(stopWhenLocked(first, params)) << logOf(box, "first", "err");
  const auto second = irkIn(box, {"tune", "@base.yaml", "-o", "@p.yaml", "--iterations", "1", "--force"});
  expectBusy(second.exit_code, second.out, second.err, first);
  kill(first, SIGCONT);
  EXPECT_EQ(waitExit(first), 0) << logOf(box, "first", "err");
  EXPECT_EQ(readFile(params).rfind("# written by irk tune", 0), 0u);
  expectNothingBeside(params);
}

// A file that appears at the output while irk works (an editor saving it) is not replaced: the
// result is kept beside it, and irk says where.
TEST(OutputLock, AFileThatAppearsAtAnOutputFileDuringTheRunIsKept) {
  Sandbox box;
  const fs::path report = box.root / "r.json";
  const pid_t first = startIrk(box, {"soak", "@base.yaml", "--cycles", "100000", "--json", "@r.json"}, "first");
  // Past the checks: the soak reports its first tenth.
  const fs::path out = box.root.string() + ".first.out";
  ASSERT_TRUE(stopWhen(first, [&] { return readFile(out).find(" cycles, ") != std::string::npos; }))
      << logOf(box, "first", "err");
  box.write("r.json", "my own notes\n");
  kill(first, SIGCONT);
  EXPECT_EQ(waitExit(first), 1);
  EXPECT_THAT(logOf(box, "first", "err"), HasSubstr("r.json appeared during the run, so irk leaves it"));
  EXPECT_EQ(readFile(report), "my own notes\n");
}

TEST(OutputLock, ASecondSoakIntoTheSameReportIsRefusedAndTheFirstWritesItsReport) {
  Sandbox box;
  const fs::path report = box.root / "r.json";
  const pid_t first = startIrk(box, {"soak", "@base.yaml", "--cycles", "20000", "--json", "@r.json"}, "first");
  ASSERT_TRUE(stopWhenLocked(first, report)) << logOf(box, "first", "err");
  const auto second = irkIn(box, {"soak", "@base.yaml", "--cycles", "100", "--json", "@r.json", "--force"});
  expectBusy(second.exit_code, second.out, second.err, first);
  kill(first, SIGCONT);
  const int code = waitExit(first);
  EXPECT_TRUE(code == 0 || code == 1) << logOf(box, "first", "err");  // 1: the soak found violations
  const nlohmann::json file = nlohmann::json::parse(readFile(report));
  EXPECT_EQ(file["written_by"], "irk soak");
  EXPECT_EQ(file["cycles"].get<long>(), 20000);
  expectNothingBeside(report);
}

// A lock held by another process (here the test, with flock as irk takes it) refuses every
// writing door at once, naming the holder's pid, and changes nothing.
struct Door {
  std::string name;
  std::vector<std::string> args;
  std::string target;
};

void PrintTo(const Door& door, std::ostream* os) { *os << door.name; }

class OutputLockDoor : public ::testing::TestWithParam<Door> {};

TEST_P(OutputLockDoor, ALockHeldByAnotherProcessRefusesTheDoorAndChangesNothing) {
  if (GetParam().name == "inspect" && !viewerAvailable()) GTEST_SKIP() << "irk was built without the viewer: no --html";
  Sandbox box;
  const fs::path lock = lockOf(box.root / GetParam().target);
  const int fd = ::open(lock.c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  const std::string text = "irk lock: pid " + std::to_string(::getpid()) + ", a test\n";
  ASSERT_EQ(::write(fd, text.data(), text.size()), static_cast<ssize_t>(text.size()));
  const auto before = snapshot(box.root);
  const auto r = irkIn(box, GetParam().args);
  expectBusy(r.exit_code, r.out, r.err, ::getpid());
  EXPECT_EQ(snapshot(box.root), before);
  ::close(fd);
}

INSTANTIATE_TEST_SUITE_P(
    Doors, OutputLockDoor,
    ::testing::Values(Door{"run", {"run", "@base.yaml", "-o", "@res"}, "res"},
                      Door{"replay", {"replay", "@base.yaml", "--clouds", "@clouds", "-o", "@res"}, "res"},
                      Door{"tune", {"tune", "@base.yaml", "-o", "@p.yaml", "--iterations", "1"}, "p.yaml"},
                      Door{"soak", {"soak", "@base.yaml", "--cycles", "100", "--json", "@r.json"}, "r.json"},
                      Door{"inspect", {"inspect", "@robot/planar4.urdf", "--html", "@v.html"}, "v.html"},
                      Door{"bench_growth", {"bench", "--growth", "-o", "@g"}, "g"},
                      // The same output by another spelling, and by a door of the other kind.
                      Door{"run_spelled_otherwise", {"run", "@base.yaml", "-o", "@robot/.././res/"}, "res"},
                      Door{"tune_into_a_run_folder_name", {"tune", "@base.yaml", "-o", "@res", "--iterations", "1"}, "res"}),
    [](const ::testing::TestParamInfo<Door>& info) { return info.param.name; });

// SIGKILL leaves the lock file, but its flock died with the process: the next irk takes it over
// (and reuses the killed run's partial folder with --force), and removes it when it ends.
TEST(OutputLock, AKilledIrkLeavesNoLockThatBlocksTheNextRun) {
  Sandbox box;
  const fs::path res = box.root / "res";
  const pid_t first = startIrk(box, {"run", "@base.yaml", "-o", "@res", "--duration", "20"}, "first");
  ASSERT_TRUE(stopWhenLocked(first, res)) << logOf(box, "first", "err");
  kill(first, SIGKILL);
  EXPECT_EQ(waitExit(first), -1);
  EXPECT_TRUE(fs::exists(lockOf(res)));  // the file stays; nobody holds it
  const auto next = irkIn(box, {"run", "@base.yaml", "-o", "@res", "--force"});
  ASSERT_EQ(next.exit_code, 0) << next.err;
  expectWholeRun(res, 50);
  expectNothingBeside(res);
}

// A file put into the old result during a run (a user saving a notebook there) is not irk's to
// delete: the run keeps its new result in the partial folder and says so; the old one stays.
TEST(OutputLock, AFileAddedToTheOldResultDuringARunIsKept) {
  Sandbox box;
  const fs::path res = box.root / "res";
  result("res")(box);
  const pid_t first = startIrk(box, {"run", "@base.yaml", "-o", "@res", "--force", "--duration", "2"}, "first");
  // Past the checks: the partial folder is there.
  ASSERT_TRUE(stopWhen(first, [&] { return fs::exists(box.root / "res.partial/INCOMPLETE"); }))
      << logOf(box, "first", "err");
  box.write("res/notebook.ipynb", "{}\n");
  kill(first, SIGCONT);
  EXPECT_EQ(waitExit(first), 1);
  EXPECT_THAT(logOf(box, "first", "err"), HasSubstr("gained notebook.ipynb"));
  EXPECT_EQ(readFile(res / "notebook.ipynb"), "{}\n");
  fs::remove(res / "notebook.ipynb");
  expectWholeRun(res, 50);  // the old result, whole
  EXPECT_TRUE(fs::exists(box.root / "res.partial/INCOMPLETE"));  // the new one, kept
  EXPECT_EQ(nlohmann::json::parse(readFile(box.root / "res.partial/summary.json"))["methods"]["irk"]["steps"], 2000);
}

// Many irks started together into one folder: each either writes it or is refused as busy, and
// what is left is one whole result (the check after flock that the path still names the file
// locked keeps two from holding "the" lock when a finished one removes it).
TEST(OutputLock, ManyRunsStartedTogetherLeaveOneWholeResult) {
  Sandbox box;
  result("res")(box);
  const fs::path res = box.root / "res";
  for (int round = 0; round < 3; ++round) {
    std::vector<pid_t> pids;
    for (int k = 0; k < 6; ++k) {
      const std::string duration = std::to_string(0.01 * (k + 1));
      pids.push_back(startIrk(box, {"run", "@base.yaml", "-o", "@res", "--force", "--duration", duration},
                              "r" + std::to_string(k)));
    }
    int written = 0;
    for (std::size_t k = 0; k < pids.size(); ++k) {
      const int code = waitExit(pids[k]);
      const std::string err = logOf(box, "r" + std::to_string(k), "err");
      logOf(box, "r" + std::to_string(k), "out");
      if (code == 0) {
        ++written;
      } else {
        EXPECT_EQ(code, 2) << err;
        EXPECT_THAT(err, HasSubstr("another irk is writing there")) << err;
      }
    }
    EXPECT_GE(written, 1);
    const long steps = nlohmann::json::parse(readFile(res / "summary.json"))["methods"]["irk"]["steps"].get<long>();
    expectWholeRun(res, steps);
    expectNothingBeside(res);
  }
}

}  // namespace
}  // namespace irk
