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

#include <algorithm>
#include <cmath>
#include <cstring>

namespace armature::simd {

// Width of the explicit partial reductions: one AVX-512 register of doubles.
constexpr int kLanes = 8;

// kLanes doubles as one GCC/Clang vector: one AVX-512 register, two AVX2 or four SSE2 ones, the
// same lane-by-lane arithmetic on each. The helpers are inlined into each clone.
typedef double Vec __attribute__((vector_size(8 * kLanes)));
typedef long long VecBits __attribute__((vector_size(8 * kLanes)));  // comparison results, bits

#define ARMATURE_SIMD_INLINE inline __attribute__((always_inline))
// load<Vec>(p): kLanes doubles from p; load<double>(p): *p. Kernels written once for both are
// the vector body and the scalar tail of a loop.
template <typename T>
ARMATURE_SIMD_INLINE T load(const double* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
ARMATURE_SIMD_INLINE Vec broadcast(double x) { return Vec{} + x; }
ARMATURE_SIMD_INLINE Vec min(Vec a, Vec b) { return a < b ? a : b; }
ARMATURE_SIMD_INLINE Vec max(Vec a, Vec b) { return a > b ? a : b; }
// The scalar ones are std's (which keep the first operand when the second is NaN).
ARMATURE_SIMD_INLINE double min(double a, double b) { return std::min(a, b); }
ARMATURE_SIMD_INLINE double max(double a, double b) { return std::max(a, b); }
// |a| by clearing the sign bit, as std::abs does (−0 becomes +0).
ARMATURE_SIMD_INLINE Vec abs(Vec a) { return (Vec)((VecBits)a & 0x7fffffffffffffffLL); }
ARMATURE_SIMD_INLINE double abs(double a) { return std::abs(a); }

// The one reduction of every kernel: combine(…combine(combine(init, x(begin)), x(begin + 1))…)
// over [begin, end), reordered for vectors in one fixed way: lane k of kLanes partial results
// (each starting at init) takes x(begin + k), x(begin + k + kLanes), …; the lanes are then
// combined into init in lane order, and the tail that fills no whole vector follows one by one.
// `x` is called as x(T{}, i) with T = Vec for kLanes elements from i and T = double for one;
// `combine` takes two Vecs or two doubles. The order does not depend on the vector width, so
// neither does the result.
template <typename Index, typename X, typename Combine>
ARMATURE_SIMD_INLINE double reduce(Index begin, Index end, double init, X x, Combine combine) {
  Vec lanes = broadcast(init);
  Index i = begin;
  for (; i + kLanes <= end; i += kLanes) lanes = combine(lanes, x(Vec{}, i));
  double out = init;
  for (int k = 0; k < kLanes; ++k) out = combine(out, lanes[k]);
  for (; i < end; ++i) out = combine(out, x(0.0, i));
  return out;
}
// The combinations, for both types.
struct Min {
  template <typename T>
  ARMATURE_SIMD_INLINE T operator()(T a, T b) const { return min(a, b); }
};
struct Max {
  template <typename T>
  ARMATURE_SIMD_INLINE T operator()(T a, T b) const { return max(a, b); }
};
struct Sum {
  template <typename T>
  ARMATURE_SIMD_INLINE T operator()(T a, T b) const { return a + b; }
};
#undef ARMATURE_SIMD_INLINE

// One term of the weighted mean y = (w_1·x_1 + w_2·x_2 + … + w_m·x_m) / d, elementwise over n
// doubles, the terms added from the left: the first term sets y, the last one also divides by d
// (a single term is both). One pass over y per term (simd.cc).
void mean_term(bool first, bool last, double w, const double* x, double d, int n, double* y);

}  // namespace armature::simd
