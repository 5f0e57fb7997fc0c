// The closed loop in simulation: robot, MPC agent and the 1 kHz policy evaluation.
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "runtime/agent/mpc_agent.h"
#include "runtime/sim/estimated_state.h"
#include "runtime/sim/run_constants.h"
#include "runtime/sim/simulated_robot.h"

namespace hmpc {

struct ClosedLoopOptions {
  enum class Mode { kLockstep, kRealtime };
  Mode mode = Mode::kLockstep;
  double seconds = 10;
  /// Lockstep: virtual planning time per iteration (the robot runs this long on the old policy while the
  /// planner works). When `measured_plan_time` is set, the iteration's measured wall time is used instead
  /// (then a run is no longer reproducible).
  double lockstep_plan_time = kDefaultLockstepIteration;
  bool measured_plan_time = false;
  int warmup_iterations = kWarmupIterations;  ///< planning iterations from the initial state before the clock starts
  double fall_height = kFallHeight;           ///< see kFallHeight
  /// Operator commands submitted once the robot's time has run `time` seconds past the start, before the
  /// planning iteration that follows (lockstep), or within 5 ms (realtime). Those at 0 go in before the warm-up.
  std::vector<ScheduledCommand> commands;
  /// Called after every physics step with the robot's data (on the 1 kHz thread in realtime mode: it must not
  /// block or allocate).
  std::function<void(const mjData*)> observer;
  double progress_interval = 1.0;  ///< seconds of sim time between progress reports
  /// When set, the loop ends early once it reads true (the operator closed `hmpc run --view`'s window); checked
  /// every physics step without a lock.
  const std::atomic<bool>* stop = nullptr;
  /// When set (owned by the caller), the planner and the controller get the state estimated from the robot's
  /// sensors instead of the simulator's truth; the loop first holds the robot in the harness while the
  /// estimator calibrates. Its report() then says how far the estimate was from the truth.
  EstimatedState* estimated_state = nullptr;
};

/// One line of progress.
struct ClosedLoopProgress {
  double sim_time = 0;
  double cost = 0;
  double policy_lag_ms = 0;
  double iteration_ms = 0;
  double mu = 0;       ///< the last iteration's regularization
  double alpha = 0;    ///< its accepted line-search step (0: none)
  double torso_height = 0;
  int iterations = 0;
  std::string active_cost;
};

struct ClosedLoopResult {
  bool fell = false;
  bool stopped = false;  ///< ended early by ClosedLoopOptions::stop
  /// Planning iterations that met a value that was not finite (the robot kept the last good policy), and the
  /// first one's report naming the cost and the term; any makes the run `diverged`.
  long non_finite_iterations = 0;
  std::string non_finite;
  bool diverged = false;
  double sim_seconds = 0;
  double wall_seconds = 0;  ///< of the closed loop, the warm-up not counted
  int iterations = 0;
  double min_torso_height = 0;
  /// One entry per planning iteration of the loop (the warm-up's left out), in order.
  std::vector<double> iteration_ms;
  std::vector<double> rollout_ms, derivatives_ms, backward_ms, line_search_ms;
  std::vector<double> plan_time;      ///< the state time each iteration planned from
  std::vector<int> cost_index;        ///< the active cost it planned in
  std::vector<double> planned_cost;   ///< its plan's total cost after the line search
  /// One entry per policy the 1 kHz loop took up: how old the state it was planned from was then.
  std::vector<double> policy_lag_ms;
};

/// Runs the loop until options.seconds of sim time have passed. The agent must plan for a model whose
/// state layout equals the robot's. `progress` (may be empty) is called every progress_interval.
ClosedLoopResult RunClosedLoop(MpcAgent& agent, SimulatedRobot& robot, const ClosedLoopOptions& options,
                               const std::function<void(const ClosedLoopProgress&)>& progress);

}  // namespace hmpc
