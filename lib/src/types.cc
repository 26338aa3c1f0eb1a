// Construction and validation of trajectories.
#include "armature/types.h"

#include "kernels/simd.h"

#include <algorithm>
#include <numeric>
#include <sstream>

namespace armature {
namespace {

// Whether v[0..n) are all finite: x − x is 0 for a finite x and NaN for ±∞ and NaN.
ARMATURE_CLONES bool all_finite(const double* v, size_t n) {
  // x − x is 0 for a finite x and NaN for ±inf and NaN, which the sum keeps.
  return simd::reduce(size_t{0}, n, 0.0, [v](auto type, size_t i) {
    const auto x = simd::load<decltype(type)>(v + i);
    return x - x;
  }, simd::Sum{}) == 0;
}

}  // namespace

Trajectories Trajectories::from_frames(const std::vector<std::vector<Eigen::Vector2d>>& p_frames) {
  Trajectories out;
  out.num_frames = static_cast<int>(p_frames.size());
  const size_t n = p_frames.empty() ? 0 : p_frames[0].size();
  out.point_ids.resize(n);
  std::iota(out.point_ids.begin(), out.point_ids.end(), 0);
  out.p_image.resize(n * p_frames.size());
  for (size_t t = 0; t < p_frames.size(); ++t) {
    if (p_frames[t].size() != n) {
      throw Error("trajectories: every frame needs " + std::to_string(n) + " points, frame " +
                  std::to_string(t) + " has " + std::to_string(p_frames[t].size()));
    }
    for (size_t i = 0; i < n; ++i) out.at(static_cast<int>(t), static_cast<int>(i)) = p_frames[t][i];
  }
  return out;
}

void validate_layout(const Trajectories& tracks, const std::string& source) {
  const int n = tracks.num_points();
  if (n < 3) {
    throw Error(source + ": need at least 3 points to form a triangle, got " + std::to_string(n));
  }
  if (tracks.num_frames < 2) {
    throw Error(source + ": need at least 2 frames to observe motion, got " +
                std::to_string(tracks.num_frames));
  }
  if (tracks.p_image.size() != static_cast<size_t>(n) * tracks.num_frames) {
    throw Error(source + ": holds " + std::to_string(tracks.p_image.size()) + " positions for " +
                std::to_string(n) + " points × " + std::to_string(tracks.num_frames) + " frames");
  }
  if (!tracks.seen.empty() && tracks.seen.size() != tracks.p_image.size()) {
    throw Error(source + ": holds " + std::to_string(tracks.seen.size()) + " visibility flags for " +
                std::to_string(tracks.p_image.size()) + " positions");
  }
}

int Trajectories::seen_frames(int i) const {
  if (seen.empty()) return num_frames;
  const uint8_t* s = seen.data() + static_cast<size_t>(i) * num_frames;
  return static_cast<int>(std::count(s, s + num_frames, uint8_t{1}));
}

Trajectories complete_tracks(const Trajectories& tracks, std::vector<int>* dropped) {
  if (dropped) dropped->clear();
  if (tracks.complete()) return tracks;
  Trajectories out;
  out.num_frames = tracks.num_frames;
  // Sized once: grown by doubling, the copy of dense tracks would hold up to twice their size.
  size_t kept = 0;
  for (int i = 0; i < tracks.num_points(); ++i) kept += tracks.seen_frames(i) == tracks.num_frames;
  out.point_ids.reserve(kept);
  out.p_image.reserve(kept * static_cast<size_t>(tracks.num_frames));
  for (int i = 0; i < tracks.num_points(); ++i) {
    if (tracks.seen_frames(i) < tracks.num_frames) {
      if (dropped) dropped->push_back(tracks.point_ids[i]);
      continue;
    }
    out.point_ids.push_back(tracks.point_ids[i]);
    out.p_image.insert(out.p_image.end(), tracks.track(i), tracks.track(i) + tracks.num_frames);
  }
  return out;
}

void split_complete_tracks(Trajectories* tracks, Trajectories* rest, std::vector<int>* dropped) {
  dropped->clear();
  *rest = Trajectories();
  rest->num_frames = tracks->num_frames;
  if (tracks->complete()) return;
  const size_t frames = static_cast<size_t>(tracks->num_frames);
  size_t kept = 0;
  for (int i = 0; i < tracks->num_points(); ++i) {
    const Eigen::Vector2d* track = tracks->track(i);
    if (tracks->seen_frames(i) < tracks->num_frames) {
      dropped->push_back(tracks->point_ids[i]);
      rest->point_ids.push_back(tracks->point_ids[i]);
      rest->p_image.insert(rest->p_image.end(), track, track + frames);
      rest->seen.insert(rest->seen.end(), tracks->seen.begin() + i * frames, tracks->seen.begin() + (i + 1) * frames);
      continue;
    }
    // Down in place: the kept tracks never overtake the one being read.
    if (kept != static_cast<size_t>(i)) {
      std::copy(track, track + frames, tracks->p_image.begin() + kept * frames);
      tracks->point_ids[kept] = tracks->point_ids[i];
    }
    ++kept;
  }
  tracks->point_ids.resize(kept);
  tracks->p_image.resize(kept * frames);
  tracks->p_image.shrink_to_fit();
  tracks->seen.clear();
  tracks->seen.shrink_to_fit();
}

void validate_trajectories(const Trajectories& tracks, const std::string& source) {
  validate_layout(tracks, source);
  const int n = tracks.num_points();
  std::vector<int> ids = tracks.point_ids;
  std::sort(ids.begin(), ids.end());
  if (ids.front() < 0) {
    throw Error(source + ": point ids must be ≥ 0, got " + std::to_string(ids.front()));
  }
  if (const auto dup = std::adjacent_find(ids.begin(), ids.end()); dup != ids.end()) {
    throw Error(source + ": point id " + std::to_string(*dup) + " appears twice");
  }
  // One pass in memory order; the first bad position in frame order is looked for only if there is one.
  const bool finite = all_finite(tracks.p_image.data()->data(), 2 * tracks.p_image.size());
  for (int t = 0; !finite && t < tracks.num_frames; ++t) {
    for (int i = 0; i < n; ++i) {
      if (tracks.visible(t, i) && !tracks.at(t, i).allFinite()) {
        std::ostringstream msg;
        msg << source << ": point " << tracks.point_ids[i] << " at frame " << t
            << " has a non-finite position (" << tracks.at(t, i).x() << ", " << tracks.at(t, i).y()
            << ")";
        throw Error(msg.str());
      }
    }
  }
  std::vector<int> order;
  for (int i = 0; i < n; ++i) {
    if (tracks.visible(0, i)) order.push_back(i);
  }
  auto less = [&](int a, int b) {
    const auto &p = tracks.at(0, a), &q = tracks.at(0, b);
    return p.x() < q.x() || (p.x() == q.x() && p.y() < q.y());
  };
  std::sort(order.begin(), order.end(), less);
  for (size_t k = 1; k < order.size(); ++k) {
    if (tracks.at(0, order[k - 1]) == tracks.at(0, order[k])) {
      const int a = std::min(tracks.point_ids[order[k - 1]], tracks.point_ids[order[k]]);
      const int b = std::max(tracks.point_ids[order[k - 1]], tracks.point_ids[order[k]]);
      std::ostringstream msg;
      msg << source << ": points " << a << " and " << b << " are both at ("
          << tracks.at(0, order[k]).x() << ", " << tracks.at(0, order[k]).y()
          << ") in frame 0; the triangulation needs distinct positions";
      throw Error(msg.str());
    }
  }
}

}  // namespace armature
