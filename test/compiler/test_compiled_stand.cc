// Golden test: behaviors/stand.yaml, compiled, reproduces the hand-written standing cost of the core issue
// (test/fixtures/reference/) in residuals, cost, gradient and Hessian.
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "runtime/cost/cost_derivatives.h"
#include "runtime/cost/residual_sensor.h"
#include "runtime/model/robot_models.h"
#include "runtime/model/state.h"
#include "runtime/sim/simulated_robot.h"
#include "test/fixtures/reference/reference_stand_cost.h"
#include "test/fixtures/test_models.h"

namespace hmpc {
namespace {

// A planning model bound to one library, with what a knot's cost needs.
struct BoundModel {
  BoundModel(const std::string& path, const BehaviorLibrary& library) : library(library) {
    std::string error;
    model = LoadPlanningModel(path, library, PlanningModelOptions(), &error);
    INFO(error);
    REQUIRE(model);
    std::vector<int> ids;
    REQUIRE(ResolveObjects(model.get(), library, &ids, &error));
    BindResidual(model.get(), library, ids);
    data.reset(mj_makeData(model.get()));
    model->opt.timestep = 0.01;
  }
  ~BoundModel() { UnbindResidual(model.get()); }

  void Load(const State& state, const std::vector<double>& ctrl) {
    state.ToData(data.get());
    data->userdata[kUserdataCostIndex] = 0;
    data->userdata[kUserdataParameters] = library.parameters[0].value[0];
    std::copy(ctrl.begin(), ctrl.end(), data->ctrl);
    mj_forward(model.get(), data.get());
  }
  const double* Residual() const { return data->sensordata + ResidualAddress(model.get()); }

  const BehaviorLibrary& library;
  UniqueModel model;
  UniqueData data;
};

const TermDefinition& FindTerm(const CostDefinition& cost, const std::string& name) {
  for (const TermDefinition& t : cost.terms) {
    if (t.name == name) return t;
  }
  FAIL("no term " << name);
  throw std::logic_error("unreachable");
}

void RequireClose(const std::vector<double>& a, const std::vector<double>& b, const char* what) {
  REQUIRE(a.size() == b.size());
  double worst = 0;
  for (size_t i = 0; i < a.size(); i++) worst = std::max(worst, std::fabs(a[i] - b[i]) / std::max(1.0, std::fabs(a[i])));
  INFO(what << ": largest relative difference " << worst);
  CHECK(worst <= 1e-12);
}

}  // namespace

TEST_CASE("compiled stand.yaml equals the hand-written standing cost on many states", "[compiler][golden]") {
  const BehaviorLibrary& reference = test::ReferenceStandLibrary();
  const BehaviorLibrary& compiled = test::CompiledLibrary("stand");
  const std::string path = test::RobotModelPath(compiled);
  std::string error;

  // The same terms, norms and weights, whatever the row layout.
  const CostDefinition& ref_cost = reference.costs[0];
  const CostDefinition& gen_cost = compiled.costs[compiled.CostIndex("stand")];
  REQUIRE(gen_cost.terms.size() == ref_cost.terms.size());
  for (const TermDefinition& r : ref_cost.terms) {
    const TermDefinition& g = FindTerm(gen_cost, r.name);
    CHECK(g.dim == r.dim);
    CHECK(g.norm.type == r.norm.type);
    CHECK(g.norm.parameter == r.norm.parameter);
    CHECK(g.weight == r.weight);
    CHECK(g.origin == r.origin);
  }

  BoundModel ref(path, reference), gen(path, compiled);
  SimulatedRobot robot(LoadSimulationModel(path, SimulationModelOptions(), &error), "torso");
  State state;
  state.Allocate(robot.model());
  const int nv = ref.model->nv, nu = ref.model->nu, ndx = 2 * nv, ns = ref.model->nsensordata;
  REQUIRE(gen.model->nsensordata - gen.library.residual_dim == ns - reference.residual_dim);

  std::mt19937 random(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  int states = 0;
  for (unsigned seed = 1; seed <= 6; seed++) {
    robot.ResetStanding(seed);
    robot.ReadState(&state);
    for (int variant = 0; variant < 5; variant++) {
      // Perturb posture, velocities and controls, more with each variant (up to falling-over states).
      State s = state;
      const double scale = 0.1 * variant;
      for (int j = 7; j < static_cast<int>(s.qpos.size()); j++) s.qpos[j] += scale * normal(random);
      s.qpos[2] += 0.2 * scale * normal(random);
      for (double& v : s.qvel) v += 5 * scale * normal(random);
      std::vector<double> ctrl(nu);
      for (double& u : ctrl) u = std::clamp(0.5 * normal(random), -1.0, 1.0);
      ref.Load(s, ctrl);
      gen.Load(s, ctrl);
      states++;

      // Residuals, term by term.
      for (const TermDefinition& r : ref_cost.terms) {
        const TermDefinition& g = FindTerm(gen_cost, r.name);
        for (int i = 0; i < r.dim; i++) {
          INFO("state " << states << " term " << r.name << " row " << i);
          CHECK(std::fabs(ref.Residual()[r.residual_offset + i] - gen.Residual()[g.residual_offset + i]) <= 1e-12);
        }
      }

      // Cost, gradient and Gauss-Newton Hessian of a knot, through mjd_transitionFD on each model.
      auto knot = [&](BoundModel& b, const CostDefinition& cost, std::vector<double>* out) {
        const int nr = b.library.residual_dim, nsb = b.model->nsensordata, adr = ResidualAddress(b.model.get());
        std::vector<double> C(nsb * ndx), D(nsb * nu);
        mjd_transitionFD(b.model.get(), b.data.get(), 1e-6, 1, nullptr, nullptr, C.data(), D.data());
        std::vector<double> weights;
        for (const TermDefinition& t : cost.terms) weights.push_back(t.weight);
        CostDerivatives derivatives(nr, ndx, nu);
        std::vector<double> lx(ndx), lu(nu), lxx(ndx * ndx), luu(nu * nu), lux(nu * ndx);
        const double value = derivatives.Compute(cost, weights.data(), b.Residual(), C.data() + adr * ndx,
                                                 D.data() + adr * nu, 1.0, lx.data(), lu.data(), lxx.data(),
                                                 luu.data(), lux.data());
        out->assign(1, value);
        for (const std::vector<double>* v : {&lx, &lu, &lxx, &luu, &lux}) out->insert(out->end(), v->begin(), v->end());
      };
      std::vector<double> ref_knot, gen_knot;
      knot(ref, ref_cost, &ref_knot);
      knot(gen, gen_cost, &gen_knot);
      INFO("state " << states);
      RequireClose(ref_knot, gen_knot, "cost, gradient and Hessian");
    }
  }
  CHECK(states == 30);
}

}  // namespace hmpc
