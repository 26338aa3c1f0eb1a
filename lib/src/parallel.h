// How many threads a parallel region gets for a given amount of work.
#pragma once

#include <cstdint>

namespace armature {

// Starting and joining a second thread costs about 5 µs on the 2-core machines this is measured
// on, the time to stream some 64k doubles: a region with less work than that runs on one thread.
// The work is counted in doubles read or written (or in items of like cost). Results never depend
// on the count.
constexpr int64_t kParallelWork = int64_t{1} << 16;

inline int threads_for(int64_t work, int threads) { return work >= kParallelWork ? threads : 1; }

}  // namespace armature
