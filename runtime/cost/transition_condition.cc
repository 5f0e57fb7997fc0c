#include "runtime/cost/transition_condition.h"

#include <cmath>

namespace hmpc {

double ConditionMeasureValue(const TransitionDefinition& transition, const double* c) {
  const int n = transition.condition_dim;
  switch (transition.measure) {
    case ConditionMeasure::kL2: {
      double sum = 0;
      for (int i = 0; i < n; i++) sum += c[i] * c[i];
      return std::sqrt(sum);
    }
    case ConditionMeasure::kMaxAbs: {
      double largest = 0;
      for (int i = 0; i < n; i++) largest = std::fmax(largest, std::fabs(c[i]));
      return largest;
    }
    case ConditionMeasure::kValue:
      return n > 0 ? c[0] : 0;
    case ConditionMeasure::kNorm:
      return NormValue(transition.norm, c, n);
  }
  return 0;
}

bool TransitionFires(const TransitionDefinition& transition, double measure, double time_in_cost) {
  if (time_in_cost < transition.dwell) return false;
  if (transition.condition_dim == 0) return true;
  return transition.below ? measure < transition.threshold : measure > transition.threshold;
}

FiredTransition FireFirstTransition(const mjModel* m, mjData* d, const BehaviorLibrary& library, const int* ids,
                                    TransitionScope scope, const double* weights, CostState* cost_state,
                                    double* condition) {
  FiredTransition fired;
  const CostDefinition& cost = library.costs[cost_state->cost];
  const double time_in_cost = d->time - cost_state->entered_time;
  ResidualContext context;
  context.cost_index = cost_state->cost;
  context.time_in_cost = time_in_cost;
  context.parameters = cost_state->parameters.data();
  context.ids = ids;
  for (size_t k = 0; k < cost.transitions.size(); k++) {
    const TransitionDefinition& t = cost.transitions[k];
    if (time_in_cost < t.dwell || (scope == TransitionScope::kRollout && !t.predicted)) continue;
    if (t.enabled_by_term >= 0 && !(weights[t.enabled_by_term] > 0)) continue;
    double measure = 0;
    if (t.condition_dim > 0) {
      library.condition(m, d, context, t.index, condition);
      measure = ConditionMeasureValue(t, condition);
    }
    if (!TransitionFires(t, measure, time_in_cost)) continue;
    // The generated function computes every value before it assigns any, so the parameter vector it reads
    // (through the context) may be the one it writes.
    if (!t.alterations.empty()) library.alteration(m, d, context, t.index, cost_state->parameters.data());
    cost_state->cost = t.to_cost;
    cost_state->entered_time = d->time;
    fired.position = static_cast<int>(k);
    fired.measure = measure;
    fired.time_in_cost = time_in_cost;
    return fired;
  }
  return fired;
}

}  // namespace hmpc
