// iLQG converges on nonlinear problems with known solutions: pendulum swing-up and cart-pole swing-up.
#include <catch2/catch.hpp>

#include <cmath>

#include "runtime/model/robot_models.h"
#include "runtime/planner/ilqg/ilqg_planner.h"
#include "test/fixtures/test_models.h"

namespace hmpc {
namespace {

struct OfflineResult {
  double final_cost;
  double first_cost;
  std::vector<double> final_qpos, final_qvel;
  int improved;
  int sweeps;                // over all iterations
  int line_search_rollouts;  // over all iterations
  bool rollouts_as_batched;  // every iteration rolled out what line_search_batch allows (see the test below)
  double max_substep;        // the last iteration's IterationReport::max_substep
  std::vector<double> feedback;  // the last policy's gains
};

// The IlqgOptions a test changes from these problems' defaults.
struct Settings {
  double terminal_scale = 1;
  double max_substep = 0;
  int sweeps = 1;
  int line_search_batch = 0;
  int threads = 2;
  int cost = 0;  // the cost every iteration starts in
};

// Iterates from (qpos0, qvel0) until `iterations`; a small initial velocity breaks the symmetry of hanging still.
OfflineResult Optimize(const char* xml, const BehaviorLibrary& library, const std::vector<double>& qpos0,
                       const std::vector<double>& qvel0, int knots, double horizon, int iterations,
                       const Settings& settings = Settings()) {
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
  options.threads = settings.threads;
  options.terminal_scale = settings.terminal_scale;
  options.max_substep = settings.max_substep;
  options.sweeps = settings.sweeps;
  options.line_search_batch = settings.line_search_batch;
  // The regularization floor is scaled for the humanoid's costs; these small problems want a smaller one.
  options.mu_min = 1e-6;
  options.mu_initial = 1e-4;
  // Offline, one problem is solved again and again: a line search that finds nothing must change the next step
  // (raise mu as far as it takes), or it repeats forever. The MPC defaults keep mu instead, for a state that
  // moves on.
  options.mu_line_search_max = options.mu_max;
  std::unique_ptr<IlqgPlanner> planner = IlqgPlanner::Create(model.get(), library, options, &error);
  INFO(error);
  REQUIRE(planner);
  State state;
  state.Allocate(model.get());
  state.qpos = qpos0;
  state.qvel = qvel0;
  const CostSnapshot snapshot = test::DefaultSnapshot(library, settings.cost);
  OfflineResult result{};
  result.rollouts_as_batched = true;
  const int steps = static_cast<int>(options.line_search.size());
  const int batch = settings.line_search_batch > 0 ? settings.line_search_batch : steps;
  for (int i = 0; i < iterations; i++) {
    const IterationReport report = planner->Iterate(state, snapshot);
    if (i == 0) result.first_cost = report.cost_before;
    result.improved += report.improved;
    result.final_cost = report.cost_after;
    result.max_substep = report.max_substep;
    result.sweeps += report.sweeps;
    result.line_search_rollouts += report.line_search_rollouts;
    // The first sweep rolls out whole batches until one has an acceptable step (all of them at most); every
    // later sweep rolls out the first batch only.
    const int later = report.sweeps - 1;
    const int first = report.line_search_rollouts - later * batch;
    result.rollouts_as_batched &= later >= 0 && first >= batch && first <= steps && first % batch == 0;
  }
  const Trajectory& tr = planner->nominal();
  const int T = tr.knots;
  result.final_qpos.assign(tr.qpos.begin() + (T - 1) * tr.nq, tr.qpos.begin() + T * tr.nq);
  result.final_qvel.assign(tr.qvel.begin() + (T - 1) * tr.nv, tr.qvel.begin() + T * tr.nv);
  result.feedback = planner->policy().feedback;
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
      Optimize(test::kPendulumXml, test::PendulumLibrary(), {0.0}, {0.1}, 201, 4.0, 200, Settings{1, 0.005});
  INFO("first cost " << r.first_cost << " final cost " << r.final_cost);
  CHECK(std::fabs(std::remainder(r.final_qpos[0], 2 * M_PI)) > M_PI - 0.05);
  CHECK(std::fabs(r.final_qvel[0]) < 0.2);
  CHECK(r.final_cost < 0.6 * r.first_cost);
}

TEST_CASE("iLQG: a cost's own max_substep plans as the planner's would, the shorter of the two winning", "[ilqg][substep]") {
  // The pendulum's cost 0 asks for 5 ms substeps, cost 1 for none; 0.02 s knot intervals, 30 iterations each.
  BehaviorLibrary library = test::PendulumLibrary();
  library.costs[0].max_substep = 0.005;
  auto run = [&](const BehaviorLibrary& l, double planner_substep, int cost) {
    Settings settings;
    settings.max_substep = planner_substep;
    settings.cost = cost;
    return Optimize(test::kPendulumXml, l, {0.0}, {0.1}, 51, 1.0, 30, settings);
  };
  auto same = [](const OfflineResult& a, const OfflineResult& b) {
    return a.final_cost == b.final_cost && a.final_qpos == b.final_qpos && a.feedback == b.feedback;
  };
  // In cost 0 the planner without a bound of its own plans exactly as one bounded at 5 ms.
  const OfflineResult own = run(library, 0, 0);
  CHECK(own.max_substep == 0.005);
  CHECK(same(own, run(test::PendulumLibrary(), 0.005, 0)));
  CHECK_FALSE(same(own, run(test::PendulumLibrary(), 0, 0)));
  // In cost 1, as the planner without substeps.
  const OfflineResult other = run(library, 0, 1);
  CHECK(other.max_substep == 0);
  CHECK(same(other, run(test::PendulumLibrary(), 0, 1)));
  // Both bounds set: the shorter.
  CHECK(run(library, 0.004, 0).max_substep == 0.004);
  CHECK(same(run(library, 0.01, 0), own));
  CHECK(run(library, 0.01, 1).max_substep == 0.01);
}

TEST_CASE("iLQG: later sweeps of an iteration only lower the cost its first sweep reached", "[ilqg]") {
  // One iteration each from the same start: the first sweeps are identical, the others accepted only when
  // they lower the cost.
  const OfflineResult one = Optimize(test::kPendulumXml, test::PendulumLibrary(), {0.0}, {0.1}, 101, 2.0, 1);
  const OfflineResult four =
      Optimize(test::kPendulumXml, test::PendulumLibrary(), {0.0}, {0.1}, 101, 2.0, 1, Settings{1, 0, 4});
  CHECK(four.first_cost == one.first_cost);
  CHECK(one.improved == 1);
  CHECK(four.final_cost < one.final_cost);
}

TEST_CASE("iLQG: a batched line search stops at the first batch with an acceptable step", "[ilqg]") {
  // Two steps at a time out of six, three sweeps an iteration: far fewer rollouts than all six each sweep,
  // the same result on one thread as on two, and the pendulum still swings up.
  Settings batched;
  batched.sweeps = 3;
  batched.line_search_batch = 2;
  const OfflineResult two = Optimize(test::kPendulumXml, test::PendulumLibrary(), {0.0}, {0.1}, 201, 4.0, 200, batched);
  batched.threads = 1;
  const OfflineResult one = Optimize(test::kPendulumXml, test::PendulumLibrary(), {0.0}, {0.1}, 201, 4.0, 200, batched);
  INFO("sweeps " << two.sweeps << " rollouts " << two.line_search_rollouts << " final cost " << two.final_cost);
  CHECK(two.rollouts_as_batched);
  CHECK(two.line_search_rollouts < 6 * two.sweeps / 2);
  CHECK(one.final_cost == two.final_cost);
  CHECK(one.final_qpos == two.final_qpos);
  CHECK(std::fabs(std::remainder(two.final_qpos[0], 2 * M_PI)) > M_PI - 0.05);
  CHECK(std::fabs(two.final_qvel[0]) < 0.2);
  CHECK(two.final_cost < 0.6 * two.first_cost);

  // Unbatched, every sweep rolls out all six.
  Settings all;
  all.sweeps = 3;
  const OfflineResult unbatched = Optimize(test::kPendulumXml, test::PendulumLibrary(), {0.0}, {0.1}, 101, 2.0, 5, all);
  CHECK(unbatched.rollouts_as_batched);
  CHECK(unbatched.line_search_rollouts == 6 * unbatched.sweeps);
}

TEST_CASE("iLQG swings a cart-pole up from rest", "[ilqg]") {
  const OfflineResult r =
      Optimize(test::kCartPoleXml, test::CartPoleLibrary(), {0.0, M_PI}, {0.0, 0.1}, 201, 4.0, 200, Settings{50});
  INFO("first cost " << r.first_cost << " final cost " << r.final_cost);
  const double pole = std::remainder(r.final_qpos[1], 2 * M_PI);
  CHECK(std::fabs(pole) < 0.05);
  CHECK(std::fabs(r.final_qpos[0]) < 0.2);
  CHECK(std::fabs(r.final_qvel[1]) < 0.2);
  CHECK(r.final_cost < 0.3 * r.first_cost);
}

}  // namespace
}  // namespace hmpc
