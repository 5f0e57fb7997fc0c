#include "runtime/sim/run_builder.h"

namespace hmpc {

std::unique_ptr<Run> BuildRun(const Scenario& scenario, const BehaviorLibrary& library, const RunRequest& request,
                              std::string* error) {
  auto run = std::make_unique<Run>();
  run->scenario = scenario;
  const PlannerSettings settings = request.planner.Over(scenario.planning);
  settings.ApplyTo(&run->planner);

  run->start_cost = request.start_cost.empty() ? scenario.start_cost : request.start_cost;
  if (!run->start_cost.empty() && library.CostIndex(run->start_cost) < 0) {
    std::string costs;
    for (const CostDefinition& c : library.costs) costs += (costs.empty() ? "" : ", ") + c.name;
    *error = "library '" + library.name + "' has no cost '" + run->start_cost + "' (valid: " + costs + ")";
    return nullptr;
  }

  ClosedLoopSystemOptions options;
  options.robot_model = request.robot_model;
  options.planner = run->planner;
  options.planning_model = request.planning_model;
  if (request.with_agent) {
    const RobotDescription* robot = request.robot_description ? &*request.robot_description : nullptr;
    const std::string& model = request.robot_model.empty() ? library.robot_model : request.robot_model;
    if (!ChoosePlanningContacts(robot, model, settings.planning_contacts, &options.planning_model, error)) {
      return nullptr;
    }
  }
  options.simulation_model = request.simulation_model;
  options.simulation_model.ground_patches.insert(options.simulation_model.ground_patches.end(),
                                                 scenario.ground_patches.begin(), scenario.ground_patches.end());
  options.with_robot = request.with_robot;
  options.with_agent = request.with_agent;
  run->planning_model = options.planning_model;
  run->system = BuildClosedLoopSystem(library, options, error);
  if (!run->system) return nullptr;

  ClosedLoopOptions& loop = run->loop;
  loop.seconds = request.seconds.value_or(scenario.seconds);
  loop.mode = request.mode;
  loop.measured_plan_time = request.measured_plan_time;
  if (settings.lockstep_iteration) loop.lockstep_plan_time = *settings.lockstep_iteration;
  // The start cost's switch, the scenario's commands, then the command line's: the order the agent applies them.
  if (!run->start_cost.empty()) {
    ScheduledCommand start;
    start.command.kind = AgentCommand::Kind::kSwitchCost;
    start.command.cost = run->start_cost;
    loop.commands.push_back(start);
  }
  loop.commands.insert(loop.commands.end(), scenario.commands.begin(), scenario.commands.end());
  for (const AgentCommand& c : request.commands) loop.commands.push_back({0, c});

  run->pushes = request.pushes ? *request.pushes : scenario.PushesFor(loop.seconds, request.seed);
  if (SimulatedRobot* robot = run->system->robot.get()) {
    if (scenario.start == Scenario::Start::kStanding) {
      robot->ResetStanding(request.seed);
    } else {
      robot->ResetLying(request.seed, scenario.start == Scenario::Start::kLyingOnBack);
    }
    robot->SetPushes(run->pushes);
    if (request.estimation) {
      run->estimated_state = std::make_unique<EstimatedState>(*robot, *request.estimation);
      if (!run->estimated_state->ok()) {
        *error = run->estimated_state->why();
        return nullptr;
      }
      loop.estimated_state = run->estimated_state.get();
    }
  }
  return run;
}

RunOutcome RunScenario(Run& run, const std::function<void(const mjData*)>& observer,
                       const std::function<void(const ClosedLoopProgress&)>& progress) {
  SimulatedRobot& robot = *run.system->robot;
  ScenarioObserver measure(run.scenario.measure, run.scenario.target, robot.model(), run.loop.fall_height);
  ClosedLoopOptions loop = run.loop;
  loop.observer = [&](const mjData* d) {
    measure.Observe(d);
    if (observer) observer(d);
  };
  RunOutcome outcome;
  outcome.result = RunClosedLoop(*run.system->agent, robot, loop, progress);
  outcome.measure = measure.Measure();
  outcome.measure.fell = outcome.result.fell;
  outcome.missed = MissedBounds(outcome.measure, run.scenario.pass);
  if (run.estimated_state) outcome.estimation = run.estimated_state->report();
  return outcome;
}

}  // namespace hmpc
