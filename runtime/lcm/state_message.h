// The robot state message: filled from the simulated robot's data, read back into a State with checks.
#pragma once

#include <mujoco/mujoco.h>

#include <cstdint>
#include <string>

#include "hmpc/lcmt_robot_state.hpp"
#include "runtime/model/state.h"

namespace hmpc {

/// Fills `msg` from `d` (after mj_step or mj_forward): time, qpos, qvel, act, and the raw sensors a real robot
/// has: encoders of the joints the actuators drive, and an IMU on the root body (orientation, angular velocity
/// and the linear acceleration an accelerometer reads, gravity included). Calls mj_rnePostConstraint on `d`.
/// Reuses the message's storage: after the first call it does not allocate.
void FillStateMessage(const mjModel* m, mjData* d, int64_t sequence, int64_t utime, lcmt_robot_state* msg);

/// Reads `msg` into `state` (allocated for `m`; its mocap arrays are left alone). False, and why, when the
/// sizes do not match the model or a value is not finite.
bool StateFromMessage(const lcmt_robot_state& msg, const mjModel* m, State* state, std::string* why);

}  // namespace hmpc
