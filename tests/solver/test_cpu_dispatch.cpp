// The kernels' dispatch (solver/cpu_dispatch.hpp) names the clone this process runs.
#include <gtest/gtest.h>

#include <string>

#include "solver/cpu_dispatch.hpp"

namespace hexmpc::solver {
namespace {

TEST(CpuDispatch, NamesTheCloneThatRuns) {
  const std::string target = kernel_target();
#if HEXMPC_KERNEL_CLONES
  __builtin_cpu_init();
  EXPECT_EQ(target, __builtin_cpu_supports("x86-64-v3") ? "x86-64-v3" : "x86-64");
#else
  EXPECT_EQ(target, "single target");
#endif
}

}  // namespace
}  // namespace hexmpc::solver
