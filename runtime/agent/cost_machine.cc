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

bool CostMachine::Step(State* state, CostState* cost_state, CostSwitch* event) {
  const CostDefinition& cost = library_.costs[cost_state->cost];
  if (cost.transitions.empty()) return false;
  const double time_in_cost = state->time - cost_state->entered_time;
  mjData* d = data_.get();
  state->ToData(d);
  d->userdata[kUserdataCostIndex] = cost_state->cost;
  d->userdata[kUserdataTimeInCost] = time_in_cost;
  std::copy(cost_state->parameters.begin(), cost_state->parameters.end(), d->userdata + kUserdataParameters);
  mj_forward(model_, d);

  ResidualContext context;
  context.cost_index = cost_state->cost;
  context.time_in_cost = time_in_cost;
  context.parameters = cost_state->parameters.data();
  context.ids = ids_.data();
  for (size_t k = 0; k < cost.transitions.size(); k++) {
    const TransitionDefinition& t = cost.transitions[k];
    if (time_in_cost < t.dwell) continue;
    double measure = 0;
    if (t.condition_dim > 0) {
      library_.condition(model_, d, context, t.index, condition_.data());
      measure = ConditionMeasureValue(t, condition_.data());
    }
    if (!TransitionFires(t, measure, time_in_cost)) continue;

    if (!t.alterations.empty()) {
      // The generated function computes every value before it assigns any, so the parameter vector it reads
      // (through the context) may be the one it writes.
      library_.alteration(model_, d, context, t.index, cost_state->parameters.data());
      std::copy(d->mocap_pos, d->mocap_pos + 3 * model_->nmocap, state->mocap_pos.begin());
      std::copy(d->mocap_quat, d->mocap_quat + 4 * model_->nmocap, state->mocap_quat.begin());
    }
    char reason[512];
    if (t.condition_dim > 0) {
      std::snprintf(reason, sizeof(reason), "transition %zu of '%s': %s(%s) %s %g (%.4g) after %.2f s", k + 1,
                    cost.name.c_str(), t.measure == ConditionMeasure::kL2       ? "l2"
                                       : t.measure == ConditionMeasure::kMaxAbs ? "max_abs"
                                       : t.measure == ConditionMeasure::kValue  ? "value"
                                                                                : NormName(t.norm.type),
                    t.condition.c_str(), t.below ? "below" : "above", t.threshold, measure, time_in_cost);
    } else {
      std::snprintf(reason, sizeof(reason), "transition %zu of '%s': after %g s", k + 1, cost.name.c_str(), t.dwell);
    }
    event->time = state->time;
    event->from = cost_state->cost;
    event->to = t.to_cost;
    event->transition = t.index;
    event->reason = reason;
    for (const AlterationDefinition& a : t.alterations) event->reason += "; " + a.target + " = " + a.expression;
    cost_state->cost = t.to_cost;
    cost_state->entered_time = state->time;
    return true;
  }
  return false;
}

}  // namespace hmpc
