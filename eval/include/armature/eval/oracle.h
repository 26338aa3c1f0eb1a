// The oracle: the model a per-frame estimator could at best make from these tracks, given the
// true partition. It is what the joint error of a method is measured against (issue: "accuracy
// that holds beyond the scenes it was tuned on").
//
// Parts: the true parts, from the truth's point labels only (outliers and sliding points are
// unassigned). Part frames: for each part and frame t the least-squares rigid motion of its
// points from frame 0 (2D Kabsch: the rotation θ(t) = atan2(Σ p × q, Σ p · q) of the centred
// positions p at frame 0 and q at t, the translation the centroid m(t); fit_rigid_frames in
// armature/motion.h, which stage 5b uses too), over the part's tracks seen in every frame, as the
// methods have them (a part with fewer than 2 of those has no frames, and its joints are left out):
//     p_world(t) = m(t) + R(θ(t)) p_part,   p_part in frame-0 coordinates about m(0);
// then, when the part has tracks that miss frames, refitted to all of its tracks over the frames
// each is seen in, as the default's parts are (fit_part_frames, armature/motion.h).
// Joints: for each true joint (a, b) the local positions c_a, c_b that minimise
//     Σ_t ‖m_a(t) + R_a(t) c_a − m_b(t) − R_b(t) c_b‖²
// (linear least squares in four unknowns, the minimum-norm solution where two parts never turn
// relative to each other); its track is the mean of the two images, μ their largest distance.
// The tree is the true tree.
#pragma once

#include "armature/extract.h"
#include "armature/synth/truth.h"

namespace armature::eval {

// Throws Error when the truth is not of these tracks (frames, points).
Model oracle_model(const Trajectories& tracks, const synth::Truth& truth);

}  // namespace armature::eval
