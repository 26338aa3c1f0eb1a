// Sparse Subspace Clustering (Elhamifar & Vidal, "Sparse Subspace Clustering: Algorithm, Theory,
// and Applications", PAMI 2013), the peer that motion segmentation is measured against. Each
// point's trajectory y_i (its 2F coordinates) is written as an affine combination of the others,
// sparse by the Lasso
//     min ‖C‖₁ + (λ/2) ‖Y − YC‖²_F   subject to 1ᵀC = 1ᵀ, diag(C) = 0,
// λ = α / min_i max_{j≠i} |y_iᵀ y_j|, solved by ADMM (penalty ρ = α) until the constraints hold
// to `tolerance` or after `max_iterations`, as the authors' code does. The coefficients are
// thresholded per column (the largest keeping a fraction `keep` of its ℓ1 mass), normalised by
// each column's largest, symmetrised into an affinity W = |C| + |C|ᵀ; spectral clustering then
// takes the eigenvectors of the `groups` smallest eigenvalues of the normalised Laplacian
// I − D^{-1/2} W D^{-1/2}, normalises their rows, and k-means (OpenCV, k-means++ seeding from
// `seed`, `attempts` restarts) labels them. It needs the number of groups.
#pragma once

#include "armature/types.h"

#include <cstdint>
#include <string>
#include <vector>

namespace armature {

struct SscOptions {
  double alpha = 800;        // the authors' setting for Hopkins 155
  double tolerance = 2e-4;   // of max |Z − C| and max |1ᵀZ − 1ᵀ|
  int max_iterations = 200;
  double keep = 0.7;         // the authors' ρ of thrC
  int attempts = 20;         // k-means restarts
  uint64_t seed = 1;
};

// Labels 0..groups−1, one per point. Throws Error unless 1 ≤ groups ≤ the number of points.
// The same for any `threads` (0: every core).
std::vector<int> ssc_labels(const Trajectories& tracks, int groups, const SscOptions& options = {},
                            int threads = 0);

}  // namespace armature
