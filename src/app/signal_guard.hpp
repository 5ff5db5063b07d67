#pragma once
// SIGINT and SIGTERM during a run or a sweep: while a SignalGuard lives, either signal only sets
// a flag, which the closed loop (and the sweep, between runs) checks once per sample; the run
// then stops and writes what it has. The previous handlers come back when the guard goes. One
// guard at a time (the handlers are process-wide).
#include <atomic>

namespace hexmpc::app {

class SignalGuard {
 public:
  SignalGuard();
  ~SignalGuard();
  SignalGuard(const SignalGuard&) = delete;
  SignalGuard& operator=(const SignalGuard&) = delete;

  /// The flag to hand to io::RunOptions / batch::SweepOptions.
  const std::atomic<bool>* interrupt() const;
  /// The signal received (SIGINT or SIGTERM), 0 for none.
  int received() const;
};

/// 130 for SIGINT, 143 for SIGTERM (README: exit codes).
int exit_code_for_signal(int signal);
/// "SIGINT" or "SIGTERM".
const char* signal_name(int signal);

}  // namespace hexmpc::app
