#include "ordered_residuals.h"

#include "parallel.h"
#include "spectral.h"
#include "subspace.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <limits>
#include <numeric>
#include <optional>

namespace armature {
namespace {

// The least-squares affine subspace of dimension ≤ `dim` of the columns `points` of y, from the
// eigendecomposition of their k × k Gram matrix (k points, far fewer than coordinates) or of
// their scatter (more).
Subspace fit(const Eigen::MatrixXd& y, const std::vector<int>& points, int dim) {
  const Eigen::Index k = static_cast<Eigen::Index>(points.size()), d = y.rows();
  Eigen::MatrixXd x(d, k);
  for (Eigen::Index c = 0; c < k; ++c) x.col(c) = y.col(points[c]);
  Subspace a;
  a.mean = x.rowwise().mean();
  x.colwise() -= a.mean;
  const bool gram = k <= d;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(gram ? Eigen::MatrixXd(x.transpose() * x)
                                                                   : Eigen::MatrixXd(x * x.transpose()));
  const Eigen::VectorXd& values = solver.eigenvalues();  // ascending
  const Eigen::Index m = values.size();
  const double largest = std::max(values[m - 1], 0.0);
  std::vector<Eigen::VectorXd> directions;
  for (Eigen::Index j = m - 1; j >= 0 && j >= m - dim; --j) {
    if (!(values[j] > 1e-12 * largest) || largest == 0) break;  // no spread left along it
    directions.push_back(gram ? Eigen::VectorXd(x * solver.eigenvectors().col(j) / std::sqrt(values[j]))
                              : Eigen::VectorXd(solver.eigenvectors().col(j)));
  }
  a.basis.resize(d, static_cast<Eigen::Index>(directions.size()));
  for (size_t j = 0; j < directions.size(); ++j) a.basis.col(static_cast<Eigen::Index>(j)) = directions[j];
  return a;
}

// The top of the ranking: of the hypotheses, the `top` of least residual for each point (ties:
// the lower hypothesis), as lists of points per hypothesis and of hypotheses per point.
void rank(const Eigen::MatrixXd& residuals, int top, std::vector<std::vector<int>>* best_of_point,
          std::vector<std::vector<int>>* points_of_best, int threads) {
  const int hypotheses = static_cast<int>(residuals.rows()), n = static_cast<int>(residuals.cols());
  best_of_point->assign(n, {});
#pragma omp parallel for num_threads(threads) schedule(static)
  for (int i = 0; i < n; ++i) {
    std::vector<int> order(hypotheses);
    std::iota(order.begin(), order.end(), 0);
    auto less = [&](int a, int b) { return residuals(a, i) < residuals(b, i) || (residuals(a, i) == residuals(b, i) && a < b); };
    std::nth_element(order.begin(), order.begin() + (top - 1), order.end(), less);
    order.resize(top);
    (*best_of_point)[i] = std::move(order);
  }
  points_of_best->assign(hypotheses, {});
  for (int i = 0; i < n; ++i) {
    for (int h : (*best_of_point)[i]) (*points_of_best)[h].push_back(i);
  }
}

// Each group's least-squares affine subspace of dimension `dim` (its points: labels ≥ 0), or none
// where the group has no more points than such a subspace holds exactly (it has nothing to offer).
std::vector<std::optional<Subspace>> group_subspaces(const Eigen::MatrixXd& y, int groups,
                                                     const std::vector<int>& labels, int dim) {
  std::vector<std::vector<int>> members(groups);
  for (size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] >= 0) members[labels[i]].push_back(static_cast<int>(i));
  }
  std::vector<std::optional<Subspace>> spaces(groups);
  for (int g = 0; g < groups; ++g) {
    if (members[g].size() > static_cast<size_t>(dim + 1)) spaces[g] = fit(y, members[g], dim);
  }
  return spaces;
}

