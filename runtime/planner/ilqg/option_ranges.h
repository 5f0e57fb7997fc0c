// The values the planner's settings may take when they come from outside the program: command-line flags
// (runtime/cli/planner_flags) and a logged status message (runtime/lcm/planner_settings_message). One table,
// so that a setting a flag accepts is one that replay accepts back.
#pragma once

#include <cmath>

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
  static constexpr RealRange max_substep{0, 1};
  static constexpr IntRange sweeps{1, 20};
  static constexpr IntRange line_search_batch{0, 100};
};

}  // namespace hmpc
