#include "runtime/model/planning_dynamics.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "runtime/model/smooth_contact.h"

// Exported by MuJoCo 2.2's library, not declared in its public header: d->qDeriv (sparse, D_rowadr /
// D_colind) = d (qfrc_actuator + qfrc_passive - qfrc_bias) / d qvel at d's forward pass, analytically. The
// passive callback's forces (the smooth contacts) are not in it.
extern "C" void mjd_smooth_vel(const mjModel* m, mjData* d);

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
  mjtNum *qacc;                        // the nominal's accelerations (analytic columns)
  mjtNum *dv_dqvel;                    // row i: d dv / d qvel_i (analytic columns)
  mjtNum *qacc_dqvel;                  // row i: d qacc / d qvel_i
  mjtNum *qacc_dctrl;                  // row i: d qacc / d ctrl_i
  double time;
};

bool FixedGainActuators(const mjModel* m) {
  for (int i = 0; i < m->nu; i++) {
    if (m->actuator_dyntype[i] != mjDYN_NONE || m->actuator_gaintype[i] != mjGAIN_FIXED) return false;
  }
  return true;
}

}  // namespace

bool SmoothDerivativesAnalytic(const mjModel* m) {
  if (m->na != 0 || m->ntendon != 0 || !FixedGainActuators(m) || m->opt.density != 0 || m->opt.viscosity != 0) {
    return false;
  }
  return m->nsensor == 1 && m->sensor_type[0] == mjSENS_USER && m->sensor_needstage[0] == mjSTAGE_ACC;
}

