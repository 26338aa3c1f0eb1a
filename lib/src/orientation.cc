// Stage 3 — accumulated edge orientation O_e(t), triangle orientation O_r(t), Δ(r1, r2).
#include "armature/orientation.h"

#include "simd.h"

#include <algorithm>
#include <cmath>

namespace armature {

namespace {

constexpr double kTanPi8 = 0.41421356237309503, kPi = 3.141592653589793,
                 kPi2 = 1.5707963267948966, kPi4 = 0.7853981633974483;

// atan(z) = z + z·s·g(s), s = z², for |z| ≤ tan(π/8): g is the Chebyshev fit of degree 10 to
// (atan(√s)/√s − 1)/s on [0, tan²(π/8)], kAtanG[k] the coefficient of s^k. Against atan
// evaluated in 50 digits its error is below 0.7 ulp over the range (Horner's rule).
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

// theta[t] = θ(t) = atan2(cross, dot) of the segment from track a to track b, t = 1..F−1.
ARMATURE_CLONES void turns(const double* a, const double* b, int frames, double* theta) {
  int any_nan = 0;
  for (int t = 1; t < frames; ++t) {
    double cross, dot;
    cross_dot(a, b, t, &cross, &dot);
    theta[t] = atan2_octant(cross, dot);
    any_nan |= theta[t] != theta[t];
  }
  if (!any_nan) return;
  for (int t = 1; t < frames; ++t) {
    if (theta[t] != theta[t]) {  // a segment of length zero, or an overflow
      double cross, dot;
      cross_dot(a, b, t, &cross, &dot);
      theta[t] = std::atan2(cross, dot);
    }
  }
}

// out[0] = 0, out[t] = (θ1 + θ2 + θ3)(t) / 3: a triangle's mean increment.
ARMATURE_CLONES void mean_of_three(const double* t1, const double* t2, const double* t3,
                                   int frames, double* out) {
  out[0] = 0;
  for (int t = 1; t < frames; ++t) out[t] = (t1[t] + t2[t] + t3[t]) / 3.0;
}

ARMATURE_CLONES double max_abs_difference(const double* a, const double* b, int n) {
  double lane[simd::kLanes] = {};
  int t = 0;
  for (; t + simd::kLanes <= n; t += simd::kLanes) {
    for (int k = 0; k < simd::kLanes; ++k) {
      const double d = std::abs(a[t + k] - b[t + k]);
      lane[k] = d > lane[k] ? d : lane[k];
    }
  }
  double out = 0;
  for (; t < n; ++t) out = std::max(out, std::abs(a[t] - b[t]));
  for (double d : lane) out = std::max(out, d);
  return out;
}

const double* coordinates(const Trajectories& tracks, int point) { return tracks.track(point)->data(); }

}  // namespace

Eigen::VectorXd edge_orientation(const Trajectories& tracks, int a, int b) {
  Eigen::VectorXd o(tracks.num_frames);
  turns(coordinates(tracks, a), coordinates(tracks, b), tracks.num_frames, o.data());
  o[0] = 0;
  for (int t = 1; t < tracks.num_frames; ++t) o[t] += o[t - 1];
  return o;
}

Signals triangle_orientations(const Trajectories& tracks, const Triangulation& tri,
                              const std::vector<int>& triangles, int threads) {
  const int frames = tracks.num_frames, n = static_cast<int>(triangles.size());
  Signals out(frames, n);
  // Triangles go in groups whose running sums advance together, frame by frame: one sum alone
  // would wait on each addition before the next.
  constexpr int kGroup = 8;
  const int groups = (n + kGroup - 1) / kGroup;
#pragma omp parallel num_threads(threads)
  {
    std::vector<double> t1(frames), t2(frames), t3(frames);
#pragma omp for schedule(static)
    for (int g = 0; g < groups; ++g) {
      const int begin = g * kGroup, end = std::min(n, begin + kGroup);
      for (int k = begin; k < end; ++k) {
        const auto& v = tri.triangles[triangles[k]];
        const double *p0 = coordinates(tracks, v[0]), *p1 = coordinates(tracks, v[1]),
                     *p2 = coordinates(tracks, v[2]);
        turns(p0, p1, frames, t1.data());
        turns(p1, p2, frames, t2.data());
        turns(p0, p2, frames, t3.data());
        mean_of_three(t1.data(), t2.data(), t3.data(), frames, out.col(k).data());
      }
      for (int t = 1; t < frames; ++t) {
        for (int k = begin; k < end; ++k) out(t, k) += out(t - 1, k);
      }
    }
  }
  return out;
}

double dissimilarity(const Eigen::Ref<const Eigen::VectorXd>& s1,
                     const Eigen::Ref<const Eigen::VectorXd>& s2) {
  return max_abs_difference(s1.data(), s2.data(), static_cast<int>(s1.size()));
}

}  // namespace armature
