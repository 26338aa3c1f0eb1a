// Sparse Subspace Clustering: the ADMM Lasso, the affinity, spectral clustering.
#include "armature/ssc.h"

#include "armature/settings.h"
#include "spectral.h"

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace armature {
namespace {

// The coefficients: columns of C, C(i, i) = 0.
Eigen::MatrixXd lasso(const Eigen::MatrixXd& y, const SscOptions& o) {
  const Eigen::Index n = y.cols();
  const Eigen::MatrixXd gram = y.transpose() * y;
  // λ's denominator: for each point its largest |y_iᵀ y_j| over the others, least over points.
  double least = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < n; ++i) {
    double most = 0;
    for (Eigen::Index j = 0; j < n; ++j) {
      if (j != i) most = std::max(most, std::abs(gram(i, j)));
    }
    least = std::min(least, most);
  }
  const double mu1 = o.alpha / std::max(least, 1e-300), mu2 = o.alpha;
  // Z = A (mu1 G + mu2 (C − Λ/mu2) + mu2 1 (1ᵀ − λᵀ/mu2)) with A = (mu1 G + mu2 I + mu2 11ᵀ)⁻¹.
  Eigen::MatrixXd m = mu1 * gram;
  m.diagonal().array() += mu2;
  m.array() += mu2;
  const Eigen::MatrixXd a = m.llt().solve(Eigen::MatrixXd::Identity(n, n));  // products beat solves
  Eigen::MatrixXd fixed = mu1 * gram;
  fixed.array() += mu2;  // the mu2 11ᵀ term
  fixed = a * fixed;
  const Eigen::VectorXd a_ones = a.rowwise().sum();
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(n, n), lambda2 = Eigen::MatrixXd::Zero(n, n);
  Eigen::RowVectorXd lambda3 = Eigen::RowVectorXd::Zero(n);
  for (int it = 0; it < o.max_iterations; ++it) {
    Eigen::MatrixXd z = fixed - a_ones * lambda3;
    z.noalias() += a * (mu2 * c - lambda2);
    z.diagonal().setZero();
    const Eigen::MatrixXd v = z + lambda2 / mu2;
    Eigen::MatrixXd next = (v.array().abs() - 1 / mu2).max(0.0) * v.array().sign();
    next.diagonal().setZero();
    lambda2 += mu2 * (z - next);
    const Eigen::RowVectorXd sums = z.colwise().sum();
    lambda3 += mu2 * (sums.array() - 1).matrix();
    const double err1 = (z - next).cwiseAbs().maxCoeff(), err2 = (sums.array() - 1).abs().maxCoeff();
    c = std::move(next);
    if (err1 <= o.tolerance && err2 <= o.tolerance) break;
  }
  return c;
}

}  // namespace

std::vector<int> ssc_labels(const Trajectories& tracks, int groups, const SscOptions& options, int threads) {
  const int n = tracks.num_points(), frames = tracks.num_frames;
  if (groups < 1 || groups > n) {
    throw Error("ssc: groups must be in [1, " + std::to_string(n) + "] (the number of points), not " +
                std::to_string(groups));
  }
  // Eigen's products split the result's blocks among its threads, each summed in one order:
  // the bits do not depend on the count.
  const int previous = Eigen::nbThreads();
  Eigen::setNbThreads(thread_count(threads));
  // Positions about their centroid, in units of their RMS distance from it: λ's denominator
  // reads inner products of raw coordinates, which depend on where the image's origin is (the
  // authors' Hopkins runs read coordinates normalised by the camera, origin at its centre).
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& p : tracks.p_image) centroid += p;
  centroid /= static_cast<double>(tracks.p_image.size());
  double spread = 0;
  for (const Eigen::Vector2d& p : tracks.p_image) spread += (p - centroid).squaredNorm();
  spread = std::sqrt(spread / static_cast<double>(tracks.p_image.size()));
  if (!(spread > 0)) spread = 1;
  Eigen::MatrixXd y(2 * frames, n);
  for (int i = 0; i < n; ++i) {
    for (int t = 0; t < frames; ++t) y.block<2, 1>(2 * t, i) = (tracks.at(t, i) - centroid) / spread;
  }
  const Eigen::MatrixXd c = lasso(y, options);
  Eigen::setNbThreads(previous);

  // thrC: per column, the largest coefficients that make up `keep` of its ℓ1 mass; then each
  // column over its largest, and W = |C| + |C|ᵀ.
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(n, n);
  for (int j = 0; j < n; ++j) {
    std::vector<int> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return std::abs(c(a, j)) > std::abs(c(b, j)); });
    const double mass = c.col(j).cwiseAbs().sum();
    double kept = 0;
    for (int k = 0; k < n && kept < options.keep * mass; ++k) {
      w(order[k], j) = std::abs(c(order[k], j));
      kept += w(order[k], j);
    }
    const double largest = w(order[0], j);
    w.col(j) /= largest + std::numeric_limits<double>::epsilon();
  }
  return spectral_labels(w + w.transpose(), groups, options.seed, options.attempts);
}

}  // namespace armature
