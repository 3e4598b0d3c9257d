#include "interrupt.hpp"

#include <atomic>
#include <csignal>

namespace irk::apps {

namespace {
std::atomic<bool> g_requested{false};
extern "C" void onSignal(int) { g_requested = true; }
constexpr int kSignals[3] = {SIGINT, SIGTERM, SIGHUP};
}  // namespace

InterruptScope::InterruptScope() {
  g_requested = false;
  for (int k = 0; k < 3; ++k) previous_[k] = std::signal(kSignals[k], onSignal);
}

InterruptScope::~InterruptScope() {
  for (int k = 0; k < 3; ++k) std::signal(kSignals[k], previous_[k]);
}

bool InterruptScope::requested() { return g_requested.load(); }

}  // namespace irk::apps
