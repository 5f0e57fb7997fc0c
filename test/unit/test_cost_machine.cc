// The run-time cost machine (Algorithm II of the seed): transitions tried in the order declared, the first
// that fires wins; dwell times; alterations simultaneous and applied with the switch; the operator's weight
// changes wait for a cycle without a transition; the warm start survives a switch; every switch is recorded;
// the planner's horizon crosses the transitions the machine would take, except those marked `predict: false`.
#include <mujoco/mujoco.h>

#include <cmath>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>

#include <catch2/catch.hpp>

#include "compiler/behavior_compiler.h"
#include "compiler/code_generator.h"
#include "compiler/shared_library_builder.h"
#include "runtime/agent/cost_machine.h"
#include "runtime/agent/mpc_agent.h"
#include "runtime/cost/residual_sensor.h"
#include "runtime/planner/ilqg/ilqg_planner.h"
#include "runtime/cost/behavior_loader.h"
#include "runtime/model/robot_models.h"
#include "test/fixtures/test_models.h"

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

// a's first transition is enabled by its term `reach`, dormant at weight 0; its second fires on time alone.
const char* const kEnabledSpec = R"(robot: pendulum.xml
default_cost: a
classes:
  base:
    abstract: true
    terms:
      effort: {residual: ctrl, norm: quadratic, weight: 0.01}
      reach: {residual: sin(qpos(hinge)), norm: quadratic, weight: {value: 0, max: 10}, dormant: true}
  a:
    extends: base
    transitions:
      - {to: b, after: 0.05, enabled_by: reach}
      - {to: c, after: 0.1}
  b: {extends: base, entry: true}
  c: {extends: base, entry: true}
)";

// Two costs that pull the pendulum to different angles; x hands over to y after 0.1 s and records where the
// hinge was then in `target`, which y's term pulls toward; y hands back after 0.2 s.
const char* const kHorizonSpec = R"(robot: pendulum.xml
default_cost: x
parameters:
  target: 0
classes:
  x:
    terms:
      effort: {residual: ctrl, norm: quadratic, weight: 0.01}
      down: {residual: qpos(hinge), norm: quadratic, weight: 1}
    transitions:
      - to: y
        after: 0.1
        alter: {target: qpos(hinge) + 1}
  y:
    terms:
      effort: {residual: ctrl, norm: quadratic, weight: 0.01}
      held: {residual: qpos(hinge) - target, norm: quadratic, weight: 1}
    transitions:
      - {to: x, after: 0.2}
)";

// x's first transition (to y after 0.1 s) is not predicted; its second (to z after 0.2 s) is.
const char* const kUnpredictedSpec = R"(robot: pendulum.xml
default_cost: x
classes:
  base:
    abstract: true
    terms:
      effort: {residual: ctrl, norm: quadratic, weight: 0.01}
      down: {residual: qpos(hinge), norm: quadratic, weight: 1}
  x:
    extends: base
    transitions:
      - {to: y, after: 0.1, predict: false}
      - {to: z, after: 0.2}
  y:
    extends: base
    transitions:
      - {to: x, after: 0.2, predict: false}
  z:
    extends: base
    entry: true
)";

struct MachineFixture {
  explicit MachineFixture(const char* spec = kMachineSpec, const std::string& name = "machine") {
    const std::string model_path = test::WriteTemporaryModel("pendulum.xml", test::kPendulumXml);
    const std::string dir = model_path.substr(0, model_path.find_last_of('/'));
    const std::string spec_path = dir + "/" + name + ".yaml";
    std::ofstream(spec_path) << spec;
    compiler::Diagnostics diagnostics;
    compiler::CompiledBehavior behavior;
    const bool ok = compiler::CompileBehaviorFile(spec_path, &diagnostics, &behavior);
    INFO(diagnostics.FormatText());
    REQUIRE(ok);
    std::string error;
    REQUIRE(compiler::BuildSharedLibrary(compiler::DefaultToolchain(), compiler::GenerateBehaviorSource(behavior),
                                         dir + "/" + name + ".so", &error));
    loaded = LoadedBehaviorLibrary::Open(dir + "/" + name + ".so", &error);
    INFO(error);
    REQUIRE(loaded);
    model = LoadPlanningModel(model_path, loaded->library(), PlanningModelOptions(), &error);
    REQUIRE(model);
    state.Allocate(model.get());
    weights = loaded->library().DefaultWeights();
  }
  const BehaviorLibrary& library() const { return loaded->library(); }
  int Cost(const char* name) const { return library().CostIndex(name); }
  // A one-thread planner over 21 knots and 0.4 s, so that switches 0.1-0.3 s ahead fall inside its horizon.
  std::unique_ptr<IlqgPlanner> HorizonPlanner(bool predict_transitions = true) const {
    IlqgOptions options;
    options.schedule.knots = 21;
    options.schedule.horizon = 0.4;
    options.threads = 1;
    options.predict_transitions = predict_transitions;
    std::string error;
    std::unique_ptr<IlqgPlanner> planner = IlqgPlanner::Create(model.get(), library(), options, &error);
    INFO(error);
    REQUIRE(planner);
    return planner;
  }

