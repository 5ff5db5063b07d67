#pragma once
// Native speed from a portable binary (issue 26): each hot kernel marked HEXMPC_KERNEL is
// compiled for the baseline x86-64 (SSE2) and for x86-64-v3 (AVX2, FMA, BMI2), and the dynamic
// loader picks the clone the CPU supports once, at start-up (GCC's target_clones: an ifunc).
// flatten inlines every call the kernel makes (the model, the cost, Eigen's loops) into each
// clone, so a clone never calls code compiled for another target, and the copies of Eigen's
// templates that other translation units share stay baseline code. The kernels: the forward and
// backward sweeps (12a)-(12e) (solver/shooting_sweeps.hpp), GMRES's Arnoldi iteration
// (solver/gmres.hpp) and the stage-block preconditioner's factorisation
// (solver/stage_block_preconditioner.hpp).
//
// Off by default (CMake -DHEXMPC_KERNEL_CLONES=ON turns it on): the clones round differently
// (FMA, other reduction orders), so the same run gives other last bits on a CPU with AVX2 than on
// one without, and the paper's fragile settings can change outcome (configs/paper/case4.json
// diverged with the x86-64-v3 clone and recovered without it; case7 the other way round). Until a
// run can ask for the baseline clone (issue 26), a default build keeps one result per input.
// A build for one CPU (-DHEXMPC_MARCH=..., which defines HEXMPC_SINGLE_TARGET) or another
// compiler compiles one copy.
#if defined(HEXMPC_KERNEL_CLONES_REQUESTED) && defined(__GNUC__) && !defined(__clang__) && \
    defined(__x86_64__) && !defined(HEXMPC_SINGLE_TARGET)
#define HEXMPC_KERNEL __attribute__((target_clones("arch=x86-64-v3", "default"), flatten))
#define HEXMPC_KERNEL_CLONES 1
#else
#define HEXMPC_KERNEL
#define HEXMPC_KERNEL_CLONES 0
#endif

namespace hexmpc::solver {

/// Which clone of the kernels this process runs: "x86-64-v3" or "x86-64" (the baseline) when they
/// are cloned; "single target" when the build compiled one copy (the default, HEXMPC_MARCH, or
/// another compiler).
const char* kernel_target();

}  // namespace hexmpc::solver
