// iLQG on the standing humanoid from seed 2's start (both knees within 2 degrees of straight, a foot's capsules
// at the floor): finite differences there switch contacts inside the perturbation, and the planner must neither
// let one such knot wreck every backward pass nor end the warm-up with its regularization at the ceiling.
#include <catch2/catch.hpp>

#include <algorithm>

#include "runtime/sim/closed_loop_system.h"
#include "runtime/sim/run_constants.h"
#include "test/fixtures/test_models.h"

namespace hmpc {
namespace {

struct WarmUp {
  std::vector<IterationReport> reports;
  int differentiated_knots = 0;
};

// The 20 iterations the closed loop plans from the initial state before its clock starts.
WarmUp PlanFromSeed2(double fd_jump_limit) {
  std::string error;
  ClosedLoopSystemOptions options;
  options.planner.threads = 2;
  test::BuiltinScenario("stand").planning.ApplyTo(&options.planner);
  options.planner.fd_jump_limit = fd_jump_limit;
  std::unique_ptr<ClosedLoopSystem> system = BuildClosedLoopSystem(test::CompiledLibrary("stand"), options, &error);
  INFO(error);
  REQUIRE(system);
  system->robot->ResetStanding(2);
  State state;
  state.Allocate(system->robot->model());
  system->robot->ReadState(&state);
  system->agent->PublishState(state);
  for (int i = 0; i < kWarmupIterations; i++) REQUIRE(system->agent->PlanIteration());
  WarmUp out;
  for (const IterationRecord& r : system->agent->TakeIterationRecords()) out.reports.push_back(r.report);
  out.differentiated_knots = system->agent->planner().differentiated_knots();
  return out;
}

TEST_CASE("iLQG: knots whose finite differences jumped across a contact are filled in from their neighbours",
          "[ilqg][humanoid]") {
  const WarmUp guarded = PlanFromSeed2(IlqgOptions().fd_jump_limit);
  int jumped = 0;
  for (const IterationReport& r : guarded.reports) {
    INFO("jumped " << r.jumped_knots << " mu " << r.mu << " cost " << r.cost_after);
    CHECK_FALSE(r.backward_failed);
    CHECK(r.jumped_knots < guarded.differentiated_knots);
    jumped += r.jumped_knots;
  }
  CHECK(jumped > 0);  // this start does switch a contact inside a perturbation
  // Converged on the state it plans from: the cost of the last iterations is well below the first's.
  CHECK(guarded.reports.back().cost_after < 0.5 * guarded.reports.front().cost_before);

  // Unguarded, the same start's Jacobians reach 1e12 and the backward pass fails at every mu up to mu_max.
  const WarmUp unguarded = PlanFromSeed2(1e300);
  const long failed = std::count_if(unguarded.reports.begin(), unguarded.reports.end(),
                                    [](const IterationReport& r) { return r.backward_failed; });
  CHECK(failed > 10);
  CHECK(guarded.reports.back().cost_after < 0.5 * unguarded.reports.back().cost_after);
}

TEST_CASE("iLQG: a converged plan does not drive its regularization up", "[ilqg][humanoid]") {
  // Replanning one state, most line searches of the second half of the warm-up find nothing better; mu stays
  // where the sweeps that did improve left it, at most mu_line_search_max.
  const WarmUp w = PlanFromSeed2(IlqgOptions().fd_jump_limit);
  int failed_line_searches = 0;
  for (const IterationReport& r : w.reports) {
    INFO("mu " << r.mu << " improved " << r.improved);
    CHECK(r.mu <= IlqgOptions().mu_line_search_max);
    failed_line_searches += !r.improved;
  }
  CHECK(failed_line_searches > 0);
}

}  // namespace
}  // namespace hmpc
