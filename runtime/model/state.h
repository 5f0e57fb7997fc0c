// The robot's state as the planner and the controller exchange it.
#pragma once

#include <mujoco/mujoco.h>

#include <vector>

namespace hmpc {

/// Time and the MuJoCo state vectors (qpos, qvel, act) plus the mocap poses (targets the operator moves).
/// Sized once by Allocate; copying between states of one model never allocates.
struct State {
  double time = 0;
  std::vector<double> qpos, qvel, act, mocap_pos, mocap_quat;

  void Allocate(const mjModel* m);
  /// Copies the state of `d` (sizes must match the model Allocate was given).
  void FromData(const mjData* d);
  /// Writes this state into `d`.
  void ToData(mjData* d) const;
  /// True when every entry is finite.
  bool IsFinite() const;
};

}  // namespace hmpc
