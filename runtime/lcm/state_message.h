// The robot state message: filled from the simulated robot's data or an estimate, read back into a State with
// checks.
#pragma once

#include <mujoco/mujoco.h>

#include <cstdint>
#include <string>

#include "hmpc/lcmt_robot_state.hpp"
#include "runtime/model/state.h"

namespace hmpc {

/// Fills `msg` from `d`: time, qpos, qvel, act. Reuses the message's storage: after the first call it does not
/// allocate.
void FillStateMessage(const mjModel* m, const mjData* d, int64_t sequence, int64_t utime, lcmt_robot_state* msg);

/// The same from a State (an estimate): time, qpos, qvel, act.
void FillStateMessage(const State& state, int64_t sequence, int64_t utime, lcmt_robot_state* msg);

/// Reads `msg` into `state` (allocated for `m`; its mocap arrays are left alone). False, and why, when the
/// sizes do not match the model or a value is not finite.
bool StateFromMessage(const lcmt_robot_state& msg, const mjModel* m, State* state, std::string* why);

}  // namespace hmpc
