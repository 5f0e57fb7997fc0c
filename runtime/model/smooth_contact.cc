#include "runtime/model/smooth_contact.h"

#include <cmath>
#include <cstring>
#include <vector>

namespace hmpc {
namespace {

// The numeric field's layout: the parameters in SmoothContactParameters' order, the sphere count, then per
// sphere its body id, position in the body frame and radius.
constexpr int kParameterCount = 9;
constexpr int kSphereValues = 5;

// Spheres further than this many smoothing widths above the ground feel less than 1e-5 of k s: skipped.
constexpr double kCutoffWidths = 12;
// The width of q's smooth floor at zero force (see SmoothContactParameters).
constexpr double kFloorWidth = 0.1;

double Softplus(double x) { return x > 30 ? x : std::log1p(std::exp(x)); }
double Sigmoid(double x) { return 1 / (1 + std::exp(-x)); }

// q(y) = 0.1 sp((1 + y) / 0.1): 1 + y held smoothly above zero.
double Floor(double y) { return kFloorWidth * Softplus((1 + y) / kFloorWidth); }

int NumericId(const mjModel* m) {
  for (int i = 0; i < m->nnumeric; i++) {
    if (std::strcmp(m->names + m->name_numericadr[i], kSmoothContactNumeric) == 0) return i;
  }
  return -1;
}

const double* CarriedData(const mjModel* m) {
  const int id = NumericId(m);
  if (id < 0 || m->numeric_size[id] < kParameterCount + 1) return nullptr;
  const double* data = m->numeric_data + m->numeric_adr[id];
  const int spheres = static_cast<int>(data[kParameterCount]);
  return spheres >= 0 && m->numeric_size[id] >= SmoothContactNumericSize(spheres) ? data : nullptr;
}

SmoothContactParameters UnpackParameters(const double* data) {
  SmoothContactParameters p;
  p.stiffness = data[0];
  p.dissipation = data[1];
  p.smoothing = data[2];
  p.friction = data[3];
  p.slip_speed = data[4];
  p.ground_height = data[5];
  p.limit_stiffness = data[6];
  p.limit_dissipation = data[7];
  p.limit_smoothing = data[8];
  return p;
}

void PassiveCallback(const mjModel* m, mjData* d) { AddSmoothContactForces(m, d, d->qfrc_passive); }

}  // namespace

const char* PlanningContactsName(PlanningContacts contacts) {
  return contacts == PlanningContacts::kSmooth ? "smooth" : "mujoco";
}

bool PlanningContactsFromName(const std::string& name, PlanningContacts* contacts) {
  if (name == "mujoco") {
    *contacts = PlanningContacts::kMujoco;
  } else if (name == "smooth") {
    *contacts = PlanningContacts::kSmooth;
  } else {
    return false;
  }
  return true;
}

int SmoothContactNumericSize(int spheres) { return kParameterCount + 1 + kSphereValues * spheres; }

bool ContactSpheres(const mjModel* m, const SmoothContactModel& contacts, std::vector<ContactSphere>* spheres,
                    std::string* why) {
  spheres->clear();
  for (const std::string& name : contacts.geoms) {
    const int g = mj_name2id(m, mjOBJ_GEOM, name.c_str());
    if (g < 0) {
      *why = "the model has no geom named '" + name + "'";
      return false;
    }
    const int body = m->geom_bodyid[g];
    if (body == 0) {
      *why = "geom '" + name + "' belongs to the world, not to the robot";
      return false;
    }
    const double* pos = m->geom_pos + 3 * g;
    const double radius = m->geom_size[3 * g];
    if (m->geom_type[g] == mjGEOM_SPHERE) {
      ContactSphere s;
      s.body = body;
      std::memcpy(s.pos, pos, sizeof(s.pos));
      s.radius = radius;
      spheres->push_back(s);
    } else if (m->geom_type[g] == mjGEOM_CAPSULE) {
      // The capsule's axis is its frame's z axis; its half length is size[1].
      double axis[3];
      double mat[9];
      mju_quat2Mat(mat, m->geom_quat + 4 * g);
      for (int k = 0; k < 3; k++) axis[k] = mat[3 * k + 2] * m->geom_size[3 * g + 1];
      for (int end = -1; end <= 1; end += 2) {
        ContactSphere s;
        s.body = body;
        for (int k = 0; k < 3; k++) s.pos[k] = pos[k] + end * axis[k];
        s.radius = radius;
        spheres->push_back(s);
      }
    } else {
      *why = "geom '" + name + "' is neither a sphere nor a capsule (the shapes a contact sphere is made of)";
      return false;
    }
  }
  return true;
}

void InstallSmoothContacts(mjModel* m, const SmoothContactParameters& parameters,
                           const std::vector<ContactSphere>& spheres) {
  const int id = NumericId(m);
  if (id < 0 || m->numeric_size[id] < SmoothContactNumericSize(static_cast<int>(spheres.size()))) {
    mju_error("hmpc: the planning model has no smooth-contact field of the right size");
  }
  double* data = m->numeric_data + m->numeric_adr[id];
  const double values[kParameterCount] = {parameters.stiffness,       parameters.dissipation,
                                          parameters.smoothing,       parameters.friction,
                                          parameters.slip_speed,      parameters.ground_height,
                                          parameters.limit_stiffness, parameters.limit_dissipation,
                                          parameters.limit_smoothing};
  std::memcpy(data, values, sizeof(values));
  data[kParameterCount] = static_cast<double>(spheres.size());
  double* sphere = data + kParameterCount + 1;
  for (const ContactSphere& s : spheres) {
    sphere[0] = s.body;
    std::memcpy(sphere + 1, s.pos, sizeof(s.pos));
    sphere[4] = s.radius;
    sphere += kSphereValues;
  }
  // No collision detection, no contact or joint-limit rows, no constraint solver: the passive forces replace
  // them. The callback is process-global; it touches only models that carry the field.
  m->opt.disableflags |= mjDSBL_CONTACT | mjDSBL_CONSTRAINT;
  mjcb_passive = PassiveCallback;
}

bool CarriesSmoothContacts(const mjModel* m) { return m->nnumeric > 0 && CarriedData(m) != nullptr; }

std::vector<ContactSphere> CarriedContactSpheres(const mjModel* m, SmoothContactParameters* parameters) {
  std::vector<ContactSphere> spheres;
  const double* data = CarriedData(m);
  if (!data) return spheres;
  if (parameters) *parameters = UnpackParameters(data);
  const int count = static_cast<int>(data[kParameterCount]);
  const double* sphere = data + kParameterCount + 1;
  for (int i = 0; i < count; i++, sphere += kSphereValues) {
    ContactSphere s;
    s.body = static_cast<int>(sphere[0]);
    std::memcpy(s.pos, sphere + 1, sizeof(s.pos));
    s.radius = sphere[4];
    spheres.push_back(s);
  }
  return spheres;
}

namespace {

// One contact sphere's state, force and the derivatives the implicit step uses.
struct SphereContact {
  // Position-dependent.
  bool near = false;   // in or near the ground (closer than the cutoff)
  double point[3];     // the sphere's lowest point
  double spring = 0;   // k s sp(depth / s)
  double normal_position_slope_of_spring = 0;  // k sigmoid(depth / s)
  // Velocity-dependent.
  double v[3];         // the lowest point's velocity
  double force[3];     // the ground's force on it
  double normal_position_slope = 0;  // -dn/dz >= 0 (the spring's stiffness at this depth)
  double normal_velocity_slope = 0;  // -dn/dv_z >= 0
  double friction_slope[3] = {0, 0, 0};  // -df_t/dv_t >= 0 (symmetric 2 x 2: xx, xy, yy)
  double friction_direction[2] = {0, 0};  // mu v_t / rho: f_t = -n friction_direction