namespace {

// MuJoCo 2.2 builds qDeriv's sparsity (D_rownnz, D_rowadr, D_colind in mjData) only inside its implicit
// integrator; mjd_smooth_vel needs it. It is MuJoCo's own pattern: dof pairs on one kinematic chain (one an
// ancestor of the other), columns ascending. False when it does not fit nD.
bool EnsureDerivativePattern(const mjModel* m, mjData* d) {
  const int nv = m->nv;
  if (nv == 0 || d->D_rownnz[0] > 0) return true;
  int adr = 0;
  for (int i = 0; i < nv; i++) {
    d->D_rowadr[i] = adr;
    int n = 0;
    for (int j = 0; j < nv; j++) {
      bool related = false;
      for (int a = i; a >= 0 && !related; a = m->dof_parentid[a]) related = a == j;
      for (int a = j; a >= 0 && !related; a = m->dof_parentid[a]) related = a == i;
      if (!related) continue;
      if (adr + n >= m->nD) {
        d->D_rownnz[0] = 0;
        return false;
      }
      d->D_colind[adr + n++] = j;
    }
    d->D_rownnz[i] = n;
    adr += n;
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

// How control i is differenced: a control at the top of its range downwards (the clamp would hide the +
// side), and on both sides only where centered differences are asked for and both stay in range.
struct ControlDifference {
  double step;
  bool two_sided;
};

ControlDifference ControlDifferenceAt(const mjModel* m, const Scratch& s, int i, double eps, bool centered) {
  const double* range = m->actuator_ctrlrange + 2 * i;
  const bool limited = m->actuator_ctrllimited[i];
  const bool at_top = limited && s.ctrl[i] + eps > range[1];
  return {at_top ? -eps : eps, centered && !at_top && !(limited && s.ctrl[i] - eps < range[0])};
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

// The analytic columns' ingredients at the nominal's forward pass (d there, W factored, dv solved): with
// f = qfrc_smooth and R = h f + h^2 K v - W dv0 the implicit step's Newton residual,
//   d dv / d qvel   = W^-1 dR/dqvel         (dR/dqvel = h mjd_smooth_vel + the contacts' and limits' parts)
//   d qacc / d qvel = M^-1 df/dqvel,        d qacc / d ctrl = M^-1 moment' gain,
// each stored by rows (row i: the derivative along coordinate i).
void AnalyticIngredients(const mjModel* m, mjData* d, const Scratch& s) {
  const int nv = m->nv, nu = m->nu;
  const double h = m->opt.timestep;
  mjMARKSTACK;
  mjtNum* dresidual = mj_stackAlloc(d, nv * nv);
  mjtNum* dforce = mj_stackAlloc(d, nv * nv);
  mju_zero(dforce, nv * nv);
  mjd_smooth_vel(m, d);
  for (int r = 0; r < nv; r++) {
    for (int k = 0; k < d->D_rownnz[r]; k++) {
      const int adr = d->D_rowadr[r] + k;
      dforce[r * nv + d->D_colind[adr]] = d->qDeriv[adr];
    }
  }
  mju_scl(dresidual, dforce, h, nv * nv);
  AddSmoothContactVelocityJacobians(m, d, h, s.dv, dresidual, dforce);
  mju_transpose(s.dv_dqvel, dresidual, nv, nv);
  for (int i = 0; i < nv; i++) LuSolve(s.W, s.pivot, nv, s.dv_dqvel + i * nv);
  mju_transpose(dresidual, dforce, nv, nv);
  mj_solveM(m, d, s.qacc_dqvel, dresidual, nv);
  for (int i = 0; i < nu; i++) mju_scl(dresidual + i * nv, d->actuator_moment + i * nv, m->actuator_gainprm[i * mjNGAIN], nv);
  mj_solveM(m, d, s.qacc_dctrl, dresidual, nu);
  mju_copy(s.qacc, d->qacc, nv);
  mjFREESTACK;
}

// The sensors at d's positions with velocities and controls already set and accelerations qacc0 + scale *
// direction: the velocity-dependent kinematics again, then the acceleration-stage sensors (the residual).
void SensorsAtLinearizedAcceleration(const mjModel* m, mjData* d, const Scratch& s, const mjtNum* direction,
                                     double scale, mjtNum* sensor) {
  mju_addScl(d->qacc, s.qacc, direction, scale, m->nv);
  mj_comVel(m, d);
  mj_sensorAcc(m, d);
  mju_copy(sensor, d->sensordata, m->nsensordata);
}

void SmoothTransitionDerivatives(const mjModel* m, mjData* d, double eps, bool centered, const Outputs& out) {
  const SmoothContactReuse reuse;  // the velocity and control columns keep the nominal's positions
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
  const bool analytic = SmoothDerivativesAnalytic(m) && EnsureDerivativePattern(m, d);
  if (analytic) {
    s.qacc = mj_stackAlloc(d, nv);
    s.dv_dqvel = mj_stackAlloc(d, nv * nv);
    s.qacc_dqvel = mj_stackAlloc(d, nv * nv);
    s.qacc_dctrl = mj_stackAlloc(d, nu * nv);
  }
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
  if (analytic && (out.A || out.B || out.C || out.D)) AnalyticIngredients(m, d, s);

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
    if (analytic) {
      // The next state along d dv / d qvel (a change of qvel_i carries through: dv' = e_i + d dv/d qvel_i),
      // the positions through the integration itself; the sensors at the linearized accelerations.
      const double h = m->opt.timestep;
      for (int i = 0; i < nv; i++) {
        for (int side = 1; side >= (centered ? -1 : 1); side -= 2) {
          mjtNum* qvel = side > 0 ? s.plus_qvel : s.minus_qvel;
          mjtNum* qpos = side > 0 ? s.plus_qpos : s.minus_qpos;
          mju_addScl(qvel, s.next_qvel, s.dv_dqvel + i * nv, side * eps, nv);
          qvel[i] += side * eps;
          mju_copy(qpos, s.qpos, nq);
          mj_integratePos(m, qpos, qvel, h);
          if (out.C) {
            d->qvel[i] = s.qvel[i] + side * eps;
            SensorsAtLinearizedAcceleration(m, d, s, s.qacc_dqvel + i * nv, side * eps,
                                            side > 0 ? s.plus_sensor : s.minus_sensor);
            Restore(m, d, s);
          }
        }
        WriteColumn(m, s, centered, eps, nv + i, ndx, out.A, out.C);
      }
    }
    for (int i = 0; i < (analytic ? 0 : nv); i++) {
      for (int side = 1; side >= (centered ? -1 : 1); side -= 2) {
        d->qvel[i] = s.qvel[i] + side * eps;
        PerturbedStep(m, d, s, mjSTAGE_POS, side);
        Restore(m, d, s);
      }
      WriteColumn(m, s, centered, eps, nv + i, ndx, out.A, out.C);
    }
  }

  // Controls: the position and velocity stages are unchanged; the sensors are differenced (analytic: at the
  // linearized accelerations), the step's Jacobian is closed-form where the actuators allow it.
  const bool closed_form = FixedGainActuators(m);
  if (analytic ? out.D != nullptr : (out.B || out.D)) {
    if (analytic) {
      mj_comVel(m, d);  // the nominal's velocity kinematics again, after the velocity columns
    } else {
      mj_forwardSkip(m, d, mjSTAGE_POS, 1);
    }
    for (int i = 0; i < nu; i++) {
      const ControlDifference c = ControlDifferenceAt(m, s, i, eps, centered);
      for (int side = 1; side >= (c.two_sided ? -1 : 1); side -= 2) {
        d->ctrl[i] = s.ctrl[i] + side * c.step;
        mjtNum* sensor = side > 0 ? s.plus_sensor : s.minus_sensor;
        if (analytic) {
          mju_addScl(d->qacc, s.qacc, s.qacc_dctrl + i * nv, side * c.step, nv);
          mj_sensorAcc(m, d);
          mju_copy(sensor, d->sensordata, ns);
        } else if (closed_form || !out.B) {
          mj_forwardSkip(m, d, mjSTAGE_VEL, 0);
          mju_copy(sensor, d->sensordata, ns);
        } else {
          PerturbedStep(m, d, s, mjSTAGE_VEL, side);
        }
        Restore(m, d, s);
      }
      WriteColumn(m, s, c.two_sided, c.step, i, nu, closed_form ? nullptr : out.B, out.D);
    }
  }
  if (analytic) {
    // Back to the nominal's forward pass: the velocity kinematics, qacc and the sensors were overwritten.
    mj_comVel(m, d);
    mju_copy(d->qacc, s.qacc, nv);
    mj_sensorAcc(m, d);
  } else {
    mj_forwardSkip(m, d, mjSTAGE_VEL, 0);
  }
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

void PlanningStep(const mjModel* m, mjData* d, StepSensors sensors) {
  const bool smooth = CarriesSmoothContacts(m);
  if (!smooth && (sensors == StepSensors::kCompute || m->opt.integrator == mjINT_IMPLICIT)) {
    mj_step(m, d);
    return;
  }
  const SmoothContactReuse reuse;  // the implicit step's terms at the forward pass's state
  mj_checkPos(m, d);
  mj_checkVel(m, d);
  mj_forwardSkip(m, d, mjSTAGE_NONE, sensors == StepSensors::kSkip ? 1 : 0);
  mj_checkAcc(m, d);
  IntegrateAfterForward(m, d);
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
