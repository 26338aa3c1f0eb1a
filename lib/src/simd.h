// Hot loops compiled three times — AVX-512, AVX2 and baseline x86-64 — and picked when the
// library loads (GCC/Clang function multiversioning).
//
// Every clone rounds exactly like the others: the library is built with -ffp-contract=off (no
// fused multiply-add is introduced), the loops do the same IEEE operations lane by lane whatever
// the vector width, and reductions keep kLanes explicit partial results combined in one fixed
// order. The output therefore does not depend on the x86-64 CPU it runs on, nor on the thread
// count (tests/isa_probe.cc builds the library for each instruction set and compares). Beside the
// clones, std::sqrt is correctly rounded everywhere, and std::atan2 is reached only for 0/0 and
// overflow, whose results are exact.
#pragma once

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && !defined(ARMATURE_NO_CLONES)
#define ARMATURE_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define ARMATURE_CLONES
#endif

#include <cstring>

namespace armature::simd {

// Width of the explicit partial reductions: one AVX-512 register of doubles.
constexpr int kLanes = 8;

// kLanes doubles as one GCC/Clang vector: one AVX-512 register, two AVX2 or four SSE2 ones, the
// same lane-by-lane arithmetic on each. The helpers are inlined into each clone.
typedef double Vec __attribute__((vector_size(8 * kLanes)));
typedef long long VecBits __attribute__((vector_size(8 * kLanes)));  // comparison results, bits

#define ARMATURE_SIMD_INLINE inline __attribute__((always_inline))
ARMATURE_SIMD_INLINE Vec load(const double* p) {
  Vec v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
ARMATURE_SIMD_INLINE Vec broadcast(double x) { return Vec{} + x; }
ARMATURE_SIMD_INLINE Vec min(Vec a, Vec b) { return a < b ? a : b; }
ARMATURE_SIMD_INLINE Vec max(Vec a, Vec b) { return a > b ? a : b; }
// |a| by clearing the sign bit, as std::abs does (−0 becomes +0).
ARMATURE_SIMD_INLINE Vec abs(Vec a) { return (Vec)((VecBits)a & 0x7fffffffffffffffLL); }
#undef ARMATURE_SIMD_INLINE

// One term of the weighted mean y = (w_1·x_1 + w_2·x_2 + … + w_m·x_m) / d, elementwise over n
// doubles, the terms added from the left: the first term sets y, the last one also divides by d
// (a single term is both). One pass over y per term (simd.cc).
void mean_term(bool first, bool last, double w, const double* x, double d, int n, double* y);

}  // namespace armature::simd
