#pragma once
// Runs a program (no shell) and captures its exit code, stdout and stderr, for end-to-end tests.

#include <string>
#include <vector>

namespace irk::test {

struct CommandResult {
  int exit_code = -1;  ///< −1 when killed by a signal.
  std::string out, err;
  long max_rss_kib = 0;  ///< The child's peak resident set.
  bool timed_out = false;  ///< Killed after the time-out.
};

/// Runs argv[0] with the arguments, in folder `cwd` when not empty, stdin from /dev/null; kills it
/// after `timeout_s` seconds.
CommandResult runCommand(const std::vector<std::string>& argv, const std::string& cwd = "", int timeout_s = 300);

#ifdef IRK_CLI_PATH
/// Runs the irk binary under test (IRK_CLI_PATH, set by the test's CMake target) with `args`.
inline CommandResult irk(std::vector<std::string> args) {
  args.insert(args.begin(), IRK_CLI_PATH);
  return runCommand(args);
}
#endif

}  // namespace irk::test
