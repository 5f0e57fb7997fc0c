// Geometric helpers that generated behavior code calls. Header-only, so that a behavior compiled into a shared
// library needs nothing of the runtime but its headers (and MuJoCo).
#pragma once

#include <mujoco/mujoco.h>

#include <cmath>

namespace hmpc {
namespace generated {

/// to[0, n) = from[0, n). Inline, unlike mju_copy: generated code copies many short vectors.
inline void Copy(double* to, const double* from, int n) {
  for (int i = 0; i < n; i++) to[i] = from[i];
}

/// to[0, n) = 0.
inline void Zero(double* to, int n) {
  for (int i = 0; i < n; i++) to[i] = 0;
}

/// Offset from the closest point of segment [a, b] to p, in the ground plane (2 values).
inline void SegmentOffsetXY(const double* p, const double* a, const double* b, double* out) {
  const double ab[2] = {b[0] - a[0], b[1] - a[1]};
  const double ap[2] = {p[0] - a[0], p[1] - a[1]};
  const double length2 = ab[0] * ab[0] + ab[1] * ab[1];
  double t = length2 > 0 ? (ap[0] * ab[0] + ap[1] * ab[1]) / length2 : 0;
  t = t < 0 ? 0 : (t > 1 ? 1 : t);
  out[0] = ap[0] - t * ab[0];
  out[1] = ap[1] - t * ab[1];
}

/// Offset from the closest point of segment [a, b] to p, in space (3 values).
inline void SegmentOffset(const double* p, const double* a, const double* b, double* out) {
  const double ab[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double ap[3] = {p[0] - a[0], p[1] - a[1], p[2] - a[2]};
  const double length2 = ab[0] * ab[0] + ab[1] * ab[1] + ab[2] * ab[2];
  double t = length2 > 0 ? (ap[0] * ab[0] + ap[1] * ab[1] + ap[2] * ab[2]) / length2 : 0;
  t = t < 0 ? 0 : (t > 1 ? 1 : t);
  for (int k = 0; k < 3; k++) out[k] = ap[k] - t * ab[k];
}

/// The unit horizontal direction of the x axis of rotation matrix R (row-major, MuJoCo's xmat); the world x
/// axis when that axis is vertical.
inline void Heading(const double* R, double* out) {
  const double x = R[0], y = R[3];
  const double length = std::sqrt(x * x + y * y);
  out[0] = length > 1e-12 ? x / length : 1;
  out[1] = length > 1e-12 ? y / length : 0;
  out[2] = 0;
}

/// v / |v|; zero when |v| is zero.
inline void Normalize(const double* v, int n, double* out) {
  double sum = 0;
  for (int i = 0; i < n; i++) sum += v[i] * v[i];
  const double length = std::sqrt(sum);
  for (int i = 0; i < n; i++) out[i] = length > 0 ? v[i] / length : 0;
}

/// The linear velocity of the centre of mass of body `body`'s subtree, bit for bit what mj_subtreeVel leaves
/// in subtree_linvel (the same MuJoCo calls in the same order: each body's momentum at its centre of mass, summed
/// from the leaves up, times the reciprocal of the subtree's mass), for that subtree alone and without the
/// angular momenta mj_subtreeVel also computes for every body, which cost several times more. MuJoCo numbers
/// bodies depth first, so the subtree is the bodies from `body` up to the first whose parent comes before it.
inline void SubtreeLinvel(const mjModel* m, mjData* d, int body, double* out) {
  int end = body + 1;
  while (end < m->nbody && m->body_parentid[end] >= body) end++;
  mjMARKSTACK;
  mjtNum* momentum = mj_stackAlloc(d, 3 * (end - body));  // [i - body]: body i's subtree momentum
  for (int i = body; i < end; i++) {
    mjtNum velocity[6];  // [angular; linear] at the body's centre of mass, world frame
    mj_objectVelocity(m, d, mjOBJ_BODY, i, velocity, 0);
    mju_scl3(momentum + 3 * (i - body), velocity + 3, m->body_mass[i]);
  }
  for (int i = end - 1; i > body; i--) {
    mju_addTo3(momentum + 3 * (m->body_parentid[i] - body), momentum + 3 * (i - body));
  }
  mju_scl3(out, momentum, 1 / mjMAX(mjMINVAL, m->body_subtreemass[body]));
  mjFREESTACK;
}

}  // namespace generated
}  // namespace hmpc
