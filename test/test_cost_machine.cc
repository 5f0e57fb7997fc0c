// The run-time cost machine (Algorithm II of the seed): transitions tried in the order declared, the first
// that fires wins; dwell times; alterations simultaneous and applied with the switch; the operator's weight
// changes wait for a cycle without a transition; the warm start survives a switch; every switch is recorded.
#include <mujoco/mujoco.h>

#include <fstream>
#include <memory>
#include <string>

#include <catch2/catch.hpp>

#include "compiler/behavior_compiler.h"
#include "compiler/code_generator.h"
#include "compiler/shared_library_builder.h"
#include "runtime/agent/cost_machine.h"
#include "runtime/agent/mpc_agent.h"
#include "runtime/cost/behavior_loader.h"
#include "runtime/model/robot_models.h"
#include "test/test_models.h"

namespace hmpc {
namespace {

// Three costs with the same terms over the pendulum; a's two transitions can both fire.
const char* const kMachineSpec = R"(robot: pendulum.xml
default_cost: a
parameters:
  p: 1
  q: 2
classes:
  base:
    abstract: true
    terms:
      effort: {residual: ctrl, norm: quadratic, weight: 0.01}
      angle: {residual: "[cos(qpos(hinge)) + 1, sin(qpos(hinge))]", norm: quadratic, weight: 1}
  a:
    extends: base
    transitions:
      - to: b
        when: {residual: time_in_cost, norm: value, above: 0.05}
        alter: {p: "qpos(hinge) + q", q: p}
      - to: c
        when: {residual: time_in_cost, norm: value, above: 0.01}
  b:
    extends: base
    transitions:
      - {to: a, after: 0.3}
  c:
    extends: base
    entry: true
    transitions:
      - to: a
        when: {residual: qpos(hinge), norm: l2, below: 0.5}
        after: 0.1
)";

struct MachineFixture {
  MachineFixture() {
    const std::string model_path = test::WriteTemporaryModel("pendulum.xml", test::kPendulumXml);
    const std::string dir = model_path.substr(0, model_path.find_last_of('/'));
    const std::string spec_path = dir + "/machine.yaml";
    std::ofstream(spec_path) << kMachineSpec;
    compiler::Diagnostics diagnostics;
    compiler::CompiledBehavior behavior;
    const bool ok = compiler::CompileBehaviorFile(spec_path, &diagnostics, &behavior);
    INFO(diagnostics.FormatText());
    REQUIRE(ok);
    std::string error;
    REQUIRE(compiler::BuildSharedLibrary(compiler::DefaultToolchain(), compiler::GenerateBehaviorSource(behavior),
                                         dir + "/machine.so", &error));
    loaded = LoadedBehaviorLibrary::Open(dir + "/machine.so", &error);
    INFO(error);
    REQUIRE(loaded);
    model = LoadPlanningModel(model_path, loaded->library(), PlanningModelOptions(), &error);
    REQUIRE(model);
    state.Allocate(model.get());
  }
  const BehaviorLibrary& library() const { return loaded->library(); }
  int Cost(const char* name) const { return library().CostIndex(name); }

  std::unique_ptr<LoadedBehaviorLibrary> loaded;
  UniqueModel model;
  State state;
};

}  // namespace

