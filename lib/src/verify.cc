// Stage 7 — inaccuracy μ of each hypothesis, selection of the best valid one per pair.
#include "armature/verify.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <optional>

namespace armature {

const SettingsTable<VerifyOptions>& verify_settings() {
  static const SettingsTable<VerifyOptions> table = {
      member_setting("eps_v", &VerifyOptions::max_inaccuracy, "px", {0, INFINITY, true, true},
                     "eps_v: a joint is valid iff its two part-frame positions stay closer than "
                     "this in every frame"),
  };
  return table;
}

std::string VerifyOptions::validate() const { return validate_settings(verify_settings(), *this); }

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

// The least-μ valid hypothesis of one pair among [first, last), as a joint. Each is checked at
// `check_first` frames before the pass over every frame: a violation there rejects it early.
std::optional<Joint> select_joint(const Part& a, const PartRotations& ra, const Part& b,
                                  const PartRotations& rb, const Hypothesis* first,
                                  const Hypothesis* last, const std::vector<int>& check_first,
                                  double max_inaccuracy) {
  const int frames = static_cast<int>(a.centroid.size());
  const Hypothesis* best = nullptr;
  double bound = max_inaccuracy;  // beat ε_v and, strictly, the best so far
  for (const Hypothesis* h = first; h != last; ++h) {
    auto at = [&](int t) { return gap(a, ra, h->c_part_a, b, rb, h->c_part_b, t); };
    if (std::any_of(check_first.begin(), check_first.end(), [&](int t) { return at(t) >= bound; })) {
      continue;
    }
    double mu = 0;
    for (int t = 0; t < frames && mu < bound; ++t) mu = std::max(mu, at(t));
    if (mu >= bound) continue;
    best = h;
    bound = mu;
  }
  if (!best) return {};
  return make_joint(a, b, *best, bound);
}

std::vector<PartRotations> rotations_of(const std::vector<Part>& parts, int threads) {
  std::vector<PartRotations> out(parts.size());
  const int n = static_cast<int>(parts.size());
#pragma omp parallel for num_threads(threads) schedule(static)
  for (int p = 0; p < n; ++p) out[p] = PartRotations(parts[p]);
  return out;
}

std::vector<Joint> found(std::vector<std::optional<Joint>>& chosen) {
  std::vector<Joint> joints;
  for (auto& j : chosen) {
    if (j) joints.push_back(std::move(*j));
  }
  return joints;
}

}  // namespace

std::vector<Joint> find_joints(const std::vector<Part>& parts, int num_frames,
                               const HypothesesOptions& hypotheses, const VerifyOptions& verify,
                               int threads) {
  const std::vector<PartRotations> rotations = rotations_of(parts, threads);
  const std::vector<int> instants = window_boundaries(num_frames, hypotheses.num_windows);
  const std::vector<std::pair<int, int>> pairs = part_pairs(static_cast<int>(parts.size()));
  std::vector<std::optional<Joint>> chosen(pairs.size());
  const int num_pairs = static_cast<int>(pairs.size());
#pragma omp parallel for num_threads(threads) schedule(dynamic)
  for (int k = 0; k < num_pairs; ++k) {
    const auto [ia, ib] = pairs[k];
    const std::vector<Hypothesis> h = pair_hypotheses(parts, ia, ib, instants, hypotheses.min_rotation);
    chosen[k] = select_joint(parts[ia], rotations[ia], parts[ib], rotations[ib], h.data(),
                             h.data() + h.size(), instants, verify.max_inaccuracy);
  }
  return found(chosen);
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
  const std::vector<PartRotations> rotations = rotations_of(parts, threads);
  std::vector<std::optional<Joint>> chosen(runs.size());
  const int num_runs = static_cast<int>(runs.size());
#pragma omp parallel for num_threads(threads) schedule(dynamic)
  for (int r = 0; r < num_runs; ++r) {
    const Hypothesis& h = hypotheses[runs[r].first];
    chosen[r] = select_joint(parts[h.part_a], rotations[h.part_a], parts[h.part_b], rotations[h.part_b],
                             hypotheses.data() + runs[r].first, hypotheses.data() + runs[r].second, {},
                             options.max_inaccuracy);
  }
  return found(chosen);
}

}  // namespace armature
