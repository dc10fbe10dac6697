#pragma once

// WARMSTART_TARGET_CLONES before a function: GCC compiles it for AVX-512, AVX2 and the baseline,
// and the loader picks the widest the CPU has (x86-64 GCC only; elsewhere nothing). Only for
// code whose result is the same on every one of them: exact operations (min, max, copies), or
// arithmetic in a file compiled with -ffp-contract=off and a fixed order of operations.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define WARMSTART_TARGET_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define WARMSTART_TARGET_CLONES
#endif
