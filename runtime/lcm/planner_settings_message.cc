#include "runtime/lcm/planner_settings_message.h"

#include <cmath>

namespace hmpc {

void FillPlannerSettings(const IlqgOptions& options, int threads, lcmt_planner_status* status) {
  status->threads = threads;
  status->knots = options.schedule.knots;
  status->horizon = options.schedule.horizon;
  status->max_substep = options.max_substep;
  status->fd_stride = options.fd_stride;
  status->sweeps = options.sweeps;
  status->line_search_batch = options.line_search_batch;
  status->predict_transitions = options.predict_transitions;
}

bool PlannerSettingsFromStatus(const lcmt_planner_status& status, IlqgOptions* options) {
  // The ranges of the planner's flags (runtime/cli/planner_flags.cc): anything else is not a setting to trust.
  const bool valid = status.knots >= 3 && status.knots <= 200 &&
                     std::isfinite(status.horizon) && status.horizon >= 0.05 && status.horizon <= 5 &&
                     std::isfinite(status.max_substep) && status.max_substep >= 0 && status.max_substep <= 1 &&
                     status.fd_stride >= 1 && status.fd_stride <= 100 && status.sweeps >= 1 && status.sweeps <= 20 &&
                     status.line_search_batch >= 0 && status.line_search_batch <= 100;
  if (!valid) return false;
  options->schedule.knots = status.knots;
  options->schedule.horizon = status.horizon;
  options->max_substep = status.max_substep;
  options->fd_stride = status.fd_stride;
  options->sweeps = status.sweeps;
  options->line_search_batch = status.line_search_batch;
  options->predict_transitions = status.predict_transitions;
  return true;
}

}  // namespace hmpc
