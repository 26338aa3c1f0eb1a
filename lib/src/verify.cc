// Stage 7 — inaccuracy μ of each hypothesis, selection of the best valid one per pair.
#include "armature/verify.h"

#include <cmath>
#include <map>

namespace armature {

std::string VerifyOptions::validate() const {
  if (!(max_inaccuracy > 0) || !std::isfinite(max_inaccuracy)) {
    return "verify.max_inaccuracy (ε_v) must be a finite number of pixels > 0, got " +
           std::to_string(max_inaccuracy);
  }
  return {};
}

double inaccuracy(const Part& a, const Part& b, const Hypothesis& h, double give_up_at) {
  double mu = 0;
  const int frames = static_cast<int>(a.centroid.size());
  for (int t = 0; t < frames && mu < give_up_at; ++t) {
    mu = std::max(mu, (a.to_world(t, h.c_part_a) - b.to_world(t, h.c_part_b)).norm());
  }
  return mu;
}

std::vector<Joint> verify_hypotheses(const std::vector<Part>& parts,
                                     const std::vector<Hypothesis>& hypotheses,
                                     const VerifyOptions& options) {
  // Per pair, the best valid hypothesis so far and its μ.
  std::map<std::pair<int, int>, std::pair<const Hypothesis*, double>> best;
  for (const Hypothesis& h : hypotheses) {
    auto it = best.find({h.part_a, h.part_b});
    // A hypothesis must beat ε_v and, strictly, the pair's best so far.
    const double bound = it == best.end() ? options.max_inaccuracy : it->second.second;
    const double mu = inaccuracy(parts[h.part_a], parts[h.part_b], h, bound);
    if (mu >= bound) continue;
    best[{h.part_a, h.part_b}] = {&h, mu};
  }
  std::vector<Joint> joints;
  for (const auto& [pair, chosen] : best) {
    const Hypothesis& h = *chosen.first;
    const Part& a = parts[h.part_a];
    const Part& b = parts[h.part_b];
    Joint j;
    j.part_a = h.part_a;
    j.part_b = h.part_b;
    j.inaccuracy = chosen.second;
    j.t1 = h.t1;
    j.t2 = h.t2;
    j.c_part_a = h.c_part_a;
    j.c_part_b = h.c_part_b;
    j.track.resize(a.centroid.size());
    for (size_t t = 0; t < j.track.size(); ++t) {
      j.track[t] = (a.to_world(t, h.c_part_a) + b.to_world(t, h.c_part_b)) / 2;
    }
    joints.push_back(std::move(j));
  }
  return joints;
}

}  // namespace armature
