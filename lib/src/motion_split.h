// Stage 5b, step 0b (motion.h): splitting the pyramid's parts where two rigid motions explain
// them apart (motion_split.cc).
#pragma once

#include "armature/parts.h"
#include "armature/triangulate.h"
#include "armature/types.h"
#include "motion_fits.h"

#include <vector>

namespace armature::stage5b {

// The pyramid's parts split in two, and their halves again, wherever two rigid motions each
// explain their half within merge_scale times the local noise (the median over the
// triangles of their own rigid fit's residual) and move apart by more than merge_scale times
// their residual r, or one of the cuts their division started from moves apart by more than
// merge_scale times step 1b's pair scale (motion.h; e² = r² − w², `white2` = w²), or they turn
// about one joint (hinge_ratio, motion_fits.h) by more than noise would, unless one
// affine subspace explains the part within half the local noise (a body turning in depth). A
// half keeps the part's object and the triangles whose corners are all its own, and takes the
// next part id. Returns the number of splits; the same at any `threads`. With `judged`, only the
// parts it marks (and their halves) are judged; `root`, if given, is set to the part of the
// input each part is a piece of.
int split_parts(const Trajectories& tracks, const Triangulation& tri, double merge_scale, double white2, Complex origin,
                PartsResult* result, int threads, const std::vector<char>& judged = {},
                std::vector<int>* root = nullptr);

}  // namespace armature::stage5b
