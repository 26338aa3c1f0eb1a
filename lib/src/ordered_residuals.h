// Told the number of groups, a grouping that is not built by merging pieces: the ordered residual
// kernel (Chin, Wang & Suter, "The Ordered Residual Kernel for Robust Motion Subspace
// Clustering", NIPS 2009), its hypotheses the affine subspaces of the image's neighbourhoods.
// Stage 5b (motion.cc) groups by it when told K under the affine model.
#pragma once

#include <Eigen/Core>

#include <vector>

namespace armature {

// The dimension of the affine subspaces fitted: a rigid body under an affine camera spans 3
// (motion.h), and one more takes up what the affine camera leaves out (perspective, a body's
// slight bending), which would otherwise send the points where it shows to another body.
constexpr int kRankedDim = 4;
// A hypothesis' points: the fewest that leave its fit freedom (kRankedDim + 1 fit any subspace
// exactly) with some to spare, and as few as that so that most neighbourhoods lie on one body.
// Chosen among 8, 10 and 12 on Hopkins (told, articulated and checkerboard, two / three groups:
// 1.9 / 1.6 and 2.2 / 3.8 %, 1.4 / 1.6 and 2.9 / 4.9 %, 1.2 / 1.6 and 3.0 / 5.7 % in the Python
// prototype over every frame; ssc 2.1 / 2.1 and 2.3 / 5.8 %).
constexpr int kRankedNeighbours = 8;
// Beyond this many points, a subset makes the hypotheses and the kernel (an n × n affinity and
// its eigenvectors); 300 instead lost Hopkins' three-group checkerboards 3.9 → 7.7 %.
constexpr int kRankedPoints = 500;

// The n points' trajectories are the columns of `y` (their coordinates at some frames, 2 per
// frame), `at` their image positions (any one frame). Each point's kRankedNeighbours nearest in
// the image make a hypothesis, their least-squares affine subspace of dimension kRankedDim; each
// point ranks the hypotheses by its residual, and two points are as similar as the share of
// their best-ranked hypotheses (a tenth of them, as the authors', but at most half a group's
// average share) that they have in common; spectral clustering (spectral.h) divides them into
// `groups`, and k-subspaces at kRankedDim refine that until no point moves. Of the spectral
// labels and their refinement, the grouping whose groups lie closer to affine subspaces of
// dimension 3 (a rigid body's) stands: the refinement can take a body's points into another
// group's spare dimension. Ranks, not residuals: no noise scale enters. Returns a label per
// point, 0 .. groups − 1 (a group may lose all its points to the others in the refinement), or
// −1 for every point when no group has more points than a subspace of kRankedDim holds. Of
// more than kRankedPoints points, every (n / kRankedPoints)-th makes the hypotheses and the
// kernel; the refinement labels all, and so do the spectral labels' groups' subspaces.
// The same for any `threads`. Needs 1 ≤ groups ≤ min(n, kRankedPoints).
std::vector<int> ranked_grouping(const Eigen::MatrixXd& y, const std::vector<Eigen::Vector2d>& at, int groups,
                                 int threads);

}  // namespace armature
