#include "runtime/model/planning_dynamics.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "runtime/model/smooth_contact.h"

namespace hmpc {
namespace {

// In-place LU factorization with partial pivoting of the n x n row-major W (the implicit step's matrix, not
// symmetric: friction couples the tangential force to the normal one); pivot[i] is the row swapped into row i.
void LuFactor(mjtNum* W, int n, int* pivot) {
  for (int k = 0; k < n; k++) {
    int best = k;
    for (int i = k + 1; i < n; i++) {
      if (std::fabs(W[i * n + k]) > std::fabs(W[best * n + k])) best = i;
    }
    pivot[k] = best;
    if (best != k) {
      for (int j = 0; j < n; j++) std::swap(W[k * n + j], W[best * n + j]);
    }
    // M plus a positive semi-definite damping part is never singular; the floor only guards against NaN.
    const mjtNum diagonal = std::fabs(W[k * n + k]) > mjMINVAL ? W[k * n + k] : mjMINVAL;
    for (int i = k + 1; i < n; i++) {
      const mjtNum factor = W[i * n + k] / diagonal;
      W[i * n + k] = factor;
      for (int j = k + 1; j < n; j++) W[i * n + j] -= factor * W[k * n + j];
    }
  }
}

// Solves LU x = b in place (x holds b on entry).
void LuSolve(const mjtNum* LU, const int* pivot, int n, mjtNum* x) {
  for (int k = 0; k < n; k++) {
    if (pivot[k] != k) std::swap(x[k], x[pivot[k]]);
  }
  for (int i = 1; i < n; i++) {
    for (int j = 0; j < i; j++) x[i] -= LU[i * n + j] * x[j];
  }
  for (int i = n - 1; i >= 0; i--) {
    for (int j = i + 1; j < n; j++) x[i] -= LU[i * n + j] * x[j];
    const mjtNum diagonal = std::fabs(LU[i * n + i]) > mjMINVAL ? LU[i * n + i] : mjMINVAL;
    x[i] /= diagonal;
  }
}

// Where the Jacobians' columns and rows of one perturbation go.
struct Outputs {
  double* A;
  double* B;
  double* C;
  double* D;
};

// The nominal's results and the scratch of one differentiation, on mjData's stack.
struct Scratch {
  mjtNum *qpos, *qvel, *ctrl;          // the state differentiated
  mjtNum *next_qpos, *next_qvel;       // the nominal's next state
  mjtNum *sensor;                      // the nominal's sensors
  mjtNum *plus_qpos, *plus_qvel, *plus_sensor;    // a perturbed step (the + side)
  mjtNum *minus_qpos, *minus_qvel, *minus_sensor;  // the - side (centered differences)
  mjtNum *dq;                          // tangent difference of two positions
  mjtNum *W;                           // the nominal's implicit-step matrix, factored (LU)
  int *pivot;                          // its row exchanges
  mjtNum *dv;                          // the nominal's velocity change
  mjtNum *residual;                    // a perturbed state's implicit-step residual
  double time;
};

bool FixedGainActuators(const mjModel* m) {
  for (int i = 0; i < m->nu; i++) {
    if (m->actuator_dyntype[i] != mjDYN_NONE || m->actuator_gaintype[i] != mjGAIN_FIXED) return false;
  }
  return true;
}

void Restore(const mjModel* m, mjData* d, const Scratch& s) {
  mju_copy(d->qpos, s.qpos, m->nq);
  mju_copy(d->qvel, s.qvel, m->nv);
  mju_copy(d->ctrl, s.ctrl, m->nu);
  d->time = s.time;
}

// The forward pass resumed after `skip` (mjSTAGE_NONE: all of it), then the implicit step as one Newton step
// from the nominal's: dv = dv0 + W0^-1 (h f + h^2 K v - W dv0) at the perturbed state, exact to first order in
// the perturbation without forming and factoring the perturbed W. Keeps the sensors and the next state in the
// + (side > 0) or - buffers of `s`.
void PerturbedStep(const mjModel* m, mjData* d, const Scratch& s, int skip, int side) {
  mjtNum* qpos = side > 0 ? s.plus_qpos : s.minus_qpos;
  mjtNum* qvel = side > 0 ? s.plus_qvel : s.minus_qvel;
  mjtNum* sensor = side > 0 ? s.plus_sensor : s.minus_sensor;
  const int nv = m->nv;
  const double h = m->opt.timestep;
  mj_forwardSkip(m, d, skip, 0);
  mju_copy(sensor, d->sensordata, m->nsensordata);
  mj_mulM(m, d, s.residual, s.dv);
  for (int k = 0; k < nv; k++) s.residual[k] = h * d->qfrc_smooth[k] - s.residual[k] - h * m->dof_damping[k] * s.dv[k];
  AddSmoothContactNewtonResidual(m, d, h, s.dv, s.residual);
  LuSolve(s.W, s.pivot, nv, s.residual);
  for (int k = 0; k < nv; k++) qvel[k] = d->qvel[k] + s.dv[k] + s.residual[k];
  mju_copy(qpos, d->qpos, m->nq);
  mj_integratePos(m, qpos, qvel, h);
}

// The implicit step's matrix W = M + h diag(damping) + P at d's forward pass, and its right-hand side.
void ImplicitSystem(const mjModel* m, mjData* d, mjtNum* W, mjtNum* rhs) {
  const int nv = m->nv;
  const double h = m->opt.timestep;
  mj_fullM(m, W, d->qM);
  mju_scl(rhs, d->qfrc_smooth, h, nv);  // h f: with no constraints, M qacc = qfrc_smooth
  for (int k = 0; k < nv; k++) W[k * nv + k] += h * m->dof_damping[k];
  AddSmoothContactImplicitTerms(m, d, h, W, rhs);
}

// Column `col` of the state (or control) Jacobians from the + and - steps (or the nominal's, forward
// differences), `width` the total columns of that Jacobian.
void WriteColumn(const mjModel* m, const Scratch& s, bool centered, double eps, int col, int width, double* jac_state,
                 double* jac_sensor) {
  const int nv = m->nv, ns = m->nsensordata;
  const mjtNum* base_qpos = centered ? s.minus_qpos : s.next_qpos;
  const mjtNum* base_qvel = centered ? s.minus_qvel : s.next_qvel;
  const mjtNum* base_sensor = centered ? s.minus_sensor : s.sensor;
  const double scale = 1 / (centered ? 2 * eps : eps);
  if (jac_state) {
    mj_differentiatePos(m, s.dq, 1, base_qpos, s.plus_qpos);
    for (int r = 0; r < nv; r++) jac_state[r * width + col] = s.dq[r] * scale;
    for (int r = 0; r < nv; r++) jac_state[(nv + r) * width + col] = (s.plus_qvel[r] - base_qvel[r]) * scale;
  }
  if (jac_sensor) {
    for (int r = 0; r < ns; r++) jac_sensor[r * width + col] = (s.plus_sensor[r] - base_sensor[r]) * scale;
  }
}

void SmoothTransitionDerivatives(const mjModel* m, mjData* d, double eps, bool centered, const Outputs& out) {
  const int nq = m->nq, nv = m->nv, nu = m->nu, ns = m->nsensordata, ndx = 2 * nv;
  mjMARKSTACK;
  Scratch s;
  s.qpos = mj_stackAlloc(d, nq);
  s.qvel = mj_stackAlloc(d, nv);
  s.ctrl = mj_stackAlloc(d, nu);
  s.next_qpos = mj_stackAlloc(d, nq);
  s.next_qvel = mj_stackAlloc(d, nv);
  s.sensor = mj_stackAlloc(d, ns);
  s.plus_qpos = mj_stackAlloc(d, nq);
  s.plus_qvel = mj_stackAlloc(d, nv);
  s.plus_sensor = mj_stackAlloc(d, ns);
  s.minus_qpos = mj_stackAlloc(d, nq);
  s.minus_qvel = mj_stackAlloc(d, nv);
  s.minus_sensor = mj_stackAlloc(d, ns);
  s.dq = mj_stackAlloc(d, nv);
  s.W = mj_stackAlloc(d, nv * nv);
  s.pivot = reinterpret_cast<int*>(mj_stackAlloc(d, nv));
  s.dv = mj_stackAlloc(d, nv);
  s.residual = mj_stackAlloc(d, nv);
  mju_copy(s.qpos, d->qpos, nq);
  mju_copy(s.qvel, d->qvel, nv);
  mju_copy(s.ctrl, d->ctrl, nu);
  s.time = d->time;

  // The nominal step, as SmoothImplicitEuler takes it.
  mj_forward(m, d);
  mju_copy(s.sensor, d->sensordata, ns);
  ImplicitSystem(m, d, s.W, s.residual);
  LuFactor(s.W, nv, s.pivot);
  mju_copy(s.dv, s.residual, nv);
  LuSolve(s.W, s.pivot, nv, s.dv);
  for (int k = 0; k < nv; k++) s.next_qvel[k] = s.qvel[k] + s.dv[k];
  mju_copy(s.next_qpos, s.qpos, nq);
  mj_integratePos(m, s.next_qpos, s.next_qvel, m->opt.timestep);

  // Positions: the whole forward pass.
  if (out.A || out.C) {
    for (int i = 0; i < nv; i++) {
      for (int side = 1; side >= (centered ? -1 : 1); side -= 2) {
        mju_zero(s.dq, nv);
        s.dq[i] = side * eps;
        mju_copy(d->qpos, s.qpos, nq);
        mj_integratePos(m, d->qpos, s.dq, 1);
        PerturbedStep(m, d, s, mjSTAGE_NONE, side);
        Restore(m, d, s);
      }
      WriteColumn(m, s, centered, eps, i, ndx, out.A, out.C);
    }
    // Velocities: the position stage is unchanged (restored to the nominal's).
    mj_fwdPosition(m, d);
    for (int i = 0; i < nv; i++) {
      for (int side = 1; side >= (centered ? -1 : 1); side -= 2) {
        d->qvel[i] = s.qvel[i] + side * eps;
        PerturbedStep(m, d, s, mjSTAGE_POS, side);
        Restore(m, d, s);
      }
      WriteColumn(m, s, centered, eps, nv + i, ndx, out.A, out.C);
    }
  }

  // Controls: the position and velocity stages are unchanged; the sensors are differenced, the step's
  // Jacobian is closed-form where the actuators allow it.
  const bool closed_form = FixedGainActuators(m);
  if (out.B || out.D) {
    mj_forwardSkip(m, d, mjSTAGE_POS, 1);
    for (int i = 0; i < nu; i++) {
      // A control at the top of its range is differenced downwards (the clamp would hide the + side).
      const double* range = m->actuator_ctrlrange + 2 * i;
      const bool at_top = m->actuator_ctrllimited[i] && s.ctrl[i] + eps > range[1];
      const bool two_sided = centered && !at_top && !(m->actuator_ctrllimited[i] && s.ctrl[i] - eps < range[0]);
      const double step = at_top ? -eps : eps;
      for (int side = 1; side >= (two_sided ? -1 : 1); side -= 2) {
        d->ctrl[i] = s.ctrl[i] + side * step;
        if (closed_form || !out.B) {
          mj_forwardSkip(m, d, mjSTAGE_VEL, 0);
          mju_copy(side > 0 ? s.plus_sensor : s.minus_sensor, d->sensordata, ns);
        } else {
          PerturbedStep(m, d, s, mjSTAGE_VEL, side);
        }
        Restore(m, d, s);
      }
      WriteColumn(m, s, two_sided, step, i, nu, closed_form ? nullptr : out.B, out.D);
    }
  }
  mj_forwardSkip(m, d, mjSTAGE_VEL, 0);
  if (out.B && closed_form) {
    // dv/du = h W^-1 (moment' gain), dq/du = h dv/du (the positions integrate the new velocities).
    const double h = m->opt.timestep;
    for (int i = 0; i < nu; i++) {
      const double gain = m->actuator_gainprm[i * mjNGAIN];
      for (int k = 0; k < nv; k++) s.residual[k] = h * gain * d->actuator_moment[i * nv + k];
      mju_copy(s.dq, s.residual, nv);
      LuSolve(s.W, s.pivot, nv, s.dq);
      for (int r = 0; r < nv; r++) {
        out.B[r * nu + i] = h * s.dq[r];
        out.B[(nv + r) * nu + i] = s.dq[r];
      }
    }
  }
  mjFREESTACK;
}

}  // namespace

void SmoothImplicitEuler(const mjModel* m, mjData* d) {
  const int nv = m->nv;
  mjMARKSTACK;
  mjtNum* W = mj_stackAlloc(d, nv * nv);
  mjtNum* rhs = mj_stackAlloc(d, nv);
  int* pivot = reinterpret_cast<int*>(mj_stackAlloc(d, nv));
  ImplicitSystem(m, d, W, rhs);
  LuFactor(W, nv, pivot);
  LuSolve(W, pivot, nv, rhs);
  mju_addTo(d->qvel, rhs, nv);
  mj_integratePos(m, d->qpos, d->qvel, m->opt.timestep);
  d->time += m->opt.timestep;
  mjFREESTACK;
}

void PlanningStep(const mjModel* m, mjData* d) {
  if (!CarriesSmoothContacts(m)) {
    mj_step(m, d);
    return;
  }
  mj_checkPos(m, d);
  mj_checkVel(m, d);
  mj_forward(m, d);
  mj_checkAcc(m, d);
  SmoothImplicitEuler(m, d);
}

void IntegrateAfterForward(const mjModel* m, mjData* d) {
  if (CarriesSmoothContacts(m)) {
    SmoothImplicitEuler(m, d);
    return;
  }
  // MuJoCo 2.2 exports no implicit integration step alone, so the implicit integrator takes a whole mj_step
  // (the same forward pass again, then its integration).
  switch (m->opt.integrator) {
    case mjINT_EULER: mj_Euler(m, d); break;
    case mjINT_RK4: mj_RungeKutta(m, d, 4); break;
    default: mj_step(m, d); break;
  }
}

void PlanningTransitionDerivatives(const mjModel* m, mjData* d, double eps, bool centered, double* A, double* B,
                                   double* C, double* D) {
  if (!CarriesSmoothContacts(m)) {
    mjd_transitionFD(m, d, eps, centered, A, B, C, D);
    return;
  }
  SmoothTransitionDerivatives(m, d, eps, centered, Outputs{A, B, C, D});
}

}  // namespace hmpc
