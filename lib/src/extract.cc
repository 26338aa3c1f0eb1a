// extract(): the stages composed, each timed.
#include "armature/extract.h"

#include "armature/baseline_joints.h"
#include "armature/orientation.h"
#include "armature/parts.h"
#include "armature/tree.h"
#include "armature/triangulate.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <map>
#include <unordered_map>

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

// Each incomplete track of `input` (the ids in `incomplete`) seen in at least 3 frames goes to
// the part whose frames carry it best over those frames: its positions in the part's frame,
// q_t = to_part(t, x_t), scatter about their mean by an RMS e (times sqrt(n / (n − 1)) for the
// mean fitted from n frames), and the part of least e takes it if e ≤ limit and every other
// part's e is at least kAmbiguity times as large (with an infinite limit, the told case, the
// least e); else, as every track seen in fewer frames, it is unassigned.
constexpr double kAmbiguity = 2;

// `taken` gets, per part, the indices in `input` of the tracks it took.
void assign_incomplete(const Trajectories& input, const std::vector<int>& incomplete, const std::vector<Part>& parts,
                       double limit, int threads, Model* model, std::vector<std::vector<int>>* taken) {
  taken->assign(parts.size(), {});
  std::vector<int> index;  // of each incomplete id in input
  for (int i = 0, k = 0; i < input.num_points() && k < static_cast<int>(incomplete.size()); ++i) {
    if (input.point_ids[i] == incomplete[k]) index.push_back(i), ++k;
  }
  std::vector<int> best_part(index.size(), -1);
#pragma omp parallel for num_threads(threads) schedule(dynamic, 16)
  for (int k = 0; k < static_cast<int>(index.size()); ++k) {
    const int i = index[k];
    const int n = input.seen_frames(i);
    if (n < 3) continue;
    double best = std::numeric_limits<double>::infinity(), second = best;
    std::vector<Eigen::Vector2d> q;
    for (size_t p = 0; p < parts.size(); ++p) {
      q.clear();
      Eigen::Vector2d mean = Eigen::Vector2d::Zero();
      for (int t = 0; t < input.num_frames; ++t) {
        if (!input.visible(t, i)) continue;
        q.push_back(parts[p].to_part(t, input.at(t, i)));
        mean += q.back();
      }
      mean /= n;
      double sum = 0;
      for (const Eigen::Vector2d& v : q) sum += (v - mean).squaredNorm();
      const double e = std::sqrt(sum / (n - 1));
      if (e < best) {
        second = best;
        best = e;
        best_part[k] = static_cast<int>(p);
      } else {
        second = std::min(second, e);
      }
    }
    // Over a few frames two parts may carry a track about as well (a still background and a body
    // that hardly moves then): it goes to the best only if that fits at least twice as well as
    // any other (Lowe's ratio test), unless told.
    if (best > limit || (!std::isinf(limit) && second < kAmbiguity * best)) best_part[k] = -1;
  }
  for (size_t k = 0; k < index.size(); ++k) {
    const int id = input.point_ids[index[k]];
    if (best_part[k] >= 0) {
      model->parts[best_part[k]].points.push_back(id);
      (*taken)[best_part[k]].push_back(index[k]);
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

// mark_frames_seen() with the points found in `first` or else in `second` (the complete tracks
// the stages used and the input's others).
void mark_frames_seen(const Trajectories& first, const Trajectories& second, Model* model) {
  std::unordered_map<int, std::pair<const Trajectories*, int>> where;
  for (const Trajectories* source : {&second, &first}) {  // first's entries win
    for (int i = 0; i < source->num_points(); ++i) where[source->point_ids[i]] = {source, i};
  }
  const int frames = model->frames;
  std::vector<std::vector<int>> count(model->parts.size(), std::vector<int>(frames, 0));
  for (size_t p = 0; p < model->parts.size(); ++p) {
    int everywhere = 0;  // points seen in every frame, counted once rather than frame by frame
    for (int id : model->parts[p].points) {
      const auto [source, i] = where.at(id);
      if (source->seen_frames(i) == frames) {
        ++everywhere;
        continue;
      }
      for (int t = 0; t < frames; ++t) count[p][t] += source->visible(t, i);
    }
    for (int& c : count[p]) c += everywhere;
    model->parts[p].seen = intervals_of(frames, [&](int t) { return count[p][t] >= 2; });
  }
  for (ModelJoint& j : model->joints) {
    j.seen = intervals_of(frames, [&](int t) { return count[j.parts[0]][t] >= 2 && count[j.parts[1]][t] >= 2; });
  }
}

}  // namespace

void mark_frames_seen(const Trajectories& tracks, Model* model) { mark_frames_seen(tracks, tracks, model); }

Trajectories extractable_tracks(const Trajectories& input, std::vector<int>* dropped) {
  validate_trajectories(input, "trajectories");  // ids and seen positions of every track
  Trajectories out = complete_tracks(input, dropped);
  require_three(out, input.num_points());
  return out;
}

namespace {

// The frames of each part that took incomplete tracks (taken[p], indices in `incomplete`),
// refitted to all of its tracks over the frames each is seen in (fit_part_frames), and the
// joints of those parts refined again in the new frames (the joints' validity was decided on
// the complete tracks; μ and the track are the refined joint's, or with refine_joints off the
// same local positions', in the new frames).
void refit_with_incomplete(const Trajectories& tracks, const Trajectories& incomplete,
                           const std::vector<std::vector<int>>& taken, const VerifyOptions& verify,
                           int threads, PartsResult* parts, Model* model) {
  const int num_parts = static_cast<int>(parts->parts.size());
#pragma omp parallel for num_threads(threads) schedule(dynamic)
  for (int p = 0; p < num_parts; ++p) {
    if (taken[p].empty()) continue;
    std::vector<TrackRef> refs;
    for (int i : parts->parts[p].points) refs.push_back({&tracks, i});
    for (int i : taken[p]) refs.push_back({&incomplete, i});
    fit_part_frames(refs, &parts->parts[p]);
  }
  auto refitted = [&taken](int p) { return !taken[p].empty(); };
  for (ModelJoint& mj : model->joints) {
    if (!refitted(mj.parts[0]) && !refitted(mj.parts[1])) continue;
    Joint j;
    j.part_a = mj.parts[0];
    j.part_b = mj.parts[1];
    j.c_part_a = mj.local_a;
    j.c_part_b = mj.local_b;
    if (verify.refine) refine_selected(parts->parts, verify, j);
    mj.local_a = j.c_part_a;
    mj.local_b = j.c_part_b;
    mj.inaccuracy = joint_track(parts->parts[j.part_a], parts->parts[j.part_b], j.c_part_a, j.c_part_b, &mj.track);
  }
}

// extract() of the complete `tracks` of an input of `num_points`, whose others are `dropped`
// (their ids) and are read from `incomplete` (which may hold the complete ones too); with the
// triangle baseline's joints (baseline_joints.h) when `triangle_baseline`.
Model extract_complete(const Trajectories& tracks, const Trajectories& incomplete, std::vector<int> dropped,
                       int num_points, const ExtractOptions& options, int groups, bool triangle_baseline) {
  if (groups < 0 || groups > tracks.num_points()) {
    throw Error("groups: " + std::to_string(groups) + " parts told for " + std::to_string(tracks.num_points()) +
                " points (expected 0, not told, to the number of points)");
  }
  if (groups > 0 && !options.motion.enabled) {
    throw Error("groups: told the number of parts, the method needs motion_groups (stage 5b), which is off");
  }
  const int threads = thread_count(options.num_threads);
  StageClock clock;
  Model model;
  model.frames = tracks.num_frames;
  model.num_points = num_points;
  model.incomplete = std::move(dropped);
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
  PartsResult parts =
      extract_parts(tracks, tri, filter, pyramid, pyramid_parts, threads, !options.motion.enabled);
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
  if (options.motion.enabled && !model.incomplete.empty()) {
    // Told the number of parts, stage 5b labels every point; so here.
    const double limit = groups > 0 ? std::numeric_limits<double>::infinity()
                                    : options.motion.assign_scale * model.motion_noise;
    std::vector<std::vector<int>> taken;
    assign_incomplete(incomplete, model.incomplete, parts.parts, limit, threads, &model, &taken);
    if (options.motion.rigid_frames) {
      refit_with_incomplete(tracks, incomplete, taken, options.verify, threads, &parts, &model);
    }
  }
  mark_frames_seen(tracks, incomplete, &model);
  return model;
}

Model extract_with(const Trajectories& input, const ExtractOptions& options, int groups, bool triangle_baseline) {
  if (const std::string error = options.validate(); !error.empty()) throw Error(error);
  if (input.complete()) return extract_complete(input, input, {}, input.num_points(), options, groups, triangle_baseline);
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
    Part part;
    part.object = 0;
    for (int i : points) parts.part_of_point[i] = static_cast<int>(parts.parts.size());
    part.points = std::move(points);
    part.frame_points = part.points;
    fit_rigid_frames(tracks, part.points, &part);
    parts.parts.push_back(std::move(part));
  }
  model.timings.parts = clock.lap();
  add_joints_and_parts(tracks, nullptr, parts, options, threads, &clock, &model);
  mark_frames_seen(tracks, &model);
  return model;
}

}  // namespace armature
