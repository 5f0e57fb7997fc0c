// A state-control trajectory along the planning horizon.
#pragma once

#include <mujoco/mujoco.h>

#include <vector>

namespace hmpc {

/// knots states x_0..x_{T-1} and T-1 controls; knot-major, row-major arrays. ctrl has T rows, the last a
/// copy of the one before (the terminal knot's residual is evaluated with it). residual[T*nr] holds the
/// residual vector at every knot, cost[T] the scaled cost of every knot, qacc_warmstart[T*nv] the solver
/// warm start the rollout saw (so finite differences start from the same point).
struct Trajectory {
  int knots = 0, nq = 0, nv = 0, na = 0, nu = 0, nr = 0;
  std::vector<double> time, qpos, qvel, act, ctrl, residual, cost, qacc_warmstart;
  double total_cost = 0;
  bool diverged = false;  ///< MuJoCo reported an unstable simulation during the rollout

  void Allocate(const mjModel* m, int knot_count, int residual_dim);
};

}  // namespace hmpc
