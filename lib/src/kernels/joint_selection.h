// Stage 7's inner loop: the least-μ valid hypothesis of a pair of parts, with each part's
// rotations computed once and each hypothesis first checked at a few frames.
#pragma once

#include "armature/verify.h"

#include <optional>
#include <vector>

namespace armature::kernels {

// cos and sin of a part's orientation at every frame: what Part::to_world computes each time.
struct PartRotations {
  std::vector<double> cos, sin;
  PartRotations() = default;
  explicit PartRotations(const Part& p);
};
std::vector<PartRotations> rotations_of(const std::vector<Part>& parts, int threads);

// The least-μ valid hypothesis (μ < max_inaccuracy; ties: the first) of one pair among
// [first, last), as a joint: the same as inaccuracy() of each and the least kept. Each is checked
// at `check_first` frames before the pass over every frame: a violation there rejects it early.
std::optional<Joint> select_joint(const Part& a, const PartRotations& ra, const Part& b,
                                  const PartRotations& rb, const Hypothesis* first,
                                  const Hypothesis* last, const std::vector<int>& check_first,
                                  double max_inaccuracy);

}  // namespace armature::kernels
