// The model JSON: what extract() found, written and read back.
#include "armature/model_json.h"

#include "armature/json.h"

#include <algorithm>

namespace armature {
namespace {

nlohmann::ordered_json xy(const Eigen::Vector2d& p) { return {p.x(), p.y()}; }

}  // namespace

nlohmann::ordered_json model_to_json(const Model& model, bool with_timings) {
  nlohmann::ordered_json j;
  j["frames"] = model.frames;
  j["points"] = model.num_points;
  j["objects"] = model.num_objects;
  j["options"] = settings_to_json(extract_settings(), model.options);
  j["filter"] = {{"length_noise", model.length_noise}, {"threshold", model.relevance_threshold}};
  j["motion"] = {{"model", model.motion_model}, {"noise", model.motion_noise}, {"merges", model.motion_merges}};
  if (model.groups > 0) j["motion"]["groups"] = model.groups;  // told
  j["parts"] = nlohmann::ordered_json::array();
  for (const ModelPart& p : model.parts) {
    j["parts"].push_back(
        {{"id", p.id}, {"object", p.object}, {"points", p.points}, {"triangles", p.triangles}});
    if (!p.seen.empty()) j["parts"].back()["seen"] = p.seen;
  }
  j["joints"] = nlohmann::ordered_json::array();
  for (const ModelJoint& joint : model.joints) {
    j["joints"].push_back({{"parts", joint.parts},
                           {"inaccuracy", joint.inaccuracy},
                           {"local", {{"a", xy(joint.local_a)}, {"b", xy(joint.local_b)}}},
                           {"track", track_to_json(joint.track)}});
    if (!joint.seen.empty()) j["joints"].back()["seen"] = joint.seen;
  }
  j["tree"] = nlohmann::ordered_json::array();
  for (const auto& edge : model.tree) j["tree"].push_back(edge);
  j["unassigned"] = nlohmann::ordered_json::array();
  for (int id : model.unassigned) j["unassigned"].push_back(id);
  j["incomplete"] = model.incomplete;
  if (!model.block.empty()) j["block"] = model.block;
  if (with_timings) {
    const StageTimings& s = model.timings;
    j["timings"] = {{"triangulate", s.triangulate}, {"filter", s.filter},
                    {"orientation", s.orientation}, {"pyramid", s.pyramid},
                    {"parts", s.parts},             {"joints", s.joints},
                    {"tree", s.tree},
                    {"total", s.total}};
  }
  return j;
}

void write_model_json(const Model& model, const std::string& path, bool with_timings) {
  write_text_file_atomic(path, model_to_json(model, with_timings).dump(1) + "\n");
}

namespace {

// A joint's track has a position (not null) in some frame, and, when `seen` is given, in
// exactly the frames it names.
void check_track_seen(const ModelJoint& joint, const std::string& where) {
  std::vector<bool> in_seen(joint.track.size(), joint.seen.empty());
  for (const auto& [first, last] : joint.seen) std::fill(in_seen.begin() + first, in_seen.begin() + last + 1, true);
  bool any = false;
  for (size_t t = 0; t < joint.track.size(); ++t) {
    const bool given = joint.track[t].allFinite();
    any = any || given;
    if (!joint.seen.empty() && given != in_seen[t]) {
      throw Error(where + ".track[" + std::to_string(t) + "]: expected " +
                  (in_seen[t] ? "a position (the joint is seen in that frame)" : "null (the joint is not seen in that frame)"));
    }
  }
  if (!any && !joint.track.empty()) throw Error(where + ".track: expected a position in some frame, got only null");
}

Eigen::Vector2d json_xy(const nlohmann::ordered_json& j, const char* key, const std::string& where) {
  const auto xy = json_field<std::array<double, 2>>(j, key, where);
  return {xy[0], xy[1]};
}

// `seen`: ascending, disjoint frame intervals [first, last] within 0..frames−1.
std::vector<std::array<int, 2>> json_intervals(const nlohmann::ordered_json& j, int frames, const std::string& where) {
  const auto seen = json_field<std::vector<std::array<int, 2>>>(j, "seen", where);
  for (size_t k = 0; k < seen.size(); ++k) {
    const bool after = k == 0 || seen[k][0] > seen[k - 1][1] + 1;
    if (seen[k][0] < 0 || seen[k][1] < seen[k][0] || seen[k][1] >= frames || !after) {
      throw Error(where + ".seen[" + std::to_string(k) + "]: expected ascending, disjoint [first, last] frames in 0.." +
                  std::to_string(frames - 1));
    }
  }
  return seen;
}

}  // namespace

Model parse_model_json(const std::string& text, const std::string& source) {
  const nlohmann::ordered_json j = parse_json(text, source);
  Model m;
  m.frames = json_field<int>(j, "frames", source);
  m.num_points = json_field<int>(j, "points", source);
  m.num_objects = json_field<int>(j, "objects", source);
  if (m.frames < 1) throw Error(source + ".frames: must be ≥ 1, got " + std::to_string(m.frames));
  // A model of another program (a sweep's command method) has no settings of this one.
  if (j.contains("options")) settings_from_json(extract_settings(), j["options"], source + ": options", true, &m.options);
  if (j.contains("filter")) {
    m.length_noise = json_field<double>(j["filter"], "length_noise", source + ".filter");
    m.relevance_threshold = json_field<double>(j["filter"], "threshold", source + ".filter");
  }
  if (j.contains("motion")) {
    m.motion_noise = json_field<double>(j["motion"], "noise", source + ".motion");
    m.motion_merges = json_field<int>(j["motion"], "merges", source + ".motion");
    if (j["motion"].contains("model")) m.motion_model = json_field<std::string>(j["motion"], "model", source + ".motion");
    if (j["motion"].contains("groups")) m.groups = json_field<int>(j["motion"], "groups", source + ".motion");
  }
  const auto& parts = json_array(j, "parts", source);
  for (size_t i = 0; i < parts.size(); ++i) {
    const std::string where = source + ": parts[" + std::to_string(i) + "]";
    ModelPart p;
    p.id = json_field<int>(parts[i], "id", where);
    if (p.id != static_cast<int>(i)) throw Error(where + ".id: expected " + std::to_string(i));
    p.object = json_field<int>(parts[i], "object", where);
    p.points = json_field<std::vector<int>>(parts[i], "points", where);
    p.triangles = json_field<std::vector<std::array<int, 3>>>(parts[i], "triangles", where);
    if (parts[i].contains("seen")) p.seen = json_intervals(parts[i], m.frames, where);
    m.parts.push_back(std::move(p));
  }
  const int num_parts = static_cast<int>(m.parts.size());
  const auto& joints = json_array(j, "joints", source);
  for (size_t i = 0; i < joints.size(); ++i) {
    const std::string where = source + ": joints[" + std::to_string(i) + "]";
    ModelJoint joint;
    joint.parts = json_field<std::array<int, 2>>(joints[i], "parts", where);
    for (int p : joint.parts) {
      if (p < 0 || p >= num_parts) throw Error(where + ".parts: no part " + std::to_string(p));
    }
    joint.inaccuracy = json_field<double>(joints[i], "inaccuracy", where);
    if (!joints[i].contains("local")) throw Error(where + ": missing field \"local\"");
    joint.local_a = json_xy(joints[i]["local"], "a", where + ".local");
    joint.local_b = json_xy(joints[i]["local"], "b", where + ".local");
    joint.track = json_track(joints[i], "track", m.frames, where);
    if (joints[i].contains("seen")) joint.seen = json_intervals(joints[i], m.frames, where);
    check_track_seen(joint, where);
    m.joints.push_back(std::move(joint));
  }
  m.tree = json_field<std::vector<std::array<int, 2>>>(j, "tree", source);
  for (const auto& edge : m.tree) {
    for (int p : edge) {
      if (p < 0 || p >= num_parts) throw Error(source + ": tree names part " + std::to_string(p));
    }
  }
  m.unassigned = json_field<std::vector<int>>(j, "unassigned", source);
  if (j.contains("incomplete")) m.incomplete = json_field<std::vector<int>>(j, "incomplete", source);
  if (j.contains("block")) {
    const auto block = json_field<std::array<int, 2>>(j, "block", source);
    if (block[0] < 0 || block[1] <= block[0] || block[1] >= m.frames) {
      throw Error(source + ": block: expected [first, last] frames with 0 <= first < last < " + std::to_string(m.frames));
    }
    m.block = {block[0], block[1]};
  }
  return m;
}

Model read_model_json(const std::string& path) { return parse_model_json(read_text_file(path), path); }

void check_model_fits(const Model& model, const Trajectories& tracks, const std::string& model_source,
                      const std::string& tracks_source) {
  if (model.frames != tracks.num_frames || model.num_points != tracks.num_points()) {
    throw Error(model_source + ": a model of " + std::to_string(model.num_points) + " points × " +
                std::to_string(model.frames) + " frames does not fit " + tracks_source);
  }
  std::vector<int> ids = tracks.point_ids;
  std::sort(ids.begin(), ids.end());
  auto check = [&](int id, const std::string& where) {
    if (!std::binary_search(ids.begin(), ids.end(), id)) {
      throw Error(model_source + ": " + where + " names point " + std::to_string(id) + ", which " + tracks_source +
                  " does not have");
    }
  };
  for (const ModelPart& part : model.parts) {
    const std::string where = "parts[" + std::to_string(part.id) + "]";
    for (int id : part.points) check(id, where + ".points");
    for (const auto& tri : part.triangles) {
      for (int id : tri) check(id, where + ".triangles");
    }
  }
}

}  // namespace armature
