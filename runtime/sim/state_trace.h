// A trace of a closed-loop run for people and plots: every `interval` seconds of sim time, the active cost and
// where the robot's body, centre of mass and feet are, which feet touch the ground (TouchesGround), how the torso
// and the pelvis lie, where the head, pelvis, hands and shins are, and every hinge and slide joint's angle
// (`qpos`), which is what a pose is read and copied by; on the estimate, the estimated root beside its truth.
#pragma once

#include <mujoco/mujoco.h>

#include <string>
#include <vector>

#include "runtime/model/state.h"
#include "runtime/sim/estimated_state.h"

namespace hmpc {

class StateTrace {
 public:
  /// Rows for `seconds` of sim time are allocated here, so that Record never allocates (it runs at 1 kHz).
  /// With `estimate` (the run's estimator, on the estimate or beside it), each row also holds the root's
  /// estimated and true position and velocity (MuJoCo's qpos[0:3], qvel[0:3]), whether the estimate was
  /// confident, and how many contacts its last update believed still.
  StateTrace(const mjModel* m, double seconds, double interval, const EstimatedState* estimate = nullptr);
  /// Records a row when `interval` has passed since the last; `cost` is the active cost's index.
  void Record(const mjData* d, int cost);
  /// Writes the rows as CSV with a header; false and why when the file cannot be written.
  bool Write(const std::string& path, const std::vector<std::string>& cost_names, std::string* error) const;

 private:
  static constexpr int kLimbs = 6;
  // The bodies whose positions are columns (x, y, z each), in column order; the pelvis's up axis is one too.
  static constexpr const char* kLimbNames[kLimbs] = {"head", "pelvis", "right_hand", "left_hand", "right_shin",
                                                     "left_shin"};
  static constexpr int kPelvis = 1;
  static constexpr int kFixedColumns = 18 + 3 * kLimbs;
  static constexpr int kEstimateColumns = 14;
  int Columns() const {
    return kFixedColumns + static_cast<int>(joints_.size()) + (estimate_ != nullptr ? kEstimateColumns : 0);
  }
  const EstimatedState* estimate_;
  State estimated_;  // scratch for the estimate of a row
  const mjModel* model_;
  double interval_;
  double next_ = -1;
  int torso_, right_foot_, left_foot_;
  int limbs_[kLimbs];
  std::vector<int> joints_;   // the hinge and slide joints, in model order: one column each after the fixed ones
  std::vector<double> rows_;  // Columns() values per row
  std::vector<int> costs_;
  size_t count_ = 0;
};

}  // namespace hmpc
