#include "runtime/planner/knot_schedule.h"

#include <algorithm>
#include <cmath>

namespace hmpc {

bool KnotSteps(const KnotScheduleOptions& o, std::vector<double>* steps, std::string* why) {
  if (o.knots < 2) {
    *why = "a horizon needs at least 2 knots";
    return false;
  }
  if (!(o.horizon > 0) || !std::isfinite(o.horizon)) {
    *why = "the horizon must be a positive number of seconds";
    return false;
  }
  const int n = o.knots - 1;
  steps->assign(n, o.horizon / n);
  const double first = o.first_step;
  if (!(first > 0) || first * n >= o.horizon) return true;  // uniform steps
  // step_i = first + (late - first) * min(1, i / ramp); solve the sum for `late`.
  const int ramp = std::max(o.ramp_steps, 1);
  double ramp_weight = 0;
  for (int i = 0; i < n; i++) ramp_weight += std::min(1.0, static_cast<double>(i) / ramp);
  const double late = first + (o.horizon - first * n) / ramp_weight;
  for (int i = 0; i < n; i++) (*steps)[i] = first + (late - first) * std::min(1.0, static_cast<double>(i) / ramp);
  return true;
}

}  // namespace hmpc
