// The RAII signal guard shared by run and sweep: while it lives, SIGINT and SIGTERM set its flag
// instead of ending the process; the handlers before it come back when it goes.
#include <gtest/gtest.h>

#include <atomic>
#include <csignal>

#include "app/exit_codes.hpp"
#include "app/signal_guard.hpp"

namespace hexmpc::test {
namespace {

std::atomic<int> g_outer{0};
extern "C" void outer_handler(int sig) { g_outer.store(sig); }

TEST(SignalGuard, CatchesBothSignalsAndRestoresTheHandlersBefore) {
  auto* before_int = std::signal(SIGINT, outer_handler);
  auto* before_term = std::signal(SIGTERM, outer_handler);
  for (const int sig : {SIGINT, SIGTERM}) {
    g_outer.store(0);
    {
      const app::SignalGuard guard;
      EXPECT_FALSE(guard.interrupt()->load());
      EXPECT_EQ(guard.received(), 0);
      ASSERT_EQ(std::raise(sig), 0);
      EXPECT_TRUE(guard.interrupt()->load());
      EXPECT_EQ(guard.received(), sig);
      EXPECT_EQ(g_outer.load(), 0);  // the guard's handler, not the one before
      EXPECT_EQ(app::exit_code_for_signal(guard.received()), sig == SIGTERM ? app::kExitTerminated : app::kExitInterrupted);
    }
    ASSERT_EQ(std::raise(sig), 0);
    EXPECT_EQ(g_outer.load(), sig);  // restored
  }
  {
    const app::SignalGuard guard;  // a new guard starts with a clear flag
    EXPECT_FALSE(guard.interrupt()->load());
    EXPECT_THROW(app::SignalGuard second, std::logic_error);  // one at a time
  }
  std::signal(SIGINT, before_int);
  std::signal(SIGTERM, before_term);
}

}  // namespace
}  // namespace hexmpc::test
