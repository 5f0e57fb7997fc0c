// Whether a body stands on the ground: the one contact test of the scenario measures and the run trace.
#pragma once

#include <mujoco/mujoco.h>

namespace hmpc {

/// True when a geom of `body` touches a geom of the world body (the floor). False for body < 0.
bool TouchesGround(const mjModel* m, const mjData* d, int body);

}  // namespace hmpc
