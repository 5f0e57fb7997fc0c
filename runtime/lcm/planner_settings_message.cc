#include "runtime/lcm/planner_settings_message.h"

#include "runtime/planner/ilqg/option_ranges.h"

namespace hmpc {

void FillPlannerSettings(const IlqgOptions& options, PlanningContacts contacts, int threads,
                         lcmt_planner_status* status) {
  status->threads = threads;
  status->knots = options.schedule.knots;
  status->horizon = options.schedule.horizon;
  status->max_substep = options.max_substep;
  status->fd_stride = options.fd_stride;
  status->sweeps = options.sweeps;
  status->line_search_batch = options.line_search_batch;
  status->predict_transitions = options.predict_transitions;
  status->planning_contacts = PlanningContactsName(contacts);
}

bool PlannerSettingsFromStatus(const lcmt_planner_status& status, PlannerSettings* settings) {
  using R = IlqgOptionRanges;
  const bool valid = R::knots.Contains(status.knots) && R::horizon.Contains(status.horizon) &&
                     R::max_substep.Contains(status.max_substep) && R::fd_stride.Contains(status.fd_stride) &&
                     R::sweeps.Contains(status.sweeps) && R::line_search_batch.Contains(status.line_search_batch);
  PlanningContacts contacts = PlanningContacts::kMujoco;
  const bool has_contacts = !status.planning_contacts.empty();
  if (!valid || (has_contacts && !PlanningContactsFromName(status.planning_contacts, &contacts))) return false;
  if (has_contacts) settings->planning_contacts = contacts;
  settings->knots = status.knots;
  settings->horizon = status.horizon;
  settings->max_substep = status.max_substep;
  settings->fd_stride = status.fd_stride;
  settings->sweeps = status.sweeps;
  settings->line_search_batch = status.line_search_batch;
  settings->predict_transitions = status.predict_transitions;
  return true;
}

}  // namespace hmpc
