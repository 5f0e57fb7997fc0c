#include "runtime/lcm/planner_status_message.h"

#include <cstdio>

namespace hmpc {

void FillIterationStatus(const MpcAgent& agent, const IterationRecord& record, lcmt_planner_status* status) {
  const BehaviorLibrary& library = agent.library();
  const CostDefinition& cost = library.costs[record.cost_index];
  const std::vector<double> weights = agent.Weights(record.cost_index);
  status->plan_time = record.plan_time;
  status->active_cost = cost.name;
  status->ncosts = static_cast<int32_t>(library.costs.size());
  status->cost_names.resize(library.costs.size());
  for (size_t k = 0; k < library.costs.size(); k++) status->cost_names[k] = library.costs[k].name;
  status->cost = record.report.cost_after;
  status->nterms = static_cast<int32_t>(cost.terms.size());
  status->term_name.resize(cost.terms.size());
  status->term_weight.resize(cost.terms.size());
  status->term_cost.assign(cost.terms.size(), 0.0);
  for (size_t k = 0; k < cost.terms.size(); k++) {
    status->term_name[k] = cost.terms[k].name;
    status->term_weight[k] = k < weights.size() ? weights[k] : 0.0;
  }
  status->rollout_ms = record.report.rollout_ms;
  status->derivatives_ms = record.report.derivatives_ms;
  status->backward_ms = record.report.backward_ms;
  status->line_search_ms = record.report.line_search_ms;
  status->iteration_ms = record.report.total_ms;
  status->regularization = record.report.mu;
  status->step = record.report.alpha;
  status->spec_hash = library.content_hash;
  status->parameters = agent.Parameters();
  status->nparameters = static_cast<int32_t>(status->parameters.size());
  status->switch_count = static_cast<int32_t>(agent.switch_count());
  if (status->switch_count > 0) {
    const CostSwitch s = agent.LastSwitch();
    char line[600];
    std::snprintf(line, sizeof(line), "t=%.2f %s -> %s (%s)", s.time, library.costs[s.from].name.c_str(),
                  library.costs[s.to].name.c_str(), s.reason.c_str());
    status->last_switch = line;
  }
}

}  // namespace hmpc
