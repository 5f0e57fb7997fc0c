// The planner's status message filled from the agent after an iteration: one way for the planner process (over
// LCM) and for the window on an in-process run (RunFeed).
#pragma once

#include "hmpc/lcmt_planner_status.hpp"
#include "runtime/agent/mpc_agent.h"

namespace hmpc {

/// Fills what `record` and the agent say of the iteration: its plan time and cost, the cost it planned in (its
/// name among the library's, its terms and their weights now), the timing of its phases, its regularization and
/// step, the spec hash, the parameters, and the switches so far with the newest. The term costs are left at 0
/// (the caller that evaluates the residuals fills them); utime, the policy's sequence and lag, pause and the
/// command's answer are the caller's too.
void FillIterationStatus(const MpcAgent& agent, const IterationRecord& record, lcmt_planner_status* status);

}  // namespace hmpc
