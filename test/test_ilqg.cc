// iLQG converges on nonlinear problems with known solutions: pendulum swing-up and cart-pole swing-up.
#include <catch2/catch.hpp>

#include <cmath>

#include "runtime/model/robot_models.h"
#include "runtime/planner/ilqg/ilqg_planner.h"
#include "test/test_models.h"

namespace hmpc {
namespace {

struct OfflineResult {
  double final_cost;
  double first_cost;
  std::vector<double> final_qpos, final_qvel;
  int improved;
};

// Iterates from (qpos0, qvel0) until `iterations`; a small initial velocity breaks the symmetry of hanging still.
OfflineResult Optimize(const char* xml, const BehaviorLibrary& library, const std::vector<double>& qpos0,
                       const std::vector<double>& qvel0, int knots, double horizon, int iterations,
                       double terminal_scale = 1, double max_substep = 0, int sweeps = 1) {
  const std::string path = test::WriteTemporaryModel("model.xml", xml);
  std::string error;
  PlanningModelOptions planning;
  planning.integrator = mjINT_EULER;
  UniqueModel model = LoadPlanningModel(path, library, planning, &error);
  INFO(error);
  REQUIRE(model);
  IlqgOptions options;
  options.schedule.knots = knots;
  options.schedule.horizon = horizon;
  options.schedule.first_step = 0;  // uniform steps
  options.threads = 2;
  options.terminal_scale = terminal_scale;
  options.max_substep = max_substep;
  options.sweeps = sweeps;
  // The regularization floor is scaled for the humanoid's costs; these small problems want a smaller one.
  options.mu_min = 1e-6;
  options.mu_initial = 1e-4;
  std::unique_ptr<IlqgPlanner> planner = IlqgPlanner::Create(model.get(), library, options, &error);
  INFO(error);
  REQUIRE(planner);
  State state;
  state.Allocate(model.get());
  state.qpos = qpos0;
  state.qvel = qvel0;
  const CostSnapshot snapshot = test::DefaultSnapshot(library, 0);
  OfflineResult result{};
  result.improved = 0;
  for (int i = 0; i < iterations; i++) {
    const IterationReport report = planner->Iterate(state, snapshot);
    if (i == 0) result.first_cost = report.cost_before;
    result.improved += report.improved;
    result.final_cost = report.cost_after;
  }
  const Trajectory& tr = planner->nominal();
  const int T = tr.knots;
  result.final_qpos.assign(tr.qpos.begin() + (T - 1) * tr.nq, tr.qpos.begin() + T * tr.nq);
  result.final_qvel.assign(tr.qvel.begin() + (T - 1) * tr.nv, tr.qvel.begin() + T * tr.nv);
  return result;
}

TEST_CASE("iLQG swings a torque-limited pendulum up", "[ilqg]") {
  const OfflineResult r = Optimize(test::kPendulumXml, test::PendulumLibrary(), {0.0}, {0.1}, 201, 4.0, 200);
  INFO("first cost " << r.first_cost << " final cost " << r.final_cost);
  CHECK(std::fabs(std::remainder(r.final_qpos[0], 2 * M_PI)) > M_PI - 0.05);
  CHECK(std::fabs(r.final_qvel[0]) < 0.2);
  CHECK(r.final_cost < 0.6 * r.first_cost);
}

TEST_CASE("iLQG with substeps and composed Jacobians swings the pendulum up too", "[ilqg][substep]") {
  // 0.02 s knot intervals, each rolled out as four 5 ms substeps.
  const OfflineResult r =
      Optimize(test::kPendulumXml, test::PendulumLibrary(), {0.0}, {0.1}, 201, 4.0, 200, 1, 0.005);
  INFO("first cost " << r.first_cost << " final cost " << r.final_cost);
  CHECK(std::fabs(std::remainder(r.final_qpos[0], 2 * M_PI)) > M_PI - 0.05);
  CHECK(std::fabs(r.final_qvel[0]) < 0.2);
  CHECK(r.final_cost < 0.6 * r.first_cost);
}

TEST_CASE("iLQG: later sweeps of an iteration only lower the cost its first sweep reached", "[ilqg]") {
  // One iteration each from the same start: the first sweeps are identical, the others accepted only when
  // they lower the cost.
  const OfflineResult one = Optimize(test::kPendulumXml, test::PendulumLibrary(), {0.0}, {0.1}, 101, 2.0, 1);
  const OfflineResult four =
      Optimize(test::kPendulumXml, test::PendulumLibrary(), {0.0}, {0.1}, 101, 2.0, 1, 1, 0, 4);
  CHECK(four.first_cost == one.first_cost);
  CHECK(one.improved == 1);
  CHECK(four.final_cost < one.final_cost);
}

TEST_CASE("iLQG swings a cart-pole up from rest", "[ilqg]") {
  const OfflineResult r =
      Optimize(test::kCartPoleXml, test::CartPoleLibrary(), {0.0, M_PI}, {0.0, 0.1}, 201, 4.0, 200, 50);
  INFO("first cost " << r.first_cost << " final cost " << r.final_cost);
  const double pole = std::remainder(r.final_qpos[1], 2 * M_PI);
  CHECK(std::fabs(pole) < 0.05);
  CHECK(std::fabs(r.final_qpos[0]) < 0.2);
  CHECK(std::fabs(r.final_qvel[1]) < 0.2);
  CHECK(r.final_cost < 0.3 * r.first_cost);
}

}  // namespace
}  // namespace hmpc
