#include "runtime/planner/substep_jacobians.h"

namespace hmpc {

void ComposeSubstepJacobians(int n, Eigen::Map<RowMajorMatrix> A, Eigen::Map<RowMajorMatrix> B,
                             SubstepScratch* s) {
  if (n <= 1) return;
  const int nu = static_cast<int>(B.cols());
  // power = A^k and sum = I + A + ... + A^(k-1), built up together.
  s->power.setIdentity();
  s->sum.setZero();
  for (int k = 0; k < n; k++) {
    s->sum += s->power;
    s->product.noalias() = s->power * A;
    s->power.swap(s->product);
  }
  A = s->power;
  s->product.leftCols(nu).noalias() = s->sum * B;
  B = s->product.leftCols(nu);
}

}  // namespace hmpc
