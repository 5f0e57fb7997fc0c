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

}  // namespace hmpc
