// The backward pass against the exact LQR (Riccati) solution of a linear-quadratic problem.
#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <limits>
#include <random>
#include <vector>

#include "runtime/planner/backward_pass.h"

namespace hmpc {
namespace {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct LqProblem {
  int T, n, m;
  std::vector<RowMatrix> A, B, Q, R, N;  // cost 0.5 x'Qx + 0.5 u'Ru + u'Nx + q'x + r'u
  std::vector<Eigen::VectorXd> q, r;
};

LqProblem RandomProblem(int T, int n, int m, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0, 1);
  auto random = [&](int rows, int cols, double scale) {
    RowMatrix M(rows, cols);
    for (int i = 0; i < rows; i++)
      for (int j = 0; j < cols; j++) M(i, j) = scale * normal(rng);
    return M;
  };
  LqProblem p{T, n, m, {}, {}, {}, {}, {}, {}, {}};
  for (int i = 0; i < T; i++) {
    p.A.push_back(RowMatrix::Identity(n, n) + random(n, n, 0.1));
    p.B.push_back(random(n, m, 0.3));
    const RowMatrix L = random(n, n, 1);
    p.Q.push_back(L * L.transpose() + RowMatrix::Identity(n, n));
    const RowMatrix S = random(m, m, 1);
    p.R.push_back(S * S.transpose() + RowMatrix::Identity(m, m));
    p.N.push_back(random(m, n, 0.05));
    p.q.push_back(random(n, 1, 1).col(0));
    p.r.push_back(random(m, 1, 1).col(0));
  }
  return p;
}

// The problem in the knot-major arrays the backward pass reads, with nominal controls `u0` and box [lo, hi].
struct PackedProblem {
  std::vector<double> A, B, lx, lu, lxx, luu, lux, ctrl, lower, upper;
  LqModel model;

  PackedProblem(const LqProblem& p, double u0, double lo, double hi) {
    const int T = p.T, n = p.n, m = p.m;
    A.resize(T * n * n);
    B.resize(T * n * m);
    lx.resize(T * n);
    lu.resize(T * m);
    lxx.resize(T * n * n);
    luu.resize(T * m * m);
    lux.resize(T * m * n);
    ctrl.assign(T * m, u0);
    lower.assign(m, lo);
    upper.assign(m, hi);
    for (int i = 0; i < T; i++) {
      Eigen::Map<RowMatrix>(A.data() + i * n * n, n, n) = p.A[i];
      Eigen::Map<RowMatrix>(B.data() + i * n * m, n, m) = p.B[i];
      Eigen::Map<RowMatrix>(lxx.data() + i * n * n, n, n) = p.Q[i];
      Eigen::Map<RowMatrix>(luu.data() + i * m * m, m, m) = p.R[i];
      Eigen::Map<RowMatrix>(lux.data() + i * m * n, m, n) = p.N[i];
      Eigen::Map<Eigen::VectorXd>(lx.data() + i * n, n) = p.q[i];
      Eigen::Map<Eigen::VectorXd>(lu.data() + i * m, m) = p.r[i];
    }
    model = LqModel{T, n, m, A.data(), B.data(), lx.data(), lu.data(), lxx.data(), luu.data(), lux.data(),
                    ctrl.data(), lower.data(), upper.data()};
  }
  PackedProblem(const PackedProblem&) = delete;
};

TEST_CASE("backward pass equals the Riccati recursion on an LQ problem", "[backward]") {
  const int T = 8, n = 4, m = 2;
  const LqProblem p = RandomProblem(T, n, m, 11);
  const double inf = std::numeric_limits<double>::infinity();
  const PackedProblem packed(p, 0.0, -inf, inf);
  const LqModel& lq = packed.model;
  const BackwardPassResult result = BackwardPass(lq, 0.0, {});
  REQUIRE(result.success);

  // Textbook Riccati with affine terms: V(x) = 0.5 x'Px + s'x.
  RowMatrix P = p.Q[T - 1];
  Eigen::VectorXd s = p.q[T - 1];
  for (int i = T - 2; i >= 0; i--) {
    const RowMatrix H = p.R[i] + p.B[i].transpose() * P * p.B[i];
    const RowMatrix G = p.N[i] + p.B[i].transpose() * P * p.A[i];
    const Eigen::VectorXd h = p.r[i] + p.B[i].transpose() * s;
    const RowMatrix K = -H.ldlt().solve(G);
    const Eigen::VectorXd k = -H.ldlt().solve(h);
    const RowMatrix K_test = Eigen::Map<const RowMatrix>(result.K.data() + i * m * n, m, n);
    for (int a = 0; a < m; a++) {
      CHECK(result.k[i * m + a] == Approx(k[a]).margin(1e-10));
      for (int b = 0; b < n; b++) CHECK(K_test(a, b) == Approx(K(a, b)).margin(1e-10));
    }
    P = p.Q[i] + p.A[i].transpose() * P * p.A[i] - G.transpose() * H.ldlt().solve(G);
    P = 0.5 * (P + P.transpose()).eval();
    s = p.q[i] + p.A[i].transpose() * s + G.transpose() * k;
  }

  // And the policy's rollout from x0 = 0 minimizes the batch QP over all controls.
  // Batch: x_{i+1} = A x_i + B u_i, x_0 = 0; cost sum_i (0.5 x'Qx + 0.5 u'Ru + u'Nx + q'x + r'u) + terminal.
  const int nuall = (T - 1) * m;
  Eigen::MatrixXd Sx = Eigen::MatrixXd::Zero(T * n, nuall);  // x = Sx U
  for (int i = 1; i < T; i++) {
    Sx.block(i * n, 0, n, nuall) = p.A[i - 1] * Sx.block((i - 1) * n, 0, n, nuall);
    Sx.block(i * n, (i - 1) * m, n, m) += p.B[i - 1];
  }
  Eigen::MatrixXd Hb = Eigen::MatrixXd::Zero(nuall, nuall);
  Eigen::VectorXd gb = Eigen::VectorXd::Zero(nuall);
  for (int i = 0; i < T; i++) {
    const Eigen::MatrixXd Si = Sx.block(i * n, 0, n, nuall);
    Hb += Si.transpose() * p.Q[i] * Si;
    gb += Si.transpose() * p.q[i];
    if (i < T - 1) {
      Eigen::MatrixXd Ei = Eigen::MatrixXd::Zero(m, nuall);
      Ei.block(0, i * m, m, m).setIdentity();
      Hb += Ei.transpose() * p.R[i] * Ei + Ei.transpose() * p.N[i] * Si + Si.transpose() * p.N[i].transpose() * Ei;
      gb += Ei.transpose() * p.r[i];
    }
  }
  const Eigen::VectorXd U = -Hb.ldlt().solve(gb);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < T - 1; i++) {
    const RowMatrix K = Eigen::Map<const RowMatrix>(result.K.data() + i * m * n, m, n);
    const Eigen::VectorXd u = Eigen::Map<const Eigen::VectorXd>(result.k.data() + i * m, m) + K * x;
    for (int a = 0; a < m; a++) CHECK(u[a] == Approx(U[i * m + a]).margin(1e-9));
    x = p.A[i] * x + p.B[i] * u;
  }
  // The expected reduction of a full step is the decrease of the batch objective from U = 0.
  CHECK(-(result.expected_linear + result.expected_quadratic) == Approx(-0.5 * U.dot(Hb * U) - gb.dot(U) + 0.0 - 0.0).epsilon(1e-9));
}

