// Cost gradients and Gauss-Newton Hessians from residual Jacobians, and the residual Jacobians that
// mjd_transitionFD returns for the residual sensor (the seed's trick) against direct finite differences.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "runtime/cost/cost_derivatives.h"
#include "runtime/cost/residual_sensor.h"
#include "runtime/model/robot_models.h"
#include "runtime/sim/simulated_robot.h"
#include "test/fixtures/numerical_differentiation.h"
#include "test/fixtures/test_models.h"

namespace hmpc {
namespace {

// For a residual linear in z = (x, u), r = r0 + J z, the Gauss-Newton Hessian J' f'' J is the exact Hessian, so
// gradient and Hessian must both match finite differences of the cost value.
TEST_CASE("cost derivatives match finite differences for linear residuals", "[cost]") {
  const int ndx = 5, nu = 3, nr = 7;
  CostDefinition cost;
  const NormType types[3] = {NormType::kQuadratic, NormType::kSmoothAbs, NormType::kCosh};
  const int offsets[3] = {0, 2, 5}, dims[3] = {2, 3, 2};
  for (int k = 0; k < 3; k++) {
    TermDefinition t;
    t.name = "term" + std::to_string(k);
    t.residual_offset = offsets[k];
    t.dim = dims[k];
    t.norm.type = types[k];
    t.norm.parameter = {0.3, 0};
    cost.terms.push_back(t);
  }
  const std::vector<double> weights = {1.5, 2.0, 0.7};
  std::mt19937 rng(5);
  std::normal_distribution<double> normal(0, 1);
  std::vector<double> r0(nr), C(nr * ndx), D(nr * nu);
  for (double& v : r0) v = normal(rng);
  for (double& v : C) v = normal(rng);
  for (double& v : D) v = normal(rng);
  for (int c = 0; c < ndx; c++) C[0 * ndx + c] = C[1 * ndx + c] = 0;  // term 0 depends on u only

  const double scale = 0.02;
  auto value = [&](const std::vector<double>& z) {
    std::vector<double> r = r0;
    for (int i = 0; i < nr; i++) {
      for (int c = 0; c < ndx; c++) r[i] += C[i * ndx + c] * z[c];
      for (int c = 0; c < nu; c++) r[i] += D[i * nu + c] * z[ndx + c];
    }
    return scale * CostValue(cost, weights.data(), r.data());
  };
  CostDerivatives derivatives(nr, ndx, nu);
  std::vector<double> lx(ndx), lu(nu), lxx(ndx * ndx), luu(nu * nu), lux(nu * ndx);
  const double l = derivatives.Compute(cost, weights.data(), r0.data(), C.data(), D.data(), scale, lx.data(),
                                       lu.data(), lxx.data(), luu.data(), lux.data());
  const int nz = ndx + nu;
  std::vector<double> z(nz, 0.0);
  CHECK(l == Approx(value(z)));
  const double h = 1e-4;
  const std::vector<double> g = test::CentralGradient(value, z, h), H = test::CentralHessian(value, z, h);
  auto gradient = [&](int a) { return g[a]; };
  auto hessian = [&](int a, int b) { return H[a * nz + b]; };
  for (int a = 0; a < ndx; a++) CHECK(lx[a] == Approx(gradient(a)).margin(1e-8));
  for (int a = 0; a < nu; a++) CHECK(lu[a] == Approx(gradient(ndx + a)).margin(1e-8));
  for (int a = 0; a < ndx; a++)
    for (int b = 0; b < ndx; b++) CHECK(lxx[a * ndx + b] == Approx(hessian(a, b)).margin(1e-6));
  for (int a = 0; a < nu; a++) {
    for (int b = 0; b < nu; b++) CHECK(luu[a * nu + b] == Approx(hessian(ndx + a, ndx + b)).margin(1e-6));
    for (int b = 0; b < ndx; b++) CHECK(lux[a * ndx + b] == Approx(hessian(ndx + a, b)).margin(1e-6));
  }
}

TEST_CASE("residual Jacobians from mjd_transitionFD equal finite differences of the stand residual", "[cost]") {
  const BehaviorLibrary& library = test::CompiledLibrary("stand");
  const std::string path = test::RobotModelPath(library);
  UniqueModel m = test::LibraryPlanningModel(library);
  std::string error;
  std::vector<int> ids;
  REQUIRE(ResolveObjects(m.get(), library, &ids, &error));
  BindResidual(m.get(), library, ids);
  SimulatedRobot robot(LoadSimulationModel(path, SimulationModelOptions(), &error), "torso");
  robot.ResetStanding(4);
  State state;
  state.Allocate(robot.model());
  robot.ReadState(&state);

  UniqueData d(mj_makeData(m.get()));
  m->opt.timestep = 0.01;
  auto load = [&](mjData* data) {
    state.ToData(data);
    data->userdata[kUserdataParameters] = 1.25;
    for (int j = 0; j < m->nu; j++) data->ctrl[j] = 0.2 * std::sin(j);
  };
  load(d.get());
  const int nv = m->nv, ndx = 2 * nv, ns = m->nsensordata, nr = library.residual_dim;
  const int adr = ResidualAddress(m.get());
  std::vector<double> C(ns * ndx), D(ns * m->nu);
  mjd_transitionFD(m.get(), d.get(), 1e-6, 1, nullptr, nullptr, C.data(), D.data());

  // Central differences of the residual along a few state directions, through mj_forward.
  UniqueData e(mj_makeData(m.get()));
  auto residual_at = [&](const std::vector<double>& dx) {
    load(e.get());
    mj_integratePos(m.get(), e->qpos, dx.data(), 1.0);
    for (int j = 0; j < nv; j++) e->qvel[j] += dx[nv + j];
    mj_forward(m.get(), e.get());
    return std::vector<double>(e->sensordata + adr, e->sensordata + adr + nr);
  };
  const double h = 1e-6;
  int checked = 0;
  for (int c : {2, 4, 8, 15, 30, 40}) {  // root height, root rotation, joint angles, velocities
    const std::vector<double> column = test::CentralJacobianColumn(residual_at, std::vector<double>(ndx, 0.0), c, h);
    for (int i = 0; i < nr; i++) {
      const double fd = column[i];
      INFO("residual row " << i << " state column " << c);
      CHECK(C[(adr + i) * ndx + c] == Approx(fd).epsilon(1e-3).margin(1e-4));
      checked++;
    }
  }
  CHECK(checked == 6 * nr);
  UnbindResidual(m.get());
}

}  // namespace
}  // namespace hmpc
