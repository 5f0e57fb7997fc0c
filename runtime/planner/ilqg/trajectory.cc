#include "runtime/planner/ilqg/trajectory.h"

namespace hmpc {

void Trajectory::Allocate(const mjModel* m, int knot_count, int residual_dim, int parameter_dim) {
  knots = knot_count;
  nq = m->nq;
  nv = m->nv;
  na = m->na;
  nu = m->nu;
  nr = residual_dim;
  np = parameter_dim;
  nmocap = m->nmocap;
  const size_t T = knot_count;
  time.assign(T, 0.0);
  qpos.assign(T * nq, 0.0);
  qvel.assign(T * nv, 0.0);
  act.assign(T * na, 0.0);
  ctrl.assign(T * nu, 0.0);
  residual.assign(T * nr, 0.0);
  cost.assign(T, 0.0);
  qacc_warmstart.assign(T * nv, 0.0);
  cost_index.assign(T, 0);
  entered_time.assign(T, 0.0);
  parameters.assign(T * np, 0.0);
  mocap_pos.assign(T * 3 * nmocap, 0.0);
  mocap_quat.assign(T * 4 * nmocap, 0.0);
  total_cost = 0;
  diverged = false;
}

int Trajectory::FirstSwitchKnot() const {
  for (int i = 1; i < knots; i++) {
    if (cost_index[i] != cost_index[0]) return i;
  }
  return 0;
}

}  // namespace hmpc
