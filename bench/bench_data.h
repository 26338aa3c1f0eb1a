// Seeded inputs for the benchmarks: articulated chains of any size, generated in-process.
#pragma once

#include "armature/parts.h"
#include "armature/types.h"

#include <cstdint>
#include <vector>

namespace armature::bench {

// `points` feature points spread evenly over a chain of `links` hinged links of aspect 200 : 60,
// sized so that there is one point per 100 px² (neighbours about 10 px apart, as a tracker
// spaces its corners) whatever the number of points, moving for `frames` frames with 0.5 px
// Gaussian noise.
Trajectories chain_tracks(int points, int frames, int links = 6, uint64_t seed = 1);

// `parts` rigid parts hinged in a chain (each joined to the previous), given directly as part
// frames: orientation signals and centroids over `frames` frames.
std::vector<Part> chain_parts(int parts, int frames, uint64_t seed = 1);

}  // namespace armature::bench
