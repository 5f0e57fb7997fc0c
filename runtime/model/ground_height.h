// How high a robot's lowest point is: where a robot that starts on the ground stands.
#pragma once

#include <mujoco/mujoco.h>

namespace hmpc {

/// The height above z = 0 of the lowest point of the robot's geoms (every geom not on the world body) at the
/// poses of `d` (after mj_kinematics): exact for capsules and spheres, the bounding sphere's for others.
/// Infinity when the model has none.
double LowestGeomHeight(const mjModel* m, const mjData* d);

}  // namespace hmpc
