// The box-constrained QP against exhaustive enumeration of active sets.
#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>

#include "runtime/planner/box_qp.h"

namespace hmpc {
namespace {

// Exact minimizer by brute force: for every assignment of each dimension to {free, lower, upper}, solve the
// equality-constrained QP and keep the best feasible point.
Eigen::VectorXd BruteForce(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::VectorXd& lo,
                           const Eigen::VectorXd& hi) {
  const int n = static_cast<int>(g.size());
  int combos = 1;
  for (int i = 0; i < n; i++) combos *= 3;
  double best = std::numeric_limits<double>::infinity();
  Eigen::VectorXd best_x = Eigen::VectorXd::Zero(n);
  for (int c = 0; c < combos; c++) {
    std::vector<int> state(n);
    int code = c;
    for (int i = 0; i < n; i++) {
      state[i] = code % 3;
      code /= 3;
    }
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    std::vector<int> free;
    for (int i = 0; i < n; i++) {
      if (state[i] == 1) x[i] = lo[i];
      else if (state[i] == 2) x[i] = hi[i];
      else free.push_back(i);
    }
    if (!free.empty()) {
      const int nf = static_cast<int>(free.size());
      Eigen::MatrixXd Hff(nf, nf);
      Eigen::VectorXd rhs(nf);
      for (int a = 0; a < nf; a++) {
        rhs[a] = -g[free[a]];
        for (int i = 0; i < n; i++) {
          if (state[i] != 0) rhs[a] -= H(free[a], i) * x[i];
        }
        for (int b = 0; b < nf; b++) Hff(a, b) = H(free[a], free[b]);
      }
      const Eigen::VectorXd xf = Hff.ldlt().solve(rhs);
      for (int a = 0; a < nf; a++) x[free[a]] = xf[a];
    }
    bool feasible = true;
    for (int i = 0; i < n; i++) feasible &= x[i] >= lo[i] - 1e-12 && x[i] <= hi[i] + 1e-12;
    if (!feasible) continue;
    const double f = 0.5 * x.dot(H * x) + g.dot(x);
    if (f < best) {
      best = f;
      best_x = x;
    }
  }
  return best_x;
}

TEST_CASE("box QP matches brute force on random small problems", "[boxqp]") {
  std::mt19937 rng(3);
  std::normal_distribution<double> normal(0, 1);
  for (int n : {1, 2, 3, 4}) {
    for (int trial = 0; trial < 50; trial++) {
      Eigen::MatrixXd M(n, n);
      for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) M(i, j) = normal(rng);
      const Eigen::MatrixXd H = M * M.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
      Eigen::VectorXd g(n), lo(n), hi(n);
      for (int i = 0; i < n; i++) {
        g[i] = 3 * normal(rng);
        lo[i] = -std::fabs(normal(rng));
        hi[i] = std::fabs(normal(rng));
      }
      const BoxQpResult r = SolveBoxQp(H, g, lo, hi, Eigen::VectorXd::Zero(n));
      REQUIRE(r.success);
      const Eigen::VectorXd exact = BruteForce(H, g, lo, hi);
      INFO("n " << n << " trial " << trial);
      for (int i = 0; i < n; i++) CHECK(r.x[i] == Approx(exact[i]).margin(1e-6));
      // Free dimensions are exactly those strictly inside their bounds (or at one with zero gradient).
      for (int i = 0; i < n; i++) {
        if (r.x[i] > lo[i] + 1e-9 && r.x[i] < hi[i] - 1e-9) CHECK(r.free[i]);
      }
    }
  }
}

TEST_CASE("box QP without active bounds is the Newton step", "[boxqp]") {
  Eigen::MatrixXd H(2, 2);
  H << 2, 0.5, 0.5, 1;
  Eigen::VectorXd g(2);
  g << -0.1, 0.2;
  const Eigen::VectorXd inf = Eigen::VectorXd::Constant(2, std::numeric_limits<double>::infinity());
  const BoxQpResult r = SolveBoxQp(H, g, -inf, inf, Eigen::VectorXd::Zero(2));
  const Eigen::VectorXd newton = -H.ldlt().solve(g);
  CHECK(r.x[0] == Approx(newton[0]));
  CHECK(r.x[1] == Approx(newton[1]));
}

TEST_CASE("box QP reports a Hessian that is not positive definite", "[boxqp]") {
  Eigen::MatrixXd H(2, 2);
  H << 1, 0, 0, -1;
  Eigen::VectorXd g(2);
  g << 0.1, 0.1;
  const BoxQpResult r = SolveBoxQp(H, g, Eigen::VectorXd::Constant(2, -1), Eigen::VectorXd::Constant(2, 1),
                                   Eigen::VectorXd::Zero(2));
  CHECK_FALSE(r.success);
}

}  // namespace
}  // namespace hmpc
