// The kernels' dispatch (solver/cpu_dispatch.hpp): it names the clone this process runs, and
// every clone gives the baseline's bits.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <string>

#include "solver/cgmres_solver.hpp"
#include "solver/cpu_dispatch.hpp"
#include "support/paper_case1_flight.hpp"

namespace hexmpc::solver {
namespace {

TEST(CpuDispatch, NamesTheCloneThatRuns) {
  const std::string target = kernel_target();
#if HEXMPC_KERNEL_FMA
  __builtin_cpu_init();
  EXPECT_EQ(target, __builtin_cpu_supports("x86-64-v3") ? "x86-64-v3" : "x86-64");
#elif HEXMPC_KERNEL_CLONES
  __builtin_cpu_init();
  EXPECT_EQ(target, __builtin_cpu_supports("avx2") ? "avx2" : "x86-64");
#else
  EXPECT_EQ(target, "single target");
#endif
}

/// FNV-1a over the bit patterns of v's entries: any difference in any bit changes it.
std::uint64_t bits_hash(const Eigen::VectorXd& v) {
  std::uint64_t h = 14695981039346656037ull;
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    std::uint64_t b;
    std::memcpy(&b, &v[i], sizeof b);
    for (int k = 0; k < 8; ++k) {
      h ^= (b >> (8 * k)) & 0xffu;
      h *= 1099511628211ull;
    }
  }
  return h;
}

// One result per input, whatever the CPU: 300 samples of the paper's case 1 with the
// preconditioner and the Fischer-Burmeister bounds (every kernel: both sweeps, the Arnoldi
// iteration, the factorisation) end at the same U and x, to the bit, as with the baseline
// (SSE2) code. The hashes were recorded by a build without clones (GCC 12.2, glibc 2.36, Debian
// 12); a build for one CPU (HEXMPC_MARCH) or with the FMA clone (HEXMPC_KERNEL_FMA) may fuse
// multiply-adds and is not held to them.
#if !defined(HEXMPC_SINGLE_TARGET) && !HEXMPC_KERNEL_FMA
TEST(CpuDispatch, EveryCloneGivesTheBaselineBits) {
  const model::Airframe a;
  SolverSettings s;
  s.preconditioner = Preconditioner::stage_block;
  CgmresSolver<ocp::Problem<model::QuaternionModel, ocp::FischerBurmeisterBounds>> solver(
      test::paper_case1_problem<ocp::FischerBurmeisterBounds>(a), s);
  const model::QuaternionModel::State x = test::fly_paper_case1(solver, a, 300);
  EXPECT_EQ(bits_hash(solver.decision()), 0x91b59de910cadae0ull) << "kernels: " << kernel_target();
  EXPECT_EQ(bits_hash(x), 0xe935a6dc57621d7full) << "kernels: " << kernel_target();
}
#endif

}  // namespace
}  // namespace hexmpc::solver
