// Stage 7 — inaccuracy μ of each hypothesis, selection of the best valid one per pair.
#include "armature/verify.h"

#include <cmath>
#include <optional>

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
                                     const VerifyOptions& options, int threads) {
  // Runs of hypotheses of one pair.
  std::vector<std::pair<size_t, size_t>> runs;
  for (size_t k = 0; k < hypotheses.size(); ++k) {
    const Hypothesis& h = hypotheses[k];
    if (runs.empty() || hypotheses[runs.back().first].part_a != h.part_a ||
        hypotheses[runs.back().first].part_b != h.part_b) {
      runs.push_back({k, k});
    }
    runs.back().second = k + 1;
  }
  std::vector<std::optional<Joint>> chosen(runs.size());
  const int num_runs = static_cast<int>(runs.size());
#pragma omp parallel for num_threads(threads) schedule(dynamic)
  for (int r = 0; r < num_runs; ++r) {
    // The best valid hypothesis so far: it must beat ε_v and, strictly, the best before it.
    const Hypothesis* best = nullptr;
    double bound = options.max_inaccuracy;
    for (size_t k = runs[r].first; k < runs[r].second; ++k) {
      const Hypothesis& h = hypotheses[k];
      const double mu = inaccuracy(parts[h.part_a], parts[h.part_b], h, bound);
      if (mu >= bound) continue;
      best = &h;
      bound = mu;
    }
    if (!best) continue;
    const Part& a = parts[best->part_a];
    const Part& b = parts[best->part_b];
    Joint j;
    j.part_a = best->part_a;
    j.part_b = best->part_b;
    j.inaccuracy = bound;
    j.t1 = best->t1;
    j.t2 = best->t2;
    j.c_part_a = best->c_part_a;
    j.c_part_b = best->c_part_b;
    j.track.resize(a.centroid.size());
    for (size_t t = 0; t < j.track.size(); ++t) {
      j.track[t] = (a.to_world(t, best->c_part_a) + b.to_world(t, best->c_part_b)) / 2;
    }
    chosen[r] = std::move(j);
  }
  std::vector<Joint> joints;
  for (auto& j : chosen) {
    if (j) joints.push_back(std::move(*j));
  }
  return joints;
}

}  // namespace armature
