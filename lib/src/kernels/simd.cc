// Elementwise kernels shared by the stages.
#include "simd.h"

namespace armature::simd {

ARMATURE_CLONES void mean_term(bool first, bool last, double w, const double* x, double d, int n,
                               double* y) {
  if (first && last) {
    for (int i = 0; i < n; ++i) y[i] = w * x[i] / d;
  } else if (first) {
    for (int i = 0; i < n; ++i) y[i] = w * x[i];
  } else if (last) {
    for (int i = 0; i < n; ++i) y[i] = (y[i] + w * x[i]) / d;
  } else {
    for (int i = 0; i < n; ++i) y[i] += w * x[i];
  }
}

}  // namespace armature::simd
