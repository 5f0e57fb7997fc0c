#include "runtime/agent/cost_machine.h"

#include <algorithm>
#include <cstdio>

#include "runtime/cost/residual_sensor.h"
#include "runtime/cost/transition_condition.h"

namespace hmpc {

std::unique_ptr<CostMachine> CostMachine::Create(const mjModel* planning_model, const BehaviorLibrary& library,
                                                 std::string* error) {
  std::vector<int> ids;
  if (!ResolveObjects(planning_model, library, &ids, error)) return nullptr;
  return std::unique_ptr<CostMachine>(new CostMachine(planning_model, library, std::move(ids)));
}

CostMachine::CostMachine(const mjModel* m, const BehaviorLibrary& library, std::vector<int> ids)
    : model_(m),
      library_(library),
      ids_(std::move(ids)),
      data_(mj_makeData(m)),
      condition_(std::max(1, library.max_condition_dim)) {}

bool CostMachine::Step(State* state, CostState* cost_state, const double* weights, CostSwitch* event) {
  const CostDefinition& cost = library_.costs[cost_state->cost];
  if (cost.transitions.empty()) return false;
  const int from = cost_state->cost;
  mjData* d = data_.get();
  state->ToData(d);
  d->userdata[kUserdataCostIndex] = cost_state->cost;
  d->userdata[kUserdataTimeInCost] = state->time - cost_state->entered_time;
  std::copy(cost_state->parameters.begin(), cost_state->parameters.end(), d->userdata + kUserdataParameters);
  mj_forward(model_, d);

  const FiredTransition fired =
      FireFirstTransition(model_, d, library_, ids_.data(), TransitionScope::kRunTime, weights, cost_state, condition_.data());
  if (fired.position < 0) return false;
  const TransitionDefinition& t = cost.transitions[fired.position];
  if (!t.alterations.empty()) {
    std::copy(d->mocap_pos, d->mocap_pos + 3 * model_->nmocap, state->mocap_pos.begin());
    std::copy(d->mocap_quat, d->mocap_quat + 4 * model_->nmocap, state->mocap_quat.begin());
  }
  char reason[512];
  if (t.condition_dim > 0) {
    std::snprintf(reason, sizeof(reason), "transition %d of '%s': %s(%s) %s %g (%.4g) after %.2f s",
                  fired.position + 1, cost.name.c_str(),
                  t.measure == ConditionMeasure::kNorm ? NormName(t.norm.type) : ConditionMeasureName(t.measure),
                  t.condition.c_str(), t.below ? "below" : "above", t.threshold, fired.measure, fired.time_in_cost);
  } else {
    std::snprintf(reason, sizeof(reason), "transition %d of '%s': after %g s", fired.position + 1, cost.name.c_str(),
                  t.dwell);
  }
  event->time = state->time;
  event->from = from;
  event->to = t.to_cost;
  event->transition = t.index;
  event->reason = reason;
  if (t.enabled_by_term >= 0) event->reason += " (enabled by " + cost.terms[t.enabled_by_term].name + ")";
  for (const AlterationDefinition& a : t.alterations) event->reason += "; " + a.target + " = " + a.expression;
  return true;
}

}  // namespace hmpc
