// The oracle's part frames and joints.
#include "armature/eval/oracle.h"

#include "armature/extract.h"
#include "armature/motion.h"
#include "armature/verify.h"


#include <chrono>
#include <cmath>
#include <map>
#include <set>
#include <tuple>

namespace armature::eval {
namespace {

// The least-squares joint of two parts (refine_joint without reweighting).
ModelJoint fit_joint(const Part& a, const Part& b, std::array<int, 2> parts) {
  ModelJoint j;
  j.parts = parts;
  std::tie(j.local_a, j.local_b) = refine_joint(a, b, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), 0);
  j.inaccuracy = joint_track(a, b, j.local_a, j.local_b, &j.track);
  return j;
}

}  // namespace

Model oracle_model(const Trajectories& tracks, const synth::Truth& truth) {
  const auto start = std::chrono::steady_clock::now();
  if (tracks.num_frames != truth.frames || tracks.num_points() != static_cast<int>(truth.points.size())) {
    throw Error("oracle: the truth is of " + std::to_string(truth.frames) + " frames and " +
                std::to_string(truth.points.size()) + " points, the tracks of " +
                std::to_string(tracks.num_frames) + " and " + std::to_string(tracks.num_points()));
  }
  std::map<int, int> index_of;  // point id -> index
  for (int i = 0; i < tracks.num_points(); ++i) index_of[tracks.point_ids[i]] = i;
  std::map<int, std::vector<int>> members;  // true part -> point indices
  Model model;
  model.frames = tracks.num_frames;
  model.num_points = tracks.num_points();
  for (const synth::TruthPoint& p : truth.points) {
    const auto it = index_of.find(p.id);
    if (it == index_of.end()) throw Error("oracle: truth point " + std::to_string(p.id) + " is not in the tracks");
    if (p.part >= 0) {
      members[p.part].push_back(it->second);
    } else {
      model.unassigned.push_back(p.id);
    }
  }
  std::map<int, int> model_part;  // true part -> model part id
  std::vector<Part> frames;
  std::vector<bool> framed;  // whether frame_part could frame it
  std::set<int> objects;
  for (const auto& [part, points] : members) {
    model_part[part] = static_cast<int>(model.parts.size());
    ModelPart mp;
    mp.id = static_cast<int>(model.parts.size());
    mp.object = truth.parts.at(part).object;
    objects.insert(mp.object);
    for (int i : points) mp.points.push_back(tracks.point_ids[i]);
    model.parts.push_back(std::move(mp));
    // Frames as the methods have them; a part too sparsely seen for any has no pose anywhere.
    frames.emplace_back();
    framed.push_back(frame_part(tracks, points, &frames.back()));
    if (!framed.back()) {
      frames.back().orientation = Eigen::VectorXd::Constant(tracks.num_frames, std::nan(""));
      frames.back().centroid.assign(tracks.num_frames, Eigen::Vector2d::Constant(std::nan("")));
    }
  }
  model.num_objects = static_cast<int>(objects.size());
  for (const synth::TruthJoint& tj : truth.joints) {
    const auto a = model_part.find(tj.parts[0]), b = model_part.find(tj.parts[1]);
    if (a == model_part.end() || b == model_part.end()) continue;  // a part without points
    if (!framed[a->second] || !framed[b->second]) continue;
    std::array<int, 2> ids{std::min(a->second, b->second), std::max(a->second, b->second)};
    bool together = false;  // in some frame
    for (int t = 0; t < tracks.num_frames && !together; ++t) together = frames[ids[0]].posed(t) && frames[ids[1]].posed(t);
    if (!together) continue;
    model.joints.push_back(fit_joint(frames[ids[0]], frames[ids[1]], ids));
    model.tree.push_back({a->second, b->second});
  }
  mark_frames_posed(frames, &model);
  model.timings.total = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return model;
}

}  // namespace armature::eval
