#pragma once

// WARMSTART_TARGET_CLONES before a function: GCC compiles it for AVX-512, AVX2 and the baseline,
// and the loader picks the widest the CPU has (x86-64 GCC only; elsewhere nothing). Only for
// code whose result is the same on every one of them: exact operations (min, max, copies), or
// arithmetic in a file compiled with -ffp-contract=off and a fixed order of operations.
//
// Sanitizer builds compile the baseline only. The clones are chosen by an ifunc resolver that
// the dynamic loader runs during relocation, before a sanitizer's runtime is set up; GCC
// instruments the resolver too, and under ThreadSanitizer that code crashes before main. The
// build defines WARMSTART_NO_TARGET_CLONES for each of its sanitizer and fuzz options
// (CMakeLists.txt: WARMSTART_SANITIZE, WARMSTART_TSAN, WARMSTART_FUZZ); GCC's own
// __SANITIZE_THREAD__, __SANITIZE_ADDRESS__ and __SANITIZE_HWADDRESS__ cover builds that pass
// those -fsanitize flags themselves (UndefinedBehaviorSanitizer alone defines no macro: such a
// build needs -DWARMSTART_NO_TARGET_CLONES). The `target_clones.guard` ctest checks this guard,
// and `target_clones.only_in_macro` that no other file uses multi-versioning.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && \
    !defined(__SANITIZE_THREAD__) && !defined(__SANITIZE_ADDRESS__) && \
    !defined(__SANITIZE_HWADDRESS__) && !defined(WARMSTART_NO_TARGET_CLONES)
#define WARMSTART_TARGET_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define WARMSTART_TARGET_CLONES
#endif
