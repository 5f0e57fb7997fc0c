// The planner's settings in its status message: what hmpc plan publishes and hmpc replay reads back.
#pragma once

#include "hmpc/lcmt_planner_status.hpp"
#include "runtime/planner/ilqg/ilqg_planner.h"
#include "runtime/planner/ilqg/planner_settings.h"

namespace hmpc {

/// Writes the settings of `options` that shape a plan (knots, horizon, substep, fd stride, sweeps, line-search
/// batch, prediction), the planning model's contacts and the number of worker threads in use into `status`.
void FillPlannerSettings(const IlqgOptions& options, PlanningContacts contacts, int threads,
                         lcmt_planner_status* status);

/// Reads the settings that shape a plan back into `settings` (a layer over the scenario's), leaving its other
/// fields alone; not the threads, which change how fast a plan comes, not what it is. False, leaving `settings`
/// untouched, when a value is out of the ranges of runtime/planner/ilqg/option_ranges.h (a status without
/// settings reads as zeros) or names contacts there are none of. A status without contacts (a log from before
/// they were recorded) leaves them unset. A robot description of one's own (`--robot-description`) is not
/// recorded: give it to hmpc replay again.
bool PlannerSettingsFromStatus(const lcmt_planner_status& status, PlannerSettings* settings);

}  // namespace hmpc
