// The iLQG backward pass with box control limits and Levenberg-Marquardt regularization.
#pragma once

#include <vector>

namespace hmpc {

/// The local linear-quadratic model along a nominal trajectory of `knots` states: dynamics
/// dx' = A dx + B du and cost derivatives at every knot. Arrays are knot-major and row-major with one slot
/// per knot (the last knot's A, B, lu, luu, lux are unused): A[knots*ndx*ndx], B[knots*ndx*nu], lx[knots*ndx],
/// lu[knots*nu], lxx[knots*ndx*ndx], luu[knots*nu*nu], lux[knots*nu*ndx], ctrl[knots*nu] (the nominal
/// controls). ctrl_lower/ctrl_upper (nu) bound the controls (infinite where unlimited).
struct LqModel {
  int knots = 0, ndx = 0, nu = 0;
  const double* A = nullptr;
  const double* B = nullptr;
  const double* lx = nullptr;
  const double* lu = nullptr;
  const double* lxx = nullptr;
  const double* luu = nullptr;
  const double* lux = nullptr;
  const double* ctrl = nullptr;
  const double* ctrl_lower = nullptr;
  const double* ctrl_upper = nullptr;
};

/// Output of the backward pass: open-loop steps k, feedback gains K, expected cost change terms.
struct BackwardPassResult {
  bool success = false;
  int failed_knot = -1;          ///< where Quu + mu I was not positive definite
  std::vector<double> k;         ///< knots*nu, the update du = k + K dx
  std::vector<double> K;         ///< knots*nu*ndx; rows of clamped controls are zero
  double expected_linear = 0;    ///< sum k'Qu: the cost changes by alpha*linear + alpha^2*quadratic
  double expected_quadratic = 0; ///< sum 0.5 k'Quu k
  int clamped_controls = 0;      ///< controls held at a bound, summed over knots
};

/// Solves the LQ model backwards (Tassa, Mansard, Todorov 2014): at each knot the control step minimizes
/// the regularized local Q-function subject to the box, by SolveBoxQp; gains act on the free controls only.
/// `mu` regularizes Quu (Levenberg-Marquardt). `warm_k` (knots*nu, may be empty) warm-starts the box QPs.
BackwardPassResult BackwardPass(const LqModel& model, double mu, const std::vector<double>& warm_k);

}  // namespace hmpc
