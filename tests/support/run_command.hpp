#pragma once
// Runs a program (no shell) and captures its exit code, stdout and stderr, for end-to-end tests.

#include <string>
#include <vector>

namespace irk::test {

struct CommandResult {
  int exit_code = -1;  ///< −1 when killed by a signal.
  std::string out, err;
};

CommandResult runCommand(const std::vector<std::string>& argv);

}  // namespace irk::test