TEST_CASE("backward pass with box limits gives feasible steps and no gain on clamped controls", "[backward]") {
  const int T = 6, n = 3, m = 2;
  LqProblem p = RandomProblem(T, n, m, 5);
  for (int i = 0; i < T; i++) p.r[i] *= 20;  // strong pull that the box must stop
  const PackedProblem packed(p, 0.1, -1.0, 1.0);
  const LqModel& lq = packed.model;
  const std::vector<double>& ctrl = packed.ctrl;
  const BackwardPassResult result = BackwardPass(lq, 0.0, {});
  REQUIRE(result.success);
  CHECK(result.clamped_controls > 0);
  for (int i = 0; i < T - 1; i++) {
    for (int a = 0; a < m; a++) {
      const double u = ctrl[i * m + a] + result.k[i * m + a];
      CHECK(u >= -1 - 1e-9);
      CHECK(u <= 1 + 1e-9);
      const bool at_bound = std::fabs(u - 1) < 1e-9 || std::fabs(u + 1) < 1e-9;
      if (at_bound) {
        for (int b = 0; b < n; b++) CHECK(result.K[(i * m + a) * n + b] == 0.0);
      }
    }
  }
  CHECK(result.expected_linear < 0);
}

TEST_CASE("backward pass fails without regularization on an indefinite Quu and succeeds with it", "[backward]") {
  const int T = 3, n = 1, m = 1;
  std::vector<double> A(T, 1.0), B(T, 1.0), lx(T, 0.0), lu(T, 0.1), lxx(T, 0.0), luu(T, -1.0), lux(T, 0.0),
      ctrl(T, 0.0);
  const std::vector<double> inf(1, std::numeric_limits<double>::infinity()), minus_inf(1, -inf[0]);
  LqModel lq{T, n, m, A.data(), B.data(), lx.data(), lu.data(), lxx.data(), luu.data(), lux.data(),
             ctrl.data(), minus_inf.data(), inf.data()};
  CHECK_FALSE(BackwardPass(lq, 0.0, {}).success);
  CHECK(BackwardPass(lq, 2.0, {}).success);
}

}  // namespace
}  // namespace hmpc
