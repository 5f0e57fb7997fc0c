// The operator window's flags, one parser for the commands that open it: `hmpc view` (--size, --fps, --scale,
// --seconds, --screenshot, --print-layout, --priority) and `hmpc run SCENARIO --view` (the same with "view-" in front:
// --view-size, ...; the run decides when the window closes, so it has no --view-seconds).
#pragma once

#include <string>
#include <vector>

#include "runtime/cli/usage_error.h"
#include "runtime/view/operator_window.h"

namespace hmpc {

struct ViewFlagValues {
  OperatorWindowOptions window;
  std::string priority = "idle";  ///< idle, low or normal (ApplyViewPriority)
};

/// When `flag` is one of ViewFlags(prefix), reads its value from `cursor` into `values` and returns true;
/// otherwise returns false and consumes nothing. `prefix` is "" or "view-". A malformed value is a UsageError
/// naming the flag and what it expects.
bool ParseViewFlag(const std::string& flag, ArgumentCursor& cursor, const std::string& prefix, ViewFlagValues* values);

/// The flags ParseViewFlag reads with `prefix`, for the list of valid flags.
std::vector<std::string> ViewFlags(const std::string& prefix);

/// Lowers the calling thread (and the threads it starts afterwards: LCM's, the software renderer's) so that the
/// window yields to the robot and the planner: "idle" is SCHED_IDLE (only the CPU they leave), "low" nice 19
/// (more frames, taken from them), "normal" leaves it (BENCHMARKS.md has the figures).
void ApplyViewPriority(const std::string& priority);

}  // namespace hmpc
