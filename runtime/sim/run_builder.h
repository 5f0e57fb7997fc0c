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
  /// The robot's planning description (its default planning contacts and its smooth ones); unset: it has none.
  /// The planning contacts are the planner settings' choice, else this description's default.
  std::optional<RobotDescription> robot_description;
  /// The planning model's other options; its contacts are chosen as said above.
  PlanningModelOptions planning_model;
  SimulationModelOptions simulation_model;
  /// False: the planner alone, without a simulated robot (`hmpc plan`, `hmpc replay`).
  bool with_robot = true;
  /// False: the simulated robot alone, without a planning model or an agent (`hmpc sim`).
  bool with_agent = true;
  /// Set: the planner and the controller get the state estimated from the robot's sensors (calibrated in the
  /// harness first); unset: the simulator's true state.
  std::optional<EstimationSetup> estimation;
};

/// A run, ready to start: the models, the agent (null without one), the robot placed and pushed as the
/// scenario starts it (null without one), and the loop's options with the scenario's commands scheduled.
struct Run {
  Scenario scenario;
  std::unique_ptr<ClosedLoopSystem> system;
  IlqgOptions planner;         ///< what the agent plans with
  PlanningModelOptions planning_model;  ///< what the planning model was built with (its contacts chosen)
  ClosedLoopOptions loop;      ///< seconds, mode, lockstep iteration, commands (the start cost's switch first)
  std::vector<Push> pushes;    ///< what the robot is pushed with (set on it)
  std::string start_cost;      ///< the cost the run starts in
  /// The sensors and the estimator when the request asked for them (loop.estimated_state points at it).
  std::unique_ptr<EstimatedState> estimated_state;
};

/// Builds the run; null, and why in `error`, when a model does not load, the start cost is not the library's
/// (the valid ones listed), smooth planning contacts are asked of a robot that declares none, or the sensors
/// the estimation asks for do not fit the robot.
std::unique_ptr<Run> BuildRun(const Scenario& scenario, const BehaviorLibrary& library, const RunRequest& request,
                              std::string* error);

/// What became of a run: the loop's result and the scenario's measure, with the pass bounds it missed.
struct RunOutcome {
  ClosedLoopResult result;
  ScenarioMeasure measure;
  std::vector<std::string> missed;  ///< MissedBounds of the scenario's pass bounds; empty: passed
  std::optional<EstimationReport> estimation;  ///< how far the estimate was from the truth, when estimated
};

/// Runs `run` to its end (it needs a robot). `observer` (may be empty) sees every physics step after the
/// measure does; `progress` is RunClosedLoop's.
RunOutcome RunScenario(Run& run, const std::function<void(const mjData*)>& observer,
                       const std::function<void(const ClosedLoopProgress&)>& progress);

}  // namespace hmpc
