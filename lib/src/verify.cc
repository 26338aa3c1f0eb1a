// Stage 7 — inaccuracy μ of each hypothesis, selection of the best valid one per pair.
#include "armature/verify.h"

#include <Eigen/Geometry>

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

namespace {

// The joint of pair (a, b) from its chosen hypothesis.
Joint make_joint(const Part& a, const Part& b, const Hypothesis& h, double mu) {
  Joint j;
  j.part_a = h.part_a;
  j.part_b = h.part_b;
  j.inaccuracy = mu;
  j.t1 = h.t1;
  j.t2 = h.t2;
  j.c_part_a = h.c_part_a;
  j.c_part_b = h.c_part_b;
  j.track.resize(a.centroid.size());
  for (size_t t = 0; t < j.track.size(); ++t) {
    j.track[t] = (a.to_world(t, h.c_part_a) + b.to_world(t, h.c_part_b)) / 2;
  }
  return j;
}

// cos and sin of a part's orientation at every frame: what Part::to_world computes each time.
struct PartRotations {
  std::vector<double> cos, sin;
  PartRotations() = default;
  explicit PartRotations(const Part& p) : cos(p.orientation.size()), sin(p.orientation.size()) {
    for (Eigen::Index t = 0; t < p.orientation.size(); ++t) {
      const Eigen::Matrix2d r = Eigen::Rotation2Dd(p.orientation[t]).toRotationMatrix();
      cos[t] = r(0, 0);
      sin[t] = r(1, 0);
    }
  }
};

// Distance at frame t between the joint as seen from A and from B.
double gap(const Part& a, const PartRotations& ra, const Eigen::Vector2d& ca, const Part& b,
           const PartRotations& rb, const Eigen::Vector2d& cb, int t) {
  Eigen::Matrix2d r;
  r << ra.cos[t], -ra.sin[t], ra.sin[t], ra.cos[t];
  const Eigen::Vector2d pa = a.centroid[t] + r * ca;
  r << rb.cos[t], -rb.sin[t], rb.sin[t], rb.cos[t];
  const Eigen::Vector2d pb = b.centroid[t] + r * cb;
  return (pa - pb).norm();
}

}  // namespace

std::vector<Joint> find_joints(const std::vector<Part>& parts, int num_frames,
                               const HypothesesOptions& hypotheses, const VerifyOptions& verify,
                               int threads) {
  const int num_parts = static_cast<int>(parts.size());
  std::vector<PartRotations> rotations(parts.size());
#pragma omp parallel for num_threads(threads) schedule(static)
  for (int p = 0; p < num_parts; ++p) rotations[p] = PartRotations(parts[p]);
  const std::vector<int> instants = window_boundaries(num_frames, hypotheses.num_windows);
  const std::vector<std::pair<int, int>> pairs = part_pairs(num_parts);
  std::vector<std::optional<Joint>> chosen(pairs.size());
  const int num_pairs = static_cast<int>(pairs.size());
#pragma omp parallel for num_threads(threads) schedule(dynamic)
  for (int k = 0; k < num_pairs; ++k) {
    const auto [ia, ib] = pairs[k];
    const Part& a = parts[ia];
    const Part& b = parts[ib];
    const PartRotations& ra = rotations[ia];
    const PartRotations& rb = rotations[ib];
    std::optional<Hypothesis> best;
    double bound = verify.max_inaccuracy;  // beat ε_v and, strictly, the best so far
    for (const Hypothesis& h : pair_hypotheses(parts, ia, ib, instants, hypotheses.min_rotation)) {
      bool rejected = false;
      for (int t : instants) {
        if (gap(a, ra, h.c_part_a, b, rb, h.c_part_b, t) >= bound) {
          rejected = true;
          break;
        }
      }
      if (rejected) continue;
      double mu = 0;
      for (int t = 0; t < num_frames && mu < bound; ++t) {
        mu = std::max(mu, gap(a, ra, h.c_part_a, b, rb, h.c_part_b, t));
      }
      if (mu >= bound) continue;
      best = h;
      bound = mu;
    }
    if (best) chosen[k] = make_joint(a, b, *best, bound);
  }
  std::vector<Joint> joints;
  for (auto& j : chosen) {
    if (j) joints.push_back(std::move(*j));
  }
  return joints;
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
    if (best) chosen[r] = make_joint(parts[best->part_a], parts[best->part_b], *best, bound);
  }
  std::vector<Joint> joints;
  for (auto& j : chosen) {
    if (j) joints.push_back(std::move(*j));
  }
  return joints;
}

}  // namespace armature
