// The planner's dynamics: one step and its Jacobians, for either planning contact model. A planning model
// with MuJoCo's contacts steps with mj_step and differentiates with mjd_transitionFD; one with smooth contacts
// (runtime/model/smooth_contact.h) steps with a linearly implicit Euler step that treats the contact springs,
// dampers and friction implicitly (explicit Euler through stiff contact springs blows up at the planner's
// 10-40 ms steps) and differentiates that step, perturbing only what changes and taking the control Jacobian
// in closed form.
#pragma once

#include <mujoco/mujoco.h>

namespace hmpc {

/// Whether a step computes its forward pass's sensors (the behavior's residual): a rollout reads them at its
/// knots only, a prediction never.
enum class StepSensors { kCompute, kSkip };

/// One step of the planning model (mj_step's checks, forward pass and integration), the integrator chosen
/// by the contact model: mj_step for MuJoCo contacts, SmoothImplicitEuler for smooth ones.
void PlanningStep(const mjModel* m, mjData* d, StepSensors sensors = StepSensors::kCompute);

/// The integration half of PlanningStep, after a forward pass (mj_forward) already run on `d`.
void IntegrateAfterForward(const mjModel* m, mjData* d);

/// The linearly implicit Euler step of a smooth-contact model after mj_forward: with f = M qacc (every force
/// of the forward pass), D and K the velocity and position Jacobians of the contact, friction, joint-limit and
/// joint-damping forces,
///
///   (M - h D - h^2 K) dv = h (f + h K v),    qvel += dv,    qpos = qpos (+) h qvel
///
/// which is exact for linear springs and dampers and stable for any stiffness. Needs na = 0.
void SmoothImplicitEuler(const mjModel* m, mjData* d);

/// The Jacobians of one PlanningStep at `d`'s state, in mjd_transitionFD's layout and tangent space (A:
/// (2 nv) x (2 nv), B: (2 nv) x nu, C: nsensordata x (2 nv), D: nsensordata x nu, row-major; any may be null).
/// MuJoCo contacts: mjd_transitionFD itself. Smooth contacts: the position columns by finite differences of
/// the step (each perturbed step one Newton step from the nominal's, exact to first order); B in closed form
/// (h W^-1 times the actuators' force per unit control); the velocity columns of A from the nominal's own
/// derivatives (W^-1 times mjd_smooth_vel and the contact laws' velocity Jacobians), and the sensors' velocity
/// and control columns by re-evaluating only the sensors at the linearized accelerations, where
/// SmoothDerivativesAnalytic(m); otherwise by finite differences with the forward pass resumed after the
/// stage a perturbation leaves unchanged. `d` is left at its state with the nominal's forward pass.
void PlanningTransitionDerivatives(const mjModel* m, mjData* d, double eps, bool centered, double* A, double* B,
                                   double* C, double* D);

/// Whether a smooth-contact model's velocity and control columns come from the nominal's derivatives: every
/// force's velocity dependence is in mjd_smooth_vel or the smooth contact laws (no fluid drag, no tendons, no
/// actuator dynamics), the actuators are linear in their controls (fixed gain), and the only sensor is the
/// behavior's residual, which reads positions, velocities, accelerations and controls, never forces
/// (runtime/cost/residual_sensor.h; the model has no other sensor for it to read).
bool SmoothDerivativesAnalytic(const mjModel* m);

}  // namespace hmpc
