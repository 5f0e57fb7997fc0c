// The cost as one planning iteration sees it: fixed for the whole iteration.
#pragma once

#include <vector>

namespace hmpc {

/// One immutable view of the cost per planning iteration, used by the rollout, the derivatives and the line
/// search alike, so that a weight change can never land half-way through an iteration.
struct CostSnapshot {
  int cost_index = 0;               ///< the active cost (index into BehaviorLibrary::costs)
  /// weights[c][k]: weight of term k of cost c, for every cost, since the planner's horizon may cross a
  /// transition into another cost.
  std::vector<std::vector<double>> weights;
  std::vector<double> parameters;   ///< BehaviorLibrary::parameter_dim values
  double cost_entered_time = 0;     ///< time at which the active cost was entered
};

}  // namespace hmpc
