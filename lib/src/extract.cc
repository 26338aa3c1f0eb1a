// extract(): the stages composed, each timed.
#include "armature/extract.h"

#include "armature/baseline_joints.h"
#include "armature/orientation.h"
#include "armature/parts.h"
#include "armature/tree.h"
#include "armature/triangulate.h"

#include "median.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <tuple>

namespace armature {
namespace {

class StageClock {
 public:
  // Seconds since the previous call (or construction).
  double lap() {
    const auto now = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(now - last_).count();
    last_ = now;
    return s;
  }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

// The triangulation of frame 0, made while the whole input is checked (validate_trajectories,
// which reads every coordinate) on a second thread when there is one. Bad input fails with the
// check's message; the triangulation's own errors count only for input that passed.
Triangulation checked_triangulation(const Trajectories& tracks, int threads) {
  validate_layout(tracks, "trajectories");  // before frame 0 is read
  std::exception_ptr check_error, triangulation_error;
  Triangulation tri;
#pragma omp parallel sections num_threads(std::min(threads, 2))
  {
#pragma omp section
    {
      try {
        validate_trajectories(tracks, "trajectories");
      } catch (...) {
        check_error = std::current_exception();
      }
    }
#pragma omp section
    {
      try {
        tri = triangulate(first_frame(tracks));
      } catch (...) {
        triangulation_error = std::current_exception();
      }
    }
  }
  if (check_error) std::rethrow_exception(check_error);
  if (triangulation_error) std::rethrow_exception(triangulation_error);
  return tri;
}

}  // namespace

ExtractOptions ExtractOptions::paper() {
  ExtractOptions o;
  o.pyramid.criterion = MergeCriterion::kMstContrast;
  o.pyramid.alpha = 1.0;
  o.parts.min_triangles = 1;
  o.filter.adaptive = false;
  o.verify.refine = false;
  o.motion.enabled = false;
  o.tree.tree_joints = false;
  return o;
}

const SettingsTable<ExtractOptions>& extract_settings() {
  static const SettingsTable<ExtractOptions> table = [] {
    SettingsTable<ExtractOptions> t;
    auto add = [&t](const SettingsTable<ExtractOptions>& part) { t.insert(t.end(), part.begin(), part.end()); };
    add(nested_settings(filter_settings(), &ExtractOptions::filter));
    add(nested_settings(pyramid_settings(), &ExtractOptions::pyramid));
    add(nested_settings(parts_settings(), &ExtractOptions::parts));
    add(nested_settings(motion_settings(), &ExtractOptions::motion));
    add(nested_settings(hypotheses_settings(), &ExtractOptions::hypotheses));
    add(nested_settings(verify_settings(), &ExtractOptions::verify));
    add(nested_settings(tree_settings(), &ExtractOptions::tree));
    Setting<ExtractOptions> threads = member_setting(
        "threads", &ExtractOptions::num_threads, "", {0, 256},
        "Worker threads (0: every core); the model does not depend on it");
    threads.changes_result = false;
    t.push_back(std::move(threads));
    return t;
  }();
  return table;
}

namespace {

// Stages 6–8 on `parts` (or, given, the joints instead of stages 6 and 7) and the model's parts,
// joints, tree and unassigned points (ids as in the input); triangles from `tri` when given.
void add_joints_and_parts(const Trajectories& tracks, const Triangulation* tri, const PartsResult& parts,
                          const ExtractOptions& options, int threads, StageClock* clock, Model* model,
                          const std::vector<Joint>* given = nullptr) {
  const std::vector<Joint> joints =
      given ? *given : find_joints(parts.parts, tracks.num_frames, options.hypotheses, options.verify, threads);
  model->timings.joints = clock->lap();
  const KinematicTree tree = kinematic_tree(parts.parts, joints);
  model->timings.tree = clock->lap();

  const auto& id = tracks.point_ids;
  for (size_t p = 0; p < parts.parts.size(); ++p) {
    const Part& part = parts.parts[p];
    ModelPart out;
    out.id = static_cast<int>(p);
    out.object = part.object;
    for (int i : part.points) out.points.push_back(id[i]);
    for (int r : part.triangles) {
      const auto& t = tri->triangles[r];
      out.triangles.push_back({id[t[0]], id[t[1]], id[t[2]]});
    }
    model->parts.push_back(std::move(out));
  }
  std::vector<bool> reported(joints.size(), !options.tree.tree_joints);
  for (int k : tree.joint_of_edge) reported[k] = true;
  for (size_t k = 0; k < joints.size(); ++k) {
    const Joint& j = joints[k];
    if (!reported[k]) continue;
    model->joints.push_back({{j.part_a, j.part_b}, j.inaccuracy, j.c_part_a, j.c_part_b, j.track, {}});
    // find_joints' joints come without their tracks; given ones have theirs.
    if (!given) joint_track(parts.parts[j.part_a], parts.parts[j.part_b], j.c_part_a, j.c_part_b, &model->joints.back().track);
  }
  model->tree = tree.edges;
  for (int i : parts.unassigned) model->unassigned.push_back(id[i]);
  const StageTimings& t = model->timings;
  model->timings.total = t.triangulate + t.filter + t.orientation + t.pyramid + t.parts + t.joints + t.tree;
}

}  // namespace

std::string ExtractOptions::validate() const { return validate_settings(extract_settings(), *this); }

namespace {

// Where a part's tracks are in its frame: each framing track's mean position there (over the
// frames where it is seen and the part has a pose), sorted by x, and the radius within which a
// position counts as among them: twice the median distance from one to its nearest other, so
// that it follows the tracks' density. With fewer than 2, everywhere is among them.
struct Cloud {
  std::vector<Eigen::Vector2d> at;
  double radius = std::numeric_limits<double>::infinity();