// The labels that put each point (of those `which` selects) in the group whose subspace explains
// it best (ties: the lower group); the others keep theirs.
template <typename Which>
std::vector<int> assign(const Eigen::MatrixXd& y, const std::vector<std::optional<Subspace>>& spaces,
                        const std::vector<int>& labels, Which which, int threads) {
  const int n = static_cast<int>(y.cols()), groups = static_cast<int>(spaces.size());
  std::vector<int> next = labels;
#pragma omp parallel for num_threads(threads_for(int64_t{n} * groups * y.rows(), threads)) schedule(static)
  for (int i = 0; i < n; ++i) {
    if (!which(i)) continue;
    double least = std::numeric_limits<double>::infinity();
    next[i] = -1;
    for (int g = 0; g < groups; ++g) {
      if (!spaces[g]) continue;
      const double e = squared_distance(*spaces[g], y.col(i));
      if (e < least) {
        least = e;
        next[i] = g;
      }
    }
  }
  return next;
}

// Refines `labels` (per column of y) by k-subspaces at kRankedDim: each group's subspace refitted,
// each point to the one that explains it best, until no point moves (at most a bound of rounds).
std::vector<int> refine(const Eigen::MatrixXd& y, int groups, std::vector<int> labels, int threads) {
  constexpr int kRefineRounds = 30;
  for (int round = 0; round < kRefineRounds; ++round) {
    std::vector<int> next =
        assign(y, group_subspaces(y, groups, labels, kRankedDim), labels, [](int) { return true; }, threads);
    if (next == labels) break;
    labels.swap(next);
  }
  return labels;
}

// How far the groups of `labels` are from rigid bodies: the sum of their points' squared distances
// from their group's least-squares affine subspace of dimension 3 (a rigid body's under an affine
// camera); infinite where a point has no group or a group no more points than that subspace
// holds exactly.
double spread_beyond_rigid(const Eigen::MatrixXd& y, int groups, const std::vector<int>& labels) {
  constexpr int kRigidDim = 3;
  const std::vector<std::optional<Subspace>> spaces = group_subspaces(y, groups, labels, kRigidDim);
  double sum = 0;
  for (size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] < 0 || !spaces[labels[i]]) return std::numeric_limits<double>::infinity();
    sum += squared_distance(*spaces[labels[i]], y.col(static_cast<Eigen::Index>(i)));
  }
  return sum;
}

}  // namespace

