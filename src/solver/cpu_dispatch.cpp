#include "solver/cpu_dispatch.hpp"

namespace hexmpc::solver {

const char* kernel_target() {
#if HEXMPC_KERNEL_CLONES
  // The loader's choice for target_clones(CLONE, "default") is this same test.
  __builtin_cpu_init();
#if HEXMPC_KERNEL_FMA
  return __builtin_cpu_supports("x86-64-v3") ? "x86-64-v3" : "x86-64";
#else
  return __builtin_cpu_supports("avx2") ? "avx2" : "x86-64";
#endif
#else
  return "single target";
#endif
}

}  // namespace hexmpc::solver
