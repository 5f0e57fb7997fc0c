#include "runtime/sim/ground_contact.h"

namespace hmpc {

bool TouchesGround(const mjModel* m, const mjData* d, int body) {
  if (body < 0) return false;
  for (int i = 0; i < d->ncon; i++) {
    const int b1 = m->geom_bodyid[d->contact[i].geom1], b2 = m->geom_bodyid[d->contact[i].geom2];
    if ((b1 == body && b2 == 0) || (b2 == body && b1 == 0)) return true;
  }
  return false;
}

}  // namespace hmpc
