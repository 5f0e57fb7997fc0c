// Non-uniform knot spacing (seed, section III-B): short first steps for a precise policy, long later steps
// for horizon.
#pragma once

#include <string>
#include <vector>

namespace hmpc {

struct KnotScheduleOptions {
  int knots = 16;             ///< states along the horizon, the initial and the final included
  double horizon = 0.5;       ///< seconds from the first knot to the last
  double first_step = 0.01;   ///< duration of the first step, seconds
  int ramp_steps = 4;         ///< steps over which the step length grows linearly to its final value
};

/// The knots - 1 step durations: a linear ramp from first_step to a constant late step, chosen so that the
/// durations sum to the horizon. When the horizon is too short for the ramp, the steps are uniform.
/// Returns false and says why for impossible options (fewer than 2 knots, non-positive horizon).
bool KnotSteps(const KnotScheduleOptions& options, std::vector<double>* steps, std::string* why);

}  // namespace hmpc
