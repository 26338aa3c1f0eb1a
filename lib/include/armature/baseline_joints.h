// The paper's second baseline (Sec. 5, Fig. 4): points of articulation from single triangles.
//
// A triangle whose two edges keep their lengths (Δ(e) below the filter's threshold, filter.h)
// while the third does not turns about the vertex the two rigid edges share: the baseline takes
// that vertex as a point of articulation between the parts of the triangle's other two vertices,
// where both have a part and the parts differ. It judges each triangle alone, which is what the
// paper shows it to get wrong (too many points, in the wrong places); the method's joints come
// from hypotheses and their verification over every frame (hypotheses.h, verify.h) instead.
#pragma once

#include "armature/filter.h"
#include "armature/parts.h"
#include "armature/triangulate.h"
#include "armature/types.h"
#include "armature/verify.h"

#include <vector>

namespace armature {

// One joint per (pair of parts, vertex), ordered by (part_a, part_b, vertex): its track is the
// vertex's own, its local positions the vertex's frame-0 position in each part's frame, and μ
// as joint_track() measures it for those positions. `part_of_point` gives each point's part
// (−1: none); the parts have frames.
std::vector<Joint> triangle_joints(const Trajectories& tracks, const Triangulation& tri, const FilterResult& filter,
                                   const std::vector<Part>& parts, const std::vector<int>& part_of_point);

}  // namespace armature
