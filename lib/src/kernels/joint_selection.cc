// Selecting a pair's joint among its hypotheses.
#include "kernels/joint_selection.h"

#include <Eigen/Geometry>

#include <algorithm>

namespace armature::kernels {
namespace {

// The joint of pair (a, b) from its chosen hypothesis (no track: find_joints).
Joint make_joint(const Hypothesis& h, double mu) {
  Joint j;
  j.part_a = h.part_a;
  j.part_b = h.part_b;
  j.inaccuracy = mu;
  j.t1 = h.t1;
  j.t2 = h.t2;
  j.c_part_a = h.c_part_a;
  j.c_part_b = h.c_part_b;
  return j;
}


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

PartRotations::PartRotations(const Part& p) : cos(p.orientation.size()), sin(p.orientation.size()) {
  for (Eigen::Index t = 0; t < p.orientation.size(); ++t) {
    const Eigen::Matrix2d r = Eigen::Rotation2Dd(p.orientation[t]).toRotationMatrix();
    cos[t] = r(0, 0);
    sin[t] = r(1, 0);
  }
}

std::vector<PartRotations> rotations_of(const std::vector<Part>& parts, int threads) {
  std::vector<PartRotations> out(parts.size());
  const int n = static_cast<int>(parts.size());
#pragma omp parallel for num_threads(threads) schedule(static)
  for (int p = 0; p < n; ++p) out[p] = PartRotations(parts[p]);
  return out;
}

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
  return make_joint(*best, bound);
}

}  // namespace armature::kernels
