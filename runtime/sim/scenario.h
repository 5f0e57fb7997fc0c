// The scenarios of `hmpc run` (section V of the seed): which behavior library and cost a run starts in, how the
// robot starts, what the operator does at the start, and what is measured.
#pragma once

#include <mujoco/mujoco.h>

#include <string>
#include <vector>

#include "runtime/agent/agent_command.h"
#include "runtime/planner/ilqg/ilqg_planner.h"
#include "runtime/sim/closed_loop_system.h"
#include "runtime/util/json_writer.h"

namespace hmpc {

struct Scenario {
  enum class Start { kStanding, kLyingOnBack, kLyingOnFront };
  enum class Measure { kNone, kShuffle, kWalk, kTurn, kReach, kGetUp, kCreep };

  std::string name;
  std::string description;
  std::string library;      ///< the compiled-in behavior library
  std::string start_cost;   ///< empty: the library's default cost
  double seconds = 10;
  Start start = Start::kStanding;
  bool pushes = false;      ///< the default push schedule
  Measure measure = Measure::kNone;
  /// The operator's input at the start: weights raised, targets set. Applied before the first iteration.
  std::vector<AgentCommand> commands;
  std::vector<double> target;  ///< the target the measure refers to (goal, look-at point, hand target)
  /// Planner settings the scenario needs beyond IlqgOptions' defaults (0 keeps the default). Single support
  /// held only with 10 ms dynamics and more optimization per cycle (BENCHMARKS.md, the shuffle's second round);
  /// standing under pushes at every seed only with 10 ms dynamics and every knot differentiated (eleventh round).
  struct PlannerSettings {
    double max_substep = 0;
    int fd_stride = 0;
    int sweeps = 0;
    int line_search_batch = 0;
    /// Lockstep only: the virtual time one planning iteration takes (0 keeps the loop's 20 ms). It models a
    /// planner that fast, not this machine: walking reached its goal only with an iteration every 5 ms,
    /// which this machine does in about 90 ms (BENCHMARKS.md, walking's third round).
    double lockstep_plan_time = 0;
  } planner;
};

/// Applies scenario.planner to `options` (the fields it sets; command-line options applied after override it).
void ApplyScenarioPlanner(const Scenario& scenario, IlqgOptions* options);

/// The virtual time of one planning iteration in the scenario's lockstep runs, in seconds (20 ms unless the
/// scenario sets its own).
double ScenarioLockstepPlanTime(const Scenario& scenario);

/// Every scenario, in the order `hmpc help` lists them.
const std::vector<Scenario>& Scenarios();
/// The scenario named `name`, or null.
const Scenario* FindScenario(const std::string& name);

/// Starts `scenario` on `system`: submits the switch to `start_cost` (the scenario's when empty) and the
/// scenario's operator commands to the agent (applied before its first iteration), and places the robot
/// (standing or lying, perturbed by `seed`).
void PrepareScenario(const Scenario& scenario, const std::string& start_cost, unsigned seed, ClosedLoopSystem* system);

/// Observes a run step by step (at 1 kHz; no allocation after construction) and reports the scenario's measure.
class ScenarioObserver {
 public:
  /// `fall_height`: the torso height below which the robot has fallen (ClosedLoopOptions::fall_height); a
  /// robot falling through the goal has not reached it.
  ScenarioObserver(const Scenario& scenario, const mjModel* m, double fall_height);
  void Observe(const mjData* d);
  /// The measure's fields (distance_m, time_to_goal_s, final_heading_error_deg, hand_error_m, time_to_stand_s,
  /// single_support_phases, progress_m, ...), as JSON fields and as one line for people.
  JsonObject Report() const;
  std::string Summary() const;

 private:
  // The centre of mass's displacement from the start toward the target, in the ground plane.
  double Progress() const;

  const Scenario& scenario_;
  const mjModel* model_;
  const double fall_height_;
  int torso_, right_foot_, left_foot_, right_hand_;
  double start_time_ = -1;
  double start_xy_[2] = {0, 0};
  double last_xy_[2] = {0, 0};
  double last_time_ = 0;
  double goal_time_ = -1;
  // When the progress toward the goal first passed kCruiseFrom and kCruiseTo (scenario.cc): the sustained speed
  // is the walk's between them, without the start from standing and the halt.
  double cruise_start_time_ = -1, cruise_end_time_ = -1;
  double heading_error_deg_ = 0;
  double hand_error_ = 0;
  double stand_time_ = -1;          // the first time the torso rose above 1.15 m
  bool standing_ = false;           // the torso above 1.1 m at the last state seen (it stands at 1.25 m)
  // Single-support phases: the foot alone on the ground now and for how long, and the last one counted.
  int support_ = 0;            // 0 none or both, 1 right only, 2 left only
  double support_since_ = 0;
  int last_counted_ = 0;
  int phases_ = 0;
};

}  // namespace hmpc
