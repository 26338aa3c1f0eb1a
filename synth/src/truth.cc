// Truth JSON writing and reading.
#include "armature/synth/truth.h"

#include "armature/json.h"
#include "armature/synth/simulate.h"

namespace armature::synth {
namespace {

using Json = nlohmann::ordered_json;

PointKind parse_kind(const std::string& s, const std::string& where) {
  for (PointKind k : {PointKind::kLink, PointKind::kBackground, PointKind::kSliding, PointKind::kOutlier}) {
    if (to_string(k) == s) return k;
  }
  throw Error(where + ": expected link, background, sliding or outlier, got \"" + s + "\"");
}

}  // namespace

Json truth_to_json(const Truth& t) {
  Json j;
  j["scene"] = t.scene;
  j["seed"] = t.seed;
  j["frames"] = t.frames;
  j["fps"] = kFramesPerSecond;
  j["pixels_per_meter"] = kPixelsPerMeter;
  j["image"] = {t.width, t.height};
  j["settings"] = t.settings;
  j["points"] = Json::array();
  for (const TruthPoint& p : t.points) {
    j["points"].push_back({{"id", p.id}, {"kind", to_string(p.kind)}, {"part", p.part}, {"object", p.object}});
  }
  j["parts"] = Json::array();
  for (const TruthPart& p : t.parts) {
    j["parts"].push_back({{"id", p.id}, {"object", p.object}, {"parent", p.parent}, {"name", p.name},
                          {"length", p.length}, {"width", p.width}, {"background", p.background}});
    if (!p.pose.empty()) {
      Json pose = Json::array();
      for (const Eigen::Vector3d& q : p.pose) pose.push_back({q.x(), q.y(), q.z()});
      j["parts"].back()["pose"] = std::move(pose);
    }
  }
  j["joints"] = Json::array();
  j["tree"] = Json::array();
  for (const TruthJoint& joint : t.joints) {
    j["joints"].push_back({{"parts", joint.parts}, {"track", track_to_json(joint.track)},
                           {"constraint_error", joint.constraint_error}});
    j["tree"].push_back(joint.parts);
  }
  j["max_constraint_error"] = t.max_constraint_error;
  return j;
}

Truth parse_truth_json(const std::string& text, const std::string& source) {
  const Json j = parse_json(text, source);
  Truth t;
  t.scene = json_field<std::string>(j, "scene", source);
  t.seed = json_field<uint64_t>(j, "seed", source);
  t.frames = json_field<int>(j, "frames", source);
  if (t.frames < 1) throw Error(source + ".frames: must be ≥ 1");
  if (j.contains("settings")) t.settings = j["settings"];
  if (j.contains("image")) {
    const auto image = json_field<std::array<int, 2>>(j, "image", source);
    if (image[0] < 1 || image[1] < 1) throw Error(source + ".image: expected [width, height] ≥ 1 px");
    t.width = image[0];
    t.height = image[1];
  }
  const Json& points = json_array(j, "points", source);
  for (size_t i = 0; i < points.size(); ++i) {
    const std::string where = source + ": points[" + std::to_string(i) + "]";
    TruthPoint p;
    p.id = json_field<int>(points[i], "id", where);
    p.kind = parse_kind(json_field<std::string>(points[i], "kind", where), where + ".kind");
    p.part = json_field<int>(points[i], "part", where);
    p.object = json_field<int>(points[i], "object", where);
    t.points.push_back(p);
  }
  const Json& parts = json_array(j, "parts", source);
  for (size_t i = 0; i < parts.size(); ++i) {
    const std::string where = source + ": parts[" + std::to_string(i) + "]";
    TruthPart p;
    p.id = json_field<int>(parts[i], "id", where);
    if (p.id != static_cast<int>(i)) throw Error(where + ".id: expected " + std::to_string(i));
    p.object = json_field<int>(parts[i], "object", where);
    p.parent = json_field<int>(parts[i], "parent", where);
    p.name = json_field<std::string>(parts[i], "name", where);
    p.length = json_field<double>(parts[i], "length", where);
    p.width = json_field<double>(parts[i], "width", where);
    p.background = json_field<bool>(parts[i], "background", where);
    if (parts[i].contains("pose")) {
      for (const auto& q : json_field<std::vector<std::array<double, 3>>>(parts[i], "pose", where)) {
        p.pose.emplace_back(q[0], q[1], q[2]);
      }
      if (static_cast<int>(p.pose.size()) != t.frames) {
        throw Error(where + ".pose: expected " + std::to_string(t.frames) + " frames, got " +
                    std::to_string(p.pose.size()));
      }
    }
    t.parts.push_back(p);
  }
  for (const TruthPoint& p : t.points) {
    if (p.part >= static_cast<int>(t.parts.size())) {
      throw Error(source + ": point " + std::to_string(p.id) + " names part " + std::to_string(p.part) +
                  " of " + std::to_string(t.parts.size()));
    }
  }
  const Json& joints = json_array(j, "joints", source);
  for (size_t i = 0; i < joints.size(); ++i) {
    const std::string where = source + ": joints[" + std::to_string(i) + "]";
    TruthJoint joint;
    joint.parts = json_field<std::array<int, 2>>(joints[i], "parts", where);
    for (int p : joint.parts) {
      if (p < 0 || p >= static_cast<int>(t.parts.size())) throw Error(where + ".parts: no part " + std::to_string(p));
    }
    joint.track = json_track(joints[i], "track", t.frames, where);
    joint.constraint_error = json_field<double>(joints[i], "constraint_error", where);
    t.joints.push_back(std::move(joint));
  }
  t.max_constraint_error = json_field<double>(j, "max_constraint_error", source);
  return t;
}

Truth read_truth_json(const std::string& path) { return parse_truth_json(read_text_file(path), path); }

}  // namespace armature::synth
