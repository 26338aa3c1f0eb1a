// Stage 5b — parts by rigid motion (beyond the paper; off in ExtractOptions::paper()).
//
// The pyramid groups triangles by their orientation signals, whose noise grows as triangles
// shrink: how finely it splits a body depends on the point density. This stage judges parts by
// what makes them parts, one rigid motion of their points, on a scale taken from the data.
//
// Each part P has, per frame t, the least-squares rigid motion (rotation R_t, translation) that
// carries its labelled points from frame 0 to frame t (Kabsch in 2D: the rotation is the
// argument of Σ conj(x̃_i(0)) x̃_i(t), x̃ centred). A point's residual under P is the RMS over
// frames of the distance between its position and P's motion applied to its frame-0 position:
//     e_i(P) = sqrt(mean_t ‖R_t (x_i(0) − x̄(0)) + x̄(t) − x_i(t)‖²).
// The noise scale s is the median of e_i(own part) over each object's labelled points (the
// filter's objects), then the upper median over objects: tracker and elastic noise as the parts
// see it, in pixels, whatever the density, length or amplitude; per object, so that one object
// tracked far more precisely than the others (a still background, thousands of KLT tracks at
// 0.02 px) does not set the scale for the bodies in front of it. Only the parts of at least
// min_triangles triangles (the parts the method keeps) speak for their object: one fragment of
// a triangle whose points straddle a hinge, an object of its own, was otherwise one of two votes
// and the larger. Each
// part's fit for it is robust: least trimmed squares (refitted three times to the half of its
// points that fit best, Rousseeuw's C-steps), then reweighted (refitted twice to its points
// within twice their median residual), so that a pyramid part across a hinge, which fits neither
// link, measures the noise of the link with most of its points rather than the hinge's turn, and
// a point the tracker lost does not drag it.
//
// That is the planar model (motion_model planar, the default). The affine model (motion_model
// affine) is for bodies that turn in depth: under an affine camera a rigid body's trajectories,
// as vectors of their 2F coordinates, span an affine subspace of dimension 3 (Tomasi & Kanade),
// and a part's fit is the least-squares such subspace of its points' trajectories (mean and
// principal directions, on at most 32 evenly spaced frames); e_i is the RMS per frame of the
// distance to it, corrected for the fit leaving (n − 4)(2F − 3) of the 2nF coordinates free, and every step
// below reads it in place of the rigid fit's. It is not the default: elastic deformation of
// planar links fits it better than a rigid motion too, and one subspace of dimension 3 holds
// two hinged planar links nearly as well as one, so it merges across hinges. The part frames
// (step 3) are rigid fits under either model.
//
// 0. Seeds (with rigid_frames). The points in no relevant triangle that the triangulation's rigid
//    edges (Δ(e) below the filter's threshold) join make new parts of no triangles and at least
//    as many points as the model can fit with some freedom left (two planar, five affine): a
//    thin or sparsely tracked link whose triangles all reach across to another body gets a part.
// 0b. Splitting (the planar model, with rigid_frames), before s is measured. Where hinged links
//    move apart by less than the filter's ε_r the pyramid takes them as one part, whose fit then
//    measures the hinge's turn as s, and merging at a multiple of that keeps them one (a rigid
//    chain at a quarter of the joints' usual swing: one part for four links). So each of the
//    pyramid's parts of at least 8 points is divided between two rigid motions (from the cuts
//    of its frame-0 positions across its principal axis at the quartiles and the median, each
//    point to the motion that explains it better until none moves; the division of least
//    residual) and split in two where each half's median residual under its own motion is
//    within merge_scale times the local noise — the median over the triangles of the residual
//    of their three points under their own rigid fit, which few hinges inflate — and the
//    halves would not merge: the two motions' excess d (step 1) is more than merge_scale · r, r
//    the larger half's median residual, or one of the three cuts as it is, before any point
//    moves, has halves whose excess is more than merge_scale · min(r, √(e² + 1.5 w² / h)) at
//    its h, e² = r² − w² and w as in step 1b. At r alone two rigid links whose hinge turns by
//    less than their noise stayed one part, though their pieces move apart by far more than
//    white noise moves two pieces of one body (the finger at a quarter of its swing without
//    elastic noise: one part for three, 46.8 % misclassified; a 4-link chain of another
//    generator at 0.1 rad: s 1.4 px on links of 0.95). The cut, not the division, is judged
//    at that scale: moving each point to the motion that fits it better picks, under noise
//    alone, the division whose motions differ most (a 6-link chain of rigid links under white
//    noise: 16 false splits, 18 parts after step 1b for 6). The halves are offered again. Not where one affine subspace of dimension 3 explains
//    the part's points within half the local noise: planar tracker noise leaves an affine fit
//    about 1/√2 of the triangles' residual (the rigid fit carries the frame-0 noise too), so a
//    part that the subspace explains much better than that is a body turning in depth, whose
//    planar misfit is not noise and whose halves a planar motion each would part (of Hopkins'
//    92 candidates 89 are below 0.5; the simulator's scenes 0.69–1.08). A half keeps the part's
//    object and the triangles whose corners are all its own.
// 1. Merging. Two nearby parts are one rigid body when one motion explains both nearly as well
//    as two: their excess
//        d(A, B) = sqrt(Σ_t [SSR_t(A ∪ B) − SSR_t(A) − SSR_t(B)] / (F · n_A n_B / (n_A + n_B)))
//    (SSR_t the sum of squared residuals of the rigid fit at frame t) is the RMS relative
//    displacement of the two motions over the parts' points, pixels. The pair of least d merges
//    while d ≤ merge_scale · s, one pair at a time (ties: the lower part ids). Nearby: they
//    share a triangulation edge, or touch one component of unassigned points, or share such a
//    neighbour (a link that another body crosses in the image shows as pieces on either side of
//    it, and a few unassigned points must not part two pieces of a thin link); the merged part
//    carries the union of the triangles and the triangle-weighted mean of the orientation
//    signals, as the pyramid's contraction would.
//    The pyramid's parts come in whatever their size (PartsOptions::min_triangles applies to
//    the merged parts), so that small fragments of a body join it instead of being lost.
// 2. Assignment. Every point goes to the part, among its own and those of its Delaunay
//    neighbours, whose motion explains it best (least e_i), if e_i ≤ assign_scale · s; else it is
//    unassigned (an outlier, or a point no nearby part moves like). This is repeated with the
//    labels found until none changes, so that assigned points carry their parts' candidacy to
//    their neighbours. A part left without points is dropped. Each part's motion here is robust
//    as for s, reweighted to its points within assign_scale · s.
// 2b. Re-seeding (with rigid_frames). A part that the pyramid took across two bodies keeps the
//    one its motion follows and turns the other's points away. The unassigned points are
//    grouped as step 1 merges parts, from one point each (Delaunay neighbours, d ≤ merge_scale ·
//    s, each merge fitting the whole group; for two points d is about the RMS change of their
//    distance), and every group of at least the model's fewest points becomes a part as in
//    step 0 (whether it is a body, the next round's assignment decides, as for every part).
//    Rigid edges would not do here: a chain of them, each nearly rigid, crosses hinges, and ε_r
//    is a length in pixels, not the data's noise. The affine model, whose fit needs five points,
//    keeps step 0's rigid edges. Then every part's motion is
//    refitted to its points and steps 1, 2 and 2b run again, until a round leaves the parts as it
//    found them (at most 8 rounds). s is not re-measured.
// 1b. Not told, under the planar model, once the rounds end: they run again from the pyramid's
//    parts with step 1's test (and 2b's grouping) at each pair's size,
//        d ≤ merge_scale · min(s, √(e² + 1.5 w² / h)),   h = n_A n_B / (n_A + n_B).
//    w is the residual that white tracker noise leaves a point under a rigid fit from frame 0
//    (2σ, σ per coordinate), measured from the third differences in time of the Delaunay edges
//    (a body's translation and an elastic field smooth in time drop out of them): the smaller of
//    the scale of their vectors' and of their lengths' (on edges at least 3 w long), for the
//    vectors keep a fast turn (a Box2D chain's distal links: 0.78 px without noise) and a
//    length varies less than the noise on an edge as short as the noise; e² = max(s, s′)² − w² is the rest, s′ the scale measured on the parts the
//    first rounds found (the links' scale: the pyramid's small patches of dense tracks fit away
//    part of an elastic field, and e must be the field between pieces of a link); a found part
//    that holds two of step 0b's pieces of one pyramid's part (4 points each or more) is
//    measured for s′ as step 0b splits it (the rounds merge at merge_scale · s, and two rigid
//    links whose hinge turns by less, which step 0b parted at the pair scale, set e at their
//    merged fit's residual otherwise: a 4-link chain at a tenth of the simulator's swing, 2 parts
//    and 50 % misclassified; 4 parts and 0 % so). Under white
//    noise alone two pieces of one body move apart by about √(1.5 / h) · w (the union's fit has
//    three freedoms a frame fewer, each taking 2σ², over h points), and d ≤ merge_scale · s does
//    not see their size: where tracker noise is most of s it merged links whose hinges turn by
//    less (the human at σ 2 px: 23.9 % misclassified; 6.5 % after 1b). The test never merges what
//    the first one parts; it is skipped where it is the first one at every pair (h ≤ n / 4), as
//    where tracker noise is far below s (on Hopkins it changes no grouping).
// 2c. Told the number of parts K (extract's `groups`), once the rounds end: while there are more
//    than K parts, the pair whose merge adds least to the total residual (d² n_A n_B / (n_A + n_B),
//    Ward's criterion) merges, adjacent or not and whatever d; then every
//    point goes to the part, among all, whose motion explains it best, however far (no point
//    is unassigned: a method told K labels every point). Fewer than K parts stay as they are.
//    This step is under the affine model whenever every part has the five points its fit needs
//    (else under the rounds' model): which K groups explain the points best is the question,
//    and a rigid body that turns in depth is one affine subspace, where no planar rigid motion
//    explains it. The merging is greedy and a wrong early merge stays, so steps 1–2c run from
//    nine scales, merge_scale and assign_scale times 2^(k/2) for k in [−4, 4], each from the
//    pyramid's parts, and the grouping that explains the points best stands: among those with
//    the most parts and the fewest points unassigned, under the affine model if it fits every
//    part of one of them (those it cannot fit are then out), the least sum over groups of
//        min over d ≤ 3 of  SSR_d + d · σ² (√n + √D)²
//    (SSR_d the residual of the group's n trajectories, D coordinates each, about their best
//    subspace of dimension d; σ² = s²/2 the noise per coordinate; σ² (√n + √D)² the largest
//    eigenvalue pure noise gives an n × D scatter, the Marchenko–Pastur edge, so what a fitted
//    dimension takes from noise alone), else the least total residual under the planar model.
//    Charging each dimension keeps a group that spans fewer than 3 (a translating or planar
//    body) from soaking up another body's points in its spare one.
//    The ordered residual kernel's grouping (Chin, Wang & Suter 2009; lib/src/
//    ordered_residuals.h), global where the merging is greedy, is a tenth candidate (with
//    rigid_frames): each point's nearest neighbours in the image fit an affine subspace of
//    dimension 4, points are alike as the share of their best-ranked such hypotheses they have
//    in common, spectral clustering gives K groups and k-subspaces refine them; the refinement
//    stands unless the spectral groups lie closer to subspaces of dimension 3 (a rigid body's).
//    It is held to the merged candidates: it is considered only where those with the most parts
//    and fewest points unassigned among the nine have K parts, none unassigned, and the affine
//    model judges them (where the merging of a sparse scene leaves fewer parts, or a part too
//    sparse for an affine fit, a missing link is no reason to take another grouping), and it
//    stands where it costs less than the chosen one of the nine by the same sum, or leaves less
//    total planar residual (the merging is greedy in that residual: a grouping with less of it
//    is one the merging missed). Two hinged planar links span one subspace of dimension 4, and
//    the kernel's grouping of a planar chain can mix them; a merged grouping then costs less
//    under both. The sum is of squares: on a three-link chain told two with one point wandering
//    20 px a frame, where that point lands makes the kernel's grouping (merging the hinged pair
//    that moves apart more) the cheaper.
//    Under the affine model (`model` kAffine, with rigid_frames), told K, the kernel's grouping
//    is the grouping, without the merging; then step 3.
// 2d. Not told, once the rounds end. First, each of the pyramid's parts whose points the rounds
//    left mostly (more than half) without a body, unassigned or in parts of fewer than five
//    points, is restored with those points, wherever they are enough that a subspace fitted to
//    them keeps at least half their freedom (n D ≤ 2 (n − 1 − d)(D − d), d = 3; 9 points at 32
//    frames): where a body turns in depth the planar rounds can turn every point of it away and
//    re-seed it in pairs, which no subspace can test, while the pyramid's parts grew on its
//    rigid triangles. Then two nearby parts merge when one affine subspace of no more
//    dimensions than either's own (its d above) explains their points at a lower charged cost
//    (the sum above) than two, the pair that lowers it most first, while one does; only parts
//    of at least five points (a subspace of dimension 3 holds any four). Under an affine camera
//    the pieces of one body that turns in depth, which no planar rigid motion explains whole,
//    lie in one subspace that each spans; two links hinged together span more than either (a
//    planar link spans 2, the pair up to 4), and so do two bodies moving apart, and stay apart.
//    The points keep their labels (the pieces' union is the part).
// 2e. After 2d (not told), and on the merged grouping 2c chose (told; not on the kernel's,
//    an assignment of every point already): k-subspaces. Each part of at least five points is
//    fitted its affine subspace at the dimension d ≤ 3 of least charged cost (as in 2c), and
//    each point of such a part goes to the subspace that explains its trajectory best (least
//    RMS distance over the frames) among its own part's and its Delaunay neighbours' parts; the
//    subspaces are refitted and the points reassigned until none moves (at most 8 times). A planar rigid motion only approximates a body that turns in depth or
//    bends, and near a boundary the wrong one can fit a point better; its subspace describes
//    the motion as it is. Points of smaller parts stay (a sparse link keeps its own), and so do
//    the unassigned ones: a subspace has more freedom than a rigid motion, and near a hinge the
//    neighbouring link's explains them well enough to drag the part's frames. Told, it runs on
//    the merged grouping 2c chose (whose assignment fitted each group once, to the points of
//    its merged parts); should it leave a part too few points to stay, the told number stands
//    and 2c's grouping with it.
// 2f. Not told, after 2e: the parts of fewer than five points and the unassigned points join
//    the nearby part (a Delaunay neighbour's) whose subspace explains them within assign_scale
//    times the median residual of that part's own points under it (corrected for the fit's
//    freedom); a small part joins whole, every point within, the part that explains its worst
//    point best. The parts that gained refit their subspaces and the rest are offered again,
//    until none joins (at most 8 times). Where a body turns in depth, the rounds leave it in
//    small pieces and loose points that no rigid motion explains within assign_scale · s, and
//    its largest piece's subspace explains them as well as its own points; a sparse link beside
//    another, or a point at a hinge, lies farther from the neighbour's subspace than that
//    subspace's own points do, and stays. The points joined so are in the part but do not
//    frame it (step 3): no rigid motion explained them.
// 3. Frames (rigid_frames). Each part's frame at t becomes its points' least-squares rigid
//    motion: origin at their centroid x̄(t), angle the rotation's, unwrapped from frame to frame
//    (0 at frame 0), instead of stage 5's centroid of triangle vertices and mean triangle
//    orientation. Points beyond assign_scale · s are not in the part, so none drags the fit,
//    and those step 2f joined are not among the part's frame points.
//    The joints' local positions are in these frames.
#pragma once