std::vector<int> ranked_grouping(const Eigen::MatrixXd& y, const std::vector<Eigen::Vector2d>& at, int groups,
                                 int threads) {
  const int n = static_cast<int>(y.cols());
  // The points that make the hypotheses and the kernel: all, or every (n / kRankedPoints)-th.
  const int m = std::min(n, kRankedPoints);
  std::vector<int> chosen(m);
  for (int k = 0; k < m; ++k) chosen[k] = static_cast<int>(static_cast<int64_t>(k) * n / m);
  const int neighbours = std::min(kRankedNeighbours, m);

  // Hypothesis h: the subspace of chosen point h's nearest chosen points in the image (itself
  // first; ties: the lower index), as the columns [μ B] of bases, h's block of kRankedDim + 1
  // (directions it lacks are zero).
  const int width = kRankedDim + 1;
  Eigen::MatrixXd bases = Eigen::MatrixXd::Zero(y.rows(), static_cast<Eigen::Index>(width) * m);
#pragma omp parallel for num_threads(threads) schedule(dynamic, 16)
  for (int h = 0; h < m; ++h) {
    std::vector<int> order(m);
    std::iota(order.begin(), order.end(), 0);
    const Eigen::Vector2d centre = at[chosen[h]];
    auto nearer = [&](int a, int b) {
      const double da = (at[chosen[a]] - centre).squaredNorm(), db = (at[chosen[b]] - centre).squaredNorm();
      return da < db || (da == db && a < b);
    };
    std::partial_sort(order.begin(), order.begin() + neighbours, order.end(), nearer);
    std::vector<int> points(neighbours);
    for (int k = 0; k < neighbours; ++k) points[k] = chosen[order[k]];
    const Subspace space = fit(y, points, kRankedDim);
    bases.col(static_cast<Eigen::Index>(width) * h) = space.mean;
    bases.middleCols(static_cast<Eigen::Index>(width) * h + 1, space.basis.cols()) = space.basis;
  }
  // The residuals |y − μ|² − |Bᵀ(y − μ)|² of every hypothesis at every chosen point, from one
  // product [μ B]ᵀ Y: μᵀy and Bᵀy.
  Eigen::MatrixXd points_y(y.rows(), m);
  for (int k = 0; k < m; ++k) points_y.col(k) = y.col(chosen[k]);
  const Eigen::RowVectorXd norms = points_y.colwise().squaredNorm();
  const Eigen::MatrixXd projected = bases.transpose() * points_y;
  Eigen::MatrixXd residuals(m, m);
#pragma omp parallel for num_threads(threads) schedule(static)
  for (int h = 0; h < m; ++h) {
    const Eigen::Index row = static_cast<Eigen::Index>(width) * h;
    const Eigen::VectorXd mean = bases.col(row);
    const Eigen::VectorXd offset = bases.middleCols(row + 1, kRankedDim).transpose() * mean;
    const double mean_norm = mean.squaredNorm();
    for (int i = 0; i < m; ++i) {
      const double to_mean = norms[i] - 2 * projected(row, i) + mean_norm;
      const double along = (projected.block(row + 1, i, kRankedDim, 1) - offset).squaredNorm();
      residuals(h, i) = std::max(0.0, to_mean - along);
    }
  }

  // The kernel: the share of the `top` best-ranked hypotheses two points have in common, top a
  // tenth of them (the authors' setting) but at most half a group's average share, so that the
  // best of a point of the smallest groups can still be hypotheses of its own group.
  const int top = std::max(1, static_cast<int>(std::min(0.1, 0.5 / groups) * m));
  std::vector<std::vector<int>> best_of_point, points_of_best;
  rank(residuals, top, &best_of_point, &points_of_best, threads);
  Eigen::MatrixXd affinity = Eigen::MatrixXd::Zero(m, m);
#pragma omp parallel for num_threads(threads) schedule(static)
  for (int i = 0; i < m; ++i) {
    for (int h : best_of_point[i]) {
      for (int j : points_of_best[h]) affinity(j, i) += 1.0 / top;
    }
  }
  // No self-affinity, and a floor that keeps a point whose best hypotheses no other point shares
  // connected to all (the Laplacian's degrees are positive).
  affinity.diagonal().setZero();
  affinity.array() += 1e-9;
  const std::vector<int> seeded = spectral_labels(affinity, groups, 1, 10);

  // The spectral labels, the points outside the subset put where their subspaces explain them
  // best; and their refinement. k-subspaces at kRankedDim lower their own objective also where
  // one group's spare dimension takes in points of another body (on Hopkins' 2R3RTC_g13 the
  // spectral labels misclassify 0.3 %, their refinement 42 %, even started from the truth), so
  // the grouping that stands is the one whose groups lie closer to rigid bodies' subspaces, a
  // dimension below the one both were fitted at: the refinement where it corrected the spectral
  // labels, these where it drifted.
  std::vector<int> labels(n, -1);
  for (int k = 0; k < m; ++k) labels[chosen[k]] = seeded[k];
  const std::vector<int> refined = refine(y, groups, labels, threads);
  if (m < n) {
    labels = assign(y, group_subspaces(y, groups, labels, kRankedDim), labels, [&](int i) { return labels[i] < 0; },
                    threads);
  }
  return spread_beyond_rigid(y, groups, labels) < spread_beyond_rigid(y, groups, refined) ? labels : refined;
}

}  // namespace armature
