// Scenario files (spec/scenario.md): the built-in ones check; one failing file per error class, with the line
// and column it points at; the planner settings' layers; pass bounds; commands given at a time of the run.
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "compiler/scenario_loader.h"
#include "runtime/cli/robot_catalog.h"
#include "runtime/cli/scenario_catalog.h"
#include "runtime/cost/compiled_behaviors.h"
#include "runtime/model/smooth_contact.h"
#include "runtime/sim/run_builder.h"
#include "test/fixtures/compiler_fixtures.h"
#include "test/fixtures/test_models.h"

namespace hmpc {
namespace {

// A valid scenario whose last lines the cases below add to or replace; lines count from 1 here.
const char* const kHeader =
    "description: a test\n"                   // 1
    "behavior: humanoid\n"                    // 2
    "start: {pose: standing, cost: stand}\n"  // 3
    "seconds: 1\n";                           // 4

struct Parsed {
  bool ok = false;
  Scenario scenario;
  compiler::Diagnostics diagnostics;
};

Parsed Parse(const std::string& yaml) {
  Parsed p;
  p.ok = compiler::ParseScenario("test.yaml", yaml, CompiledBehaviors(), &p.diagnostics, &p.scenario);
  return p;
}

}  // namespace

TEST_CASE("scenario files: every built-in scenario checks against its behavior", "[scenario_file]") {
  INFO(BuiltinScenarioErrors());
  CHECK(BuiltinScenarioErrors().empty());
  CHECK(BuiltinScenarios().size() == BuiltinScenarioFiles().size());
  for (const Scenario& s : BuiltinScenarios()) {
    INFO(s.source);
    CHECK(s.source == "behaviors/scenarios/" + s.name + ".yaml");
    CHECK_FALSE(s.description.empty());
    // Every built-in scenario says what a good run is, but `free`: the neutral run of one's own behavior, where
    // only a fall (exit 3) is judged.
    CHECK(s.pass.empty() == (s.name == "free"));
  }
  // By name, and the same file by path.
  std::string error;
  const std::optional<Scenario> walk = FindScenario("walk", &error);
  REQUIRE(walk);
  const std::optional<Scenario> file = FindScenario(std::string(HMPC_SOURCE_DIR) + "/behaviors/scenarios/walk.yaml", &error);
  INFO(error);
  REQUIRE(file);
  CHECK(file->name == "walk");
  CHECK(file->target == walk->target);
  CHECK(walk->target == std::vector<double>{3, 0, 0});  // the goal its commands set
  CHECK(walk->planning.lockstep_iteration == 0.005);
  CHECK_FALSE(FindScenario("wlak", &error));
  CHECK(error.find("unknown scenario 'wlak' (valid: free, getup-back,") == 0);
}

TEST_CASE("scenario files: every error class has a message that points at its line and column", "[scenario_file]") {
  struct Case {
    const char* what;
    std::string yaml;
    int line;
    std::string token;
    const char* message;
  };
  const std::string h = kHeader;
  const std::vector<Case> cases = {
      {"missing key", "description: x\nbehavior: humanoid\nseconds: 1\n", 1, "description", "missing required key 'start'"},
      {"unknown key", h + "second: 2\n", 5, "second", "unknown key 'second'"},
      {"unknown behavior", "description: x\nbehavior: humanoids\nstart: {pose: standing}\nseconds: 1\n", 2, "humanoids",
       "behavior: unknown 'humanoids' (did you mean 'humanoid'?)"},
      {"unknown pose", "description: x\nbehavior: humanoid\nstart: {pose: sitting}\nseconds: 1\n", 3, "sitting",
       "start: pose: unknown 'sitting'; valid: standing, lying_on_back, lying_on_front"},
      {"unknown start cost", "description: x\nbehavior: humanoid\nstart: {pose: standing, cost: stnd}\nseconds: 1\n", 3,
       "stnd", "has no cost 'stnd' (did you mean 'stand'?)"},
      {"seconds out of range", "description: x\nbehavior: humanoid\nstart: {pose: standing}\nseconds: 0\n", 4, "0",
       "seconds: expected a number in [0.001, 1e+06], found 0"},
      {"seconds not a number", "description: x\nbehavior: humanoid\nstart: {pose: standing}\nseconds: long\n", 4, "long",
       "seconds: expected a finite number, found 'long'"},
      {"pushes half periodic", h + "pushes: {every: 2, force: 50}\n", 5, "{every", "missing required key 'duration'"},
      {"push direction", h + "pushes:\n  - {at: 1, force: 50, direction: [0, 0]}\n", 6, "[0, 0]",
       "direction: expected two numbers [dx, dy], not both zero"},
      {"ground patch half size", h + "ground_patches:\n  - {center: [0, 0], half_size: [0.2, 0], friction: 0.05}\n", 6,
       "[0.2, 0]", "ground_patches[0]: half_size: expected two numbers, each in [0.001, 10000]"},
      {"ground patch friction", h + "ground_patches:\n  - {center: [0, 0], half_size: [0.2, 0.1], friction: 0}\n", 6,
       "0}", "ground_patches[0]: friction: expected a number in [0.001, 10], found 0"},
      {"ground patches not a sequence", h + "ground_patches: {center: [0, 0]}\n", 5, "{center",
       "ground_patches: expected a sequence of patches {center, half_size, friction}, found a mapping"},
      {"command with two verbs", h + "commands:\n  - {switch: walk, set: goal, value: [1, 0, 0]}\n", 6, "{switch",
       "expected exactly one of switch: COST, weight: COST.TERM, set: PARAMETER; found 2"},
      {"switch to an unknown cost", h + "commands:\n  - {switch: walks}\n", 6, "walks", "has no cost 'walks' (did you mean 'walk'?)"},
      {"weight without its cost", h + "commands:\n  - {weight: face_look_at, value: 1}\n", 6, "face_look_at",
       "weight: expected COST.TERM, found 'face_look_at'"},
      {"weight of an unknown term", h + "commands:\n  - {weight: stand.face_lookat, value: 1}\n", 6, "stand.",
       "cost 'stand' has no term 'face_lookat' (did you mean 'face_look_at'?)"},
      {"weight out of its range", h + "commands:\n  - {weight: stand.face_look_at, value: -1}\n", 6, "-1",
       "weight -1 of stand.face_look_at outside its range"},
      {"weight without a value", h + "commands:\n  - {weight: stand.face_look_at}\n", 6, "stand.", "a weight needs its value"},
      {"unknown parameter", h + "commands:\n  - {set: goals, value: [1, 0, 0]}\n", 6, "goals",
       "has no parameter 'goals' (did you mean 'goal'?)"},
      {"parameter of the wrong size", h + "commands:\n  - {set: goal, value: [1, 0]}\n", 6, "[1, 0]",
       "parameter 'goal' has 3 values, found 2"},
      {"command time out of range", h + "commands:\n  - {at: -1, switch: walk}\n", 6, "-1", "at: expected a number in [0, 1e+06]"},
      {"unknown planning key", h + "planning: {max_substep: 0.01, subteps: 2}\n", 5, "subteps",
       "unknown key 'subteps'; valid: knots, horizon, fd_stride, max_substep, sweeps, line_search_batch"},
      {"planning out of range", h + "planning: {sweeps: 0}\n", 5, "0", "planning: sweeps: expected an integer in [1, 20], found 0"},
      {"planning not an integer", h + "planning: {knots: 16.5}\n", 5, "16.5", "planning: knots: expected an integer in [3, 200]"},
      {"planning threads", h + "planning: {threads: 2}\n", 5, "threads", "unknown key 'threads'"},
      {"planning flag not a boolean", h + "planning: {plan_ahead: yes}\n", 5, "yes", "plan_ahead: expected true or false"},
      {"unknown planning contacts", h + "planning: {contacts: soft}\n", 5, "soft",
       "planning: contacts: unknown 'soft'"},
      {"unknown measure", h + "measure: {kind: jump}\n", 5, "jump", "measure: kind: unknown 'jump'"},
      {"measure without its target", h + "measure: {kind: reach}\n", 5, "{kind", "a reach measure needs a target"},
      {"measure with a target it does not use", h + "measure: {kind: shuffle, target: [1, 0, 0]}\n", 5, "[1, 0, 0]",
       "a shuffle measure takes no target"},
      {"target of the wrong size", h + "measure: {kind: reach, target: [1, 0]}\n", 5, "[1, 0]",
       "measure: target: expected three numbers [x, y, z], found 2"},
      {"target that is no parameter", h + "measure: {kind: reach, target: hand_target}\n", 5, "hand_target",
       "'hand_target' is neither set at the start by the scenario's commands nor a parameter of behavior 'humanoid'"},
      {"bound on a field the measure lacks", h + "measure: {kind: reach, target: right_hand_target}\npass:\n  hand_error: {max: 1}\n",
       7, "hand_error", "a reach measure has no field 'hand_error' (did you mean 'hand_error_m'?)"},
      {"bound on a flag as a range", h + "pass:\n  fell: {max: 1}\n", 6, "{max", "pass: fell: expected true or false"},
      {"range without bounds", h + "measure: {kind: reach, target: right_hand_target}\npass:\n  hand_error_m: {}\n", 7, "{}",
       "pass: hand_error_m: expected min, max or both"},
      {"range upside down", h + "measure: {kind: reach, target: right_hand_target}\npass:\n  hand_error_m: {min: 2, max: 1}\n",
       7, "{min", "pass: hand_error_m: min is above max"},
  };
  for (const Case& c : cases) {
    const Parsed p = Parse(c.yaml);
    const std::string text = p.diagnostics.FormatText();
    INFO("case: " << c.what << "\n" << c.yaml << "\ndiagnostics:\n" << text);
    CHECK_FALSE(p.ok);
    const int column = test::ColumnOf(c.yaml, c.line, c.token);
    REQUIRE(column != -1);
    bool found = false;
    for (const compiler::Diagnostic& d : p.diagnostics.all()) {
      found = found || (d.location.line == c.line && d.location.column == column &&
                        d.message.find(c.message) != std::string::npos);
    }
    CHECK(found);
  }
}

TEST_CASE("scenario files: malformed files get an error, never a crash", "[scenario_file]") {
  for (const std::string& yaml : {std::string(""), std::string("- a\n- b\n"), std::string("description: [\n"),
                                 std::string("\x01\x02"), std::string(kHeader) + "commands: {switch: walk}\n",
                                 std::string(kHeader) + "pushes: 3\n", std::string(kHeader) + "pass: [fell]\n"}) {
    const Parsed p = Parse(yaml);
    INFO(yaml << "\n" << p.diagnostics.FormatText());
    CHECK_FALSE(p.ok);
    CHECK(p.diagnostics.HasErrors());
  }
  compiler::Diagnostics d;
  Scenario s;
  CHECK_FALSE(compiler::LoadScenarioFile("/nonexistent/scenario.yaml", CompiledBehaviors(), &d, &s));
  CHECK(d.FormatText().find("/nonexistent/scenario.yaml: error: cannot open file") == 0);
}

TEST_CASE("scenario files: planner settings layer robot defaults < scenario < flags, zeros included", "[scenario_file]") {
  // Zero is a value like any other: one step per knot interval, every line-search step at once.
  const Parsed p = Parse(std::string(kHeader) + "planning: {max_substep: 0, line_search_batch: 0, fd_stride: 3}\n");
  INFO(p.diagnostics.FormatText());
  REQUIRE(p.ok);
  IlqgOptions robot;
  robot.max_substep = 0.02;
  robot.line_search_batch = 2;
  IlqgOptions scenario = robot;
  p.scenario.planning.ApplyTo(&scenario);
  CHECK(scenario.max_substep == 0);
  CHECK(scenario.line_search_batch == 0);
  CHECK(scenario.fd_stride == 3);
  CHECK(scenario.sweeps == robot.sweeps);  // not named: the layer below stays
  PlannerSettings flags;
  flags.fd_stride = 1;
  IlqgOptions both = robot;
  flags.Over(p.scenario.planning).ApplyTo(&both);
  CHECK(both.fd_stride == 1);
  CHECK(both.max_substep == 0);
}

TEST_CASE("scenario files: the planning contacts are the scenario's unless a flag names them", "[scenario_file]") {
  const Parsed p = Parse(std::string(kHeader) + "planning: {contacts: smooth}\n");
  INFO(p.diagnostics.FormatText());
  REQUIRE(p.ok);
  REQUIRE(p.scenario.planning.planning_contacts);
  CHECK(*p.scenario.planning.planning_contacts == PlanningContacts::kSmooth);
  CHECK(*PlannerSettings().Over(p.scenario.planning).planning_contacts == PlanningContacts::kSmooth);
  PlannerSettings flags;
  flags.planning_contacts = PlanningContacts::kMujoco;
  CHECK(*flags.Over(p.scenario.planning).planning_contacts == PlanningContacts::kMujoco);
  const Parsed none = Parse(kHeader);
  REQUIRE(none.ok);
  CHECK_FALSE(none.scenario.planning.planning_contacts);  // the robot's description decides
}

TEST_CASE("scenario files: pass bounds name what a run missed", "[scenario_file]") {
  ScenarioMeasure m;
  m.kind = ScenarioMeasure::Kind::kWalk;
  m.fell = false;
  m.reached_goal = false;
  m.goal_error_m = 0.5;
  std::vector<PassBound> bounds(4);
  bounds[0].field = "fell";
  bounds[0].equals = false;
  bounds[1].field = "reached_goal";
  bounds[1].equals = true;
  bounds[2].field = "goal_error_m";
  bounds[2].max = 0.3;
  bounds[3].field = "time_to_goal_s";
  bounds[3].max = 7.5;
  const std::vector<std::string> missed = MissedBounds(m, bounds);
  CHECK(missed == std::vector<std::string>{"reached_goal false, wanted true", "goal_error_m 0.5 above 0.3",
                                           "time_to_goal_s not measured"});
  m.reached_goal = true;
  m.goal_error_m = 0.1;
  m.time_to_goal_s = 6.5;
  CHECK(MissedBounds(m, bounds).empty());
  bounds[2].min = 0.2;
  CHECK(MissedBounds(m, bounds) == std::vector<std::string>{"goal_error_m 0.1 below 0.2"});
  // The JSON report lists the fields the kind measured, without `fell`.
  CHECK(MeasureJson(m).str() == "{\"reached_goal\":true,\"time_to_goal_s\":6.5,\"goal_error_m\":0.1}");
}

TEST_CASE("scenario files: a command with a time is applied once the run reaches it", "[scenario_file]") {
  const Parsed p = Parse(
      "description: reach, then let go\nbehavior: humanoid\nstart: {pose: standing, cost: stand}\nseconds: 0.3\n"
      "commands:\n"
      "  - {set: right_hand_target, value: [0.45, -0.15, 1.2]}\n"
      "  - {at: 0.2, weight: stand.right_hand_reach, value: 3}\n");
  INFO(p.diagnostics.FormatText());
  REQUIRE(p.ok);
  RunRequest request;
  // One planner thread: ctest runs two tests at a time on two cores, and a lockstep run's outcome does not
  // depend on the thread count.
  request.planner.threads = 1;
  std::string error;
  std::unique_ptr<Run> run = BuildRun(p.scenario, test::CompiledLibrary("humanoid"), request, &error);
  INFO(error);
  REQUIRE(run);
  RunScenario(*run, nullptr, nullptr);
  const std::vector<CommandResult> results = run->system->agent->TakeCommandResults();
  REQUIRE(results.size() == 3);  // the start cost's switch, then the file's two
  CHECK(results[0].message == "switched to cost 'stand'");
  CHECK(results[1].time == 0);
  // Before the first iteration after 0.2 s of the run: at most one 20 ms iteration late.
  CHECK(results[2].accepted);
  CHECK(results[2].time >= 0.2 - 1e-9);
  CHECK(results[2].time <= 0.2 + kDefaultLockstepIteration + 1e-9);
  const int reach = test::CompiledLibrary("humanoid").CostIndex("stand");
  const std::vector<double> weights = run->system->agent->Weights(reach);
  const std::vector<TermDefinition>& terms = test::CompiledLibrary("humanoid").costs[reach].terms;
  for (size_t k = 0; k < terms.size(); k++) {
    if (terms[k].name == "right_hand_reach") CHECK(weights[k] == 3);
  }
}

TEST_CASE("scenario files: the run builder plans with the scenario's contacts, a flag's over them, and refuses "
          "smooth contacts for a robot that declares none",
          "[scenario_file]") {
  const Parsed p = Parse(
      "description: stand on smooth contacts\nbehavior: humanoid\nstart: {pose: standing, cost: stand}\n"
      "seconds: 0.1\nplanning: {contacts: smooth}\n");
  INFO(p.diagnostics.FormatText());
  REQUIRE(p.ok);
  const BehaviorLibrary& library = test::CompiledLibrary("humanoid");
  RunRequest request;
  request.planner.threads = 1;
  request.with_robot = false;
  std::string error;
  REQUIRE(FindLibraryRobot(library, "", &request.robot_description, &error));
  std::unique_ptr<Run> run = BuildRun(p.scenario, library, request, &error);
  INFO(error);
  REQUIRE(run);
  CHECK(run->planning_model.contacts == PlanningContacts::kSmooth);
  CHECK(CarriesSmoothContacts(run->system->planning_model.get()));
  // The flag over the scenario.
  request.planner.planning_contacts = PlanningContacts::kMujoco;
  run = BuildRun(p.scenario, library, request, &error);
  REQUIRE(run);
  CHECK(run->planning_model.contacts == PlanningContacts::kMujoco);
  CHECK_FALSE(CarriesSmoothContacts(run->system->planning_model.get()));
  // Without a description the robot has no smooth contacts: the scenario's choice is refused, not dropped.
  request.planner.planning_contacts.reset();
  request.robot_description.reset();
  CHECK_FALSE(BuildRun(p.scenario, library, request, &error));
  CHECK_THAT(error, Catch::Contains("has no smooth planning contacts"));
}

}  // namespace hmpc
