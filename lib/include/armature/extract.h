// The whole method: trajectories → rigid parts, joints, kinematic tree.
//
// extract() only composes the stages, each in its own header:
//   triangulate → filter → orientation → pyramid → parts → hypotheses → verify → tree.
#pragma once

#include "armature/filter.h"
#include "armature/hypotheses.h"
#include "armature/motion.h"
#include "armature/parts.h"
#include "armature/pyramid.h"
#include "armature/settings.h"
#include "armature/types.h"
#include "armature/tree.h"
#include "armature/verify.h"

#include <Eigen/Core>

#include <array>
#include <string>
#include <vector>

namespace armature {

struct ExtractOptions {
  FilterOptions filter;
  PyramidOptions pyramid;
  PartsOptions parts;
  MotionOptions motion;
  HypothesesOptions hypotheses;
  VerifyOptions verify;
  TreeOptions tree;
  // Worker threads for the parallel stages; 0: every core. The model does not depend on it.
  // Range [0, 256].
  int num_threads = 0;

  // The paper-faithful method with its settings for the synthetic sequence (Table 1, sequence
  // 3): ε_r = 15 px, ε_a = 0.4 rad, ε_v = 20 px, W = 20, the MST contrast pyramid (α = 1) and
  // every part kept. The defaults share the thresholds but raise ε_r with the tracks' noise
  // (FilterOptions::adaptive), group with the part-signal criterion (α = 2) and drop parts of
  // fewer than 4 triangles; results/sweep_noise.md compares the two.
  static ExtractOptions paper();

