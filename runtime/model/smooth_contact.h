// The smooth planning contact model (seed, section III: planning dynamics "fast ... and smooth"): spring-damper
// forces between declared contact spheres of the robot and the ground plane, friction smoothed through zero
// slip, and joint limits as smooth penalty torques. The planning model computes them as passive forces with
// MuJoCo's collision detection and constraint solver off; the simulated robot keeps MuJoCo's own contacts.
#pragma once

#include <mujoco/mujoco.h>

#include <string>
#include <vector>

namespace hmpc {

/// Which contact model the planner's dynamics use.
enum class PlanningContacts {
  kMujoco,  ///< MuJoCo's collision detection and soft-constraint contacts (solref raised to contact_timeconst)
  kSmooth,  ///< SmoothContactModel, with the constraint solver off
};

/// "mujoco" or "smooth".
const char* PlanningContactsName(PlanningContacts contacts);
/// The choices PlanningContactsName gives; false for any other name.
bool PlanningContactsFromName(const std::string& name, PlanningContacts* contacts);

/// The force laws' constants; every force below is per contact sphere, with sp(x) = log(1 + e^x):
///
///   depth    d = radius - (centre_z - ground_height)       (metres; positive in the ground)
///   normal   n = k s sp(d / s) q(-a v_z)                     (Hunt-Crossley: damping scales with the spring)
///   friction f_t = -mu n v_t / sqrt(|v_t|^2 + v_s^2)        (smooth Coulomb: no stick-slip switch)
///
/// at the sphere's lowest point, whose velocity is v; q(y) = 0.1 sp((1 + y) / 0.1) is 1 + y smoothly held
/// above 0, so the ground never pulls. A limited hinge or slide joint past a range end by e = q - q_max (or
/// q_min - q) feels -/+ k_l s_l sp(e / s_l) q(a_l qdot) in the same way. Every force is smooth in the state.
struct SmoothContactParameters {
  double stiffness = 0;          ///< k, N/m
  double dissipation = 0;        ///< a, s/m: the damping is a n per m/s of approach
  double smoothing = 0;          ///< s, m: the width of contact onset
  double friction = 0;           ///< mu
  double slip_speed = 0;         ///< v_s, m/s: friction reaches 71 % of mu n at this slip speed
  double ground_height = 0;      ///< m: the ground plane z = ground_height
  double limit_stiffness = 0;    ///< k_l, N m/rad (N/m for a slide joint)
  double limit_dissipation = 0;  ///< a_l, s/rad
  double limit_smoothing = 0;    ///< s_l, rad
};

/// The robot's smooth planning contacts, as its planning description declares them.
struct SmoothContactModel {
  SmoothContactParameters parameters;
  /// Geoms of the robot that touch the ground: a sphere gives one contact sphere, a capsule one at each end.
  std::vector<std::string> geoms;
};

/// One contact sphere, in its body's frame.
struct ContactSphere {
  int body = 0;
  double pos[3] = {0, 0, 0};
  double radius = 0;
};

/// The contact spheres of `contacts` in `m` (a sphere geom's centre, a capsule's two end centres); false, and
/// which geom is missing or of a shape without a sphere (the allowed shapes listed), in `why`.
bool ContactSpheres(const mjModel* m, const SmoothContactModel& contacts, std::vector<ContactSphere>* spheres,
                    std::string* why);

/// Makes `m` a smooth-contact planning model: writes the parameters and spheres into its numeric field
/// kSmoothContactNumeric (which must have at least SmoothContactNumericSize(spheres) values), turns MuJoCo's contacts
/// and constraint solver off, and installs the passive-force callback that computes the forces for every
/// model carrying that field (models without it, such as the simulated robot's, are left alone).
void InstallSmoothContacts(mjModel* m, const SmoothContactParameters& parameters,
                           const std::vector<ContactSphere>& spheres);

/// Name and least size of the numeric field that carries a planning model's smooth contacts (so that copies of the
/// model carry them too, and the callback needs no registry).
constexpr const char* kSmoothContactNumeric = "hmpc_smooth_contact";
int SmoothContactNumericSize(int spheres);

/// True when `m` carries smooth contacts (InstallSmoothContacts ran on it or on the model it was copied from).
bool CarriesSmoothContacts(const mjModel* m);

/// The spheres a model carries (empty for a model without smooth contacts), and its parameters.
std::vector<ContactSphere> CarriedContactSpheres(const mjModel* m, SmoothContactParameters* parameters);

/// While one is open on a thread, the smooth contacts evaluated there are kept and reused for as long as the
/// same model and data stay at the same positions (the sphere Jacobians and springs) and velocities (the
/// forces and slopes). Open one around work that changes neither the model nor mjData between the forward pass
/// and what follows it: a step, a differentiation, a rollout.
class SmoothContactReuse {
 public:
  SmoothContactReuse();
  ~SmoothContactReuse();
  SmoothContactReuse(const SmoothContactReuse&) = delete;
  SmoothContactReuse& operator=(const SmoothContactReuse&) = delete;
};

/// Adds the smooth contact and joint-limit forces of `m` at the positions and velocities of `d` to `qfrc`
/// (nv values): what the passive callback adds to qfrc_passive. Needs d's position stage (xpos, xmat).
/// Returns the number of spheres in or near the ground. Does nothing for a model without smooth contacts.
int AddSmoothContactForces(const mjModel* m, mjData* d, double* qfrc);

/// The implicit step's terms (runtime/model/planning_dynamics.h): adds P = -(h D + h^2 K) to W (nv x nv,
/// row-major) and h^2 K v to rhs (nv), D and K the velocity and position
/// Jacobians of the smooth contact and joint-limit forces at d's state. Does nothing for a model without
/// smooth contacts.
void AddSmoothContactImplicitTerms(const mjModel* m, mjData* d, double h, double* W, double* rhs);

/// Adds h^2 K v - P dv0 to `out` (nv), with the same K and P at d's state: the smooth contacts' part of the
/// implicit step's residual h f + h^2 K v - W dv0, which a differentiation evaluates at a perturbed state to
/// take one Newton step from the nominal's dv0 without forming and factoring that state's W.
void AddSmoothContactNewtonResidual(const mjModel* m, mjData* d, double h, const double* dv0, double* out);

/// Adds the smooth contacts' and joint limits' parts of two velocity Jacobians at d's state (nv x nv,
/// row-major): d/dqvel of that Newton residual (with dv0 held) to `dresidual`, and d/dqvel of the forces to
/// `dforce`. Each sphere's 3 x 3 blocks come from central differences of its force law in its point's velocity
/// (a few flops each, no forward pass), mapped through the point's Jacobian; a limit's from its own law.
void AddSmoothContactVelocityJacobians(const mjModel* m, mjData* d, double h, const double* dv0, double* dresidual,
                                       double* dforce);

}  // namespace hmpc
