// One way to set a run up from a scenario, a behavior library and the command line's choices: `hmpc run`,
// `hmpc plan`, `hmpc replay`, `hmpc bench` and the tests all build theirs here, so that they plan with the
// same settings and start the same way.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "runtime/planner/ilqg/planner_settings.h"
#include "runtime/scenario/scenario.h"
#include "runtime/sim/closed_loop.h"
#include "runtime/sim/closed_loop_system.h"

namespace hmpc {

/// What a command asks of a run over its scenario. Each field left unset keeps the scenario's choice.
struct RunRequest {
  /// The command line's planner settings (flags), over the scenario's `planning:`, over the behavior's and the
  /// robot's defaults (IlqgOptions).
  PlannerSettings planner;
  std::optional<double> seconds;
  unsigned seed = 0;  ///< perturbs the initial pose and draws the periodic pushes' directions
  ClosedLoopOptions::Mode mode = ClosedLoopOptions::Mode::kLockstep;
  bool measured_plan_time = false;          ///< lockstep: an iteration takes its measured time
  std::optional<std::vector<Push>> pushes;  ///< replaces the scenario's pushes (empty: none)
  std::string start_cost;                   ///< over the scenario's start cost
  std::vector<AgentCommand> commands;       ///< at the start, after the scenario's own
  std::string robot_model;                  ///< over the behavior's robot
  PlanningModelOptions planning_model;
  SimulationModelOptions simulation_model;
  /// False: the planner alone, without a simulated robot (`hmpc plan`, `hmpc replay`).
  bool with_robot = true;
};

/// A run, ready to start: the models, the agent, the robot placed as the scenario starts it (null without
/// one), and the loop's options with the scenario's commands scheduled.
struct Run {
  Scenario scenario;
  std::unique_ptr<ClosedLoopSystem> system;
  IlqgOptions planner;         ///< what the agent plans with
  ClosedLoopOptions loop;      ///< seconds, mode, lockstep iteration, commands (the start cost's switch first)
  std::vector<Push> pushes;    ///< what the robot is pushed with (set on it)
  std::string start_cost;      ///< the cost the run starts in
};

/// Builds the run; null, and why in `error`, when a model does not load or the start cost is not the library's
/// (the valid ones listed).
std::unique_ptr<Run> BuildRun(const Scenario& scenario, const BehaviorLibrary& library, const RunRequest& request,
                              std::string* error);

/// What became of a run: the loop's result and the scenario's measure, with the pass bounds it missed.
struct RunOutcome {
  ClosedLoopResult result;
  ScenarioMeasure measure;
  std::vector<std::string> missed;  ///< MissedBounds of the scenario's pass bounds; empty: passed
};

/// Runs `run` to its end (it needs a robot). `observer` (may be empty) sees every physics step after the
/// measure does; `progress` is RunClosedLoop's.
RunOutcome RunScenario(Run& run, const std::function<void(const mjData*)>& observer,
                       const std::function<void(const ClosedLoopProgress&)>& progress);

}  // namespace hmpc
