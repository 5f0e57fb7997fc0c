#include "runtime/planner/backward_pass.h"

#include <Eigen/Dense>
#include <cmath>

#include "runtime/planner/box_qp.h"

namespace hmpc {
namespace {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using ConstMatrixMap = Eigen::Map<const RowMatrix>;
using ConstVectorMap = Eigen::Map<const Eigen::VectorXd>;

}  // namespace

BackwardPassResult BackwardPass(const LqModel& lq, double mu, const std::vector<double>& warm_k) {
  const int T = lq.knots, n = lq.ndx, m = lq.nu;
  BackwardPassResult result;
  result.k.assign(static_cast<size_t>(T) * m, 0.0);
  result.K.assign(static_cast<size_t>(T) * m * n, 0.0);

  bool limited = false;
  for (int j = 0; j < m; j++) limited |= std::isfinite(lq.ctrl_lower[j]) || std::isfinite(lq.ctrl_upper[j]);

  Eigen::VectorXd Vx = ConstVectorMap(lq.lx + (T - 1) * n, n);
  Eigen::MatrixXd Vxx = ConstMatrixMap(lq.lxx + static_cast<size_t>(T - 1) * n * n, n, n);

  for (int i = T - 2; i >= 0; i--) {
    const ConstMatrixMap A(lq.A + static_cast<size_t>(i) * n * n, n, n);
    const ConstMatrixMap B(lq.B + static_cast<size_t>(i) * n * m, n, m);
    const ConstVectorMap lx(lq.lx + i * n, n);
    const ConstVectorMap lu(lq.lu + i * m, m);
    const ConstMatrixMap lxx(lq.lxx + static_cast<size_t>(i) * n * n, n, n);
    const ConstMatrixMap luu(lq.luu + static_cast<size_t>(i) * m * m, m, m);
    const ConstMatrixMap lux(lq.lux + static_cast<size_t>(i) * m * n, m, n);

    const Eigen::MatrixXd VxxA = Vxx * A;
    const Eigen::MatrixXd VxxB = Vxx * B;
    const Eigen::VectorXd Qx = lx + A.transpose() * Vx;
    const Eigen::VectorXd Qu = lu + B.transpose() * Vx;
    const Eigen::MatrixXd Qxx = lxx + A.transpose() * VxxA;
    const Eigen::MatrixXd Qux = lux + B.transpose() * VxxA;
    Eigen::MatrixXd Quu = luu + B.transpose() * VxxB;
    Quu = 0.5 * (Quu + Quu.transpose());
    const Eigen::MatrixXd Quu_reg = Quu + mu * Eigen::MatrixXd::Identity(m, m);

    Eigen::VectorXd k(m);
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(m, n);
    if (limited) {
      Eigen::VectorXd lower(m), upper(m), x0 = Eigen::VectorXd::Zero(m);
      for (int j = 0; j < m; j++) {
        lower[j] = lq.ctrl_lower[j] - lq.ctrl[i * m + j];
        upper[j] = lq.ctrl_upper[j] - lq.ctrl[i * m + j];
        if (!warm_k.empty()) x0[j] = warm_k[i * m + j];
      }
      const BoxQpResult qp = SolveBoxQp(Quu_reg, Qu, lower, upper, x0);
      if (!qp.success) {
        result.failed_knot = i;
        return result;
      }
      k = qp.x;
      const int nf = static_cast<int>(qp.free.count());
      result.clamped_controls += m - nf;
      if (nf > 0) {
        Eigen::MatrixXd Qux_free(nf, n);
        for (int j = 0, a = 0; j < m; j++) {
          if (qp.free[j]) Qux_free.row(a++) = Qux.row(j);
        }
        const Eigen::MatrixXd K_free = -qp.free_factor.solve(Qux_free);
        for (int j = 0, a = 0; j < m; j++) {
          if (qp.free[j]) K.row(j) = K_free.row(a++);
        }
      }
    } else {
      const Eigen::LLT<Eigen::MatrixXd> llt(Quu_reg);
      if (llt.info() != Eigen::Success) {
        result.failed_knot = i;
        return result;
      }
      k = -llt.solve(Qu);
      K = -llt.solve(Qux);
    }

    result.expected_linear += k.dot(Qu);
    result.expected_quadratic += 0.5 * k.dot(Quu * k);

    // Value update with the unregularized Quu (Tassa, Erez, Todorov 2012, eq. 11).
    const Eigen::MatrixXd KtQuu = K.transpose() * Quu;
    Vx = Qx + KtQuu * k + K.transpose() * Qu + Qux.transpose() * k;
    Vxx = Qxx + KtQuu * K + K.transpose() * Qux + Qux.transpose() * K;
    Vxx = 0.5 * (Vxx + Vxx.transpose());

    for (int j = 0; j < m; j++) result.k[i * m + j] = k[j];
    Eigen::Map<RowMatrix>(result.K.data() + static_cast<size_t>(i) * m * n, m, n) = K;
  }
  result.success = true;
  return result;
}

}  // namespace hmpc
