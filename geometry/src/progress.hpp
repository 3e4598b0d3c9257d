#pragma once
// Progress of long work on stderr (internal to geometry): one line when it starts and one when it
// ends, only when stderr is a terminal (isatty(2)); a pipe or a file gets nothing.

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>

namespace irk::geometry::detail {

class Progress {
 public:
  explicit Progress(std::string what, bool wanted = true) : what_(std::move(what)), shown_(wanted && ::isatty(2) == 1) {
    if (shown_) std::fprintf(stderr, "irk: %s ...\n", what_.c_str());
  }
  ~Progress() {
    if (!shown_) return;
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    std::fprintf(stderr, "irk: %s: done in %.1f s\n", what_.c_str(), s);
  }
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

 private:
  std::string what_;
  bool shown_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace irk::geometry::detail