  std::unique_ptr<LoadedBehaviorLibrary> loaded;
  UniqueModel model;
  State state;
  std::vector<std::vector<double>> weights;  // the declared weights, [cost][term]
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
  CHECK_FALSE(machine->Step(&f.state, &cs, f.weights[cs.cost].data(), &event));
  CHECK(cs.cost == f.Cost("a"));

  // Only the second holds: it fires, without alterations.
  f.state.time = 0.02;
  REQUIRE(machine->Step(&f.state, &cs, f.weights[cs.cost].data(), &event));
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
  REQUIRE(machine->Step(&f.state, &cs, f.weights[cs.cost].data(), &event));
  CHECK(cs.cost == f.Cost("b"));
  CHECK(event.reason.find("transition 1 of 'a'") != std::string::npos);
  CHECK(event.reason.find("p = qpos(hinge) + q") != std::string::npos);
  CHECK(cs.parameters[0] == Approx(0.25 + 2).margin(1e-12));
  CHECK(cs.parameters[1] == 1);

  // A dwell alone: b returns to a once 0.3 s have passed in b, not before.
  f.state.time = 0.1 + 0.29;
  CHECK_FALSE(machine->Step(&f.state, &cs, f.weights[cs.cost].data(), &event));
  f.state.time = 0.1 + 0.3;
  REQUIRE(machine->Step(&f.state, &cs, f.weights[cs.cost].data(), &event));
  CHECK(cs.cost == f.Cost("a"));
  CHECK(event.reason.find("after 0.3 s") != std::string::npos);

  // A condition with a dwell: c returns to a when the angle is below 0.5, but only after 0.1 s in c.
  cs.cost = f.Cost("c");
  cs.entered_time = 1;
  f.state.time = 1.05;
  CHECK_FALSE(machine->Step(&f.state, &cs, f.weights[cs.cost].data(), &event));
  f.state.time = 1.15;
  f.state.qpos[0] = 0.7;
  CHECK_FALSE(machine->Step(&f.state, &cs, f.weights[cs.cost].data(), &event));  // the angle is too large
  f.state.qpos[0] = -0.4;
  REQUIRE(machine->Step(&f.state, &cs, f.weights[cs.cost].data(), &event));
  CHECK(cs.cost == f.Cost("a"));
  CHECK(event.reason.find("l2(qpos(hinge)) below 0.5 (0.4)") != std::string::npos);
}

