// Elementwise kernels shared by the stages.
#include "simd.h"

namespace armature::simd {

ARMATURE_CLONES void weighted_add(bool first, double w, const double* x, int n, double* y) {
  if (first) {
    for (int i = 0; i < n; ++i) y[i] = w * x[i];
  } else {
    for (int i = 0; i < n; ++i) y[i] += w * x[i];
  }
}

ARMATURE_CLONES void divide(double d, int n, double* y) {
  for (int i = 0; i < n; ++i) y[i] /= d;
}

}  // namespace armature::simd
