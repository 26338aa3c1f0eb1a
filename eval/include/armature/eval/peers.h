// The peer methods as models: their groups (armature/ssc.h, armature/ransac.h) given joints and
// a tree by armature's joint stages (model_of_partition in armature/extract.h).
#pragma once

#include "armature/extract.h"

#include <cstdint>

namespace armature::eval {

enum class Peer { kSsc, kRansac };

// The peer told `groups` (ransac also takes 0: not told), seeded with `seed`; the joint stages
// run with `options`, whose thread count ssc uses too. timings.total is the whole wall clock.
Model peer_model(Peer peer, const Trajectories& tracks, int groups, uint64_t seed, const ExtractOptions& options);

}  // namespace armature::eval
