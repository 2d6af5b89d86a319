#pragma once
// fluid/Simd (private): the hot loops are compiled twice, for AVX2 and for the baseline
// x86-64 (SSE2), and the loader picks one per machine. AVX2 here does not include FMA,
// so both versions round every operation the same way: the wind is bit for bit the
// same whichever runs. Other compilers and targets get the plain function.
// (GCC 12 does not vectorise a loop inlined into a clone from a plain helper, so a
// templated kernel carries the attribute itself.)
// Not under ThreadSanitizer: the loader runs a clone's ifunc resolver before the TSan
// runtime is up, and the instrumented resolver crashes every program at load.
#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__) && !defined(__SANITIZE_THREAD__)
#define TAKO_FLUID_SIMD __attribute__((target_clones("avx2", "default")))
#else
#define TAKO_FLUID_SIMD
#endif