TEST_CASE("cost machine: a transition enabled_by a term is tried only while that term weighs more than 0", "[machine]") {
  MachineFixture f(kEnabledSpec, "enabled");
  std::string error;
  std::unique_ptr<CostMachine> machine = CostMachine::Create(f.model.get(), f.library(), &error);
  REQUIRE(machine);
  const int a = f.Cost("a");
  const int reach = 1;
  REQUIRE(f.library().costs[a].terms[reach].name == "reach");
  REQUIRE(f.library().costs[a].transitions[0].enabled_by_term == reach);
  CostState cs;
  cs.parameters = f.library().DefaultParameters();
  CostSwitch event;
  for (const double weight : {0.0, 1e-9, 5.0}) {
    INFO("weight " << weight);
    std::vector<double> w = f.weights[a];
    w[reach] = weight;
    cs.cost = a;
    cs.entered_time = 0;
    f.state.time = 0.06;  // the first transition's dwell has passed, the second's not
    if (weight == 0) {
      CHECK_FALSE(machine->Step(&f.state, &cs, w.data(), &event));
      f.state.time = 0.11;
      REQUIRE(machine->Step(&f.state, &cs, w.data(), &event));
      CHECK(cs.cost == f.Cost("c"));
      CHECK(event.reason == "transition 2 of 'a': after 0.1 s");
    } else {
      REQUIRE(machine->Step(&f.state, &cs, w.data(), &event));
      CHECK(cs.cost == f.Cost("b"));
      CHECK(event.reason == "transition 1 of 'a': after 0.05 s (enabled by reach)");
    }
  }

  // The planner's rollouts take the same transitions: over a horizon of 0.4 s from entering a, the nominal
  // trajectory goes to c at 0.1 s when reach weighs 0, to b at 0.05 s when it weighs something.
  std::unique_ptr<IlqgPlanner> planner = f.HorizonPlanner();
  f.state.time = 0;
  for (const double weight : {0.0, 5.0}) {
    INFO("weight " << weight);
    CostSnapshot snapshot = test::DefaultSnapshot(f.library(), a, 0);
    snapshot.weights[a][reach] = weight;
    planner->Reset();
    planner->Iterate(f.state, snapshot);
    const Trajectory& tr = planner->nominal();
    int first = -1;
    for (int i = 0; i < tr.knots && first < 0; i++) {
      if (tr.cost_index[i] != a) first = i;
    }
    REQUIRE(first > 0);
    CHECK(tr.cost_index[first] == (weight > 0 ? f.Cost("b") : f.Cost("c")));
    CHECK(tr.time[first] >= (weight > 0 ? 0.05 : 0.1) - 1e-9);
    CHECK(tr.time[first - 1] < (weight > 0 ? 0.05 : 0.1));
  }
}

TEST_CASE("humanoid: every cost on its feet hands a fallen robot over to getting up, the torso below 0.6 m, in its first 0.2 s below 0.3-0.6 m", "[machine]") {
  const BehaviorLibrary& library = test::CompiledLibrary("humanoid");
  const UniqueModel model = test::LibraryPlanningModel(library);
  std::string error;
  std::unique_ptr<CostMachine> machine = CostMachine::Create(model.get(), library, &error);
  REQUIRE(machine);
  State state;
  state.Allocate(model.get());
  const int lying = library.CostIndex("lying");
  const std::vector<std::vector<double>> weights = library.DefaultWeights();
  for (const char* name : {"stand", "l_stance", "r_stance", "walk", "right_step", "right_stance", "left_step",
                           "left_stance", "halt"}) {
    INFO(name);
    CostState cs;
    cs.cost = library.CostIndex(name);
    REQUIRE(cs.cost >= 0);
    cs.parameters = library.DefaultParameters();
    CostSwitch event;
    const auto fires = [&](const double time_in_cost, const double torso_height) {
      cs.cost = library.CostIndex(name);
      cs.entered_time = 0;
      state.time = time_in_cost;
      state.qpos[2] = torso_height;
      return machine->Step(&state, &cs, weights[cs.cost].data(), &event);
    };
    // 0.2 s after entering (no timed transition of its own fires at 0.2 s with the rest of qpos at qpos0), the
    // torso (the root body) at the walking height, then at 0.61 m, above the threshold, then at 0.59 m, fallen.
    mju_copy(state.qpos.data(), model->qpos0, model->nq);
    CHECK_FALSE(fires(0.2, 1.15));
    CHECK_FALSE(fires(0.2, 0.61));
    REQUIRE(fires(0.2, 0.59));
    CHECK(cs.cost == lying);
    CHECK(event.reason.find("value(torso_height_after_entry) below 0.6 (0.59)") != std::string::npos);
    // Sooner the exit reads the torso up to 0.3 m higher, falling linearly to nothing at 0.2 s: a torso rising
    // at 0.45 m just after the hand-over is not fallen (0.735 m read at 0.01 s), at 0.29 m it is (0.575 m); at
    // 0.1 s the line between the two is 0.45 m.
    CHECK_FALSE(fires(0.01, 0.45));
    REQUIRE(fires(0.01, 0.29));
    CHECK(event.reason.find("below 0.6 (0.575)") != std::string::npos);
    CHECK_FALSE(fires(0.1, 0.46));
    CHECK(fires(0.1, 0.44));
  }
}

