// The planner's dynamics: one step and its Jacobians, for either planning contact model. A planning model
// with MuJoCo's contacts steps with mj_step and differentiates with mjd_transitionFD; one with smooth contacts
// (runtime/model/smooth_contact.h) steps with a linearly implicit Euler step that treats the contact springs,
// dampers and friction implicitly (explicit Euler through stiff contact springs blows up at the planner's
// 10-40 ms steps) and differentiates that step, perturbing only what changes and taking the control Jacobian
// in closed form.
#pragma once

#include <mujoco/mujoco.h>

namespace hmpc {

/// One step of the planning model (mj_step's checks, forward pass and integration), the integrator chosen
/// by the contact model: mj_step for MuJoCo contacts, SmoothImplicitEuler for smooth ones.
void PlanningStep(const mjModel* m, mjData* d);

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
/// MuJoCo contacts: mjd_transitionFD itself. Smooth contacts: finite differences of the step with the forward
/// pass resumed after the stage a perturbation leaves unchanged (velocities skip the position stage, controls
/// the velocity stage), and B in closed form (h W^-1 times the actuators' force per unit control, for
/// fixed-gain actuators without dynamics; other actuators are differenced). `d` is left at its state with
/// the nominal's forward pass.
void PlanningTransitionDerivatives(const mjModel* m, mjData* d, double eps, bool centered, double* A, double* B,
                                   double* C, double* D);

}  // namespace hmpc
