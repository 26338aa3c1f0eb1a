// θ by a polynomial atan2 in octants; the max-abs-difference reduction.
#include "kernels/turns.h"

#include "kernels/simd.h"

#include <cmath>

namespace armature::kernels {
namespace {

constexpr double kTanPi8 = 0.41421356237309503, kPi = 3.141592653589793,
                 kPi2 = 1.5707963267948966, kPi4 = 0.7853981633974483;

// atan(z) = z + z·s·g(s), s = z², for |z| ≤ tan(π/8): g is the Chebyshev fit of degree 10 to
// (atan(√s)/√s − 1)/s on [0, tan²(π/8)], kAtanG[k] the coefficient of s^k (mpmath.chebyfit, 50
// digits). Evaluated by Horner's rule, z + z·s·g(s) is within 0.7 ulp of atan over the range;
// the whole of atan2_octant below is tested against std::atan2 (tests/orientation_test.cc).
constexpr double kAtanG[] = {
    -0.3333333333333333,  0.1999999999999552,  -0.14285714284666542, 0.11111111015256361,
    -0.09090904578123903, 0.07692183190826087, -0.06664511447381948, 0.0585814891280221,
    -0.0508544973794026,  0.03923165829558719, -0.01917688711906226};

// g(s) by Estrin's scheme: the powers s², s⁴, s⁸ and the pairs run side by side, a chain of
// five steps instead of Horner's ten.
inline double atan_g(double s) {
  const double s2 = s * s, s4 = s2 * s2, s8 = s4 * s4;
  const double q0 = kAtanG[0] + kAtanG[1] * s, q1 = kAtanG[2] + kAtanG[3] * s,
               q2 = kAtanG[4] + kAtanG[5] * s, q3 = kAtanG[6] + kAtanG[7] * s,
               q4 = kAtanG[8] + kAtanG[9] * s;
  const double r0 = q0 + q1 * s2, r1 = q2 + q3 * s2, r2 = q4 + kAtanG[10] * s2;
  return (r0 + r1 * s4) + r2 * s8;
}

// atan2(y, x) without branches, so that it vectorises: the angle of (|x|, |y|) is reduced to
// atan(z), |z| ≤ tan(π/8), by the octant — r = min/max of |x|, |y|, and for r > tan(π/8)
// atan(r) = π/4 + atan((r − 1)/(r + 1)), both in one division — then unfolded by the signs.
// NaN where x = y = 0 (0/0) or the operands are not finite: the caller falls back to std::atan2.
inline double atan2_octant(double y, double x) {
  const double ay = std::abs(y), ax = std::abs(x);
  const bool steep = ay > ax;
  const double num = steep ? ax : ay, den = steep ? ay : ax;
  const bool mid = num > kTanPi8 * den;
  const double z = (mid ? num - den : num) / (mid ? num + den : den), s = z * z;
  double a = z + z * s * atan_g(s);
  a = mid ? kPi4 + a : a;
  a = steep ? kPi2 - a : a;
  a = x < 0 ? kPi - a : a;
  return y < 0 ? -a : a;
}

// Cross and dot product of the segment a→b at frame t−1 with itself at t; positions are
// interleaved (x, y) per frame.
inline void cross_dot(const double* a, const double* b, int t, double* cross, double* dot) {
  const double ux0 = b[2 * t - 2] - a[2 * t - 2], uy0 = b[2 * t - 1] - a[2 * t - 1];
  const double ux1 = b[2 * t] - a[2 * t], uy1 = b[2 * t + 1] - a[2 * t + 1];
  *cross = ux0 * uy1 - uy0 * ux1;
  *dot = ux0 * ux1 + uy0 * uy1;
}

}  // namespace

ARMATURE_CLONES void turns(const double* a, const double* b, int begin, int end, double* theta) {
  int any_nan = 0;
  for (int t = begin; t < end; ++t) {
    double cross, dot;
    cross_dot(a, b, t, &cross, &dot);
    theta[t - begin] = atan2_octant(cross, dot);
    any_nan |= theta[t - begin] != theta[t - begin];
  }
  if (!any_nan) return;
  for (int t = begin; t < end; ++t) {
    if (theta[t - begin] != theta[t - begin]) {  // a segment of length zero, or an overflow
      double cross, dot;
      cross_dot(a, b, t, &cross, &dot);
      theta[t - begin] = std::atan2(cross, dot);
    }
  }
}

ARMATURE_CLONES double max_abs_difference(const double* a, const double* b, int n) {
  return simd::reduce(0, n, 0.0, [a, b](auto type, int t) {
    using T = decltype(type);
    return simd::abs(simd::load<T>(a + t) - simd::load<T>(b + t));
  }, simd::Max{});
}

}  // namespace armature::kernels
