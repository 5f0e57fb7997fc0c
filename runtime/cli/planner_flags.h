// The planner's tuning flags, one parser for the commands that take them (`hmpc run`, `hmpc bench plan`).
#pragma once

#include <string>
#include <vector>

#include "runtime/cli/usage_error.h"
#include "runtime/planner/ilqg/ilqg_planner.h"

namespace hmpc {

/// When `flag` is one of PlannerFlags(), reads its value from `cursor` into `options` and returns true;
/// otherwise returns false and consumes nothing. A value out of range is a UsageError naming the flag.
bool ParsePlannerFlag(const std::string& flag, ArgumentCursor& cursor, IlqgOptions* options);

/// The flags ParsePlannerFlag takes: --threads, --knots, --horizon, --fd-stride, --substep, --sweeps,
/// --ls-batch, --no-predict.
const std::vector<std::string>& PlannerFlags();

}  // namespace hmpc
