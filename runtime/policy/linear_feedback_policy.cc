#include "runtime/policy/linear_feedback_policy.h"

#include <algorithm>

namespace hmpc {

void LinearFeedbackPolicy::Allocate(const mjModel* m, int knot_count) {
  knots = knot_count;
  nq = m->nq;
  nv = m->nv;
  na = m->na;
  nu = m->nu;
  ndx = 2 * nv + na;
  time.assign(knots, 0.0);
  qpos.assign(static_cast<size_t>(knots) * nq, 0.0);
  qvel.assign(static_cast<size_t>(knots) * nv, 0.0);
  act.assign(static_cast<size_t>(knots) * na, 0.0);
  ctrl.assign(static_cast<size_t>(knots) * nu, 0.0);
  feedback.assign(static_cast<size_t>(knots) * nu * ndx, 0.0);
  qpos_step.assign(static_cast<size_t>(std::max(knots - 1, 0)) * nv, 0.0);
}

void LinearFeedbackPolicy::Finalize(const mjModel* m) {
  for (int i = 0; i + 1 < knots; i++) {
    mj_differentiatePos(m, qpos_step.data() + i * nv, 1.0, qpos.data() + i * nq, qpos.data() + (i + 1) * nq);
  }
}

PolicyEvaluator::PolicyEvaluator(const mjModel* m)
    : model_(m),
      qpos_ref_(m->nq),
      qvel_ref_(m->nv),
      act_ref_(m->na),
      ctrl_ref_(m->nu),
      dx_(2 * m->nv + m->na) {}

void PolicyEvaluator::StateDifference(const double* qpos, const double* qvel, const double* act,
                                      const double* qpos_ref, const double* qvel_ref, const double* act_ref,
                                      double* dx) const {
  const int nv = model_->nv, na = model_->na;
  mj_differentiatePos(model_, dx, 1.0, qpos_ref, qpos);
  for (int j = 0; j < nv; j++) dx[nv + j] = qvel[j] - qvel_ref[j];
  for (int j = 0; j < na; j++) dx[2 * nv + j] = act[j] - act_ref[j];
}

namespace {

// The knots i and j = i + 1 around t and the fraction s of the way from i to j, clamped to the horizon (then
// j = i and s = 0). False for a policy without knots.
bool Bracket(const LinearFeedbackPolicy& p, double t, int* i, int* j, double* s) {
  if (p.knots <= 0) return false;
  *i = 0;
  *s = 0;
  if (p.knots > 1 && t >= p.time[p.knots - 1]) {
    *i = p.knots - 1;
  } else if (p.knots > 1 && t > p.time[0]) {
    *i = static_cast<int>(std::upper_bound(p.time.begin(), p.time.begin() + p.knots, t) - p.time.begin()) - 1;
    const double span = p.time[*i + 1] - p.time[*i];
    *s = span > 0 ? (t - p.time[*i]) / span : 0;
  }
  *j = std::min(*i + 1, p.knots - 1);
  return true;
}

}  // namespace

void PolicyEvaluator::ReferenceControl(const LinearFeedbackPolicy& p, double time, double* ctrl) const {
  const int nu = model_->nu;
  int i, j;
  double s;
  if (!Bracket(p, time, &i, &j, &s)) {
    std::fill(ctrl, ctrl + nu, 0.0);
    return;
  }
  for (int r = 0; r < nu; r++) ctrl[r] = (1 - s) * p.ctrl[i * nu + r] + s * p.ctrl[j * nu + r];
}

void PolicyEvaluator::Evaluate(const LinearFeedbackPolicy& p, double time, const double* qpos,
                               const double* qvel, const double* act, double* ctrl) {
  const int nu = model_->nu;
  int i, j;
  double s;
  if (!Bracket(p, time, &i, &j, &s)) {
    std::fill(ctrl, ctrl + nu, 0.0);
    return;
  }
  const int nq = p.nq, nv = p.nv, na = p.na, ndx = p.ndx;

  // Reference state at time t: qpos by integrating along the knot's tangent step, the rest linearly.
  std::copy(p.qpos.begin() + i * nq, p.qpos.begin() + (i + 1) * nq, qpos_ref_.begin());
  if (s > 0) mj_integratePos(model_, qpos_ref_.data(), p.qpos_step.data() + i * nv, s);
  for (int k = 0; k < nv; k++) qvel_ref_[k] = (1 - s) * p.qvel[i * nv + k] + s * p.qvel[j * nv + k];
  for (int k = 0; k < na; k++) act_ref_[k] = (1 - s) * p.act[i * na + k] + s * p.act[j * na + k];
  StateDifference(qpos, qvel, act, qpos_ref_.data(), qvel_ref_.data(), act_ref_.data(), dx_.data());

  const double* Ki = p.feedback.data() + static_cast<size_t>(i) * nu * ndx;
  const double* Kj = p.feedback.data() + static_cast<size_t>(j) * nu * ndx;
  for (int r = 0; r < nu; r++) {
    double u = (1 - s) * p.ctrl[i * nu + r] + s * p.ctrl[j * nu + r];
    double fi = 0, fj = 0;
    for (int c = 0; c < ndx; c++) {
      fi += Ki[r * ndx + c] * dx_[c];
      fj += Kj[r * ndx + c] * dx_[c];
    }
    u += (1 - s) * fi + s * fj;
    if (model_->actuator_ctrllimited[r]) {
      u = std::min(std::max(u, model_->actuator_ctrlrange[2 * r]), model_->actuator_ctrlrange[2 * r + 1]);
    }
    ctrl[r] = u;
  }
}

}  // namespace hmpc
