#pragma once

// WARMSTART_TARGET_CLONES before a function: GCC compiles it for AVX-512, AVX2 and the baseline,
// and the loader picks the widest the CPU has (x86-64 GCC only; elsewhere nothing). Only for
// code whose result is the same on every one of them: exact operations (min, max, copies), or
// arithmetic in a file compiled with -ffp-contract=off and a fixed order of operations.
//
// Sanitizer builds compile the baseline only. The clones are chosen by an ifunc resolver that
// the dynamic loader runs during relocation, before a sanitizer's runtime is set up; GCC
// instruments the resolver too, and under ThreadSanitizer that code crashes before main.
// WARMSTART_NO_TARGET_CLONES is defined by the build for every sanitizer and fuzz option
// (CMakeLists.txt); GCC's own __SANITIZE_THREAD__ / __SANITIZE_ADDRESS__ cover builds with
// -fsanitize flags of their own. The guard is checked by the `target_clones.guard` ctest.
// This is the only place a target_clones (or any ifunc) attribute may appear: the
// `target_clones.only_in_macro` ctest fails on any other.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && \
    !defined(__SANITIZE_THREAD__) && !defined(__SANITIZE_ADDRESS__) && \
    !defined(WARMSTART_NO_TARGET_CLONES)
#define WARMSTART_TARGET_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define WARMSTART_TARGET_CLONES
#endif