  // The sphere's part of the implicit step: P = -(h dF/dv + h^2 dF/dp) (3 x 3) and kv = h^2 (dF/dp) v.
  void ImplicitWeights(double h, double P[3][3], double kv[3]) const {
    const double normal = h * normal_velocity_slope + h * h * normal_position_slope;
    P[0][0] = h * friction_slope[0];
    P[0][1] = h * friction_slope[1];
    P[0][2] = -friction_direction[0] * normal;
    P[1][0] = h * friction_slope[1];
    P[1][1] = h * friction_slope[2];
    P[1][2] = -friction_direction[1] * normal;
    P[2][0] = 0;
    P[2][1] = 0;
    P[2][2] = normal;
    const double z = h * h * normal_position_slope * v[2];
    kv[0] = friction_direction[0] * z;
    kv[1] = friction_direction[1] * z;
    kv[2] = -z;
  }
};

// The position-dependent part of sphere `sphere` (its packed values) at d's positions; jacp (3 x nv) receives
// the Jacobian of its lowest point when it is near the ground.
SphereContact EvaluateSpherePosition(const mjModel* m, const mjData* d, const SmoothContactParameters& p,
                                     const double* sphere, double* jacp) {
  SphereContact c;
  const int body = static_cast<int>(sphere[0]);
  const double* xpos = d->xpos + 3 * body;
  const double* xmat = d->xmat + 9 * body;
  const double radius = sphere[4];
  const double centre_z = xpos[2] + xmat[6] * sphere[1] + xmat[7] * sphere[2] + xmat[8] * sphere[3];
  const double depth = radius - (centre_z - p.ground_height);
  if (depth < -kCutoffWidths * p.smoothing) return c;
  c.near = true;
  for (int k = 0; k < 3; k++) {
    c.point[k] = xpos[k] + xmat[3 * k] * sphere[1] + xmat[3 * k + 1] * sphere[2] + xmat[3 * k + 2] * sphere[3];
  }
  c.point[2] -= radius;
  mj_jac(m, d, jacp, nullptr, c.point, body);
  const double x = depth / p.smoothing;
  c.spring = p.stiffness * p.smoothing * Softplus(x);
  c.normal_position_slope_of_spring = p.stiffness * Sigmoid(x);
  return c;
}

// The velocity-dependent part of a near sphere `c` whose lowest point moves at v.
void EvaluateSphereAtVelocity(const SmoothContactParameters& p, const double v[3], SphereContact* c) {
  for (int k = 0; k < 3; k++) c->v[k] = v[k];
  const double y = -p.dissipation * c->v[2];
  const double floor = Floor(y), floor_slope = Sigmoid((1 + y) / kFloorWidth);
  const double normal = c->spring * floor;
  c->normal_position_slope = c->normal_position_slope_of_spring * floor;
  c->normal_velocity_slope = c->spring * floor_slope * p.dissipation;
  const double rho = std::sqrt(c->v[0] * c->v[0] + c->v[1] * c->v[1] + p.slip_speed * p.slip_speed);
  const double mu_n = p.friction * normal;
  c->friction_direction[0] = p.friction * c->v[0] / rho;
  c->friction_direction[1] = p.friction * c->v[1] / rho;
  c->force[0] = -normal * c->friction_direction[0];
  c->force[1] = -normal * c->friction_direction[1];
  c->force[2] = normal;
  // -d f_t / d v_t = mu n (I / rho - v_t v_t' / rho^3)
  const double rho3 = rho * rho * rho;
  c->friction_slope[0] = mu_n * (1 / rho - c->v[0] * c->v[0] / rho3);
  c->friction_slope[1] = -mu_n * c->v[0] * c->v[1] / rho3;
  c->friction_slope[2] = mu_n * (1 / rho - c->v[1] * c->v[1] / rho3);
}

// The same at velocities qvel (jacp the sphere's lowest point's Jacobian).
void EvaluateSphereVelocity(const mjModel* m, const SmoothContactParameters& p, const double* jacp,
                            const double* qvel, SphereContact* c) {
  const int nv = m->nv;
  const double v[3] = {mju_dot(jacp, qvel, nv), mju_dot(jacp + nv, qvel, nv), mju_dot(jacp + 2 * nv, qvel, nv)};
  EvaluateSphereAtVelocity(p, v, c);
}

// A limited joint's penalty torque and its slopes (-dtau/dq >= 0, -dtau/dqdot >= 0).
struct LimitTorque {
  double torque = 0, position_slope = 0, velocity_slope = 0;
};

LimitTorque EvaluateLimit(const SmoothContactParameters& p, double q, double qdot, const double* range) {
  LimitTorque t;
  const double s = p.limit_smoothing;
  const double above = (q - range[1]) / s, below = (range[0] - q) / s;
  if (above > -kCutoffWidths) {
    const double y = p.limit_dissipation * qdot;
    const double spring = p.limit_stiffness * s * Softplus(above), floor = Floor(y);
    t.torque -= spring * floor;
    t.position_slope += p.limit_stiffness * Sigmoid(above) * floor;
    t.velocity_slope += spring * Sigmoid((1 + y) / kFloorWidth) * p.limit_dissipation;
  }
  if (below > -kCutoffWidths) {
    const double y = -p.limit_dissipation * qdot;
    const double spring = p.limit_stiffness * s * Softplus(below), floor = Floor(y);
    t.torque += spring * floor;
    t.position_slope += p.limit_stiffness * Sigmoid(below) * floor;
    t.velocity_slope += spring * Sigmoid((1 + y) / kFloorWidth) * p.limit_dissipation;
  }
  return t;
}

bool Limited(const mjModel* m, int j) {
  return m->jnt_limited[j] && (m->jnt_type[j] == mjJNT_HINGE || m->jnt_type[j] == mjJNT_SLIDE);
}

}  // namespace

namespace {

// The near spheres of the last evaluation on this thread, kept while a SmoothContactReuse is open: a
// differentiation's velocity and control columns keep the nominal's positions (so the Jacobians and springs
// stand), and the implicit step and its Newton residual follow a forward pass at the same state. Grown once,
// then reused without allocation.
struct ContactCache {
  int open = 0;  // SmoothContactReuse nesting on this thread
  const mjModel* m = nullptr;
  const mjData* d = nullptr;
  bool valid = false;
  std::vector<double> qpos, qvel;  // the state the contacts were evaluated at
  std::vector<SphereContact> contacts;
  std::vector<double> jacp;  // 3 x nv per contact
};

thread_local ContactCache t_cache;

bool SameValues(const std::vector<double>& kept, const double* values, int n) {
  return static_cast<int>(kept.size()) == n && std::memcmp(kept.data(), values, sizeof(double) * n) == 0;
}

// Evaluates every sphere at d's state into the cache (positions too unless only the velocities changed).
void EvaluateIntoCache(const mjModel* m, const mjData* d, const double* data) {
  ContactCache& c = t_cache;
  const SmoothContactParameters p = UnpackParameters(data);
  const int nv = m->nv;
  const bool same_positions = c.valid && c.m == m && c.d == d && SameValues(c.qpos, d->qpos, m->nq);
  if (!same_positions) {
    const int count = static_cast<int>(data[kParameterCount]);
    if (static_cast<int>(c.jacp.size()) < 3 * nv * count) c.jacp.resize(3 * nv * count);
    c.contacts.clear();
    for (int i = 0; i < count; i++) {
      double* jacp = c.jacp.data() + 3 * nv * c.contacts.size();
      const SphereContact s = EvaluateSpherePosition(m, d, p, data + kParameterCount + 1 + kSphereValues * i, jacp);
      if (s.near) c.contacts.push_back(s);
    }
    c.qpos.assign(d->qpos, d->qpos + m->nq);
  }
  for (size_t i = 0; i < c.contacts.size(); i++) {
    EvaluateSphereVelocity(m, p, c.jacp.data() + 3 * nv * i, d->qvel, &c.contacts[i]);
  }
  c.qvel.assign(d->qvel, d->qvel + nv);
  c.m = m;
  c.d = d;
  c.valid = true;
}

// Calls sphere(contact, jacp) for every contact sphere near the ground (jacp its lowest point's 3 x nv
// Jacobian) and limit(dof, qdot, torque) for every limited joint with its penalty, at d's state; returns how
// many spheres were near. Nothing for a model without smooth contacts.
template <typename SphereVisitor, typename LimitVisitor>
int VisitContacts(const mjModel* m, mjData* d, SphereVisitor sphere, LimitVisitor limit) {
  const double* data = CarriedData(m);
  if (!data) return 0;
  const SmoothContactParameters p = UnpackParameters(data);
  int near = 0;
  if (t_cache.open > 0) {
    ContactCache& c = t_cache;
    const bool current = c.valid && c.m == m && c.d == d && SameValues(c.qpos, d->qpos, m->nq) &&
                         SameValues(c.qvel, d->qvel, m->nv);
    if (!current) EvaluateIntoCache(m, d, data);
    for (size_t i = 0; i < c.contacts.size(); i++) sphere(c.contacts[i], c.jacp.data() + 3 * m->nv * i);
    near = static_cast<int>(c.contacts.size());
  } else {
    const int count = static_cast<int>(data[kParameterCount]);
    mjMARKSTACK;
    mjtNum* jacp = mj_stackAlloc(d, 3 * m->nv);
    for (int i = 0; i < count; i++) {
      SphereContact c = EvaluateSpherePosition(m, d, p, data + kParameterCount + 1 + kSphereValues * i, jacp);
      if (!c.near) continue;
      EvaluateSphereVelocity(m, p, jacp, d->qvel, &c);
      near++;
      sphere(c, jacp);
    }
    mjFREESTACK;
  }
  if (p.limit_stiffness > 0) {
    for (int j = 0; j < m->njnt; j++) {
      if (!Limited(m, j)) continue;
      const int dof = m->jnt_dofadr[j];
      const double qdot = d->qvel[dof];
      limit(dof, qdot, EvaluateLimit(p, d->qpos[m->jnt_qposadr[j]], qdot, m->jnt_range + 2 * j));
    }
  }
  return near;
}

// out (nv x nv) += J' E J over the columns of J (3 x nv) that are not zero; dofs (nv) and ej (3 nv) scratch.
void AddCongruence(int nv, const double* jacp, const double E[3][3], int* dofs, double* ej, double* out) {
  int n = 0;
  for (int k = 0; k < nv; k++) {
    if (jacp[k] != 0 || jacp[nv + k] != 0 || jacp[2 * nv + k] != 0) dofs[n++] = k;
  }
  for (int r = 0; r < 3; r++) {
    for (int a = 0; a < n; a++) {
      const int k = dofs[a];
      ej[r * nv + k] = E[r][0] * jacp[k] + E[r][1] * jacp[nv + k] + E[r][2] * jacp[2 * nv + k];
    }
  }
  for (int a = 0; a < n; a++) {
    const int row = dofs[a];
    for (int b = 0; b < n; b++) {
      const int col = dofs[b];
      out[row * nv + col] += jacp[row] * ej[col] + jacp[nv + row] * ej[nv + col] + jacp[2 * nv + row] * ej[2 * nv + col];
    }
  }
}

}  // namespace

SmoothContactReuse::SmoothContactReuse() { t_cache.open++; }

SmoothContactReuse::~SmoothContactReuse() {
  if (--t_cache.open == 0) t_cache.valid = false;
}

int AddSmoothContactForces(const mjModel* m, mjData* d, double* qfrc) {
  const int nv = m->nv;
  return VisitContacts(
      m, d,
      [&](const SphereContact& c, const mjtNum* jacp) {
        for (int k = 0; k < nv; k++) {
          qfrc[k] += jacp[k] * c.force[0] + jacp[nv + k] * c.force[1] + jacp[2 * nv + k] * c.force[2];
        }
      },
      [&](int dof, double, const LimitTorque& t) { qfrc[dof] += t.torque; });
}

void AddSmoothContactImplicitTerms(const mjModel* m, mjData* d, double h, double* W, double* rhs) {
  if (!CarriesSmoothContacts(m)) return;
  const int nv = m->nv;
  mjMARKSTACK;
  mjtNum* scratch = mj_stackAlloc(d, 3 * nv);
  int* dofs = reinterpret_cast<int*>(mj_stackAlloc(d, nv));
  VisitContacts(
      m, d,
      [&](const SphereContact& c, const mjtNum* jacp) {
        double g[3][3], kv[3];
        c.ImplicitWeights(h, g, kv);
        AddCongruence(nv, jacp, g, dofs, scratch, W);
        for (int k = 0; k < 3; k++) mju_addToScl(rhs, jacp + k * nv, kv[k], nv);
      },
      [&](int dof, double qdot, const LimitTorque& t) {
        W[dof * nv + dof] += h * t.velocity_slope + h * h * t.position_slope;
        rhs[dof] -= h * h * t.position_slope * qdot;
      });
  mjFREESTACK;
}

void AddSmoothContactNewtonResidual(const mjModel* m, mjData* d, double h, const double* dv0, double* out) {
  const int nv = m->nv;
  VisitContacts(
      m, d,
      [&](const SphereContact& c, const mjtNum* jacp) {
        // out += J' (kv - P J dv0)
        double g[3][3], kv[3], w[3], a[3];
        c.ImplicitWeights(h, g, kv);
        for (int k = 0; k < 3; k++) w[k] = mju_dot(jacp + k * nv, dv0, nv);
        for (int r = 0; r < 3; r++) a[r] = kv[r] - g[r][0] * w[0] - g[r][1] * w[1] - g[r][2] * w[2];
        for (int k = 0; k < 3; k++) mju_addToScl(out, jacp + k * nv, a[k], nv);
      },
      [&](int dof, double qdot, const LimitTorque& t) {
        out[dof] -= (h * t.velocity_slope + h * h * t.position_slope) * dv0[dof] + h * h * t.position_slope * qdot;
      });
}

namespace {

// The step of the force laws' local central differences, m/s (rad/s): far below the slip speed and the
// dissipation's scale, far above round-off.
constexpr double kLawStep = 1e-6;

}  // namespace

void AddSmoothContactVelocityJacobians(const mjModel* m, mjData* d, double h, const double* dv0, double* dresidual,
                                       double* dforce) {
  const double* data = CarriedData(m);
  if (!data) return;
  const SmoothContactParameters p = UnpackParameters(data);
  const int nv = m->nv;
  mjMARKSTACK;
  mjtNum* ej = mj_stackAlloc(d, 3 * nv);
  int* dofs = reinterpret_cast<int*>(mj_stackAlloc(d, nv));
  VisitContacts(
      m, d,
      [&](const SphereContact& c, const mjtNum* jacp) {
        // phi(v) = h F(v) + kv(v) - P(v) w, w = J dv0: the sphere's part of the Newton residual.
        double w[3];
        for (int k = 0; k < 3; k++) w[k] = mju_dot(jacp + k * nv, dv0, nv);
        double E[3][3], Df[3][3];
        for (int col = 0; col < 3; col++) {
          double phi[2][3], force[2][3];
          for (int side = 0; side < 2; side++) {
            double v[3] = {c.v[0], c.v[1], c.v[2]};
            v[col] += side == 0 ? kLawStep : -kLawStep;
            SphereContact e = c;
            EvaluateSphereAtVelocity(p, v, &e);
            double P[3][3], kv[3];
            e.ImplicitWeights(h, P, kv);
            for (int r = 0; r < 3; r++) {
              force[side][r] = e.force[r];
              phi[side][r] = h * e.force[r] + kv[r] - P[r][0] * w[0] - P[r][1] * w[1] - P[r][2] * w[2];
            }
          }
          for (int r = 0; r < 3; r++) {
            E[r][col] = (phi[0][r] - phi[1][r]) / (2 * kLawStep);
            Df[r][col] = (force[0][r] - force[1][r]) / (2 * kLawStep);
          }
        }
        AddCongruence(nv, jacp, E, dofs, ej, dresidual);
        AddCongruence(nv, jacp, Df, dofs, ej, dforce);
      },
      [&](int dof, double qdot, const LimitTorque&) {
        // psi(qdot) = h tau - h^2 k_q qdot - (h k_v + h^2 k_q) dv0: the limit's part of the Newton residual.
        const int j = m->dof_jntid[dof];
        const double q = d->qpos[m->jnt_qposadr[j]];
        double psi[2], tau[2];
        for (int side = 0; side < 2; side++) {
          const double v = qdot + (side == 0 ? kLawStep : -kLawStep);
          const LimitTorque t = EvaluateLimit(p, q, v, m->jnt_range + 2 * j);
          tau[side] = t.torque;
          psi[side] = h * t.torque - h * h * t.position_slope * v -
                      (h * t.velocity_slope + h * h * t.position_slope) * dv0[dof];
        }
        dresidual[dof * nv + dof] += (psi[0] - psi[1]) / (2 * kLawStep);
        dforce[dof * nv + dof] += (tau[0] - tau[1]) / (2 * kLawStep);
      });
  mjFREESTACK;
}

}  // namespace hmpc