#include "armature/filter.h"
#include "armature/parts.h"
#include "armature/settings.h"
#include "armature/triangulate.h"
#include "armature/types.h"

#include <string>
#include <vector>

namespace armature {

// What one rigid body's motion is in the image (see motion_fits.h's models).
enum class MotionModel { kPlanar, kAffine };

struct MotionOptions {
  bool enabled = true;       // false: the pyramid's parts as they are (the paper)
  MotionModel model = MotionModel::kPlanar;
  // Multiples of the noise scale s. A relative motion of merge_scale · s between two parts'
  // rigid fits is the most that still counts as one body; a point farther than assign_scale · s
  // from every nearby part's motion is unassigned. Range (0, 100].
  double merge_scale = 3;
  double assign_scale = 4;
  // Part frames from the rigid fits (step 3); false keeps stage 5's frames of the merged parts.
  bool rigid_frames = true;

  std::string validate() const;
};

// The names of MotionModel's values, in its order: "planar", "affine".
const std::vector<std::string>& motion_model_names();

// motion_groups, merge_scale, assign_scale, motion_model, rigid_frames.
const SettingsTable<MotionOptions>& motion_settings();

struct MotionResult {
  double noise = 0;  // s, pixels
  double white = 0;  // w, pixels: the residual white tracker noise leaves a point (steps 0b and 1b; planar)
  int merges = 0;
};

// Rewrites `parts` (merged, relabelled, ids renumbered in the order of each part's lowest
// former id). Does nothing when !options.enabled. The result does not depend on `threads`.
// Parts of fewer than `min_triangles` triangles after merging are dropped before assignment.
// `told` > 0 is the number of parts when known (step 2c).
MotionResult group_by_motion(const Trajectories& tracks, const Triangulation& tri,
                             const FilterResult& filter, const MotionOptions& options,
                             int min_triangles, PartsResult* parts, int threads = 1, int told = 0);

// A part's frames from its points' least-squares rigid motion from frame 0 (step 3): the
// centroid of `points` at every frame, and the rotation's angle unwrapped from frame to frame, 0
// at frame 0 (0 throughout for a single point). `points` is not empty.
void fit_rigid_frames(const Trajectories& tracks, const std::vector<int>& points, Part* part);

// One point's track: point `index` of `tracks`, which may miss frames.
struct TrackRef {
  const Trajectories* tracks = nullptr;
  int index = 0;
};

// The frames extract() gives a part of these tracks: fit_rigid_frames of those seen in every
// frame (which are of one Trajectories), then, when some miss frames, refitted to them all over
// the frames each is seen in. The refit alternates three times: each track's position in the
// part's frame is the mean, over the frames it is seen in, of its image under the current frames
// (to_part); each frame's pose is then the least-squares rigid motion (2D Kabsch) that carries
// the positions of the tracks seen in that frame onto their images, its angle unwrapped from the
// previous frame's. The second and third rounds fit only the tracks within twice the median RMS
// residual of the round before (as stage 5b's robust fits reweight). The complete tracks' frames
// set the convention (origin near their centroid, angle near 0 at frame 0); a frame with fewer
// than two tracks seen keeps their pose. The oracle's parts and the Python model's poses are
// framed so too. At least one of `points` is seen in every frame.
void fit_part_frames(const std::vector<TrackRef>& points, Part* part);

// fit_part_frames' refit from the part's current frames, for a part found from tracks complete
// over only some frames (posed() false elsewhere): a track's position in the part is its mean
// over the frames where it is seen and the part has a pose, and a frame without a pose gets one
// where 2 tracks with such a position are seen, so the frames reach as far as the tracks carry
// them. Each of `points` is seen where the part has a pose in at least one frame, or is left out
// until a round gives it one.
void extend_part_frames(const std::vector<TrackRef>& points, Part* part);

}  // namespace armature
