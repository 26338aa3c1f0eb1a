// Stage 3 for many triangles at once: O_r(t) of each, in blocks that stay in cache, and Δ of
// pairs of them while their signals are in cache.
#pragma once

#include "armature/orientation.h"

namespace armature::kernels {

// What triangle_orientations() returns, computed block by block (triangle_signals.cc says how);
// `pairs` are checked by the caller. The result does not depend on `threads`.
TriangleSignals blocked_triangle_signals(const Trajectories& tracks, const Triangulation& tri,
                                         const std::vector<int>& triangles,
                                         const std::vector<std::array<int, 2>>& pairs, int threads);

}  // namespace armature::kernels
