// The Jacobians of n equal substeps from those of one, the linearization held over the interval.
#pragma once

#include <Eigen/Dense>

namespace hmpc {

using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Scratch for ComposeSubstepJacobians (ndx x ndx each), so that planner threads do not allocate.
struct SubstepScratch {
  Eigen::MatrixXd power, sum, product;
  explicit SubstepScratch(int ndx) : power(ndx, ndx), sum(ndx, ndx), product(ndx, ndx) {}
};

/// Replaces the one-substep Jacobians A (ndx x ndx) and B (ndx x nu) of x' = f(x, u) by those of n substeps
/// with u held: A <- A^n, B <- (I + A + ... + A^(n-1)) B. Exact for linear dynamics; for MuJoCo's, the
/// error is that of holding the linearization over the interval.
void ComposeSubstepJacobians(int n, Eigen::Map<RowMajorMatrix> A, Eigen::Map<RowMajorMatrix> B,
                             SubstepScratch* scratch);

}  // namespace hmpc
