// The values the planner's settings may take when they come from outside the program: command-line flags
// (runtime/cli/planner_flags), a scenario file's `planning:` block (compiler/scenario_loader) and a logged
// status message (runtime/lcm/planner_settings_message). One table, so that a setting one accepts the others
// accept too.
#pragma once

#include <cmath>

#include "runtime/cost/behavior_library.h"

namespace hmpc {

struct IntRange {
  int min, max;
  bool Contains(int v) const { return v >= min && v <= max; }
};

struct RealRange {
  double min, max;
  bool Contains(double v) const { return std::isfinite(v) && v >= min && v <= max; }
};

/// The ranges of IlqgOptions' settings (seconds for horizon and max_substep).
struct IlqgOptionRanges {
  static constexpr IntRange threads{1, 256};
  static constexpr IntRange knots{3, 200};
  static constexpr RealRange horizon{0.05, 5};
  static constexpr IntRange fd_stride{1, 100};
  /// A cost's own bound (`planning: {max_substep}` in a behavior) has the same upper end.
  static constexpr RealRange max_substep{0, kMaxCostSubstep};
  static constexpr IntRange sweeps{1, 20};
  static constexpr IntRange line_search_batch{0, 100};
  /// PlannerSettings::lockstep_iteration (the loop's, not IlqgOptions').
  static constexpr RealRange lockstep_iteration{0.001, 1};
};

}  // namespace hmpc
