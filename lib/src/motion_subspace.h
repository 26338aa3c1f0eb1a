// Stage 5b, steps 2d–2f (motion.h): the parts' affine subspaces, after the planar rounds (not
// told) or on the grouping step 2c chose (told): restoring the pyramid's parts that the rounds
// left without a body, merging the pieces of one body, and each point and small piece to the
// subspace that explains it (motion_subspace.cc).
#pragma once

#include "armature/parts.h"
#include "armature/triangulate.h"
#include "armature/types.h"
#include "motion_fits.h"

#include <vector>

namespace armature::stage5b {

// What steps 2d (its restoring), 2e and 2f share, built once for them: the subspaces' decision
// frames, the points' Delaunay neighbours, the fewest points a subspace is fitted to and the
// noise per coordinate, σ² = s²/2.
struct SubspaceSetting {
  std::vector<int> sample;
  std::vector<std::vector<int>> neighbours;
  size_t fitted_least;
  double variance;
  SubspaceSetting(const Trajectories& tracks, const Triangulation& tri, double noise);
};

// 2d, first (not told): the pyramid's parts whose points the rounds left mostly without a body
// (unassigned, or in parts of fewer than c.fitted_least points, too few for a subspace) are
// restored, with those points, wherever their subspace's fit at c.sample leaves them at least
// half their freedom. Where a body turns in depth the planar rounds turn every point of it
// away and re-seed it in pairs, which no subspace can test; the pyramid's parts grew on its
// rigid triangles, and their subspaces can. Fewer points are no test of one body: a pyramid's
// part of five points across two sparse links, each of which the rounds gave a small part of
// its own, stays undone. The points the rounds gave to larger parts stay there. Returns the
// number restored.
int restore_parts(const std::vector<Part>& pyramid, const SubspaceSetting& c, bool rigid_frames,
                  PartsResult* result);

// 2d. Not told, once the rounds end: nearby parts that one affine subspace of no more
// dimensions than either's own explains better than two merge, each group charged per
// dimension its fit takes what that dimension takes from pure noise (penalised_residual, as in
// step 2c's choice among groupings); the pair that lowers the total most first, while one does.
// Under an affine camera the pieces of one body that turns in depth, which no planar rigid
// motion explains whole, lie in one subspace, and each spans it; two links hinged together, or
// two bodies moving apart, need more dimensions than either and stay apart. Returns the number
// of merges.
int merge_by_subspace(const Trajectories& tracks, const Triangulation& tri, double noise, Complex origin,
                      PartsResult* result, int threads);

// 2e. After 2d (not told), or on the grouping 2c chose (told): each point goes to the part
// whose affine subspace, at the dimension its charged residual picks (penalised_residual),
// explains its trajectory best among its own part's and its Delaunay neighbours' parts; the
// subspaces are refitted to the points they gained and lost until no point moves (k-subspaces,
// at most kRounds times). The planar
// rounds assigned each point by a rigid motion, which a body turning in depth or bending
// elastically only approximates, and near a boundary the wrong body's motion can fit better;
// its subspace describes the body's motion as it is. Only parts of at least five points have
// a subspace to offer (a subspace of dimension 3 holds any four), and the points of smaller
// parts stay where they are, so that a sparse link keeps its own. The points that the rounds
// left unassigned, which no nearby part's rigid motion explains within assign_scale · s, stay
// so: a subspace has more freedom than a rigid motion, and near a hinge the neighbouring
// link's explains them well enough, while the part's rigid frames (step 3) would follow them.
void assign_by_subspace(const Trajectories& tracks, const SubspaceSetting& c, size_t least, Complex origin,
                        PartsResult* result, int threads);

// 2f. Not told, after 2e: the parts too small for a subspace of their own (fewer than five
// points) and the unassigned points join the nearby part whose subspace explains them within
// assign_scale times the part's own points' median residual (freedom-corrected, `freedom`):
// where a body's motion is not a planar rigid one (it turns in depth), the rounds leave it in
// small pieces and loose points that no rigid motion explains within assign_scale · s, and its
// largest piece's subspace explains them as well as it explains its own points. A small part
// joins whole (every point within), the part that explains its worst point best. The joined
// parts refit their subspaces and the rest are offered again, until none joins (at most kRounds
// times). The scale is the part's own residual, not s: a sparse link next to another, or a
// point at a hinge, lies further from the neighbour's subspace than its points do.
void join_by_subspace(const Trajectories& tracks, const SubspaceSetting& c, double scale, size_t least, Complex origin,
                      PartsResult* result, std::vector<char>* joined, int threads);

}  // namespace armature::stage5b
