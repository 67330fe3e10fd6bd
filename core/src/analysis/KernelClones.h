#pragma once
// Hot loops of the analysis area are compiled for AVX2+FMA as well as the baseline and picked
// by the CPU at load time, so one binary is fast on new machines and still runs on old ones.
// Helpers called from a cloned function must be SEGUE_ALWAYS_INLINE so that each clone gets
// its own copy. Files using these are built with -fno-math-errno (sqrt vectorises) and
// -fno-trapping-math (float compares become selects); neither changes any result.

#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__)
#define SEGUE_KERNEL_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define SEGUE_KERNEL_CLONES
#endif
#if defined(__GNUC__)
#define SEGUE_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define SEGUE_ALWAYS_INLINE inline
#endif
