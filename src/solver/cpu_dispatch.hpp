#pragma once
// Native speed from a portable binary (issue 26): each hot kernel marked HEXMPC_KERNEL is
// compiled for the baseline x86-64 (SSE2) and for AVX2, and the dynamic loader picks the clone the
// CPU supports once, at start-up (GCC's target_clones: an ifunc). flatten inlines every call the
// kernel makes (the model, the cost, Eigen's loops) into each clone, so a clone never calls code
// compiled for another target, and the copies of Eigen's templates that other translation units
// share stay baseline code. The kernels: the forward and backward sweeps (12a)-(12e)
// (solver/shooting_sweeps.hpp), GMRES's Arnoldi iteration (solver/gmres.hpp) and the stage-block
// preconditioner's factorisation (solver/stage_block_preconditioner.hpp).
//
// One result per input, whatever the CPU: the AVX2 clone leaves out FMA (x86-64-v3 has it). A
// fused multiply-add rounds once where the baseline rounds twice, and the paper's fragile settings
// then change outcome with the CPU (configs/paper/case4.json diverged with an x86-64-v3 clone and
// recovered without it; case7 the other way round); -ffp-contract=off does not prevent it, since
// GCC 12's SLP vectoriser still forms vfmsubadd there. Without FMA, wider vectors and VEX encoding
// change no bit (GCC reorders no floating-point sum without -ffast-math): the traces of the 25
// shipped scenarios are identical with either clone, and tests/solver/test_cpu_dispatch.cpp checks
// one run's final state against the baseline's bits. On by default (CMake HEXMPC_KERNEL_CLONES).
// The speed FMA buys is an opt-in: -DHEXMPC_KERNEL_FMA=ON clones for x86-64-v3 instead (about the
// -march=native build's speed, and the CPU's bits). A build for one CPU (-DHEXMPC_MARCH=..., which
// defines HEXMPC_SINGLE_TARGET and may use FMA) or another compiler compiles one copy.
#if defined(HEXMPC_KERNEL_CLONES_REQUESTED) && defined(__GNUC__) && !defined(__clang__) && \
    defined(__x86_64__) && !defined(HEXMPC_SINGLE_TARGET)
#if defined(HEXMPC_KERNEL_FMA_REQUESTED)
#define HEXMPC_KERNEL __attribute__((target_clones("arch=x86-64-v3", "default"), flatten))
#define HEXMPC_KERNEL_FMA 1
#else
#define HEXMPC_KERNEL __attribute__((target_clones("avx2", "default"), flatten))
#define HEXMPC_KERNEL_FMA 0
#endif
#define HEXMPC_KERNEL_CLONES 1
#else
#define HEXMPC_KERNEL
#define HEXMPC_KERNEL_CLONES 0
#define HEXMPC_KERNEL_FMA 0
#endif

namespace hexmpc::solver {

/// Which clone of the kernels this process runs: "avx2" (or "x86-64-v3" with HEXMPC_KERNEL_FMA)
/// or "x86-64" (the baseline) when they are cloned; "single target" when the build compiled one copy
/// (HEXMPC_MARCH, HEXMPC_KERNEL_CLONES off, or another compiler).
const char* kernel_target();

}  // namespace hexmpc::solver
