// The humanoid stands under closed-loop MPC in lockstep: no fall over 10 s, recovery from lateral and frontal
// pushes, and the same outcome, bit for bit, for the same seed.
#include <catch2/catch.hpp>

#include "runtime/sim/closed_loop.h"
#include "runtime/sim/closed_loop_system.h"
#include "runtime/sim/scenario.h"
#include "test/test_models.h"

namespace hmpc {
namespace {

// The push size every direction is recovered from in lockstep at the default planning time (BENCHMARKS.md).
constexpr double kPushForce = 50;  // N, for 0.1 s on the torso

struct Outcome {
  ClosedLoopResult result;
  std::vector<double> final_qpos;
};

Outcome Stand(unsigned seed, double seconds, const std::vector<Push>& pushes, double plan_time = 0.02) {
  std::string error;
  ClosedLoopSystemOptions options;
  options.planner.threads = 2;
  ApplyScenarioPlanner(*FindScenario("stand"), &options.planner);
  std::unique_ptr<ClosedLoopSystem> system = BuildClosedLoopSystem(test::CompiledLibrary("stand"), options, &error);
  INFO(error);
  REQUIRE(system);
  system->robot->ResetStanding(seed);
  system->robot->SetPushes(pushes);
  ClosedLoopOptions loop;
  loop.mode = ClosedLoopOptions::Mode::kLockstep;
  loop.seconds = seconds;
  loop.lockstep_plan_time = plan_time;
  Outcome outcome;
  outcome.result = RunClosedLoop(*system->agent, *system->robot, loop, nullptr);
  const mjData* d = system->robot->data();
  outcome.final_qpos.assign(d->qpos, d->qpos + system->robot->model()->nq);
  return outcome;
}

Push MakePush(double time, double dx, double dy) {
  Push p;
  p.force = kPushForce;
  p.time = time;
  p.duration = 0.1;
  p.dx = dx;
  p.dy = dy;
  return p;
}

TEST_CASE("humanoid stands 10 s in lockstep without falling, pushed every 2 s", "[closed_loop][stand]") {
  for (unsigned seed : {1u, 2u}) {
    const Outcome o = Stand(seed, 10, DefaultPushSchedule(10, kPushForce, seed));
    INFO("seed " << seed << " lowest torso " << o.result.min_torso_height);
    CHECK_FALSE(o.result.fell);
    CHECK_FALSE(o.result.diverged);
    CHECK(o.result.sim_seconds == Approx(10));
    CHECK(o.result.min_torso_height > 1.1);
    CHECK(o.result.iterations == 500);  // one iteration per 20 ms of virtual planning time
  }
}

TEST_CASE("humanoid stands 10 s, pushed every 2 s, when each plan takes 50 ms as in real time here",
          "[closed_loop][stand]") {
  // An iteration of the standing settings takes 45-55 ms of wall time on this 2-core machine, and the robot runs
  // on the previous policy meanwhile; the agent plans ahead by that lag.
  for (unsigned seed : {1u, 2u}) {
    const Outcome o = Stand(seed, 10, DefaultPushSchedule(10, kPushForce, seed), 0.05);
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
