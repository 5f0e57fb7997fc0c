#include "runtime/model/ground_height.h"

#include <algorithm>
#include <cmath>

namespace hmpc {

double LowestGeomHeight(const mjModel* m, const mjData* d) {
  double lowest = INFINITY;
  for (int g = 0; g < m->ngeom; g++) {
    if (m->geom_bodyid[g] == 0) continue;  // the floor
    const double* p = d->geom_xpos + 3 * g;
    const double* R = d->geom_xmat + 9 * g;
    double bottom = p[2] - m->geom_rbound[g];
    if (m->geom_type[g] == mjGEOM_CAPSULE) {
      bottom = p[2] - std::fabs(R[8]) * m->geom_size[3 * g + 1] - m->geom_size[3 * g];
    } else if (m->geom_type[g] == mjGEOM_SPHERE) {
      bottom = p[2] - m->geom_size[3 * g];
    }
    lowest = std::min(lowest, bottom);
  }
  return lowest;
}

}  // namespace hmpc
