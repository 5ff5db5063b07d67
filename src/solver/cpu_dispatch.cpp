#include "solver/cpu_dispatch.hpp"

namespace hexmpc::solver {

const char* kernel_target() {
#if HEXMPC_KERNEL_CLONES
  // The loader's choice for target_clones("avx2", "default") is this same test.
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2") ? "avx2" : "x86-64";
#else
  return "single target";
#endif
}

}  // namespace hexmpc::solver
