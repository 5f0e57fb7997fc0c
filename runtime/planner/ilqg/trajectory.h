// A state-control trajectory along the planning horizon.
#pragma once

#include <mujoco/mujoco.h>

#include <vector>

namespace hmpc {

/// knots states x_0..x_{T-1} and T-1 controls; knot-major, row-major arrays. ctrl has T rows, the last a
/// copy of the one before (the terminal knot's residual is evaluated with it). residual[T*nr] holds the
/// residual vector at every knot, cost[T] the scaled cost of every knot, qacc_warmstart[T*nv] the solver
/// warm start the rollout saw (so finite differences start from the same point). The cost machine's state at
/// every knot (the horizon may cross a transition): cost_index[T], entered_time[T], parameters[T*np], and the
/// mocap targets mocap_pos[T*3*nmocap], mocap_quat[T*4*nmocap], which alterations may move.
struct Trajectory {
  int knots = 0, nq = 0, nv = 0, na = 0, nu = 0, nr = 0, np = 0, nmocap = 0;
  std::vector<double> time, qpos, qvel, act, ctrl, residual, cost, qacc_warmstart;
  std::vector<int> cost_index;
  std::vector<double> entered_time, parameters, mocap_pos, mocap_quat;
  double total_cost = 0;
  bool diverged = false;  ///< MuJoCo reported an unstable simulation during the rollout

  void Allocate(const mjModel* m, int knot_count, int residual_dim, int parameter_dim);
  /// The first knot whose cost differs from the first knot's; 0 when the horizon stays in one cost.
  int FirstSwitchKnot() const;
};

}  // namespace hmpc
