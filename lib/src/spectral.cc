#include "spectral.h"

#include <Eigen/Eigenvalues>
#include <opencv2/core.hpp>

#include <limits>

namespace armature {

std::vector<int> spectral_labels(const Eigen::MatrixXd& affinity, int groups, uint64_t seed, int attempts) {
  const Eigen::Index n = affinity.rows();
  const Eigen::VectorXd d = (affinity.rowwise().sum().array() + std::numeric_limits<double>::epsilon()).rsqrt();
  Eigen::MatrixXd laplacian = -(d.asDiagonal() * affinity * d.asDiagonal());
  laplacian.diagonal().array() += 1;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(laplacian);
  const Eigen::MatrixXd kernel = solver.eigenvectors().leftCols(groups);  // the smallest eigenvalues

  cv::Mat rows(static_cast<int>(n), groups, CV_32F);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double norm = kernel.row(i).norm() + std::numeric_limits<double>::epsilon();
    for (int k = 0; k < groups; ++k) rows.at<float>(static_cast<int>(i), k) = static_cast<float>(kernel(i, k) / norm);
  }
  cv::Mat labels, centers;
  cv::theRNG().state = seed;
  cv::kmeans(rows, groups, labels, cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 1000, 1e-6),
             attempts, cv::KMEANS_PP_CENTERS, centers);
  std::vector<int> out(n);
  for (Eigen::Index i = 0; i < n; ++i) out[i] = labels.at<int>(static_cast<int>(i));
  return out;
}

}  // namespace armature
