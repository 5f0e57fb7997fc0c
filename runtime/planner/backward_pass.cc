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

  // Workspace sized once per pass; the products below write into it without temporaries.
  Eigen::VectorXd Vx = ConstVectorMap(lq.lx + (T - 1) * n, n);
  Eigen::MatrixXd Vxx = ConstMatrixMap(lq.lxx + static_cast<size_t>(T - 1) * n * n, n, n);
  Eigen::MatrixXd VxxA(n, n), VxxB(n, m), Qxx(n, n), Qux(m, n), Quu(m, m), Quu_reg(m, m), K(m, n), W(m, n);
  Eigen::VectorXd Qx(n), Qu(m), k(m);
  Eigen::VectorXd lower(m), upper(m), x0(m);

  for (int i = T - 2; i >= 0; i--) {
    const ConstMatrixMap A(lq.A + static_cast<size_t>(i) * n * n, n, n);
    const ConstMatrixMap B(lq.B + static_cast<size_t>(i) * n * m, n, m);

    VxxA.noalias() = Vxx * A;
    VxxB.noalias() = Vxx * B;
    Qx = ConstVectorMap(lq.lx + i * n, n);
    Qx.noalias() += A.transpose() * Vx;
    Qu = ConstVectorMap(lq.lu + i * m, m);
    Qu.noalias() += B.transpose() * Vx;
    Qxx = ConstMatrixMap(lq.lxx + static_cast<size_t>(i) * n * n, n, n);
    Qxx.noalias() += A.transpose() * VxxA;
    Qux = ConstMatrixMap(lq.lux + static_cast<size_t>(i) * m * n, m, n);
    Qux.noalias() += B.transpose() * VxxA;
    Quu = ConstMatrixMap(lq.luu + static_cast<size_t>(i) * m * m, m, m);
    Quu.noalias() += B.transpose() * VxxB;
    Quu = 0.5 * (Quu + Quu.transpose()).eval();
    Quu_reg = Quu;
    Quu_reg.diagonal().array() += mu;

    K.setZero();
    if (limited) {
      for (int j = 0; j < m; j++) {
        lower[j] = lq.ctrl_lower[j] - lq.ctrl[i * m + j];
        upper[j] = lq.ctrl_upper[j] - lq.ctrl[i * m + j];
        x0[j] = warm_k.empty() ? 0.0 : warm_k[i * m + j];
      }
      const BoxQpResult qp = SolveBoxQp(Quu_reg, Qu, lower, upper, x0);
      if (!qp.success) {
        result.failed_knot = i;
        return result;
      }
      k = qp.x;
      const int nf = static_cast<int>(qp.free.count());
      result.clamped_controls += m - nf;
      if (nf == m) {
        K.noalias() = -qp.free_factor.solve(Qux);
      } else if (nf > 0) {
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
      K.noalias() = -llt.solve(Qux);
    }

    result.expected_linear += k.dot(Qu);
    result.expected_quadratic += 0.5 * k.dot(Quu * k);

    // Value update with the unregularized Quu (Tassa, Erez, Todorov 2012, eq. 11), with W = Quu K + Qux:
    //   Vx = Qx + K'Quu k + K'Qu + Qux'k,  Vxx = Qxx + K'W + Qux'K.
    W.noalias() = Quu * K;
    W += Qux;
    Vx = Qx;
    Vx.noalias() += W.transpose() * k;
    Vx.noalias() += K.transpose() * Qu;
    Vxx = Qxx;
    Vxx.noalias() += K.transpose() * W;
    Vxx.noalias() += Qux.transpose() * K;
    Vxx = 0.5 * (Vxx + Vxx.transpose()).eval();

    for (int j = 0; j < m; j++) result.k[i * m + j] = k[j];
    Eigen::Map<RowMatrix>(result.K.data() + static_cast<size_t>(i) * m * n, m, n) = K;
  }
  result.success = true;
  return result;
}

}  // namespace hmpc
