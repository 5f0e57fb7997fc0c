// A translucent copy of the robot drawn into a scene at another state: the plan's last knot, or the
// simulator's true state beside the estimate.
#pragma once

#include <mujoco/mujoco.h>

namespace hmpc {

/// Appends the robot's geoms (those `option` shows) at `qpos` to `scene`, as far as it has room, coloured
/// `rgba` (its alpha the ghost's translucency; null keeps each geom's colour at alpha 0.25) and not
/// selectable. `scratch` is a data of `model` that the kinematics overwrite.
void AddRobotGhost(const mjModel* model, mjData* scratch, const mjvOption& option, const double* qpos,
                   const float* rgba, mjvScene* scene);

}  // namespace hmpc
