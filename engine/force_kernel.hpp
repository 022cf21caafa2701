// Which build of the force loop a run uses: the portable scalar loop (over contacts, the
// reference), or the chunked loop (every neighbour-list entry of a chunk computed without
// branches, then the contacts summed) compiled for AVX2 (4 doubles a vector) or AVX-512 (8).
// All compute each contact with the same arithmetic and sum in the same order, so they give
// bit-identical results (tests/test_force_kernels.cpp checks it). -ffp-contract=off: no multiply-add
// is fused in any of them.
#pragma once
#include <string>

// The targets the vector kernels are compiled for, and the loop hint that lets the compiler
// vectorise the chunk loop (no dependence between its iterations). Clang (the fuzz build) has
// no prefer-vector-width in a target string and no ivdep; the fuzz build needs no speed.
#if defined(__clang__)
#define REPOSE_TARGET_AVX2 __attribute__((target("avx2,fma")))
#define REPOSE_TARGET_AVX512 __attribute__((target("avx512f,avx512vl,avx512dq,fma")))
#define REPOSE_IVDEP
#else
#define REPOSE_TARGET_AVX2 __attribute__((target("avx2,fma")))
#define REPOSE_TARGET_AVX512 __attribute__((target("avx512f,avx512vl,avx512dq,fma,prefer-vector-width=512")))
#define REPOSE_IVDEP _Pragma("GCC ivdep")
#endif

namespace repose {

enum class ForceKernel { portable, avx2, avx512 };

// The fastest kernel this CPU runs, unless the environment says REPOSE_KERNEL=portable, avx2
// or avx512 (refused on a CPU without it).
ForceKernel default_force_kernel();
bool cpu_runs(ForceKernel kernel);
const char* kernel_name(ForceKernel kernel);

}  // namespace repose
