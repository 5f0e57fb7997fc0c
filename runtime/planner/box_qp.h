// A small box-constrained quadratic program, the core of control-limited DDP.
#pragma once

#include <Eigen/Dense>

namespace hmpc {

/// Result of SolveBoxQp.
struct BoxQpResult {
  bool success = false;    ///< false when the free block of H is not positive definite
  Eigen::VectorXd x;       ///< the minimizer
  Eigen::Matrix<bool, Eigen::Dynamic, 1> free;  ///< true where x is not held at a bound
  Eigen::LLT<Eigen::MatrixXd> free_factor;      ///< Cholesky factor of H on the free set
  int iterations = 0;
};

/// Minimizes 0.5 x'Hx + g'x subject to lower <= x <= upper with the projected-Newton method of Tassa,
/// Mansard and Todorov (control-limited DDP, 2014): Newton steps on the free set, projected line search
/// (Armijo), starting from clamp(x0). Bounds may be infinite. H must be symmetric.
BoxQpResult SolveBoxQp(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::VectorXd& lower,
                       const Eigen::VectorXd& upper, const Eigen::VectorXd& x0);

}  // namespace hmpc
