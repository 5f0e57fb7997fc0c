// The run-time cost machine (Algorithm II of the seed): every control cycle, the active cost's transitions are
// tried in the order declared on the current state; the first that fires switches the cost, with its
// alterations applied at the same moment.
#pragma once

#include <mujoco/mujoco.h>

#include <memory>
#include <string>
#include <vector>

#include "runtime/cost/behavior_library.h"
#include "runtime/cost/cost_state.h"
#include "runtime/model/robot_models.h"
#include "runtime/model/state.h"

namespace hmpc {

/// One change of the active cost, as recorded.
struct CostSwitch {
  double time = 0;      ///< state time of the cycle that switched
  int from = 0;
  int to = 0;
  int transition = -1;  ///< global transition index; -1 for the operator's switch
  std::string reason;   ///< "transition 2 of 'stand': l2(...) below 0.1 (0.08)", or "operator"
};

class CostMachine {
 public:
  /// Null and why when the library's objects do not resolve in `planning_model` (which must outlive this).
  static std::unique_ptr<CostMachine> Create(const mjModel* planning_model, const BehaviorLibrary& library,
                                             std::string* error);

  /// Tries the transitions of cost_state->cost on `state`, in order; `weights` are that cost's term weights
  /// (one a term), which enable the transitions declared `enabled_by` a term. When one fires: applies its
  /// alterations (to cost_state->parameters and to state->mocap_pos / mocap_quat), switches the cost, sets
  /// entered_time to the state's time, fills `event`, and returns true. Otherwise changes nothing and returns false.
  bool Step(State* state, CostState* cost_state, const double* weights, CostSwitch* event);

 private:
  CostMachine(const mjModel* m, const BehaviorLibrary& library, std::vector<int> ids);

  const mjModel* model_;
  const BehaviorLibrary& library_;
  std::vector<int> ids_;
  UniqueData data_;
  std::vector<double> condition_;
};

}  // namespace hmpc
