// An affine subspace of trajectory space, the affine model's description of one body's motion
// (motion_fits.h) and of the ordered residual kernel's hypotheses (ordered_residuals.cc).
#pragma once

#include <Eigen/Core>

namespace armature {

struct Subspace {
  Eigen::VectorXd mean;
  Eigen::MatrixXd basis;  // orthonormal columns, one per direction
};

// The squared distance of the coordinate vector y from the subspace.
inline double squared_distance(const Subspace& s, const Eigen::Ref<const Eigen::VectorXd>& y) {
  const Eigen::VectorXd v = y - s.mean;
  return (v - s.basis * (s.basis.transpose() * v)).squaredNorm();
}

}  // namespace armature
