// Hot loops compiled three times — AVX-512, AVX2 and baseline x86-64 — and picked when the
// library loads (GCC/Clang function multiversioning).
//
// Every clone rounds exactly like the others: the library is built with -ffp-contract=off (no
// fused multiply-add is introduced), the loops do the same IEEE operations lane by lane whatever
// the vector width, and reductions keep kLanes explicit partial results combined in one fixed
// order. The output therefore does not depend on the CPU it runs on, nor on the thread count.
#pragma once

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && !defined(ARMATURE_NO_CLONES)
#define ARMATURE_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define ARMATURE_CLONES
#endif

namespace armature::simd {

// Width of the explicit partial reductions: one AVX-512 register of doubles.
constexpr int kLanes = 8;

}  // namespace armature::simd
