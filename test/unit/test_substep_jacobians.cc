// Substepped knot intervals: the composed Jacobians of n substeps against finite differences of the n-substep
// map itself, on the cart-pole (smooth dynamics) and on a linear system (where composition is exact).
#include <mujoco/mujoco.h>

#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "runtime/planner/substep_jacobians.h"
#include "test/fixtures/numerical_differentiation.h"
#include "test/fixtures/test_models.h"

namespace hmpc {
namespace {

// x' after n steps of the model from (qpos, qvel) with ctrl held; x as (qpos, qvel) for hinge and slide joints.
void StepN(const mjModel* m, mjData* d, const std::vector<double>& x, const std::vector<double>& u, int n,
           std::vector<double>* out) {
  mj_resetData(m, d);
  std::copy(x.begin(), x.begin() + m->nq, d->qpos);
  std::copy(x.begin() + m->nq, x.end(), d->qvel);
  std::copy(u.begin(), u.end(), d->ctrl);
  for (int k = 0; k < n; k++) mj_step(m, d);
  out->assign(d->qpos, d->qpos + m->nq);
  out->insert(out->end(), d->qvel, d->qvel + m->nv);
}

}  // namespace

TEST_CASE("substep Jacobians: A^n and (I + ... + A^(n-1)) B match finite differences of n substeps",
          "[ilqg][substep]") {
  char error[1000] = "";
  const std::string path = test::WriteTemporaryModel("cartpole_substeps.xml", test::kCartPoleXml);
  mjModel* m = mj_loadXML(path.c_str(), nullptr, error, sizeof(error));
  INFO(error);
  REQUIRE(m);
  m->opt.timestep = 0.003;
  mjData* d = mj_makeData(m);
  const int nx = 2 * m->nv, nu = m->nu;
  const std::vector<double> x = {0.1, 0.4, -0.2, 0.5};
  const std::vector<double> u = {0.3};

  // One substep's Jacobians, by MuJoCo.
  mj_resetData(m, d);
  std::copy(x.begin(), x.begin() + m->nq, d->qpos);
  std::copy(x.begin() + m->nq, x.end(), d->qvel);
  std::copy(u.begin(), u.end(), d->ctrl);
  mj_forward(m, d);
  std::vector<double> A(nx * nx), B(nx * nu);
  mjd_transitionFD(m, d, 1e-6, 1, A.data(), B.data(), nullptr, nullptr);
  SubstepScratch scratch(nx);
  const int n = 4;
  ComposeSubstepJacobians(n, Eigen::Map<RowMajorMatrix>(A.data(), nx, nx), Eigen::Map<RowMajorMatrix>(B.data(), nx, nu),
                          &scratch);

  // The n-substep map's Jacobians by central differences (hinge and slide joints: qpos and qvel are tangent).
  std::vector<double> xu = x;
  xu.insert(xu.end(), u.begin(), u.end());
  const std::vector<double> J = test::CentralJacobian(
      [&](const std::vector<double>& z) {
        std::vector<double> next;
        StepN(m, d, std::vector<double>(z.begin(), z.begin() + nx), std::vector<double>(z.begin() + nx, z.end()), n,
              &next);
        return next;
      },
      xu, 1e-6);
  for (int c = 0; c < nx + nu; c++) {
    for (int r = 0; r < nx; r++) {
      const double fd = J[r * (nx + nu) + c];
      const double composed = c < nx ? A[r * nx + c] : B[r * nu + (c - nx)];
      INFO("row " << r << " column " << c);
      // Holding the linearization over 4 substeps of 3 ms errs by O(h^2) of the interval.
      CHECK(composed == Approx(fd).margin(2e-3).epsilon(2e-2));
    }
  }

  // One substep is left alone.
  std::vector<double> A1 = {1, 2, 3, 4}, B1 = {5, 6};
  SubstepScratch small(2);
  ComposeSubstepJacobians(1, Eigen::Map<RowMajorMatrix>(A1.data(), 2, 2), Eigen::Map<RowMajorMatrix>(B1.data(), 2, 1),
                          &small);
  CHECK(A1 == std::vector<double>{1, 2, 3, 4});
  CHECK(B1 == std::vector<double>{5, 6});
  // A linear map: exact. x' = 0.5 x + u, three times: x''' = 0.125 x + (1 + 0.5 + 0.25) u.
  std::vector<double> A2 = {0.5}, B2 = {1};
  SubstepScratch one(1);
  ComposeSubstepJacobians(3, Eigen::Map<RowMajorMatrix>(A2.data(), 1, 1), Eigen::Map<RowMajorMatrix>(B2.data(), 1, 1),
                          &one);
  CHECK(A2[0] == Approx(0.125).margin(1e-15));
  CHECK(B2[0] == Approx(1.75).margin(1e-15));
  mj_deleteData(d);
  mj_deleteModel(m);
}

}  // namespace hmpc
