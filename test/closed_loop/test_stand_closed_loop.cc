// The humanoid stands under closed-loop MPC in lockstep: no fall over 10 s, recovery from lateral and frontal
// pushes, and the same outcome, bit for bit, for the same seed.
#include <optional>

#include <catch2/catch.hpp>

#include "runtime/cli/robot_catalog.h"
#include "runtime/sim/run_builder.h"
#include "test/fixtures/test_models.h"

namespace hmpc {
namespace {

// The standing scenario's push (behaviors/scenarios/stand.yaml): the size every direction is recovered from in
// lockstep at the default planning time.
double PushForce() { return test::BuiltinScenario("stand").periodic_pushes->force; }

struct Outcome {
  ClosedLoopResult result;
  std::vector<double> final_qpos;
};

// `plan_time`: the robot time a lockstep iteration takes, else the scenario's (30 ms, no less than the
// measured median of its iterations).
Outcome Stand(unsigned seed, double seconds, const std::vector<Push>& pushes,
              std::optional<double> plan_time = std::nullopt) {
  RunRequest request;
  // One planner thread: ctest runs two tests at a time on two cores, and a lockstep run's outcome does not
  // depend on the thread count.
  request.planner.threads = 1;
  if (plan_time) request.planner.lockstep_iteration = *plan_time;
  request.seed = seed;
  request.seconds = seconds;
  request.pushes = pushes;
  std::string error;
  const Scenario& scenario = test::BuiltinScenario("stand");
  const BehaviorLibrary& library = test::CompiledLibrary("stand");
  REQUIRE(FindLibraryRobot(library, "", &request.robot_description, &error));
  std::unique_ptr<Run> run = BuildRun(scenario, library, request, &error);
  INFO(error);
  REQUIRE(run);
  Outcome outcome;
  outcome.result = RunScenario(*run, nullptr, nullptr).result;
  const SimulatedRobot& robot = *run->system->robot;
  outcome.final_qpos.assign(robot.data()->qpos, robot.data()->qpos + robot.model()->nq);
  return outcome;
}

Push MakePush(double time, double dx, double dy) {
  Push p;
  p.force = PushForce();
  p.time = time;
  p.duration = 0.1;
  p.dx = dx;
  p.dy = dy;
  return p;
}

TEST_CASE("humanoid stands 10 s in lockstep without falling, pushed every 2 s", "[closed_loop][stand]") {
  for (unsigned seed : {1u, 2u}) {
    const Outcome o = Stand(seed, 10, test::BuiltinScenario("stand").PushesFor(10, seed));
    INFO("seed " << seed << " lowest torso " << o.result.min_torso_height);
    CHECK_FALSE(o.result.fell);
    CHECK_FALSE(o.result.diverged);
    CHECK(o.result.sim_seconds == Approx(10));
    CHECK(o.result.min_torso_height > 1.1);
    CHECK(o.result.iterations == 334);  // one iteration per 30 ms of virtual planning time
  }
}

TEST_CASE("humanoid stands 10 s, pushed every 2 s, when each plan takes 50 ms as in real time here",
          "[closed_loop][stand]") {
  // An iteration of the standing settings takes 45-55 ms of wall time on this 2-core machine, and the robot runs
  // on the previous policy meanwhile; the agent plans ahead by that lag.
  for (unsigned seed : {1u, 2u}) {
    const Outcome o = Stand(seed, 10, test::BuiltinScenario("stand").PushesFor(10, seed), 0.05);
    INFO("seed " << seed << " lowest torso " << o.result.min_torso_height);
    CHECK_FALSE(o.result.fell);
    CHECK(o.result.min_torso_height > 1.1);
    CHECK(o.result.iterations == 200);
  }
}

TEST_CASE("humanoid recovers from lateral and frontal pushes", "[closed_loop][stand]") {
  // One push per run, at 1 s: frontal (+x), backward, and both lateral directions.
  const double directions[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  for (const auto& dir : directions) {
    const Outcome o = Stand(1, 3, {MakePush(1.0, dir[0], dir[1])});
    INFO("push toward (" << dir[0] << ", " << dir[1] << "), lowest torso " << o.result.min_torso_height);
    CHECK_FALSE(o.result.fell);
    CHECK(o.result.min_torso_height > 1.0);
    // Recovered: upright at the end, the torso back near its standing height.
    CHECK(o.final_qpos[2] > 1.2);
  }
}

TEST_CASE("lockstep closed loop is deterministic for a seed", "[closed_loop][stand]") {
  const std::vector<Push> pushes = {MakePush(0.5, 0.6, 0.8)};
  const Outcome a = Stand(3, 1.5, pushes);
  const Outcome b = Stand(3, 1.5, pushes);
  CHECK(a.final_qpos == b.final_qpos);
  CHECK(a.result.min_torso_height == b.result.min_torso_height);
  const Outcome c = Stand(4, 1.5, pushes);
  CHECK(a.final_qpos != c.final_qpos);
}

}  // namespace
}  // namespace hmpc
