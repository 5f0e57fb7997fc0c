// Where the cost machine stands: the active cost, when it was entered, the parameter vector.
#pragma once

#include <vector>

namespace hmpc {

/// What the cost machine works on, at run time and inside the planner's horizon alike.
struct CostState {
  int cost = 0;               ///< index into BehaviorLibrary::costs
  double entered_time = 0;    ///< state time at which `cost` became active
  std::vector<double> parameters;  ///< BehaviorLibrary::parameter_dim values
};

}  // namespace hmpc