TEST_CASE("cost machine: the first transition that fires wins, with its alterations", "[machine]") {
  MachineFixture f;
  std::string error;
  std::unique_ptr<CostMachine> machine = CostMachine::Create(f.model.get(), f.library(), &error);
  REQUIRE(machine);
  CostState cs;
  cs.cost = f.Cost("a");
  cs.parameters = f.library().DefaultParameters();
  CostSwitch event;
  f.state.qpos[0] = 0.25;

  // Neither condition holds yet.
  f.state.time = 0.005;
  CHECK_FALSE(machine->Step(&f.state, &cs, &event));
  CHECK(cs.cost == f.Cost("a"));

  // Only the second holds: it fires, without alterations.
  f.state.time = 0.02;
  REQUIRE(machine->Step(&f.state, &cs, &event));
  CHECK(cs.cost == f.Cost("c"));
  CHECK(cs.entered_time == 0.02);
  CHECK(event.from == f.Cost("a"));
  CHECK(event.to == f.Cost("c"));
  CHECK(event.reason.find("transition 2 of 'a'") != std::string::npos);
  CHECK(cs.parameters == std::vector<double>{1, 2});

  // Both hold: the first declared wins, and its alterations are simultaneous (q gets p's old value).
  cs.cost = f.Cost("a");
  cs.entered_time = 0;
  f.state.time = 0.1;
  REQUIRE(machine->Step(&f.state, &cs, &event));
  CHECK(cs.cost == f.Cost("b"));
  CHECK(event.reason.find("transition 1 of 'a'") != std::string::npos);
  CHECK(event.reason.find("p = qpos(hinge) + q") != std::string::npos);
  CHECK(cs.parameters[0] == Approx(0.25 + 2).margin(1e-12));
  CHECK(cs.parameters[1] == 1);

  // A dwell alone: b returns to a once 0.3 s have passed in b, not before.
  f.state.time = 0.1 + 0.29;
  CHECK_FALSE(machine->Step(&f.state, &cs, &event));
  f.state.time = 0.1 + 0.3;
  REQUIRE(machine->Step(&f.state, &cs, &event));
  CHECK(cs.cost == f.Cost("a"));
  CHECK(event.reason.find("after 0.3 s") != std::string::npos);

  // A condition with a dwell: c returns to a when the angle is below 0.5, but only after 0.1 s in c.
  cs.cost = f.Cost("c");
  cs.entered_time = 1;
  f.state.time = 1.05;
  CHECK_FALSE(machine->Step(&f.state, &cs, &event));
  f.state.time = 1.15;
  f.state.qpos[0] = 0.7;
  CHECK_FALSE(machine->Step(&f.state, &cs, &event));  // the angle is too large
  f.state.qpos[0] = -0.4;
  REQUIRE(machine->Step(&f.state, &cs, &event));
  CHECK(cs.cost == f.Cost("a"));
  CHECK(event.reason.find("l2(qpos(hinge)) below 0.5 (0.4)") != std::string::npos);
}

TEST_CASE("agent: switches are recorded, weight changes wait a cycle after a transition, the warm start survives",
          "[machine]") {
  MachineFixture f;
  IlqgOptions options;
  options.schedule.knots = 11;
  options.schedule.horizon = 0.5;
  options.threads = 1;
  std::string error;
  std::unique_ptr<MpcAgent> agent = MpcAgent::Create(f.model.get(), f.library(), options, &error);
  INFO(error);
  REQUIRE(agent);
  f.state.qpos[0] = 1.0;
  f.state.time = 0;
  agent->PublishState(f.state);
  REQUIRE(agent->PlanIteration());
  CHECK(agent->active_cost() == f.Cost("a"));
  const double cost_before = agent->LastIteration().report.cost_after;

  // At t = 0.1 both of a's transitions hold: a -> b fires; the weight change submitted now waits a cycle.
  AgentCommand weight;
  weight.kind = AgentCommand::Kind::kSetWeight;
  weight.term = "effort";
  weight.values = {0.5};
  agent->Submit(weight);
  f.state.time = 0.1;
  agent->PublishState(f.state);
  REQUIRE(agent->PlanIteration());
  CHECK(agent->active_cost() == f.Cost("b"));
  CHECK(agent->TakeCommandResults().empty());
  CHECK(agent->Weights(f.Cost("b"))[0] == 0.01);
  // The costs share their terms, so the warm-started rollout continues the previous solution.
  CHECK(agent->LastIteration().report.cost_before < 2 * cost_before + 1);
  CHECK(agent->Parameters()[0] == Approx(1.0 + 2).margin(1e-12));

  // Next cycle, no transition (b waits 0.3 s): the weight change lands, on the active cost.
  f.state.time = 0.12;
  agent->PublishState(f.state);
  REQUIRE(agent->PlanIteration());
  const std::vector<CommandResult> results = agent->TakeCommandResults();
  REQUIRE(results.size() == 1);
  CHECK(results[0].accepted);
  CHECK(agent->Weights(f.Cost("b"))[0] == 0.5);
  CHECK(agent->Weights(f.Cost("a"))[0] == 0.01);

  // The operator's switch is recorded too.
  AgentCommand sw;
  sw.kind = AgentCommand::Kind::kSwitchCost;
  sw.cost = "c";
  agent->Submit(sw);
  f.state.time = 0.14;
  agent->PublishState(f.state);
  REQUIRE(agent->PlanIteration());
  const std::vector<CostSwitch> switches = agent->Switches();
  REQUIRE(switches.size() == 2);
  CHECK(switches[0].time == 0.1);
  CHECK(switches[0].from == f.Cost("a"));
  CHECK(switches[0].to == f.Cost("b"));
  CHECK(switches[0].transition >= 0);
  CHECK(switches[1].to == f.Cost("c"));
  CHECK(switches[1].transition == -1);
  CHECK(switches[1].reason == "operator");
  CHECK(agent->TimeInCost(0.2) == Approx(0.06));
}

}  // namespace hmpc
