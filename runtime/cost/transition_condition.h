// The measure of a transition's condition residual, and whether the transition fires.
#pragma once

#include "runtime/cost/behavior_library.h"

namespace hmpc {

/// The measure (TransitionDefinition::measure) of condition residual `c` (condition_dim values).
double ConditionMeasureValue(const TransitionDefinition& transition, const double* c);

/// True when `transition` fires: its dwell time has passed and the measure is on the declared side of the
/// threshold (strictly below or strictly above). A transition without condition fires on the dwell alone.
bool TransitionFires(const TransitionDefinition& transition, double measure, double time_in_cost);

}  // namespace hmpc
