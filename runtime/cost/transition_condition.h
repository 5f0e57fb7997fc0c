// The measure of a transition's condition residual, whether a transition fires, and the step that takes the
// first one that does (shared by the run-time cost machine and the planner's rollouts).
#pragma once

#include <mujoco/mujoco.h>

#include "runtime/cost/behavior_library.h"
#include "runtime/cost/cost_state.h"

namespace hmpc {

/// The measure (TransitionDefinition::measure) of condition residual `c` (condition_dim values).
double ConditionMeasureValue(const TransitionDefinition& transition, const double* c);

/// True when `transition` fires: its dwell time has passed and the measure is on the declared side of the
/// threshold (strictly below or strictly above). A transition without condition fires on the dwell alone.
bool TransitionFires(const TransitionDefinition& transition, double measure, double time_in_cost);

/// What FireFirstTransition found.
struct FiredTransition {
  int position = -1;        ///< the transition's place in its cost's list (0-based); -1 when none fired
  double measure = 0;       ///< its condition's measure (0 for a transition on the dwell alone)
  double time_in_cost = 0;  ///< seconds the cost had been active when it fired
};

/// Where FireFirstTransition runs: the run-time cost machine takes every transition; a rollout of the planner
/// skips those that are not predicted (TransitionDefinition::predicted).
enum class TransitionScope { kRunTime, kRollout };

/// Algorithm II's step: tries the transitions of cost_state->cost in the order declared, on `d` (after
/// mj_forward, at state time d->time); the first that fires applies its alterations (to cost_state->parameters
/// and to d->mocap_pos / d->mocap_quat), switches cost_state->cost and sets entered_time to d->time. A
/// transition `enabled_by` a term is tried only while `weights` (the cost's term weights, one a term) give that
/// term more than 0. `ids` are the library's resolved objects; `condition` has room for
/// library.max_condition_dim values. Never allocates.
FiredTransition FireFirstTransition(const mjModel* m, mjData* d, const BehaviorLibrary& library, const int* ids,
                                    TransitionScope scope, const double* weights, CostState* cost_state,
                                    double* condition);

}  // namespace hmpc
