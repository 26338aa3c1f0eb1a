// Spectral clustering (Ng, Jordan & Weiss 2001), for the groupings that end in an affinity
// between points: ssc's (ssc.h) and the told default's ordered residual kernel (motion.cc).
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace armature {

// Labels 0..groups−1 of the n points of the symmetric, non-negative n × n `affinity`: the
// eigenvectors of the `groups` smallest eigenvalues of the normalised Laplacian
// I − D^{-1/2} W D^{-1/2}, their rows normalised, labelled by k-means (OpenCV, k-means++ seeding
// from `seed`, `attempts` restarts). 1 ≤ groups ≤ n.
std::vector<int> spectral_labels(const Eigen::MatrixXd& affinity, int groups, uint64_t seed, int attempts);

}  // namespace armature
