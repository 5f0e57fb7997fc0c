// The time-varying linear feedback law that the planner hands to the 1 kHz controller.
#pragma once

#include <mujoco/mujoco.h>

#include <cstdint>
#include <vector>

namespace hmpc {

/// u(t, x) = clamp(u_ref(t) + K(t) (x (-) x_ref(t))), with (-) the tangent-space difference
/// [qpos (-) qpos_ref (mj_differentiatePos, so free-joint quaternions are handled), qvel - qvel_ref,
/// act - act_ref], and u_ref, x_ref, K interpolated linearly in time between knots.
/// Before the first knot the first knot's law holds; past the last knot the last knot's law holds (reference
/// state, control and gains frozen there), so the law is defined for every time.
/// Layout (all row-major, knot-major): time[K], qpos[K*nq], qvel[K*nv], act[K*na], ctrl[K*nu],
/// feedback[K*nu*ndx] with ndx = 2*nv + na, and qpos_step[(K-1)*nv] = qpos[i+1] (-) qpos[i].
struct LinearFeedbackPolicy {
  int knots = 0;
  int nq = 0, nv = 0, na = 0, nu = 0, ndx = 0;
  std::vector<double> time, qpos, qvel, act, ctrl, feedback, qpos_step;
  double plan_time = 0;   ///< time of the state estimate it was planned from (time[0] may be later: plan-ahead)
  uint64_t sequence = 0;  ///< increases with every policy a planner publishes
  int cost_index = 0;     ///< the cost it was planned for

  /// Sizes every array for `knots` knots of model `m` (the only allocation a policy makes).
  void Allocate(const mjModel* m, int knots);
  /// Computes qpos_step from qpos; call after filling the knots.
  void Finalize(const mjModel* m);
};

/// Evaluates a policy on a state without allocating or locking (the 1 kHz path). Holds its own scratch,
/// so one evaluator per thread.
class PolicyEvaluator {
 public:
  explicit PolicyEvaluator(const mjModel* m);

  /// Writes nu controls to `ctrl`, clamped to the model's control ranges. A policy with no knots gives zeros.
  void Evaluate(const LinearFeedbackPolicy& policy, double time, const double* qpos, const double* qvel,
                const double* act, double* ctrl);

  /// The interpolated reference control u_ref(t), without feedback or clamping (an open-loop warm start).
  void ReferenceControl(const LinearFeedbackPolicy& policy, double time, double* ctrl) const;

  /// The tangent-space state difference dx = x (-) x_ref (ndx values) used by Evaluate, for any pair of states.
  void StateDifference(const double* qpos, const double* qvel, const double* act, const double* qpos_ref,
                       const double* qvel_ref, const double* act_ref, double* dx) const;

 private:
  const mjModel* model_;
  std::vector<double> qpos_ref_, qvel_ref_, act_ref_, ctrl_ref_, dx_;
};

}  // namespace hmpc
