// The MPC agent: commands applied between iterations (weights, cost switches, parameters) and rejected with a
// reason when wrong; policy hand-over and its lag.
#include <catch2/catch.hpp>

#include <cmath>

#include "runtime/agent/command_check.h"
#include "runtime/agent/mpc_agent.h"
#include "runtime/model/robot_models.h"
#include "test/fixtures/test_models.h"

namespace hmpc {
namespace {

struct PendulumAgent {
  UniqueModel model;
  std::unique_ptr<MpcAgent> agent;
  State state;
};

// The pendulum, planning with `integrator` (PlanningModelOptions::integrator).
PendulumAgent MakeAgent(bool plan_ahead = true, int integrator = mjINT_EULER) {
  PendulumAgent p;
  std::string error;
  PlanningModelOptions planning;
  planning.integrator = integrator;
  p.model = LoadPlanningModel(test::WriteTemporaryModel("pendulum.xml", test::kPendulumXml), test::PendulumLibrary(),
                              planning, &error);
  REQUIRE(p.model);
  IlqgOptions options;
  options.schedule.knots = 11;
  options.schedule.horizon = 0.5;
  options.threads = 1;
  options.plan_ahead = plan_ahead;
  p.agent = MpcAgent::Create(p.model.get(), test::PendulumLibrary(), options, &error);
  INFO(error);
  REQUIRE(p.agent);
  p.state.Allocate(p.model.get());
  p.state.qvel[0] = 0.1;
  return p;
}

TEST_CASE("agent applies weight changes before the next iteration and rejects bad ones", "[agent]") {
  PendulumAgent p = MakeAgent();
  MpcAgent& agent = *p.agent;
  REQUIRE_FALSE(agent.PlanIteration());  // no state yet
  agent.PublishState(p.state);
  REQUIRE(agent.PlanIteration());

  AgentCommand good;
  good.kind = AgentCommand::Kind::kSetWeight;
  good.term = "torque";
  good.values = {0.5};
  good.id = 1;
  AgentCommand unknown_term = good;
  unknown_term.term = "torqeu";
  unknown_term.id = 2;
  AgentCommand out_of_range = good;
  out_of_range.values = {-1};
  out_of_range.id = 3;
  AgentCommand unknown_cost = good;
  unknown_cost.cost = "sideways";
  unknown_cost.id = 4;
  for (const AgentCommand& c : {good, unknown_term, out_of_range, unknown_cost}) agent.Submit(c);
  CHECK(agent.Weights(0)[3] == 0.01);  // not applied until the next iteration
  REQUIRE(agent.PlanIteration());
  CHECK(agent.Weights(0)[3] == 0.5);
  CHECK(agent.Weights(1)[3] == 0.01);  // weights are per cost

  const std::vector<CommandResult> results = agent.TakeCommandResults();
  REQUIRE(results.size() == 4);
  CHECK(results[0].accepted);
  CHECK_FALSE(results[1].accepted);
  CHECK(results[1].message.find("no term 'torqeu'") != std::string::npos);
  CHECK_FALSE(results[2].accepted);
  CHECK(results[2].message.find("outside") != std::string::npos);
  CHECK_FALSE(results[3].accepted);
  CHECK(results[3].message.find("unknown cost 'sideways'") != std::string::npos);
}

TEST_CASE("agent switches cost between iterations and keeps the warm start", "[agent]") {
  PendulumAgent p = MakeAgent();
  MpcAgent& agent = *p.agent;
  agent.PublishState(p.state);
  for (int i = 0; i < 5; i++) REQUIRE(agent.PlanIteration());
  const double cost_before_switch = agent.LastIteration().report.cost_after;
  AgentCommand sw;
  sw.kind = AgentCommand::Kind::kSwitchCost;
  sw.cost = "down";
  agent.Submit(sw);
  REQUIRE(agent.PlanIteration());
  CHECK(agent.active_cost() == 1);
  CHECK(agent.LastIteration().cost_index == 1);
  // "down" has the same terms: the warm-started rollout starts from the previous solution's cost.
  CHECK(agent.LastIteration().report.cost_before == Approx(cost_before_switch).epsilon(1e-9));
  AgentCommand bad;
  bad.kind = AgentCommand::Kind::kSwitchCost;
  bad.cost = "upside";
  agent.Submit(bad);
  REQUIRE(agent.PlanIteration());
  const std::vector<CommandResult> results = agent.TakeCommandResults();
  REQUIRE(results.size() == 2);
  CHECK(results[0].accepted);
  CHECK_FALSE(results[1].accepted);
  CHECK(agent.active_cost() == 1);
}

TEST_CASE("agent hands its iteration records and switches over once, and keeps counting", "[agent]") {
  PendulumAgent p = MakeAgent();
  MpcAgent& agent = *p.agent;
  agent.PublishState(p.state);
  for (int i = 0; i < 3; i++) REQUIRE(agent.PlanIteration());
  AgentCommand sw;
  sw.kind = AgentCommand::Kind::kSwitchCost;
  sw.cost = "down";
  agent.Submit(sw);
  REQUIRE(agent.PlanIteration());
  const std::vector<IterationRecord> first = agent.TakeIterationRecords();
  REQUIRE(first.size() == 4);
  CHECK(first.back().cost_index == 1);
  CHECK(first.back().sequence == agent.LastIteration().sequence);
  CHECK(agent.TakeIterationRecords().empty());  // taken: the agent keeps none of them
  REQUIRE(agent.PlanIteration());
  CHECK(agent.TakeIterationRecords().size() == 1);
  CHECK(agent.iteration_count() == 5);
  const std::vector<CostSwitch> switches = agent.TakeSwitches();
  REQUIRE(switches.size() == 1);
  CHECK(switches[0].transition == -1);
  CHECK(switches[0].to == 1);
  CHECK(agent.TakeSwitches().empty());
  CHECK(agent.switch_count() == 1);
  CHECK(agent.LastSwitch().to == 1);
}

TEST_CASE("policy thread sees a policy only once published and records its lag", "[agent]") {
  PendulumAgent p = MakeAgent();
  MpcAgent& agent = *p.agent;
  double u = 7;
  agent.ComputeControl(p.state, &u);
  CHECK(u == 0.0);  // no policy yet
  agent.PublishState(p.state);
  REQUIRE(agent.PlanIteration());
  agent.ComputeControl(p.state, &u);
  CHECK(u == 0.0);  // planned but pending
  agent.PublishPolicy();
  State later = p.state;
  later.time = 0.025;
  agent.ComputeControl(later, &u);
  CHECK(u != 0.0);
  const std::vector<double> lags = agent.PolicyLags();
  REQUIRE(lags.size() == 1);
  CHECK(lags[0] == Approx(0.025));
}

TEST_CASE("agent plans from the state its newest policy predicts for when the next policy arrives", "[agent]") {
  // The prediction steps with the planning model's own integrator.
  const int integrator = GENERATE(mjINT_EULER, mjINT_RK4);
  INFO("integrator " << integrator);
  PendulumAgent p = MakeAgent(true, integrator);
  REQUIRE(p.model->opt.integrator == integrator);
  MpcAgent& agent = *p.agent;
  agent.PublishState(p.state);
  for (int i = 0; i < 3; i++) REQUIRE(agent.PlanIteration());
  // No lag measured yet: the plan starts at the estimate.
  CHECK(agent.PlanAhead() == 0);
  CHECK(agent.LastIteration().report.cost_before > 0);
  CHECK(agent.planner().policy().time[0] == p.state.time);

  // The lag the controller measured; the mean of the last four is the lead.
  agent.ReportPolicyLag(0.02);
  agent.ReportPolicyLag(0.04);
  CHECK(agent.PlanAhead() == Approx(0.03));

  // What the robot does meanwhile: the newest policy, with its feedback, in the planning model's 10 ms steps
  // (the schedule's first step; no substeps are set), from the estimate, with the model's integrator. The
  // other integrator's prediction differs, so the check tells them apart.
  const LinearFeedbackPolicy previous = agent.planner().policy();
  UniqueModel m = CopyModel(p.model.get());
  UniqueData d(mj_makeData(m.get()));
  m->opt.timestep = 0.01;
  UniqueModel other = CopyModel(m.get());
  other->opt.integrator = m->opt.integrator == mjINT_RK4 ? mjINT_EULER : mjINT_RK4;
  UniqueData other_d(mj_makeData(other.get()));
  p.state.ToData(d.get());
  p.state.ToData(other_d.get());
  PolicyEvaluator evaluator(m.get());
  for (int k = 0; k < 3; k++) {
    evaluator.Evaluate(previous, d->time, d->qpos, d->qvel, d->act, d->ctrl);
    mj_step(m.get(), d.get());
    evaluator.Evaluate(previous, other_d->time, other_d->qpos, other_d->qvel, other_d->act, other_d->ctrl);
    mj_step(other.get(), other_d.get());
  }
  REQUIRE(std::abs(other_d->qvel[0] - d->qvel[0]) > 1e-6);
  REQUIRE(agent.PlanIteration());
  const LinearFeedbackPolicy& next = agent.planner().policy();
  CHECK(next.time[0] == Approx(0.03));
  CHECK(next.qpos[0] == Approx(d->qpos[0]).epsilon(1e-12));
  CHECK(next.qvel[0] == Approx(d->qvel[0]).epsilon(1e-12));
  CHECK(next.qpos[0] != p.state.qpos[0]);  // the pendulum swung on meanwhile
  const IterationRecord record = agent.LastIteration();
  CHECK(record.plan_time == p.state.time);  // the estimate's time, so that lags measure the whole delay
  CHECK(record.plan_ahead == Approx(0.03));

  // The policy thread measures its lag from the estimate, not from the predicted start.
  agent.PublishPolicy();
  State later = p.state;
  later.time = 0.05;
  double u = 0;
  agent.ComputeControl(later, &u);
  CHECK(agent.PolicyLags().back() == Approx(0.05));

  // The lead stays within [0, a quarter of the horizon].
  for (int i = 0; i < 4; i++) agent.ReportPolicyLag(10);
  CHECK(agent.PlanAhead() == Approx(0.125));
  for (int i = 0; i < 4; i++) agent.ReportPolicyLag(-1);
  CHECK(agent.PlanAhead() == 0);

  // An explicit start time (replay) overrides the measured lag.
  REQUIRE(agent.PlanIterationFrom(0.01));
  CHECK(agent.planner().policy().time[0] == 0.01);
}

TEST_CASE("agent without plan-ahead plans from the estimate whatever the lag", "[agent]") {
  PendulumAgent p = MakeAgent(false);
  MpcAgent& agent = *p.agent;
  agent.PublishState(p.state);
  REQUIRE(agent.PlanIteration());
  agent.ReportPolicyLag(0.03);
  CHECK(agent.PlanAhead() == 0);
  REQUIRE(agent.PlanIteration());
  CHECK(agent.planner().policy().time[0] == p.state.time);
  CHECK(agent.planner().policy().qpos[0] == p.state.qpos[0]);
}

}  // namespace
}  // namespace hmpc

