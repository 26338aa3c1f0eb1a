// The frames that grouping decisions read (stage 5b, the RANSAC peer).
#pragma once

#include <cstdint>
#include <vector>

namespace armature {

// Every frame up to `most`, else that many evenly spaced from the first to the last. Every
// statistic they feed is a mean over frames, which an even sample estimates whatever the
// length; this keeps the decisions' cost from growing with it.
constexpr int kDecisionFrames = 128;
inline std::vector<int> decision_frames(int frames, int most = kDecisionFrames) {
  std::vector<int> out;
  if (frames <= most) {
    for (int t = 0; t < frames; ++t) out.push_back(t);
  } else {
    for (int k = 0; k < most; ++k) {
      out.push_back(static_cast<int>((static_cast<int64_t>(k) * (frames - 1)) / (most - 1)));
    }
  }
  return out;
}

}  // namespace armature
