// Probes of signals that a run must not take as an interrupt: a signal ignored when irk starts
// (nohup's SIGHUP) stays ignored, through a real process.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "support/probe_support.hpp"

namespace irk {
namespace {

using namespace irk::probe;
using ::testing::HasSubstr;

// Starts `irk run base.yaml -o res --duration 3600` with `ignored` set to SIG_IGN, as nohup does,
// and waits until its CSV is being written.
pid_t startLongRunIgnoring(const Sandbox& box, int ignored) {
  const pid_t pid = fork();
  if (pid == 0) {
    ::signal(ignored, SIG_IGN);
    freopen("/dev/null", "w", stdout);
    freopen(box.path("stderr.txt").c_str(), "w", stderr);
    const std::string cli = box.expand({})[0], file = box.path("base.yaml"), out = box.path("res");
    execl(cli.c_str(), cli.c_str(), "run", file.c_str(), "-o", out.c_str(), "--duration", "3600", nullptr);
    _exit(127);
  }
  for (int k = 0; k < 1000 && !fs::exists(box.root / "res.partial/irk.csv"); ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return pid;
}

TEST(ProbeSignal, ASignalIgnoredAtTheStartStaysIgnored) {
  for (const int ignored : {SIGHUP, SIGTERM}) {
    Sandbox box;
    const pid_t pid = startLongRunIgnoring(box, ignored);
    ASSERT_TRUE(fs::exists(box.root / "res.partial/irk.csv")) << "the run did not start";
    kill(pid, ignored);
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    int status = 0;
    EXPECT_EQ(waitpid(pid, &status, WNOHANG), 0) << "signal " << ignored << ", ignored at the start, stopped the run";
    // A signal that was not ignored still interrupts it cleanly.
    kill(pid, SIGINT);
    waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 130);
    EXPECT_THAT(readFile(box.root / "stderr.txt"), HasSubstr("interrupted"));
  }
}

}  // namespace
}  // namespace irk
