// Plain versions of what the library computes in fused or blocked kernels, for the tests to hold
// the kernels to: each is the formula as the paper states it, one step after another.
#pragma once

#include "armature/hypotheses.h"
#include "armature/pyramid.h"
#include "armature/verify.h"

#include <vector>

namespace armature::reference {

// Stage 6 for every pair of parts (part_a < part_b), ordered by (part_a, part_b, t1, t2).
std::vector<Hypothesis> generate_hypotheses(const std::vector<Part>& parts, int num_frames,
                                            const HypothesesOptions& options);

// Stage 7: per pair (`hypotheses` grouped by pair, as generate_hypotheses orders them), the
// hypothesis of least inaccuracy() below ε_v (ties: the first), as a joint.
std::vector<Joint> verify_hypotheses(const std::vector<Part>& parts, const std::vector<Hypothesis>& hypotheses,
                                     const VerifyOptions& options);

// Δ(r1, r2) = dissimilarity() of each adjacent pair's signals: G_0's weights from its signals.
std::vector<double> base_dissimilarities(const Signals& signals,
                                         const std::vector<std::array<int, 2>>& adjacency);

// G_0 as extract() makes it: the dual graph of the relevant triangles, their signals and Δ.
PyramidInput base_of(const Trajectories& tracks, const Triangulation& tri, const FilterResult& filter,
                     int threads = 1);

}  // namespace armature::reference
