// The in-process feed of `hmpc run --view`: the robot's state handed from the 1 kHz thread without allocating,
// the planner's status and newest plan read from the agent, and the window's commands reaching the agent with
// their answers in the status, as the planner process answers over LCM.
#include <catch2/catch.hpp>

#include "runtime/agent/mpc_agent.h"
#include "runtime/model/robot_models.h"
#include "runtime/view/run_feed.h"
#include "test/fixtures/allocation_counter.h"
#include "test/fixtures/test_models.h"

namespace hmpc {
namespace {

TEST_CASE("the run feed hands the window the state, the status, the plan and the answers to its commands",
          "[view]") {
  std::string error;
  const UniqueModel model = LoadPlanningModel(test::WriteTemporaryModel("pendulum.xml", test::kPendulumXml),
                                              test::PendulumLibrary(), PlanningModelOptions(), &error);
  REQUIRE(model);
  IlqgOptions options;
  options.schedule.knots = 11;
  options.schedule.horizon = 0.5;
  options.threads = 1;
  std::unique_ptr<MpcAgent> agent = MpcAgent::Create(model.get(), test::PendulumLibrary(), options, &error);
  REQUIRE(agent);
  RunFeed feed(*agent, model.get(), "pendulum", PlanningContacts::kMujoco);

  LiveSnapshot live;
  feed.Read(&live, true);
  CHECK(live.states == 0);
  CHECK(live.policies == 0);

  // The robot's state, as the 1 kHz loop records it: no allocation.
  UniqueData data(mj_makeData(model.get()));
  data->qpos[0] = 0.25;
  data->qvel[0] = -0.5;
  data->time = 1.5;
  feed.Record(data.get());  // the first touches every buffer
  const size_t before = test::AllocationCount();
  for (int i = 0; i < 100; i++) feed.Record(data.get());
  CHECK(test::AllocationCount() == before);
  feed.Read(&live, true);
  CHECK(live.states == 1);
  REQUIRE(live.state.nq == model->nq);
  CHECK(live.state.qpos[0] == 0.25);
  CHECK(live.state.qvel[0] == -0.5);
  CHECK(live.state.time == 1.5);

  // An iteration: a status naming the costs and the active one's weights, and the published plan.
  State state;
  state.Allocate(model.get());
  state.FromData(data.get());
  agent->PublishState(state);
  REQUIRE(agent->PlanIteration());
  agent->PublishPolicy();
  feed.Read(&live, true);
  CHECK(live.status.scenario == "pendulum");
  CHECK(live.status.spec_hash == test::PendulumLibrary().content_hash);
  REQUIRE(live.status.ncosts == static_cast<int>(test::PendulumLibrary().costs.size()));
  CHECK(live.status.active_cost == test::PendulumLibrary().costs[0].name);
  CHECK(live.status.nterms == static_cast<int>(test::PendulumLibrary().costs[0].terms.size()));
  CHECK(live.status.iteration_ms > 0);
  CHECK(live.policies == 1);
  CHECK(live.policy.knots == 11);
  CHECK(live.policy.nq == model->nq);
  CHECK(live.policy.plan_qpos[0] == 0.25);  // the estimate it was planned from
  const long statuses = live.statuses;

  // A cost switch goes to the agent; its answer comes in the status after the iteration that applied it.
  lcmt_operator_command command{};
  command.kind = lcmt_operator_command::SWITCH_COST;
  command.cost = "down";
  const int64_t id = feed.Send(command);
  REQUIRE(agent->PlanIteration());
  agent->PublishPolicy();
  feed.Read(&live, true);
  CHECK(live.statuses > statuses);
  CHECK(live.status.command_id == id);
  CHECK(live.status.command_accepted);
  CHECK(live.status.active_cost == "down");
  CHECK(live.policies == 2);

  // Pause and resume are the feed's own answers; paused, the agent plans nothing.
  command.kind = lcmt_operator_command::PAUSE;
  const int64_t pause = feed.Send(command);
  CHECK(pause > id);
  CHECK(agent->paused());
  CHECK_FALSE(agent->PlanIteration());
  feed.Read(&live, true);
  CHECK(live.status.paused);
  CHECK(live.status.command_id == pause);
  CHECK(live.status.command_message == "paused");
  command.kind = lcmt_operator_command::RESUME;
  feed.Send(command);
  CHECK_FALSE(agent->paused());
  CHECK(agent->PlanIteration());

  // A kind the planner does not know is refused with the valid ones.
  command.kind = 42;
  const int64_t unknown = feed.Send(command);
  feed.Read(&live, true);
  CHECK(live.status.command_id == unknown);
  CHECK_FALSE(live.status.command_accepted);
  CHECK(live.status.command_message.find("valid: 1 to 5") != std::string::npos);
}

}  // namespace
}  // namespace hmpc
