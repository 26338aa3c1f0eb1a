// The plain formulas the kernels are tested against.
#include "reference.h"

namespace armature::reference {

std::vector<Hypothesis> generate_hypotheses(const std::vector<Part>& parts, int num_frames,
                                            const HypothesesOptions& options) {
  const std::vector<int> instants = window_boundaries(num_frames, options.num_windows);
  std::vector<Hypothesis> out;
  for (const auto& [a, b] : part_pairs(static_cast<int>(parts.size()))) {
    for (const Hypothesis& h : pair_hypotheses(parts, a, b, instants, options.min_rotation)) out.push_back(h);
  }
  return out;
}

std::vector<Joint> verify_hypotheses(const std::vector<Part>& parts, const std::vector<Hypothesis>& hypotheses,
                                     const VerifyOptions& options) {
  std::vector<Joint> joints;
  for (size_t first = 0, last = 0; first < hypotheses.size(); first = last) {
    while (last < hypotheses.size() && hypotheses[last].part_a == hypotheses[first].part_a &&
           hypotheses[last].part_b == hypotheses[first].part_b) {
      ++last;
    }
    const Part& a = parts[hypotheses[first].part_a];
    const Part& b = parts[hypotheses[first].part_b];
    const Hypothesis* best = nullptr;
    double best_mu = options.max_inaccuracy;
    for (size_t k = first; k < last; ++k) {
      const double mu = inaccuracy(a, b, hypotheses[k]);
      if (mu < best_mu) {
        best = &hypotheses[k];
        best_mu = mu;
      }
    }
    if (!best) continue;
    Joint j;
    j.part_a = best->part_a;
    j.part_b = best->part_b;
    j.inaccuracy = best_mu;
    j.t1 = best->t1;
    j.t2 = best->t2;
    j.c_part_a = best->c_part_a;
    j.c_part_b = best->c_part_b;
    for (size_t t = 0; t < a.centroid.size(); ++t) {
      j.track.push_back((a.to_world(t, best->c_part_a) + b.to_world(t, best->c_part_b)) / 2);
    }
    joints.push_back(std::move(j));
  }
  return joints;
}

std::vector<double> base_dissimilarities(const Signals& signals,
                                         const std::vector<std::array<int, 2>>& adjacency) {
  std::vector<double> out;
  for (const auto& [u, v] : adjacency) out.push_back(dissimilarity(signals.col(u), signals.col(v)));
  return out;
}

PyramidInput base_of(const Trajectories& tracks, const Triangulation& tri, const FilterResult& filter,
                     int threads) {
  DualGraph graph = dual_graph(tri, filter);
  TriangleSignals signals = triangle_orientations(tracks, tri, graph.triangle_ids, graph.adjacency, threads);
  return pyramid_input(std::move(graph), std::move(signals));
}

}  // namespace armature::reference
