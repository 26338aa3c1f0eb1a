// extract() on small fuzzed trajectories. The bytes are: points (3 + b % 30), frames (2 + b % 15),
// the method (b % 4: default, paper, default told 1 + b / 4 % 4 parts, baseline-triangles;
// with bit 0x40, tracks that miss frames), then positions as little-endian 16-bit integers in
// eighths of a pixel, then with 0x40 each point's first frame (b % frames) and number of frames
// (1 + b % frames) seen (missing bytes are 0).
// The model must be the same on 1 and 2 threads, name only the points given, each in at most
// one part or unassigned or else left out as incomplete, and join only parts it has, at finite
// positions exactly where the joint is seen.
#include "armature/extract.h"
#include "armature/model_json.h"
#include "fuzz.h"

#include <cmath>
#include <set>

using namespace armature;

namespace {

void check(const Model& m, const Trajectories& tracks) {
  std::set<int> ids(tracks.point_ids.begin(), tracks.point_ids.end()), seen, parts;
  for (const ModelPart& p : m.parts) {
    if (!parts.insert(p.id).second) fuzz::fail("two parts with one id");
    for (int id : p.points) {
      if (!ids.count(id)) fuzz::fail("a part names a point not given");
      if (!seen.insert(id).second) fuzz::fail("a point in two parts");
    }
  }
  for (int id : m.unassigned) {
    if (!ids.count(id) || !seen.insert(id).second) fuzz::fail("an unassigned point not given or in a part");
  }
  // A point the method left out (the paper leaves out tracks that miss frames) is listed as
  // incomplete.
  const std::set<int> incomplete(m.incomplete.begin(), m.incomplete.end());
  for (int id : ids) {
    if (!seen.count(id) && !incomplete.count(id)) fuzz::fail("a point neither in a part, nor unassigned, nor left out");
  }
  for (const ModelJoint& j : m.joints) {
    if (!parts.count(j.parts[0]) || !parts.count(j.parts[1]) || j.parts[0] >= j.parts[1]) {
      fuzz::fail("a joint of parts the model lacks");
    }
    if (j.track.size() != static_cast<size_t>(tracks.num_frames)) fuzz::fail("a joint track of the wrong length");
    std::vector<bool> in_seen(j.track.size(), j.seen.empty());
    for (const auto& [first, last] : j.seen) {
      for (int t = first; t <= last; ++t) in_seen.at(t) = true;
    }
    for (size_t t = 0; t < j.track.size(); ++t) {
      if (j.track[t].allFinite() != in_seen[t]) fuzz::fail("a joint at a non-finite position where it is seen, or a position where not");
    }
  }
  for (const auto& e : m.tree) {
    if (!parts.count(e[0]) || !parts.count(e[1])) fuzz::fail("a tree edge of parts the model lacks");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  size_t at = 0;
  const auto byte = [&] { return at < size ? data[at++] : uint8_t{0}; };
  const int points = 3 + byte() % 30, frames = 2 + byte() % 15;
  const int method = byte();
  std::vector<std::vector<Eigen::Vector2d>> p(frames, std::vector<Eigen::Vector2d>(points));
  for (auto& frame : p) {
    for (Eigen::Vector2d& q : frame) {
      for (int k = 0; k < 2; ++k) {
        const int lo = byte(), hi = byte();
        q[k] = static_cast<int16_t>(lo | hi << 8) / 8.0;
      }
    }
  }
  Trajectories tracks = Trajectories::from_frames(p);
  if (method & 0x40) {
    tracks.seen.assign(tracks.p_image.size(), 0);
    for (int i = 0; i < points; ++i) {
      const int first = byte() % frames, length = 1 + byte() % frames;
      for (int t = 0; t < frames; ++t) {
        const bool seen = t >= first && t < first + length;
        tracks.seen[static_cast<size_t>(i) * frames + t] = seen;
        if (!seen) tracks.at(t, i) = Eigen::Vector2d::Constant(std::nan(""));
      }
    }
  }
  ExtractOptions options = method % 4 == 1 ? ExtractOptions::paper() : ExtractOptions{};
  const int groups = method % 4 == 2 ? 1 + method / 4 % 4 : 0;
  std::string first;
  for (int threads : {1, 2}) {
    options.num_threads = threads;
    Model m;
    // A refusal names the tracks, the triangulation of frame 0, or the number of parts told.
    const bool ok = fuzz::accepts([&] {
      m = method % 4 == 3 ? baseline_triangles(tracks, options) : extract(tracks, options, groups);
    }, {"trajectories", "triangulate", "groups"});
    const std::string text = ok ? model_to_json(m, false).dump() : "refused";
    if (ok) check(m, tracks);
    if (threads == 1) first = text;
    else if (text != first) fuzz::fail("a different model on 2 threads than on 1");
  }
  return 0;
}
