#include "run_command.hpp"

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <thread>
#include <fstream>
#include <sstream>

namespace irk::test {

CommandResult runCommand(const std::vector<std::string>& argv, const std::string& cwd, int timeout_s) {
  char out_name[] = "/tmp/irk_test_outXXXXXX";
  char err_name[] = "/tmp/irk_test_errXXXXXX";
  const int out_fd = mkstemp(out_name);
  const int err_fd = mkstemp(err_name);
  CommandResult result;
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(out_fd, 1);
    dup2(err_fd, 2);
    const int null_fd = open("/dev/null", O_RDONLY);
    dup2(null_fd, 0);
    if (!cwd.empty() && chdir(cwd.c_str()) != 0) _exit(126);
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execv(args[0], args.data());
    _exit(127);
  }
  int status = 0;
  struct rusage usage {};
  // A hang is a failure of the program, not of the test run: kill it after the time-out.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(timeout_s);
  while (wait4(pid, &status, WNOHANG, &usage) == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      kill(pid, SIGKILL);
      wait4(pid, &status, 0, &usage);
      result.timed_out = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  result.max_rss_kib = usage.ru_maxrss;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  auto slurp = [](const char* name) {
    std::ifstream file(name);
    std::stringstream s;
    s << file.rdbuf();
    return s.str();
  };
  result.out = slurp(out_name);
  result.err = slurp(err_name);
  close(out_fd);
  close(err_fd);
  std::remove(out_name);
  std::remove(err_name);
  return result;
}

}  // namespace irk::test
