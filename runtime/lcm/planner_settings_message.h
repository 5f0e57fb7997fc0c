// The planner's settings in its status message: what hmpc plan publishes and hmpc replay reads back.
#pragma once

#include "hmpc/lcmt_planner_status.hpp"
#include "runtime/planner/ilqg/ilqg_planner.h"
#include "runtime/planner/ilqg/planner_settings.h"

namespace hmpc {

/// Writes the settings of `options` that shape a plan (knots, horizon, substep, fd stride, sweeps, line-search
/// batch, prediction) and the number of worker threads in use into `status`.
void FillPlannerSettings(const IlqgOptions& options, int threads, lcmt_planner_status* status);

/// Reads the settings that shape a plan back into `settings` (a layer over the scenario's), leaving its other
/// fields alone; not the threads, which change how fast a plan comes, not what it is. False, leaving `settings`
/// untouched, when a value is out of the ranges of runtime/planner/ilqg/option_ranges.h (a status without
/// settings reads as zeros).
bool PlannerSettingsFromStatus(const lcmt_planner_status& status, PlannerSettings* settings);

}  // namespace hmpc
