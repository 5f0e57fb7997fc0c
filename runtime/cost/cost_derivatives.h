// Cost value, gradient and Gauss-Newton Hessian of one knot from the residual and its Jacobians.
#pragma once

#include <vector>

#include "runtime/cost/behavior_library.h"

namespace hmpc {

/// The value sum_k w_k f_k(r_k) of `cost` for residual vector `residual`.
double CostValue(const CostDefinition& cost, const double* weights, const double* residual);

/// Computes, for one knot, the cost l = scale * sum_k w_k f_k(r_k) and its derivatives (seed, section IV):
///   l_x = scale * sum_k w_k r_k,x' f_k'        l_xx = scale * sum_k w_k r_k,x' f_k'' r_k,x
/// and likewise for u and the mixed block, from the residual Jacobians C = dr/dx and D = dr/du. Columns that
/// are zero in a term's Jacobian (structural zeros: a torque term does not depend on the state) are skipped.
/// Owns its scratch, so one instance per worker thread; Compute does not allocate after the first call.
class CostDerivatives {
 public:
  CostDerivatives(int residual_dim, int ndx, int nu);

  /// C: residual_dim x ndx, D: residual_dim x nu, row-major (D may be null for a terminal knot, which then
  /// gets only l_x and l_xx). Outputs: lx (ndx), lu (nu), lxx (ndx x ndx), luu (nu x nu), lux (nu x ndx),
  /// all row-major and overwritten; lu, luu, lux may be null when D is null.
  double Compute(const CostDefinition& cost, const double* weights, const double* residual, const double* C,
                 const double* D, double scale, double* lx, double* lu, double* lxx, double* luu,
                 double* lux);

 private:
  int nr_, ndx_, nu_;
  std::vector<int> columns_;
  std::vector<double> jacobian_;   // compressed term Jacobian, dim x ncolumns
  std::vector<double> weighted_;   // H_f * jacobian
  std::vector<double> gradient_;   // f'
  std::vector<double> hessian_;    // f''
  std::vector<double> gz_;         // gradient in z = (x, u)
  std::vector<double> hz_;         // Hessian in z
};

}  // namespace hmpc