namespace hmpc {
namespace {

TEST_CASE("command check: one set of rules, names the valid choices, resolves a weight without a cost to the active one",
          "[agent]") {
  const BehaviorLibrary& library = test::PendulumLibrary();
  AgentCommand c;
  c.kind = AgentCommand::Kind::kSwitchCost;
  c.cost = "down";
  CHECK(CommandError(library, c, 0).empty());
  c.cost = "dwon";
  CHECK(CommandError(library, c, 0).find("unknown cost 'dwon' (valid: ") == 0);
  CHECK(CommandError(library, c, 0).find("down") != std::string::npos);

  c.kind = AgentCommand::Kind::kSetWeight;
  c.cost = "";
  c.term = "torque";
  c.values = {0.5};
  CHECK(CommandError(library, c, 1).empty());
  c.term = "torqeu";
  const std::string wrong = CommandError(library, c, 1);
  CHECK(wrong.find("cost '" + library.costs[1].name + "' has no term 'torqeu' (valid: ") == 0);
  CHECK(wrong.find("torque") != std::string::npos);
  c.term = "torque";
  c.values = {-1};
  CHECK(CommandError(library, c, 0).find("outside") != std::string::npos);
  c.values = {1, 2};
  CHECK(CommandError(library, c, 0) == "a weight is one finite number");

  c.kind = AgentCommand::Kind::kSetParameter;
  c.parameter = "nothing";
  CHECK(CommandError(library, c, 0).find("unknown parameter 'nothing' (valid: ") == 0);
}

}  // namespace
}  // namespace hmpc