TEST_CASE("humanoid: lying hands over by the side that is down, the back's get-up starts over where it lands on its back again, and its fold stands once risen",
          "[machine]") {
  const BehaviorLibrary& library = test::CompiledLibrary("humanoid");
  const UniqueModel model = test::LibraryPlanningModel(library);
  std::string error;
  std::unique_ptr<CostMachine> machine = CostMachine::Create(model.get(), library, &error);
  REQUIRE(machine);
  const std::vector<std::vector<double>> weights = library.DefaultWeights();
  State state;
  state.Allocate(model.get());
  // The model's reference pose turned a quarter about the world y axis (the torso, the root body, lies face down
  // for +90 degrees, on its back for -90), its root at `height`, moving at `speed` along x, `seconds` after the
  // cost was entered. Returns the cost the machine switches to (-1: none) and its reason.
  CostSwitch event;
  const auto step = [&](const char* cost, bool face_down, double height, double speed, double seconds) {
    mju_copy(state.qpos.data(), model->qpos0, model->nq);
    mju_zero(state.qvel.data(), model->nv);
    const double half = (face_down ? 1 : -1) * M_PI / 4;
    state.qpos[2] = height;
    state.qpos[3] = std::cos(half);
    state.qpos[4] = 0;
    state.qpos[5] = std::sin(half);
    state.qpos[6] = 0;
    state.qvel[0] = speed;
    state.time = 10 + seconds;
    CostState cs;
    cs.cost = library.CostIndex(cost);
    REQUIRE(cs.cost >= 0);
    cs.parameters = library.DefaultParameters();
    cs.entered_time = 10;
    event = CostSwitch{};
    return machine->Step(&state, &cs, weights[cs.cost].data(), &event) ? cs.cost : -1;
  };
  const auto name = [&](int cost) { return cost < 0 ? std::string("(none)") : library.costs[cost].name; };
  // `lying` is where every get-up starts (a scenario's, a fall's): face down the front's, on the back the back's.
  CHECK(name(step("lying", true, 0.12, 0, 0.01)) == "all_fours");
  CHECK(event.reason.find("transition 1 of 'lying'") == 0);
  CHECK(name(step("lying", false, 0.12, 0, 0.01)) == "roll_over");
  CHECK(event.reason.find("transition 2 of 'lying'") == 0);
  CHECK(name(step("roll_over", false, 0.12, 0, 0.5)) == "(none)");
  CHECK(name(step("roll_over", true, 0.12, 0, 0.5)) == "prone");
  // `prone` hands over once still face down for 0.3 s, or after 0.7 s in any case.
  CHECK(name(step("prone", true, 0.12, 0, 0.2)) == "(none)");
  CHECK(name(step("prone", true, 0.12, 0, 0.31)) == "push_up");
  CHECK(event.reason.find("transition 1 of 'prone'") == 0);
  CHECK(name(step("prone", true, 0.12, 1.0, 0.69)) == "(none)");
  CHECK(name(step("prone", true, 0.12, 1.0, 0.71)) == "push_up");
  CHECK(event.reason.find("transition 2 of 'prone'") == 0);
  // `push_up` hands the plank (torso and pelvis within 0.08 m of 0.42 m for 0.1 s) to the bear stance; flat on
  // the floor it tries all fours after 2 s.
  CHECK(name(step("push_up", true, 0.42, 0, 0.05)) == "(none)");
  CHECK(name(step("push_up", true, 0.42, 0, 0.11)) == "kneel_from_back");
  CHECK(event.reason.find("transition 1 of 'push_up'") == 0);
  CHECK(name(step("push_up", true, 0.12, 0, 1.99)) == "(none)");
  CHECK(name(step("push_up", true, 0.12, 0, 2.01)) == "all_fours_from_back");
  CHECK(event.reason.find("transition 2 of 'push_up'") == 0);
  // On the back again with the pelvis down, each pose of the back's get-up starts over; with the pelvis up (a
  // bear stance tipping back, not yet down) it does not. The front's poses have no such exit.
  for (const char* cost : {"push_up", "all_fours_from_back"}) {
    INFO(cost);
    CHECK(name(step(cost, false, 0.12, 0, 0.05)) == "roll_over");
    CHECK(name(step(cost, false, 0.5, 0, 0.05)) == "(none)");
  }
  // From the bear stance on, the back's get-up is the front's: no exit on the back.
  for (const char* cost : {"all_fours", "kneel", "kneel_from_back", "crouch", "crouch_from_back"}) {
    INFO(cost);
    CHECK(name(step(cost, false, 0.12, 0, 0.05)) == "(none)");
  }
  // All fours tries the bear stance after 1.5 s whatever the pose.
  CHECK(name(step("all_fours_from_back", true, 0.12, 0, 1.49)) == "(none)");
  CHECK(name(step("all_fours_from_back", true, 0.12, 0, 1.51)) == "kneel_from_back");
  CHECK(event.reason.find("transition 2 of 'all_fours_from_back'") == 0);
  // The bear stances fold after their pose's hand-over or a timeout: the back's after 2 s, the front's after 4 s.
  CHECK(name(step("kneel_from_back", true, 0.12, 0, 1.99)) == "(none)");
  CHECK(name(step("kneel_from_back", true, 0.12, 0, 2.01)) == "crouch_from_back");
  CHECK(event.reason.find("transition 2 of 'kneel_from_back': after 2 s") == 0);
  CHECK(name(step("kneel", true, 0.12, 0, 3.99)) == "(none)");
  CHECK(name(step("kneel", true, 0.12, 0, 4.01)) == "crouch");
  CHECK(event.reason.find("transition 2 of 'kneel': after 4 s") == 0);
  // The folds hand over to `stand` balanced over the feet (not here: the body lies level, its centre of mass far
  // from them); the back's also once risen, 0.3 s in it with the torso above 1.05 m, the front's not.
  CHECK(name(step("crouch_from_back", true, 1.1, 0, 0.29)) == "(none)");
  CHECK(name(step("crouch_from_back", true, 1.0, 0, 0.31)) == "(none)");
  CHECK(name(step("crouch_from_back", true, 1.1, 0, 0.31)) == "stand");
  CHECK(event.reason.find("transition 1 of 'crouch_from_back': value(pos(torso).z) above 1.05 (1.1)") == 0);
  CHECK(name(step("crouch", true, 1.1, 0, 0.31)) == "(none)");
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
  const std::vector<CostSwitch> switches = agent->TakeSwitches();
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

namespace hmpc {

TEST_CASE("planner: the horizon crosses the transitions the cost machine would take, with their alterations",
          "[machine][ilqg]") {
  MachineFixture f(kHorizonSpec, "horizon");
  std::unique_ptr<IlqgPlanner> planner = f.HorizonPlanner();
  f.state.qpos[0] = 0.3;
  // Entered x at -0.02: x's 0.1 s run out at 0.08 s of the horizon, y's 0.2 s at 0.28 s.
  const CostSnapshot snapshot = test::DefaultSnapshot(f.library(), f.Cost("x"), -0.02);
  const IterationReport report = planner->Iterate(f.state, snapshot);
  const Trajectory& tr = planner->nominal();
  int first_y = -1, back_to_x = -1;
  for (int i = 0; i < tr.knots; i++) {
    INFO("knot " << i << " at " << tr.time[i] << " s");
    const double in_x = tr.time[i] - (-0.02);
    if (first_y < 0) {
      // The first knot 0.1 s into x switches; none before it does.
      CHECK(tr.cost_index[i] == (in_x >= 0.1 - 1e-12 ? f.Cost("y") : f.Cost("x")));
      if (tr.cost_index[i] == f.Cost("y")) first_y = i;
      continue;
    }
    const double in_y = tr.time[i] - tr.time[first_y];
    if (back_to_x < 0 && in_y >= 0.2 - 1e-12) back_to_x = i;
    CHECK(tr.cost_index[i] == (back_to_x >= 0 ? f.Cost("x") : f.Cost("y")));
    // The alteration ran on the state of the switching knot and stays until the next switch.
    CHECK(tr.parameters[i * tr.np] == Approx(tr.qpos[first_y * tr.nq] + 1).margin(1e-12));
  }
  REQUIRE(first_y > 0);
  REQUIRE(back_to_x > first_y);
  CHECK(tr.entered_time[first_y] == tr.time[first_y]);
  CHECK(tr.entered_time[back_to_x] == tr.time[back_to_x]);
  CHECK(report.predicted_switch_knot == first_y);
  CHECK(report.predicted_cost == f.Cost("x"));
  // Each knot's residual is its own cost's: y's held term reads the altered target.
  const CostDefinition& y = f.library().costs[f.Cost("y")];
  const int held = y.terms[1].residual_offset;
  CHECK(tr.residual[(first_y + 1) * tr.nr + held] ==
        Approx(tr.qpos[(first_y + 1) * tr.nq] - tr.parameters[(first_y + 1) * tr.np]).margin(1e-12));

  // Without prediction the whole horizon stays in x.
  std::unique_ptr<IlqgPlanner> blind = f.HorizonPlanner(false);
  const IterationReport blind_report = blind->Iterate(f.state, snapshot);
  for (int i = 0; i < blind->nominal().knots; i++) CHECK(blind->nominal().cost_index[i] == f.Cost("x"));
  CHECK(blind_report.predicted_switch_knot == 0);

  // A snapshot that does not fit the library is refused, not read past its end.
  CostSnapshot short_weights = snapshot;
  short_weights.weights.pop_back();
  CHECK_THROWS_AS(blind->Iterate(f.state, short_weights), std::invalid_argument);
  CostSnapshot no_parameters = snapshot;
  no_parameters.parameters.clear();
  CHECK_THROWS_AS(blind->Iterate(f.state, no_parameters), std::invalid_argument);
}

TEST_CASE("planner: a transition marked predict: false is taken by the cost machine, never inside the horizon",
          "[machine][ilqg]") {
  MachineFixture f(kUnpredictedSpec, "unpredicted");
  const int x = f.Cost("x"), y = f.Cost("y"), z = f.Cost("z");
  std::unique_ptr<IlqgPlanner> planner = f.HorizonPlanner();
  f.state.qpos[0] = 0.3;
  // Entered x at -0.02: the unpredicted transition could fire from 0.08 s on; the rollout skips it, tries the
  // next one, and switches to z from 0.18 s (0.2 s in x) to the end.
  const CostSnapshot snapshot = test::DefaultSnapshot(f.library(), x, -0.02);
  const IterationReport report = planner->Iterate(f.state, snapshot);
  const Trajectory& tr = planner->nominal();
  int first_z = -1;
  for (int i = 0; i < tr.knots; i++) {
    INFO("knot " << i << " at " << tr.time[i] << " s");
    const bool in_z = tr.time[i] - (-0.02) >= 0.2 - 1e-12;
    CHECK(tr.cost_index[i] == (in_z ? z : x));
    if (in_z && first_z < 0) first_z = i;
  }
  REQUIRE(first_z > 0);
  CHECK(report.predicted_switch_knot == first_z);

  // The run-time machine takes it: 0.1 s into x the cost is y, by the first transition.
  std::string error;
  std::unique_ptr<CostMachine> machine = CostMachine::Create(f.model.get(), f.library(), &error);
  REQUIRE(machine);
  CostState cs;
  cs.cost = x;
  cs.entered_time = 0;
  cs.parameters = f.library().DefaultParameters();
  CostSwitch event;
  f.state.time = 0.05;
  CHECK_FALSE(machine->Step(&f.state, &cs, f.weights[cs.cost].data(), &event));
  f.state.time = 0.1;
  REQUIRE(machine->Step(&f.state, &cs, f.weights[cs.cost].data(), &event));
  CHECK(cs.cost == y);
  CHECK(event.transition == f.library().costs[x].transitions[0].index);

  // A cost whose transitions are all unpredicted plans its whole horizon in itself (y's return to x would fire
  // 0.2 s after it was entered, within the horizon).
  const IterationReport in_y = planner->Iterate(f.state, test::DefaultSnapshot(f.library(), y, 0.1));
  for (int i = 0; i < planner->nominal().knots; i++) CHECK(planner->nominal().cost_index[i] == y);
  CHECK(in_y.predicted_switch_knot == 0);
}

}  // namespace hmpc