  bool near(const Eigen::Vector2d& q) const {
    if (std::isinf(radius)) return true;
    auto it = std::lower_bound(at.begin(), at.end(), q.x() - radius,
                               [](const Eigen::Vector2d& p, double x) { return p.x() < x; });
    for (; it != at.end() && it->x() <= q.x() + radius; ++it) {
      if ((*it - q).squaredNorm() <= radius * radius) return true;
    }
    return false;
  }
};

// Each track's mean position in the part's frame, over the frames where it is seen and the part
// has a pose, in the tracks' order; tracks with no such frame are left out.
std::vector<Eigen::Vector2d> positions_in_part(const std::vector<TrackRef>& tracks, const Part& part) {
  std::vector<Eigen::Vector2d> out;
  for (const TrackRef& r : tracks) {
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    int n = 0;
    for (int t = 0; t < r.tracks->num_frames; ++t) {
      if (r.tracks->visible(t, r.index) && part.posed(t)) sum += part.to_part(t, r.tracks->at(t, r.index)), ++n;
    }
    if (n > 0) out.push_back(sum / n);
  }
  return out;
}

Cloud cloud_of(const std::vector<TrackRef>& tracks, const Part& part) {
  Cloud c;
  c.at = positions_in_part(tracks, part);
  std::sort(c.at.begin(), c.at.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  if (c.at.size() < 2) return c;
  std::vector<double> nearest(c.at.size(), std::numeric_limits<double>::infinity());
  for (size_t i = 0; i < c.at.size(); ++i) {  // outwards along x until no nearer one can follow
    for (size_t j = i + 1; j < c.at.size() && c.at[j].x() - c.at[i].x() < nearest[i]; ++j) {
      const double d = (c.at[j] - c.at[i]).norm();
      nearest[i] = std::min(nearest[i], d);
      nearest[j] = std::min(nearest[j], d);
    }
  }
  c.radius = 2 * upper_median(nearest);
  return c;
}

// Each of the tracks `index` (indices in `input`) seen in at least 3 frames where a part has a
// pose goes to the part whose frames carry it best over those frames: its positions in the
// part's frame, q_t = to_part(t, x_t), scatter about their mean q̄ by an RMS e (times
// sqrt(n / (n − 1)) for the mean fitted from n frames). The part of least e takes it if
// e ≤ limits.motion and every other part's e is at least kAmbiguity times as large (with an
// infinite limit, the told case, the least e); failing that, the same among the parts whose
// tracks lie about q̄ (Cloud::near) only, within limits.near: over a few frames two
// neighbouring links move alike, and where the track is tells them apart, but only for a track
// that fits as well as the part's own do (on KLT tracks most of those that fit worse slide along
// a body's edge). Else, as every track seen in fewer frames, it has none. Returns the part of
// each, or −1.
constexpr double kAmbiguity = 2;

struct Limits {
  double motion;  // assign_scale · s
  double near;    // s
};

std::vector<int> best_parts(const Trajectories& input, const std::vector<int>& index, const std::vector<Part>& parts,
                            const std::vector<Cloud>& clouds, Limits limits, int threads) {
  const double limit = limits.motion, near_limit = limits.near;
  std::vector<int> best_part(index.size(), -1);
#pragma omp parallel for num_threads(threads) schedule(dynamic, 16)
  for (int k = 0; k < static_cast<int>(index.size()); ++k) {
    const int i = index[k];
    if (input.seen_frames(i) < 3) continue;
    std::vector<std::tuple<bool, double, int>> fits;  // (near its tracks, e, part)
    std::vector<Eigen::Vector2d> q;
    for (size_t p = 0; p < parts.size(); ++p) {
      q.clear();
      Eigen::Vector2d mean = Eigen::Vector2d::Zero();
      for (int t = 0; t < input.num_frames; ++t) {
        if (!input.visible(t, i) || !parts[p].posed(t)) continue;
        q.push_back(parts[p].to_part(t, input.at(t, i)));
        mean += q.back();
      }
      const int n = static_cast<int>(q.size());
      if (n < 3) continue;
      mean /= n;
      double sum = 0;
      for (const Eigen::Vector2d& v : q) sum += (v - mean).squaredNorm();
      fits.emplace_back(clouds[p].near(mean), std::sqrt(sum / (n - 1)), static_cast<int>(p));
    }
    // The part of least e among all (near_only false) or the near ones, within `most`; -1
    // unless it passes.
    auto choose = [&](bool near_only, double most) {
      double best = std::numeric_limits<double>::infinity(), second = best;
      int part = -1;
      for (const auto& [is_near, e, p] : fits) {
        if (near_only && !is_near) continue;
        if (e < best) {
          second = best;
          best = e;
          part = p;
        } else {
          second = std::min(second, e);
        }
      }
      // Over a few frames two parts may carry a track about as well (a still background and a
      // body that hardly moves then): it goes to the best only if that fits at least twice as
      // well as any other (Lowe's ratio test), unless told.
      return best > most || (!std::isinf(most) && second < kAmbiguity * best) ? -1 : part;
    };
    best_part[k] = choose(false, limit);
    if (best_part[k] < 0) best_part[k] = choose(true, near_limit);
  }
  return best_part;
}

// The indices in `input` of the tracks with the given ids (ascending, as the input's order).
std::vector<int> indices_of(const Trajectories& input, const std::vector<int>& ids) {
  std::vector<int> index;
  for (int i = 0, k = 0; i < input.num_points() && k < static_cast<int>(ids.size()); ++i) {
    if (input.point_ids[i] == ids[k]) index.push_back(i), ++k;
  }
  return index;
}

// The tracks `index` of `input` given to their parts (part_of, −1: none) in the model: part
// points and unassigned, ids ascending; `taken` gets, per part, the indices it took.
void record_assignment(const Trajectories& input, const std::vector<int>& index, const std::vector<int>& part_of,
                       Model* model, std::vector<std::vector<int>>* taken) {
  for (size_t k = 0; k < index.size(); ++k) {
    const int id = input.point_ids[index[k]];
    if (part_of[k] >= 0) {
      model->parts[part_of[k]].points.push_back(id);
      (*taken)[part_of[k]].push_back(index[k]);
    } else {
      model->unassigned.push_back(id);
    }
  }
  for (ModelPart& part : model->parts) std::sort(part.points.begin(), part.points.end());
  std::sort(model->unassigned.begin(), model->unassigned.end());
}

}  // namespace

namespace {

void require_three(const Trajectories& complete, int num_points) {
  if (complete.num_points() < 3) {
    throw Error("trajectories: " + std::to_string(complete.num_points()) + " of " + std::to_string(num_points) +
                " tracks are seen in every frame 0.." + std::to_string(complete.num_frames - 1) +
                "; the method uses only those, and needs at least 3");
  }
}

// The intervals [first, last] of the frames 0..frames−1 at which seen(t) holds.
template <class Seen>
std::vector<std::array<int, 2>> intervals_of(int frames, const Seen& seen) {
  std::vector<std::array<int, 2>> out;
  for (int t = 0; t < frames; ++t) {
    if (!seen(t)) continue;
    if (!out.empty() && out.back()[1] == t - 1) {
      out.back()[1] = t;
    } else {
      out.push_back({t, t});
    }
  }
  return out;
}

}  // namespace

void mark_frames_posed(const std::vector<Part>& parts, Model* model) {
  for (size_t p = 0; p < parts.size(); ++p) {
    model->parts[p].seen = intervals_of(model->frames, [&](int t) { return parts[p].posed(t); });
  }
  for (ModelJoint& j : model->joints) {
    j.seen = intervals_of(model->frames, [&](int t) { return parts[j.parts[0]].posed(t) && parts[j.parts[1]].posed(t); });
  }
}

std::array<int, 2> complete_block(const Trajectories& tracks, int least) {
  const int frames = tracks.num_frames;
  if (tracks.complete()) return {0, frames - 1};
  // The runs of frames each track is seen in, by their first frame: the ends of those that
  // start at t. A block's tracks are the runs that contain it, and the best block starts where a
  // run does (one frame earlier, the same runs contain it, and it is longer).
  std::vector<std::vector<int>> ends_of_runs_from(frames);
  for (int i = 0; i < tracks.num_points(); ++i) {
    for (const auto& [first, last] : intervals_of(frames, [&](int t) { return tracks.visible(t, i); })) {
      ends_of_runs_from[first].push_back(last);
    }
  }
  std::vector<int64_t> ending_at(frames, 0);  // runs started so far, by their last frame
  std::array<int, 2> best{-1, -1};
  int64_t best_area = 0;
  for (int a = 0; a < frames; ++a) {
    if (ends_of_runs_from[a].empty()) continue;
    for (int last : ends_of_runs_from[a]) ++ending_at[last];
    int64_t containing = 0;  // runs from a or before that reach b
    for (int b = frames - 1; b > a; --b) {
      containing += ending_at[b];
      const int64_t area = containing * (b - a + 1);
      if (containing >= least && (area > best_area || (area == best_area && b - a > best[1] - best[0]))) {
        best_area = area;
        best = {a, b};
      }
    }
  }
  if (best[0] < 0) {
    throw Error("trajectories: no " + std::to_string(least) + " tracks are seen together in 2 consecutive frames of 0.." +
                std::to_string(frames - 1) + "; the method needs at least " + std::to_string(least) +
                " seen in every frame of some block of frames");
  }
  return best;
}


Trajectories extractable_tracks(const Trajectories& input, std::vector<int>* dropped) {
  validate_trajectories(input, "trajectories");  // ids and seen positions of every track
  Trajectories out = complete_tracks(input, dropped);
  require_three(out, input.num_points());
  return out;
}

namespace {

// The joints of the parts refitted(p) refined again in the parts' new frames (their validity
// was decided before; μ and the track are the refined joint's, or with refine_joints off the
// same local positions', in the new frames).
template <class Refitted>
void refresh_joints(const std::vector<Part>& parts, const VerifyOptions& verify, const Refitted& refitted,
                    Model* model) {
  for (ModelJoint& mj : model->joints) {
    if (!refitted(mj.parts[0]) && !refitted(mj.parts[1])) continue;
    Joint j;
    j.part_a = mj.parts[0];
    j.part_b = mj.parts[1];
    j.c_part_a = mj.local_a;
    j.c_part_b = mj.local_b;
    if (verify.refine) refine_selected(parts, verify, j);
    mj.local_a = j.c_part_a;
    mj.local_b = j.c_part_b;
    mj.inaccuracy = joint_track(parts[j.part_a], parts[j.part_b], j.c_part_a, j.c_part_b, &mj.track);
  }
}

// The tracks that frame part p: the labelled points that frame it (indices in `tracks`: its
// points but those stage 5b joined by their subspace alone) and those it took (taken[p],
// indices in `other`).
std::vector<TrackRef> framing_tracks(const Trajectories& tracks, const Trajectories& other, const Part& part,
                                     const std::vector<int>& taken) {
  std::vector<TrackRef> refs;
  for (int i : part.frame_points) refs.push_back({&tracks, i});
  for (int i : taken) refs.push_back({&other, i});
  return refs;
}

// The frames of each part that took incomplete tracks (taken[p], indices in `incomplete`),
// refitted to all of its tracks over the frames each is seen in (fit_part_frames), and the
// joints of those parts refined again in the new frames.
void refit_with_incomplete(const Trajectories& tracks, const Trajectories& incomplete,
                           const std::vector<std::vector<int>>& taken, const VerifyOptions& verify,
                           int threads, PartsResult* parts, Model* model) {
  const int num_parts = static_cast<int>(parts->parts.size());
#pragma omp parallel for num_threads(threads) schedule(dynamic)
  for (int p = 0; p < num_parts; ++p) {
    if (taken[p].empty()) continue;
    fit_part_frames(framing_tracks(tracks, incomplete, parts->parts[p], taken[p]), &parts->parts[p]);
  }
  refresh_joints(parts->parts, verify, [&taken](int p) { return !taken[p].empty(); }, model);
}

// What stages 1–8 give for complete tracks: the model (parts' points, joints, tree) and the parts
// with their frames.
struct Found {
  Model model;
  PartsResult parts;
};

// Stages 1–8 on the complete `tracks` of an input of `num_points`; with the triangle baseline's
// joints (baseline_joints.h) when `triangle_baseline`.
Found find_model(const Trajectories& tracks, int num_points, const ExtractOptions& options, int groups,
                 bool triangle_baseline, int threads) {
  if (groups < 0 || groups > tracks.num_points()) {
    throw Error("groups: " + std::to_string(groups) + " parts told for " + std::to_string(tracks.num_points()) +
                " points (expected 0, not told, to the number of points)");
  }
  if (groups > 0 && !options.motion.enabled) {
    throw Error("groups: told the number of parts, the method needs motion_groups (stage 5b), which is off");
  }
  StageClock clock;
  Found found;
  Model& model = found.model;
  model.frames = tracks.num_frames;
  model.num_points = num_points;
  model.options = options;
  model.groups = groups;

  const Triangulation tri = checked_triangulation(tracks, threads);
  model.timings.triangulate = clock.lap();
  const FilterResult filter = filter_triangles(tracks, tri, options.filter, threads);
  model.num_objects = filter.num_objects;
  model.length_noise = filter.length_noise;
  model.relevance_threshold = filter.threshold;
  model.timings.filter = clock.lap();
  // Stage 3 for G_0's vertices only, and Δ of its edges while the signals are in cache. The
  // signals are the pipeline's largest data (frames × relevant triangles): they move into the
  // pyramid.
  DualGraph graph = dual_graph(tri, filter);
  TriangleSignals signals = triangle_orientations(tracks, tri, graph.triangle_ids, graph.adjacency, threads);
  model.timings.orientation = clock.lap();
  const Pyramid pyramid =
      build_pyramid(pyramid_input(std::move(graph), std::move(signals)), options.pyramid, threads, false);
  model.timings.pyramid = clock.lap();
  // With stage 5b, min_triangles applies to its merged parts, not to the pyramid's.
  PartsOptions pyramid_parts = options.parts;
  if (options.motion.enabled) pyramid_parts.min_triangles = 1;
  PartsResult& parts = found.parts;
  parts = extract_parts(tracks, tri, filter, pyramid, pyramid_parts, threads, !options.motion.enabled);
  const MotionResult motion =
      group_by_motion(tracks, tri, filter, options.motion, options.parts.min_triangles, &parts, threads, groups);
  for (const Part& p : parts.parts) model.num_objects = std::max(model.num_objects, p.object + 1);  // seeds' objects
  model.motion_noise = motion.noise;
  model.motion_merges = motion.merges;
  if (options.motion.enabled) model.motion_model = motion_model_names()[static_cast<size_t>(options.motion.model)];
  model.timings.parts = clock.lap();
  if (triangle_baseline) {
    const std::vector<Joint> joints = triangle_joints(tracks, tri, filter, parts.parts, parts.part_of_point);
    add_joints_and_parts(tracks, &tri, parts, options, threads, &clock, &model, &joints);
  } else {
    add_joints_and_parts(tracks, &tri, parts, options, threads, &clock, &model);
  }
  return found;
}

// stage 5b's assignment limit for tracks the stages did not see, assign_scale · s, and s for
// those that only their position decides; none when told the number of parts (then stage 5b
// labels every point; so here).
Limits assignment_limits(const Model& model, const MotionOptions& motion) {
  if (model.groups > 0) return {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  return {motion.assign_scale * model.motion_noise, model.motion_noise};
}

// extract() of the complete `tracks` of an input of `num_points`, whose others are `dropped`
// (their ids) and are read from `incomplete` (which may hold the complete ones too).
Model extract_complete(const Trajectories& tracks, const Trajectories& incomplete, std::vector<int> dropped,
                       int num_points, const ExtractOptions& options, int groups, bool triangle_baseline) {
  const int threads = thread_count(options.num_threads);
  Found found = find_model(tracks, num_points, options, groups, triangle_baseline, threads);
  Model& model = found.model;
  model.incomplete = std::move(dropped);
  if (options.motion.enabled && !model.incomplete.empty()) {
    const std::vector<int> index = indices_of(incomplete, model.incomplete);
    const std::vector<Part>& parts = found.parts.parts;
    std::vector<Cloud> clouds(parts.size());
    for (size_t p = 0; p < parts.size(); ++p) clouds[p] = cloud_of(framing_tracks(tracks, tracks, parts[p], {}), parts[p]);
    std::vector<std::vector<int>> taken(parts.size());
    record_assignment(incomplete, index,
                      best_parts(incomplete, index, parts, clouds, assignment_limits(model, options.motion), threads),
                      &model, &taken);
    if (options.motion.rigid_frames) {
      refit_with_incomplete(tracks, incomplete, taken, options.verify, threads, &found.parts, &model);
    }
  }
  mark_frames_posed(found.parts.parts, &model);
  return model;
}

// The tracks of `input` seen in every frame of `block`, over those frames (ids kept, input
// order); `members` gets their indices in `input`.
Trajectories block_tracks(const Trajectories& input, std::array<int, 2> block, std::vector<int>* members) {
  Trajectories out;
  out.num_frames = block[1] - block[0] + 1;
  members->clear();
  for (int i = 0; i < input.num_points(); ++i) {
    bool all = true;
    for (int t = block[0]; t <= block[1] && all; ++t) all = input.visible(t, i);
    if (!all) continue;
    members->push_back(i);
    out.point_ids.push_back(input.point_ids[i]);
    out.p_image.insert(out.p_image.end(), input.track(i) + block[0], input.track(i) + block[1] + 1);
  }
  return out;
}

// The frames of a part framed over `block` alone, over frames 0..frames−1: no pose (NaN) outside
// the block.
void widen_frames(std::array<int, 2> block, int frames, Part* part) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Eigen::VectorXd orientation = Eigen::VectorXd::Constant(frames, nan);
  orientation.segment(block[0], part->orientation.size()) = part->orientation;
  part->orientation = std::move(orientation);
  part->centroid.insert(part->centroid.begin(), block[0], Eigen::Vector2d(nan, nan));
  part->centroid.resize(frames, Eigen::Vector2d(nan, nan));
}

// The frames of a part framed from a block, re-expressed in the convention that does not
// depend on the block or the order of the rounds: the mean of its tracks' positions in the part
// (over the frames where each is seen and the part has a pose) at the origin, the angle 0 at the
// first frame with a pose. Returns the map of old local positions to new ones, q' = R(θ0)(q − c).
std::pair<double, Eigen::Vector2d> canonical_frames(const std::vector<TrackRef>& tracks, Part* part) {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  const std::vector<Eigen::Vector2d> placed = positions_in_part(tracks, *part);
  for (const Eigen::Vector2d& q : placed) c += q;
  if (!placed.empty()) c /= static_cast<double>(placed.size());
  int first = 0;
  while (first < part->orientation.size() && !part->posed(first)) ++first;
  const double theta0 = first < part->orientation.size() ? part->orientation[first] : 0.0;
  for (int t = 0; t < part->orientation.size(); ++t) {
    if (!part->posed(t)) continue;
    part->centroid[t] = part->to_world(t, c);
    part->orientation[t] -= theta0;
  }
  return {theta0, c};
}

// extract() when no 3 tracks are complete over every frame, or a shorter block of frames has
// more of them (complete_block): stages 1–8 on the tracks complete over that block, then the
// parts' frames carried out from it by the other tracks (extend_part_frames): each round gives
// the tracks not yet in a part to the part that carries them best where it has frames (as
// extract_complete gives incomplete tracks), and refits the frames of the parts that took
// some, which reach further with each round; until a round gives none. The joints are then
// refined in the extended frames, and parts and joints are `seen` where they have frames.
Model extract_from_block(const Trajectories& input, std::array<int, 2> block, const ExtractOptions& options,
                         int groups, bool triangle_baseline) {
  const int threads = thread_count(options.num_threads);
  const int frames = input.num_frames;
  std::vector<int> members;
  Found found;
  {
    const Trajectories core = block_tracks(input, block, &members);
    found = find_model(core, input.num_points(), options, groups, triangle_baseline, threads);
  }
  StageClock clock;
  Model& model = found.model;
  std::vector<Part>& parts = found.parts.parts;
  model.frames = frames;
  model.block = {block[0], block[1]};
  for (int i = 0; i < input.num_points(); ++i) {
    if (input.seen_frames(i) < frames) model.incomplete.push_back(input.point_ids[i]);
  }
  std::sort(model.incomplete.begin(), model.incomplete.end());
  for (Part& part : parts) {
    widen_frames(block, frames, &part);
    for (int& i : part.points) i = members[i];
    for (int& i : part.frame_points) i = members[i];
  }
  std::vector<int> pending;  // indices in input of the tracks no stage has seen
  for (int i = 0, k = 0; i < input.num_points(); ++i) {
    if (k < static_cast<int>(members.size()) && members[k] == i) {
      ++k;
    } else {
      pending.push_back(i);
    }
  }
  const Limits limits = assignment_limits(model, options.motion);
  std::vector<std::vector<int>> taken(parts.size());
  std::vector<Cloud> clouds(parts.size());
  std::vector<bool> took(parts.size(), true);  // in the round before: whose frames and cloud changed
  while (!pending.empty()) {
#pragma omp parallel for num_threads(threads) schedule(dynamic)
    for (int p = 0; p < static_cast<int>(parts.size()); ++p) {
      if (took[p]) clouds[p] = cloud_of(framing_tracks(input, input, parts[p], taken[p]), parts[p]);
    }
    const std::vector<int> part_of = best_parts(input, pending, parts, clouds, limits, threads);
    std::vector<int> rest;
    took.assign(parts.size(), false);
    for (size_t k = 0; k < pending.size(); ++k) {
      if (part_of[k] < 0) {
        rest.push_back(pending[k]);
      } else {
        taken[part_of[k]].push_back(pending[k]);
        took[part_of[k]] = true;
      }
    }
    if (rest.size() == pending.size()) break;
    pending = std::move(rest);
#pragma omp parallel for num_threads(threads) schedule(dynamic)
    for (int p = 0; p < static_cast<int>(parts.size()); ++p) {
      if (took[p]) extend_part_frames(framing_tracks(input, input, parts[p], taken[p]), &parts[p]);
    }
  }
  std::vector<int> index = pending, part_of(pending.size(), -1);
  for (size_t p = 0; p < parts.size(); ++p) {
    index.insert(index.end(), taken[p].begin(), taken[p].end());
    part_of.resize(index.size(), static_cast<int>(p));
  }
  std::vector<std::vector<int>> recorded(parts.size());
  record_assignment(input, index, part_of, &model, &recorded);
  for (size_t p = 0; p < parts.size(); ++p) {
    const auto [theta0, c] = canonical_frames(framing_tracks(input, input, parts[p], taken[p]), &parts[p]);
    for (ModelJoint& j : model.joints) {
      for (int side : {0, 1}) {
        Eigen::Vector2d& local = side == 0 ? j.local_a : j.local_b;
        if (j.parts[side] == static_cast<int>(p)) local = Eigen::Rotation2Dd(theta0) * (local - c);
      }
    }
  }
  // Every joint's track spans every frame now; those of parts that took no track are NaN
  // outside the block.
  refresh_joints(parts, options.verify, [](int) { return true; }, &model);
  mark_frames_posed(parts, &model);
  const double extending = clock.lap();
  model.timings.parts += extending;
  model.timings.total += extending;
  return model;
}

// The block extract() with `options` runs the stages on (extract_from_block), when it is not
// every frame; carrying parts beyond a block needs stage 5b's assignment and rigid frames.
// `input` has passed validate_layout.
std::optional<std::array<int, 2>> partial_block(const Trajectories& input, const ExtractOptions& options) {
  if (!options.motion.enabled || !options.motion.rigid_frames) return std::nullopt;
  const std::array<int, 2> block = complete_block(input);
  if (block[0] == 0 && block[1] == input.num_frames - 1) return std::nullopt;
  return block;
}

Model extract_with(const Trajectories& input, const ExtractOptions& options, int groups, bool triangle_baseline) {
  if (const std::string error = options.validate(); !error.empty()) throw Error(error);
  if (input.complete()) return extract_complete(input, input, {}, input.num_points(), options, groups, triangle_baseline);
  validate_layout(input, "trajectories");
  if (const auto block = partial_block(input, options)) {
    validate_trajectories(input, "trajectories");
    return extract_from_block(input, *block, options, groups, triangle_baseline);
  }
  std::vector<int> dropped;
  const Trajectories complete = extractable_tracks(input, &dropped);
  return extract_complete(complete, input, std::move(dropped), input.num_points(), options, groups, triangle_baseline);
}

}  // namespace

Model extract(const Trajectories& tracks, const ExtractOptions& options, int groups) {
  return extract_with(tracks, options, groups, false);
}

Model extract(Trajectories&& input, const ExtractOptions& options, int groups) {
  if (const std::string error = options.validate(); !error.empty()) throw Error(error);
  if (input.complete()) return extract_complete(input, input, {}, input.num_points(), options, groups, false);
  validate_trajectories(input, "trajectories");
  if (const auto block = partial_block(input, options)) return extract_from_block(input, *block, options, groups, false);
  const int num_points = input.num_points();
  Trajectories rest;
  std::vector<int> dropped;
  split_complete_tracks(&input, &rest, &dropped);
  require_three(input, num_points);
  return extract_complete(input, rest, std::move(dropped), num_points, options, groups, false);
}

Model baseline_triangles(const Trajectories& tracks, const ExtractOptions& options) {
  return extract_with(tracks, options, 0, true);
}

Model model_of_partition(const Trajectories& tracks, const std::vector<int>& labels, const ExtractOptions& options) {
  if (const std::string error = options.validate(); !error.empty()) throw Error(error);
  validate_trajectories(tracks, "trajectories");
  if (!tracks.complete()) throw Error("model_of_partition: the tracks must be complete (extractable_tracks)");
  const int n = tracks.num_points();
  if (static_cast<int>(labels.size()) != n) {
    throw Error("model_of_partition: " + std::to_string(labels.size()) + " labels for " + std::to_string(n) +
                " points");
  }
  const int threads = thread_count(options.num_threads);
  StageClock clock;
  Model model;
  model.frames = tracks.num_frames;
  model.num_points = n;
  model.num_objects = 1;
  model.options = options;
  std::map<int, std::vector<int>> members;  // by label, ascending
  PartsResult parts;
  for (int i = 0; i < n; ++i) {
    if (labels[i] >= 0) {
      members[labels[i]].push_back(i);
    } else {
      parts.unassigned.push_back(i);
    }
  }
  parts.part_of_point.assign(n, -1);
  for (auto& [label, points] : members) {
    if (points.size() < 2) {  // no rigid frame: its point is in no part
      parts.unassigned.push_back(points[0]);
      continue;
    }
    Part part;
    part.object = 0;
    for (int i : points) parts.part_of_point[i] = static_cast<int>(parts.parts.size());
    part.points = std::move(points);
    part.frame_points = part.points;
    fit_rigid_frames(tracks, part.points, &part);
    parts.parts.push_back(std::move(part));
  }
  std::sort(parts.unassigned.begin(), parts.unassigned.end());
  model.timings.parts = clock.lap();
  add_joints_and_parts(tracks, nullptr, parts, options, threads, &clock, &model);
  mark_frames_posed(parts.parts, &model);
  return model;
}

bool frame_part(const Trajectories& tracks, const std::vector<int>& points, Part* part, bool from_block) {
  std::vector<TrackRef> refs;
  int complete = 0;
  for (int i : points) {
    refs.push_back({&tracks, i});
    complete += tracks.seen_frames(i) == tracks.num_frames;
  }
  if (complete >= 2 && !from_block) {
    fit_part_frames(refs, part);
    return true;
  }
  if (tracks.complete() && points.size() < 2) return false;
  Trajectories mine;  // the part's tracks alone, for their block
  mine.num_frames = tracks.num_frames;
  for (int i : points) {
    mine.point_ids.push_back(tracks.point_ids[i]);
    mine.p_image.insert(mine.p_image.end(), tracks.track(i), tracks.track(i) + tracks.num_frames);
    if (tracks.complete()) continue;
    const uint8_t* seen = tracks.seen.data() + static_cast<size_t>(i) * tracks.num_frames;
    mine.seen.insert(mine.seen.end(), seen, seen + tracks.num_frames);
  }
  std::array<int, 2> block;
  try {
    block = complete_block(mine, 2);
  } catch (const Error&) {
    return false;
  }
  std::vector<int> members;
  const Trajectories core = block_tracks(mine, block, &members);
  std::vector<int> all(core.num_points());
  std::iota(all.begin(), all.end(), 0);
  Part framed;
  fit_rigid_frames(core, all, &framed);
  widen_frames(block, tracks.num_frames, &framed);
  // Each round reaches as far as the tracks placed in the round before carry the frames.
  for (int posed = -1;;) {
    extend_part_frames(refs, &framed);
    int now = 0;
    for (int t = 0; t < tracks.num_frames; ++t) now += framed.posed(t);
    if (now == posed) break;
    posed = now;
  }
  canonical_frames(refs, &framed);
  part->orientation = std::move(framed.orientation);
  part->centroid = std::move(framed.centroid);
  return true;
}

}  // namespace armature
