// Truth JSON writing and reading.
#include "armature/synth/truth.h"

#include "armature/json.h"
#include "armature/synth/simulate.h"

#include <algorithm>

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
  if (t.frames > 0) j["frames"] = t.frames;  // 0: a user's labels, which need not say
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
  // A truth that says nothing of joints is written so, not as one whose object has none.
  if (t.joints_given) {
    j["joints"] = Json::array();
    j["tree"] = Json::array();
    for (const TruthJoint& joint : t.joints) {
      j["joints"].push_back({{"parts", joint.parts}, {"track", track_to_json(joint.track)},
                             {"constraint_error", joint.constraint_error}});
      j["tree"].push_back(joint.parts);
    }
  }
  j["max_constraint_error"] = t.max_constraint_error;
  return j;
}

// The user's own labelled tracks are truth too: only points[{id, part}] is required. Every
// other field is read when it is there, so that what it scores is scored: joints and the tree
// when `joints` is given, which then needs `frames`; the parts' names, lengths and parents when
// `parts` is; without `parts`, one part per label.
Truth parse_truth_json(const std::string& text, const std::string& source) {
  const Json j = parse_json(text, source);
  if (!j.is_object()) throw Error(source + ": expected an object with points[{id, part}]");
  auto optional = [](const Json& o, const char* key, auto fallback, const std::string& where) {
    return o.contains(key) ? json_field<decltype(fallback)>(o, key, where) : fallback;
  };
  Truth t;
  t.scene = optional(j, "scene", std::string(), source);
  t.seed = optional(j, "seed", uint64_t{0}, source);
  t.frames = optional(j, "frames", 0, source);
  if (j.contains("frames") && t.frames < 1) throw Error(source + ".frames: must be ≥ 1");
  if (j.contains("settings")) t.settings = j["settings"];
  if (j.contains("image")) {
    const auto image = json_field<std::array<int, 2>>(j, "image", source);
    if (image[0] < 1 || image[1] < 1) throw Error(source + ".image: expected [width, height] ≥ 1 px");
    t.width = image[0];
    t.height = image[1];
  }
  const Json& points = json_array(j, "points", source);
  std::vector<bool> object_given;
  for (size_t i = 0; i < points.size(); ++i) {
    const std::string where = source + ": points[" + std::to_string(i) + "]";
    TruthPoint p;
    p.id = json_field<int>(points[i], "id", where);
    p.part = json_field<int>(points[i], "part", where);
    if (p.part < -1) throw Error(where + ".part: expected a part id ≥ 0, or −1 for none");
    p.kind = points[i].contains("kind") ? parse_kind(json_field<std::string>(points[i], "kind", where), where + ".kind")
                                        : (p.part >= 0 ? PointKind::kLink : PointKind::kOutlier);
    p.object = optional(points[i], "object", -1, where);
    object_given.push_back(points[i].contains("object"));
    t.points.push_back(p);
  }
  if (j.contains("parts")) {
    const Json& parts = json_array(j, "parts", source);
    for (size_t i = 0; i < parts.size(); ++i) {
      const std::string where = source + ": parts[" + std::to_string(i) + "]";
      TruthPart p;
      p.id = json_field<int>(parts[i], "id", where);
      if (p.id != static_cast<int>(i)) throw Error(where + ".id: expected " + std::to_string(i));
      p.object = optional(parts[i], "object", 0, where);
      p.parent = optional(parts[i], "parent", -1, where);
      if (p.parent < -1 || p.parent >= static_cast<int>(parts.size())) {
        throw Error(where + ".parent: no part " + std::to_string(p.parent));
      }
      p.name = optional(parts[i], "name", "part " + std::to_string(i), where);
      p.length = optional(parts[i], "length", 0.0, where);
      p.width = optional(parts[i], "width", 0.0, where);
      p.background = optional(parts[i], "background", false, where);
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
  } else {
    int most = -1;
    for (const TruthPoint& p : t.points) most = std::max(most, p.part);
    if (most > 1000000) throw Error(source + ": points name part " + std::to_string(most) + "; at most 10^6 parts");
    for (int k = 0; k <= most; ++k) {
      TruthPart p;
      p.id = k;
      p.name = "part " + std::to_string(k);
      t.parts.push_back(p);
    }
  }
  for (size_t i = 0; i < t.points.size(); ++i) {
    TruthPoint& p = t.points[i];
    if (p.part >= static_cast<int>(t.parts.size())) {
      throw Error(source + ": point " + std::to_string(p.id) + " names part " + std::to_string(p.part) +
                  " of " + std::to_string(t.parts.size()));
    }
    if (!object_given[i] && p.part >= 0) p.object = t.parts[p.part].object;
  }
  t.joints_given = j.contains("joints");
  if (t.joints_given) {
    const Json& joints = json_array(j, "joints", source);
    if (!joints.empty() && t.frames == 0) throw Error(source + ".frames: needed to score the joints' tracks");
    for (size_t i = 0; i < joints.size(); ++i) {
      const std::string where = source + ": joints[" + std::to_string(i) + "]";
      TruthJoint joint;
      joint.parts = json_field<std::array<int, 2>>(joints[i], "parts", where);
      for (int p : joint.parts) {
        if (p < 0 || p >= static_cast<int>(t.parts.size())) throw Error(where + ".parts: no part " + std::to_string(p));
      }
      joint.track = json_track(joints[i], "track", t.frames, where);
      joint.constraint_error = optional(joints[i], "constraint_error", 0.0, where);
      t.joints.push_back(std::move(joint));
    }
  }
  t.max_constraint_error = optional(j, "max_constraint_error", 0.0, source);
  return t;
}

Truth read_truth_json(const std::string& path) { return parse_truth_json(read_text_file(path), path); }

}  // namespace armature::synth
