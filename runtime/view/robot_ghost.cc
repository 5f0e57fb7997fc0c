#include "runtime/view/robot_ghost.h"

namespace hmpc {

void AddRobotGhost(const mjModel* model, mjData* scratch, const mjvOption& option, const double* qpos,
                   const float* rgba, mjvScene* scene) {
  mju_copy(scratch->qpos, qpos, model->nq);
  mj_kinematics(model, scratch);
  mj_camlight(model, scratch);
  const int first = scene->ngeom;
  mjvOption ghost_option = option;
  mjv_addGeoms(model, scratch, &ghost_option, nullptr, mjCAT_DYNAMIC, scene);
  for (int g = first; g < scene->ngeom; g++) {
    if (rgba) {
      for (int k = 0; k < 4; k++) scene->geoms[g].rgba[k] = rgba[k];
    } else {
      scene->geoms[g].rgba[3] = 0.25f;
    }
    scene->geoms[g].segid = -1;
  }
}

}  // namespace hmpc
