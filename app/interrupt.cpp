#include "app/interrupt.hpp"

#include <atomic>

namespace vibrocoat::app {
namespace {

volatile std::sig_atomic_t g_signal = 0;
std::atomic<int> g_scopes{0};  // live scopes: only the outermost clears the flag and installs

extern "C" void on_signal(int sig) {
  g_signal = sig;
  std::signal(sig, SIG_DFL);  // a second Ctrl-C kills at once
}

}  // namespace

InterruptScope::InterruptScope() {
  // A command run inside another's scope (a sweep's DEM point) must not lose the sweep's signal.
  if (g_scopes.fetch_add(1) > 0) {
    nested_ = true;
    return;
  }
  g_signal = 0;
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  sigaction(SIGINT, &sa, &old_int_);
  sigaction(SIGTERM, &sa, &old_term_);
}

InterruptScope::~InterruptScope() {
  if (!nested_) {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  g_scopes.fetch_sub(1);
}

int interrupt_requested() { return g_signal; }

std::string signal_name(int signal) {
  return signal == SIGINT ? "SIGINT" : signal == SIGTERM ? "SIGTERM" : "signal " + std::to_string(signal);
}

}  // namespace vibrocoat::app
