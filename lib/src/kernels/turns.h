// The turn of a segment between frames, θ(t) = atan2(cross, dot), by a branch-free atan2 that
// vectorises, and the largest absolute difference of two signals: the inner loops of stage 3.
#pragma once

namespace armature::kernels {

// theta[t − begin] = θ(t) = atan2(cross, dot) of the segment from track a to track b (positions
// interleaved (x, y) per frame) between frames t − 1 and t, for begin ≤ t < end (begin ≥ 1).
// Within 2 ε relative of std::atan2, which it falls back to for a segment of length zero.
void turns(const double* a, const double* b, int begin, int end, double* theta);

// max_t |a[t] − b[t]| over t < n, in simd::reduce's fixed order.
double max_abs_difference(const double* a, const double* b, int n);

}  // namespace armature::kernels