  // Empty when valid, else every violated constraint, one per line, each naming its setting.
  std::string validate() const;
};

// Every setting of the extraction, in the order of the stages, then `threads` (which does not
// change the model): eps_r, adaptive_eps_r, criterion, alpha, threshold, min_triangles,
// motion_groups, merge_scale, assign_scale, motion_model, rigid_frames, eps_a, windows, eps_v,
// refine_joints, tree_joints, threads.
const SettingsTable<ExtractOptions>& extract_settings();

// The model, with point ids as in the input (not indices).
struct ModelPart {
  int id = 0;
  int object = 0;
  std::vector<int> points;                    // point ids labelled with this part
  std::vector<std::array<int, 3>> triangles;  // point-id triples
  // Frame intervals [first, last] in which it has a frame (Part::posed: where at least 2 of the
  // tracks it is framed by are seen); empty when not known (another program's model). Every part
  // extract() and model_of_partition() give has a frame in some frame, so theirs is never empty.
  std::vector<std::array<int, 2>> seen;
};

struct ModelJoint {
  std::array<int, 2> parts{};          // part ids, ascending
  double inaccuracy = 0;               // μ, pixels
  Eigen::Vector2d local_a, local_b;    // the joint in each part's frame, pixels
  std::vector<Eigen::Vector2d> track;  // image position per frame, pixels
  std::vector<std::array<int, 2>> seen;  // frame intervals in which both its parts are seen
};

struct Model {
  int frames = 0;
  int num_points = 0;
  int num_objects = 0;
  ExtractOptions options;
  double length_noise = 0;         // the filter's estimate of per-frame length noise, px
  double relevance_threshold = 0;  // the ε_r the filter used, px
  double motion_noise = 0;         // the noise scale s of stage 5b (motion.h), px; 0 when off
  int motion_merges = 0;           // parts merged by stage 5b
  std::string motion_model;        // the model stage 5b used, "planar" or "affine"; empty when off
  int groups = 0;                  // the number of parts extract() was told; 0: not told
  std::vector<ModelPart> parts;
  std::vector<ModelJoint> joints;
  std::vector<std::array<int, 2>> tree;  // [parent, child] part ids
  std::vector<int> unassigned;           // point ids in no part
  // Ids of the input's tracks that miss some frame: left out of the grouping and the joints
  // (extractable_tracks), then assigned to parts by motion with stage 5b (see extract()).
  std::vector<int> incomplete;
  // The frames [first, last] whose complete tracks the stages ran on (complete_block); empty
  // when every frame.
  std::vector<int> block;
  StageTimings timings;
};

// The tracks the method works on: those seen in every frame, as in the paper, in input order;
// `dropped` gets the ids of the others. Throws Error, saying how many were dropped, when fewer
// than 3 remain.
Trajectories extractable_tracks(const Trajectories& input, std::vector<int>* dropped);

// The block of frames [first, last] whose complete tracks (those seen in each of its frames)
// cover the most point·frames: count × length largest, among blocks of at least `least` tracks
// and 2 frames; ties go to the longer block, then the earlier. Every frame when the tracks are
// complete. Throws Error when there is no such block.
std::array<int, 2> complete_block(const Trajectories& tracks, int least = 3);

// Frames for a part of the given tracks (indices in `tracks`, ascending), as extract() frames
// its parts: fit_part_frames when 2 of them are seen in every frame and not `from_block`; else
// (a model with a `block`) fit_rigid_frames of those complete over their own complete_block (of
// 2), then extend_part_frames until no frame gains a pose, in the convention extract() gives
// such parts (the mean of the tracks' positions in the part at the origin, angle 0 at the first
// frame with a pose; the frames agree with extract()'s to the refit's convergence). Sets part's
// orientation and centroid; false (part untouched) when no 2 of the tracks are seen together in
// 2 consecutive frames.
bool frame_part(const Trajectories& tracks, const std::vector<int>& points, Part* part, bool from_block = false);

// Throws Error on invalid options or trajectories that cannot be extracted from. Parts, joints
// and tree come from the complete tracks (extractable_tracks); the others are listed in
// Model::incomplete and, with stage 5b (motion_groups, the default; not --paper), each seen in at
// least 3 frames then goes to the part whose frames carry it over those frames within
// assign_scale · s (RMS scatter of its positions in the part's frame), else is unassigned; the
// frames of a part that took some are refitted to all of its tracks (fit_part_frames) and its
// joints refined again in them (with rigid_frames; their validity was decided before).
// With stage 5b and rigid_frames, when complete_block() is not every frame (no 3 tracks are
// seen in every frame, or a shorter block has more point·frames), the stages run on that
// block's complete tracks instead, and the parts' frames are then carried beyond it, round by
// round, by the tracks they take (extend_part_frames); a part has no frame (Part::posed) where
// fewer than 2 of its tracks are seen, and its joints' tracks are NaN there (`seen` says where
// they are not).
// `groups` > 0
// tells stage 5b the number of rigid parts (motion.h, step 2c); it needs motion_groups.
Model extract(const Trajectories& tracks, const ExtractOptions& options, int groups = 0);
// The same model, without a second copy of the complete tracks: what `tracks` holds afterwards
// is its complete tracks only. For dense tracks that the caller no longer needs.
Model extract(Trajectories&& tracks, const ExtractOptions& options, int groups = 0);

// Sets each part's and joint's `seen` intervals from the parts' frames (Part::posed, parts in
// the model's order): a part is seen where it has a pose, a joint where both its parts have,
// which is where the joint's track is a position.
void mark_frames_posed(const std::vector<Part>& parts, Model* model);

// The paper's second baseline (Fig. 4): the parts as extract() finds them with `options`, and as
// joints the vertices where a triangle's two rigid edges meet (triangle_joints,
// baseline_joints.h) instead of stages 6 and 7. With ExtractOptions::paper(), the paper's.
Model baseline_triangles(const Trajectories& tracks, const ExtractOptions& options);

// The model of a given partition of complete tracks, such as a peer method's labels (ssc.h): each label's points
// (per point index; −1: none) a part framed by their least-squares rigid motion
// (fit_rigid_frames), then the joint stages (hypotheses, verification, tree) with `options`. A
// label of one point, which no rigid frame fits, leaves it unassigned.
// The parts have no triangles and all one object. Throws Error on bad tracks or labels.
Model model_of_partition(const Trajectories& tracks, const std::vector<int>& labels, const ExtractOptions& options);

}  // namespace armature
