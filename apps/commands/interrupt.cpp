#include "interrupt.hpp"

#include <signal.h>  // sigaction

#include <atomic>
#include <csignal>

namespace irk::apps {

namespace {
std::atomic<bool> g_requested{false};
extern "C" void onSignal(int) { g_requested = true; }
constexpr int kSignals[3] = {SIGINT, SIGTERM, SIGHUP};
}  // namespace

// A signal that was ignored when irk started stays ignored: `nohup irk run ...` ignores SIGHUP so
// that the run outlives its terminal, and a job control that ignores SIGINT means it.
InterruptScope::InterruptScope() {
  g_requested = false;
  for (int k = 0; k < 3; ++k) {
    struct sigaction now = {};
    ::sigaction(kSignals[k], nullptr, &now);
    ignored_[k] = now.sa_handler == SIG_IGN;
    if (!ignored_[k]) previous_[k] = std::signal(kSignals[k], onSignal);
  }
}

InterruptScope::~InterruptScope() {
  for (int k = 0; k < 3; ++k) {
    if (!ignored_[k]) std::signal(kSignals[k], previous_[k]);
  }
}

bool InterruptScope::requested() { return g_requested.load(); }

}  // namespace irk::apps
