#include "runtime/planner/box_qp.h"

#include <cmath>

namespace hmpc {
namespace {

Eigen::VectorXd Clamp(const Eigen::VectorXd& x, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
  return x.cwiseMax(lower).cwiseMin(upper);
}

double Objective(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::VectorXd& x) {
  return 0.5 * x.dot(H * x) + g.dot(x);
}

// Factors H restricted to the free set; false if that block is not positive definite.
bool FactorFree(const Eigen::MatrixXd& H, const Eigen::Matrix<bool, Eigen::Dynamic, 1>& free,
                Eigen::LLT<Eigen::MatrixXd>* factor) {
  const int n = static_cast<int>(free.size());
  const int nf = static_cast<int>(free.count());
  Eigen::MatrixXd Hff(nf, nf);
  for (int i = 0, a = 0; i < n; i++) {
    if (!free[i]) continue;
    for (int j = 0, b = 0; j < n; j++) {
      if (!free[j]) continue;
      Hff(a, b++) = H(i, j);
    }
    a++;
  }
  factor->compute(Hff);
  return factor->info() == Eigen::Success;
}

}  // namespace

BoxQpResult SolveBoxQp(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::VectorXd& lower,
                       const Eigen::VectorXd& upper, const Eigen::VectorXd& x0) {
  constexpr int kMaxIterations = 100;
  constexpr double kMinGradient = 1e-8;
  constexpr double kMinRelativeImprovement = 1e-10;
  constexpr double kStepDecrease = 0.6;
  constexpr double kMinStep = 1e-22;
  constexpr double kArmijo = 0.1;

  const int n = static_cast<int>(g.size());
  BoxQpResult result;
  result.free = Eigen::Matrix<bool, Eigen::Dynamic, 1>::Constant(n, true);
  Eigen::VectorXd x = Clamp(x0.size() == n ? x0 : Eigen::VectorXd::Zero(n), lower, upper);
  double value = Objective(H, g, x);
  Eigen::Matrix<bool, Eigen::Dynamic, 1> old_free = Eigen::Matrix<bool, Eigen::Dynamic, 1>::Constant(n, false);
  bool factored = false;
  result.success = true;  // only a free block that is not positive definite makes it fail

  for (int iteration = 0; iteration < kMaxIterations; iteration++) {
    result.iterations = iteration + 1;
    const Eigen::VectorXd gradient = g + H * x;
    Eigen::Matrix<bool, Eigen::Dynamic, 1> free(n);
    for (int i = 0; i < n; i++) {
      const bool clamped = (x[i] <= lower[i] && gradient[i] > 0) || (x[i] >= upper[i] && gradient[i] < 0);
      free[i] = !clamped;
    }
    if (free.count() == 0) break;  // every dimension pushes against its bound
    if (!factored || free != old_free) {
      if (!FactorFree(H, free, &result.free_factor)) {
        result.free = free;
        result.x = x;
        result.success = false;  // not positive definite on the free set
        return result;
      }
      factored = true;
    }
    old_free = free;
    result.free = free;

    double free_gradient_norm = 0;
    for (int i = 0; i < n; i++) {
      if (free[i]) free_gradient_norm += gradient[i] * gradient[i];
    }
    if (std::sqrt(free_gradient_norm) < kMinGradient) {
      break;
    }

    // Newton direction on the free set, holding the clamped dimensions where they are.
    Eigen::VectorXd x_clamped = Eigen::VectorXd::Zero(n);
    for (int i = 0; i < n; i++) {
      if (!free[i]) x_clamped[i] = x[i];
    }
    const Eigen::VectorXd gradient_clamped = g + H * x_clamped;
    const int nf = static_cast<int>(free.count());
    Eigen::VectorXd rhs(nf), x_free(nf);
    for (int i = 0, a = 0; i < n; i++) {
      if (free[i]) {
        rhs[a] = gradient_clamped[i];
        x_free[a++] = x[i];
      }
    }
    const Eigen::VectorXd direction_free = -result.free_factor.solve(rhs) - x_free;
    Eigen::VectorXd direction = Eigen::VectorXd::Zero(n);
    for (int i = 0, a = 0; i < n; i++) {
      if (free[i]) direction[i] = direction_free[a++];
    }
    const double slope = direction.dot(gradient);
    if (slope >= 0) {  // no descent left (numerical noise): done
      break;
    }

    // Projected backtracking line search.
    double step = 1;
    Eigen::VectorXd candidate = Clamp(x + step * direction, lower, upper);
    double candidate_value = Objective(H, g, candidate);
    while ((candidate_value - value) / (step * slope) < kArmijo) {
      step *= kStepDecrease;
      if (step < kMinStep) break;
      candidate = Clamp(x + step * direction, lower, upper);
      candidate_value = Objective(H, g, candidate);
    }
    if (step < kMinStep) {
      break;
    }
    const double improvement = value - candidate_value;
    x = candidate;
    value = candidate_value;
    if (improvement < kMinRelativeImprovement * std::fabs(value)) {
      break;
    }
  }
  result.x = x;
  // The factor must match the final free set for the feedback gains.
  Eigen::Matrix<bool, Eigen::Dynamic, 1> final_free(n);
  const Eigen::VectorXd gradient = g + H * x;
  for (int i = 0; i < n; i++) {
    final_free[i] = !((x[i] <= lower[i] && gradient[i] > 0) || (x[i] >= upper[i] && gradient[i] < 0));
  }
  if (final_free != result.free || !factored) {
    result.free = final_free;
    if (final_free.count() > 0 && !FactorFree(H, final_free, &result.free_factor)) result.success = false;
  }
  return result;
}

}  // namespace hmpc
