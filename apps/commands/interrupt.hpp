#pragma once
// Stopping a long command (run, replay, tune) cleanly: while an InterruptScope lives, SIGINT,
// SIGTERM and SIGHUP set a flag that the command polls between steps; it then throws Interrupted,
// whose message says what was kept, and the tool exits with code 130. A signal ignored when the
// scope begins (nohup's SIGHUP) is left ignored.

#include <stdexcept>

namespace irk::apps {

/// Thrown when a signal stopped a command; the message says what was kept.
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Installs the handlers (clearing the flag) and restores the previous ones when it ends.
class InterruptScope {
 public:
  InterruptScope();
  ~InterruptScope();
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;
  /// True once a signal came while a scope lived.
  static bool requested();

 private:
  void (*previous_[3])(int) = {};
  bool ignored_[3] = {};
};

}  // namespace irk::apps
