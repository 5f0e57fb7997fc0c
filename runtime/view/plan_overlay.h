// The newest policy's plan drawn into a scene: the paths of the torso, the hands and the feet over its knots,
// and a translucent ghost of the robot at its last knot.
#pragma once

#include <mujoco/mujoco.h>

#include <vector>

#include "hmpc/lcmt_policy.hpp"
#include "runtime/cost/behavior_library.h"
#include "runtime/model/robot_models.h"

namespace hmpc {

class PlanOverlay {
 public:
  /// For `model` (which must outlive it): the bodies whose paths are drawn are those of these names it has
  /// (torso, hands, feet).
  explicit PlanOverlay(const mjModel* model);

  /// Takes a new policy's knots (ignored when its sizes are not the model's).
  void SetPolicy(const lcmt_policy& policy);

  /// Appends the paths (when `paths`) and the ghost (when `ghost`) to `scene`, as far as it has room; `option`
  /// decides the ghost's geoms.
  void AddTo(const mjvOption& option, bool paths, bool ghost, mjvScene* scene);

 private:
  const mjModel* model_;
  UniqueData data_;
  std::vector<int> bodies_;
  std::vector<double> paths_;  // knots x bodies x 3
  int knots_ = 0;
  std::vector<double> last_qpos_;
};

/// Marks the behavior's targets in `scene`: every position parameter (three values in metres: a goal, a foot
/// target, a look-at point, a hand target) as a small labelled sphere at its value in `parameters` (the
/// library's parameter vector).
void AddParameterTargets(const BehaviorLibrary& library, const std::vector<double>& parameters, mjvScene* scene);

}  // namespace hmpc
