#include "app/signal_guard.hpp"

#include <csignal>
#include <stdexcept>

#include "app/exit_codes.hpp"

namespace hexmpc::app {

namespace {

std::atomic<bool> g_interrupted{false};
std::atomic<int> g_signal{0};
std::atomic<bool> g_active{false};
void (*g_old_int)(int) = SIG_DFL;
void (*g_old_term)(int) = SIG_DFL;

extern "C" void on_signal(int sig) {
  g_signal.store(sig);
  g_interrupted.store(true);
}

}  // namespace

SignalGuard::SignalGuard() {
  if (g_active.exchange(true)) throw std::logic_error("SignalGuard: one at a time");
  g_interrupted.store(false);
  g_signal.store(0);
  g_old_int = std::signal(SIGINT, on_signal);
  g_old_term = std::signal(SIGTERM, on_signal);
}

SignalGuard::~SignalGuard() {
  std::signal(SIGINT, g_old_int);
  std::signal(SIGTERM, g_old_term);
  g_active.store(false);
}

const std::atomic<bool>* SignalGuard::interrupt() const { return &g_interrupted; }
int SignalGuard::received() const { return g_signal.load(); }

int exit_code_for_signal(int signal) { return signal == SIGTERM ? kExitTerminated : kExitInterrupted; }
const char* signal_name(int signal) { return signal == SIGTERM ? "SIGTERM" : "SIGINT"; }

}  // namespace hexmpc::app
