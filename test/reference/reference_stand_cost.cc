#include "test/reference/reference_stand_cost.h"

#include <mujoco/mujoco.h>

namespace hmpc {
namespace test {
namespace {

// Object ids, in the order of BehaviorLibrary::objects.
enum Object { kTorso, kPelvis, kHead, kRightFoot, kLeftFoot };

// Residual rows.
constexpr int kTorques = 0;           // 21: ctrl
constexpr int kJointVelocities = 21;  // 21: qvel of the hinge joints
constexpr int kPelvisAngular = 42;    // 3: pelvis angular velocity, world frame
constexpr int kHeadAcceleration = 45; // 3: head linear acceleration, gravity removed
constexpr int kStaticStability = 48;  // 2: CoM minus its closest point on the feet segment, ground plane
constexpr int kFaceForward = 50;      // 6: torso forward axis minus pelvis, right foot, left foot forward axes (xy)
constexpr int kUpright = 56;          // 9: z axes of torso, right foot, left foot minus world z
constexpr int kHeight = 65;           // 1: torso height minus the target
constexpr int kComVelocity = 66;      // 2: centre-of-mass velocity in the ground plane
constexpr int kSupportCentre = 68;    // 2: CoM minus the midpoint of the feet centres, ground plane
constexpr int kResidualDim = 70;

constexpr int kNu = 21;
constexpr int kHinges = 21;

// The foot's centre lies this far ahead of the foot body's origin along its x axis (the capsules run from
// -0.07 to 0.14 m).
constexpr double kFootCentreOffset = 0.035;

void FootCentre(const mjData* d, int body, double out[3]) {
  const double* p = d->xpos + 3 * body;
  const double* R = d->xmat + 9 * body;
  for (int k = 0; k < 3; k++) out[k] = p[k] + kFootCentreOffset * R[3 * k];
}

// Offset from the closest point of segment [a, b] to p, in the ground plane.
void SegmentOffsetXY(const double p[3], const double a[3], const double b[3], double out[2]) {
  const double ab[2] = {b[0] - a[0], b[1] - a[1]};
  const double ap[2] = {p[0] - a[0], p[1] - a[1]};
  const double length2 = ab[0] * ab[0] + ab[1] * ab[1];
  double t = length2 > 0 ? (ap[0] * ab[0] + ap[1] * ab[1]) / length2 : 0;
  t = t < 0 ? 0 : (t > 1 ? 1 : t);
  out[0] = ap[0] - t * ab[0];
  out[1] = ap[1] - t * ab[1];
}

void StandResidual(const mjModel* m, mjData* d, const ResidualContext& context, double* r) {
  const int* id = context.ids;
  for (int i = 0; i < kNu; i++) r[kTorques + i] = d->ctrl[i];
  for (int i = 0; i < kHinges; i++) r[kJointVelocities + i] = d->qvel[6 + i];

  double velocity[6];
  mj_objectVelocity(m, d, mjOBJ_BODY, id[kPelvis], velocity, 0);
  for (int k = 0; k < 3; k++) r[kPelvisAngular + k] = velocity[k];

  // cacc (body accelerations) is filled by mj_rnePostConstraint; it carries -gravity as a fictitious
  // acceleration of the world, so gravity is added back.
  mj_rnePostConstraint(m, d);
  double acceleration[6];
  mj_objectAcceleration(m, d, mjOBJ_BODY, id[kHead], acceleration, 0);
  for (int k = 0; k < 3; k++) r[kHeadAcceleration + k] = acceleration[3 + k] + m->opt.gravity[k];

  double right[3], left[3];
  FootCentre(d, id[kRightFoot], right);
  FootCentre(d, id[kLeftFoot], left);
  const double* com = d->subtree_com + 3 * id[kTorso];
  SegmentOffsetXY(com, right, left, r + kStaticStability);
  r[kSupportCentre + 0] = com[0] - 0.5 * (right[0] + left[0]);
  r[kSupportCentre + 1] = com[1] - 0.5 * (right[1] + left[1]);

  const double* torso = d->xmat + 9 * id[kTorso];
  const int others[3] = {id[kPelvis], id[kRightFoot], id[kLeftFoot]};
  for (int b = 0; b < 3; b++) {
    const double* R = d->xmat + 9 * others[b];
    r[kFaceForward + 2 * b + 0] = torso[0] - R[0];
    r[kFaceForward + 2 * b + 1] = torso[3] - R[3];
  }

  const int upright[3] = {id[kTorso], id[kRightFoot], id[kLeftFoot]};
  for (int b = 0; b < 3; b++) {
    const double* R = d->xmat + 9 * upright[b];
    r[kUpright + 3 * b + 0] = R[2];
    r[kUpright + 3 * b + 1] = R[5];
    r[kUpright + 3 * b + 2] = R[8] - 1;
  }

  r[kHeight] = d->xpos[3 * id[kTorso] + 2] - context.parameters[0];

  // subtree_linvel is filled by mj_subtreeVel, which MuJoCo calls only for sensors that need it.
  mj_subtreeVel(m, d);
  r[kComVelocity + 0] = d->subtree_linvel[3 * id[kTorso] + 0];
  r[kComVelocity + 1] = d->subtree_linvel[3 * id[kTorso] + 1];
}

TermDefinition Term(const char* name, int offset, int dim, NormType type, double a, double weight,
                    const char* origin) {
  TermDefinition t;
  t.name = name;
  t.residual_offset = offset;
  t.dim = dim;
  t.norm.type = type;
  t.norm.parameter = {a, 0.0};
  t.weight = weight;
  t.weight_min = 0;
  t.weight_max = 1e4;
  t.origin = origin;
  return t;
}

BehaviorLibrary MakeStandLibrary() {
  BehaviorLibrary library;
  library.name = "stand (hand-written reference)";
  library.robot_model = "humanoid/humanoid.xml";
  library.residual_dim = kResidualDim;
  library.parameter_dim = 1;
  library.residual = StandResidual;
  library.objects = {{mjOBJ_BODY, "torso"},
                     {mjOBJ_BODY, "pelvis"},
                     {mjOBJ_BODY, "head"},
                     {mjOBJ_BODY, "right_foot"},
                     {mjOBJ_BODY, "left_foot"}};
  ParameterDefinition height;
  height.name = "stand_height";
  height.offset = 0;
  // Atlas stood its torso at 1.2 m; this humanoid's torso stands at about 1.28 m with straight legs, so the
  // target leaves the knees slightly bent.
  height.value = {1.25};
  height.unit = "m";
  library.parameters = {height};

  CostDefinition stand;
  stand.name = "stand";
  stand.terms = {
      Term("joint_torques", kTorques, kNu, NormType::kQuadratic, 0, 0.1, "common"),
      Term("joint_velocities", kJointVelocities, kHinges, NormType::kQuadratic, 0, 0.02, "common"),
      Term("pelvis_angular_velocity", kPelvisAngular, 3, NormType::kQuadratic, 0, 0.5, "common"),
      Term("head_acceleration", kHeadAcceleration, 3, NormType::kQuadratic, 0, 0.005, "common"),
      // The seed's static stability (CoM to the segment between the feet) is kept at weight 0: it costs nothing
      // for lateral CoM motion between the feet, and with it the humanoid fell in 3 of 5 seeds under 50 N
      // pushes; with support_centre below, the CoM to the segment's midpoint, 0 of 10 fell (BENCHMARKS.md).
      Term("static_stability", kStaticStability, 2, NormType::kSmoothAbs, 0.1, 0, "standing"),
      Term("support_centre", kSupportCentre, 2, NormType::kSmoothAbs, 0.1, 50, "standing"),
      Term("face_forward", kFaceForward, 6, NormType::kSmoothAbs, 0.1, 5, "standing"),
      Term("stand_upright", kUpright, 9, NormType::kSmoothAbs, 0.1, 10, "standing"),
      Term("stand_height", kHeight, 1, NormType::kSmoothAbs, 0.2, 100, "standing"),
      Term("com_velocity", kComVelocity, 2, NormType::kQuadratic, 0, 10, "standing"),
  };
  library.costs = {stand};
  library.default_cost = "stand";
  return library;
}

}  // namespace

const BehaviorLibrary& ReferenceStandLibrary() {
  static const BehaviorLibrary library = MakeStandLibrary();
  return library;
}

}  // namespace test
}  // namespace hmpc
